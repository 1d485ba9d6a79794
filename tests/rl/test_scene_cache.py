"""Processes sharing a robot cache build a robot once: a study's two trainings of one limb start
together, and the second must use the first one's build, not race it into the same folder."""

import multiprocessing as mp

from linkforge.build import build
from linkforge.design.presets import for_limb
from linkforge.rl.scene import cache_lock, cached_build_dir, robot_xml_path


def _robot_xml(cache, queue):
    queue.put(str(robot_xml_path("bennett", "closed", cache)))


def test_a_process_waits_for_the_build_another_is_writing(tmp_path):
    design = for_limb("bennett")
    out = cached_build_dir(design, "closed", tmp_path)
    ctx = mp.get_context("spawn")
    queue = ctx.Queue()
    with cache_lock(out):  # this process is the first builder
        child = ctx.Process(target=_robot_xml, args=(tmp_path, queue))
        child.start()
        build(design, out, formats="mjcf", force=True)
        built = (out / "mjcf" / "robot.xml").stat()
    child.join(timeout=300)
    assert child.exitcode == 0
    assert queue.get(timeout=5) == str(out / "mjcf" / "robot.xml")
    after = (out / "mjcf" / "robot.xml").stat()
    # the child waited and used this build: it did not write (or swap in) its own
    assert (after.st_ino, after.st_mtime_ns) == (built.st_ino, built.st_mtime_ns)
    assert not [p.name for p in tmp_path.iterdir() if ".old-" in p.name or "staging" in p.name]
