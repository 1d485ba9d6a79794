"""The resumable stage runner: skip when up to date, rerun when inputs or outputs change."""

import json

import pytest

from linkforge.bench.errors import StudyError
from linkforge.bench.stages import Stage, hash_outputs, run_stages, stamp_path


def _pipeline(root, cfg, calls):
    def make_a():
        calls.append("a")
        (root / "a").mkdir(exist_ok=True)
        (root / "a" / "x.txt").write_text(f"a {cfg['a']}\n")

    def make_b():
        calls.append("b")
        (root / "b.txt").write_text((root / "a" / "x.txt").read_text() + f"b {cfg['b']}\n")

    return [Stage("a", lambda: {"a": cfg["a"]}, ["a"], make_a),
            Stage("b", lambda: {"b": cfg["b"], "up": hash_outputs(root, ["a"])}, ["b.txt"], make_b)]


def test_skip_rerun_and_propagate(tmp_path):
    cfg, calls = {"a": 1, "b": 1}, []
    st = [s["status"] for s in run_stages(tmp_path, _pipeline(tmp_path, cfg, calls))]
    assert st == ["ran", "ran"] and calls == ["a", "b"]
    st = [s["status"] for s in run_stages(tmp_path, _pipeline(tmp_path, cfg, calls))]
    assert st == ["skipped", "skipped"] and calls == ["a", "b"]
    cfg["b"] = 2  # only b's inputs change
    st = [s["status"] for s in run_stages(tmp_path, _pipeline(tmp_path, cfg, calls))]
    assert st == ["skipped", "ran"]
    cfg["a"] = 2  # a changes, and b depends on a's outputs
    st = [s["status"] for s in run_stages(tmp_path, _pipeline(tmp_path, cfg, calls))]
    assert st == ["ran", "ran"]
    assert (tmp_path / "b.txt").read_text() == "a 2\nb 2\n"


def test_changed_or_missing_output_reruns(tmp_path):
    cfg, calls = {"a": 1, "b": 1}, []
    run_stages(tmp_path, _pipeline(tmp_path, cfg, calls))
    (tmp_path / "b.txt").write_text("edited by hand\n")
    st = [s["status"] for s in run_stages(tmp_path, _pipeline(tmp_path, cfg, calls))]
    assert st == ["skipped", "ran"]
    (tmp_path / "a" / "x.txt").unlink()
    st = [s["status"] for s in run_stages(tmp_path, _pipeline(tmp_path, cfg, calls))]
    assert st == ["ran", "skipped"]  # a reproduces the same file, so b's inputs are unchanged


def test_interrupted_stage_resumes(tmp_path):
    cfg, calls = {"a": 1, "b": 1}, []
    stages = _pipeline(tmp_path, cfg, calls)

    def crash():
        raise KeyboardInterrupt

    broken = [stages[0], Stage("b", stages[1].inputs, ["b.txt"], crash)]
    with pytest.raises(KeyboardInterrupt):
        run_stages(tmp_path, broken)
    assert stamp_path(tmp_path, "a").exists() and not stamp_path(tmp_path, "b").exists()
    st = [s["status"] for s in run_stages(tmp_path, _pipeline(tmp_path, cfg, calls))]
    assert st == ["skipped", "ran"]
    stamp = json.loads(stamp_path(tmp_path, "b").read_text())
    assert set(stamp["files"]) == {"b.txt"}


def test_stage_must_write_its_outputs(tmp_path):
    with pytest.raises(StudyError, match="without writing"):
        run_stages(tmp_path, [Stage("lazy", lambda: {}, ["nothing.txt"], lambda: None)])


def _meet(root: str, me: str, other: str, threads: int) -> None:
    """A child stage that finishes only once the other one has started: it proves the two ran at once."""
    import os
    import time
    from pathlib import Path

    r = Path(root)
    (r / f"{me}.started").write_text(str(os.getpid()))
    t0 = time.time()
    while not (r / f"{other}.started").exists():
        if time.time() - t0 > 60:
            raise SystemExit(3)
        time.sleep(0.05)
    (r / f"{me}.txt").write_text(f"{threads}\n")


def test_a_group_runs_at_once_in_separate_processes(tmp_path):
    import os

    def stage(me, other):
        return Stage(me, lambda: {"s": me}, [f"{me}.txt"], lambda: None,
                     child=(_meet, (str(tmp_path), me, other)))

    done = run_stages(tmp_path, [stage("a", "b"), stage("b", "a")], jobs=2)
    assert [d["status"] for d in done] == ["ran", "ran"]
    pids = {(tmp_path / f"{n}.started").read_text() for n in "ab"}
    assert len(pids) == 2 and str(os.getpid()) not in pids
    # each started beside the other: one thread each
    assert [(tmp_path / f"{n}.txt").read_text() for n in "ab"] == ["1\n", "1\n"]
    assert stamp_path(tmp_path, "a").exists() and stamp_path(tmp_path, "b").exists()
    # up to date now: nothing starts
    assert [d["status"] for d in run_stages(tmp_path, [stage("a", "b"), stage("b", "a")], jobs=2)] == ["skipped"] * 2


def _fail(threads: int) -> None:
    raise SystemExit(5)


def test_a_failing_process_stops_the_group_without_a_stamp(tmp_path):
    st = [Stage(n, lambda: {}, [f"{n}.txt"], lambda: None, child=(_fail, ())) for n in ("a", "b")]
    with pytest.raises(StudyError, match="failed in its process"):
        run_stages(tmp_path, st, jobs=2)
    assert not stamp_path(tmp_path, "a").exists() and not stamp_path(tmp_path, "b").exists()


def _write(root: str, name: str, threads: int) -> None:
    from pathlib import Path

    (Path(root) / f"{name}.txt").write_text("done\n")


def test_each_stamp_records_when_its_own_process_ran(tmp_path):
    """Three stages of a group, two at a time: the third starts only when a slot is free, and each stamp
    says when its own process started and ended (not when the group ended)."""
    def stage(name, child):
        return Stage(name, lambda: {"s": name}, [f"{name}.txt"], lambda: None, child=child)

    st = [stage("a", (_meet, (str(tmp_path), "a", "b"))), stage("b", (_meet, (str(tmp_path), "b", "a"))),
          stage("c", (_write, (str(tmp_path), "c")))]
    run_stages(tmp_path, st, jobs=2)
    ran = {n: json.loads(stamp_path(tmp_path, n).read_text())["ran_unix"] for n in "abc"}
    assert all(t0 < t1 for t0, t1 in ran.values())
    assert ran["c"][0] >= min(ran["a"][1], ran["b"][1])  # it waited for a free slot, and a, b ended before


def _after(root: str, name: str, needs: str, threads: int) -> None:
    """A child stage that needs another stage's output (a fine-tune needs its pre-training's checkpoint)."""
    from pathlib import Path

    if not (Path(root) / f"{needs}.txt").exists():
        raise SystemExit(4)
    (Path(root) / f"{name}.txt").write_text("done\n")


def test_stages_of_a_later_group_start_only_when_the_earlier_group_ended(tmp_path):
    """pre/a, pre/b then fine/a, fine/b, two at a time: every pre-training ends before a fine-tune starts
    (and a fine-tune's inputs, read when its group starts, see its pre-training's outputs)."""
    seen = {}

    def stage(name, group, child):
        def inputs(name=name):
            seen[name] = sorted(p.name for p in tmp_path.glob("*.txt"))
            return {"s": name}

        return Stage(name, inputs, [f"{name.replace('/', '_')}.txt"], lambda: None, child=child, group=group)

    st = [stage(f"pre/{n}", "pre", (_write, (str(tmp_path), f"pre_{n}"))) for n in "ab"]
    st += [stage(f"fine/{n}", "fine", (_after, (str(tmp_path), f"fine_{n}", f"pre_{n}"))) for n in "ab"]
    assert [d["status"] for d in run_stages(tmp_path, st, jobs=2)] == ["ran"] * 4
    assert seen["fine/a"] == seen["fine/b"] == ["pre_a.txt", "pre_b.txt"]
    ran = {s.name: json.loads(stamp_path(tmp_path, s.name).read_text())["ran_unix"] for s in st}
    assert min(ran[f"fine/{n}"][0] for n in "ab") >= max(ran[f"pre/{n}"][1] for n in "ab")
