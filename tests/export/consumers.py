"""The program that consumes each exported format, as a function (build_dir, limb) -> None that
raises AssertionError when the consumer rejects the file. MuJoCo's formats are tested in
tests/model and tests/check by the MJCF's owners; print files in tests/mesh."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

ELSEWHERE = {
    "mjcf": "MuJoCo compiles it in tests/model/test_mjcf.py",
    "open-chain": "MuJoCo compiles it in tests/model/test_mjcf.py and tests/check/test_check.py",
    "cut-chain": "MuJoCo compiles it in tests/model/test_cut_chain.py",
}


def _joints_per_leg(limb: str, variant: str) -> int:
    wheel = limb.endswith("wheel")
    return (5 if variant == "closed" else 3) + (1 if wheel else 0)


def check_urdf(path: Path) -> None:
    exe = shutil.which("check_urdf")
    assert exe, "check_urdf is missing: run `make system-deps` (Debian liburdfdom-tools)"
    r = subprocess.run([exe, str(path)], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "Successfully Parsed XML" in r.stdout, f"check_urdf {path.name}: {r.stdout}{r.stderr}"


def yourdfpy_load(path: Path, movable: int) -> None:
    import yourdfpy

    u = yourdfpy.URDF.load(str(path), load_meshes=True, build_collision_scene_graph=True,
                           load_collision_meshes=True)
    assert u.validate(), f"yourdfpy rejects {path.name}"
    assert u.num_actuated_joints == movable, (u.num_actuated_joints, movable)
    meshes = [g.geometry.mesh.filename for link in u.link_map.values() for g in (*link.visuals, *link.collisions)
              if g.geometry.mesh is not None]
    absent = [f for f in meshes if not (path.parent / f).is_file()]
    assert not absent, f"{path.name} names missing meshes: {absent[:3]}"
    empty = [k for k, m in u.scene.geometry.items() if len(getattr(m, "vertices", [])) == 0]
    assert not empty, f"yourdfpy loaded empty meshes from {path.name}: {empty[:3]}"
    visuals = sum(g.geometry.mesh is not None for link in u.link_map.values() for g in link.visuals)
    assert len(u.scene.geometry) >= visuals, "yourdfpy did not load every visual mesh"


def pybullet_load(urdf_dir: Path, closures: int, movable: int) -> None:
    import pybullet as p

    from linkforge.export.pybullet import load_robot

    client = p.connect(p.DIRECT)
    try:
        lo = load_robot(urdf_dir, client)
        assert len(lo.constraints) == 2 * closures
        n = sum(p.getJointInfo(lo.body, i, physicsClientId=client)[2] != p.JOINT_FIXED
                for i in range(p.getNumJoints(lo.body, physicsClientId=client)))
        assert n == movable, (n, movable)
        from linkforge.check.pybullet import _Robot

        rb = _Robot(p, lo)
        err = max((rb.closure_error(leg) for leg in rb.legs), default=0.0)
        assert err < 1e-9, f"loops open at the home pose by {err:.2e} m"
    finally:
        p.disconnect(physicsClientId=client)


def drake_load(path: Path, constraints: int, actuators: int) -> None:
    """pydrake parses the URDF strictly (its warnings are errors) and finalizes the plant with one
    ball constraint per closure point pair and one actuator per <transmission>."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    plant = MultibodyPlant(time_step=0.005)
    parser = Parser(plant)
    parser.SetStrictParsing()
    parser.AddModels(str(path))
    plant.Finalize()
    assert plant.num_constraints() == constraints, (path.name, plant.num_constraints(), constraints)
    assert plant.num_actuators() == actuators, (path.name, plant.num_actuators(), actuators)


def urdf(build_dir: Path, limb: str, sub: str = "urdf", variant: str = "closed") -> None:
    d = Path(build_dir) / sub
    side = json.loads(next(d.glob("*.closures.json")).read_text())
    main = d / side["urdf"]
    movable = 4 * _joints_per_leg(limb, variant)
    check_urdf(main)
    yourdfpy_load(main, movable)
    closures = 4 if variant == "closed" else 0
    assert len(side["closures"]) == closures
    plus = main.with_suffix(".urdfplus.urdf")
    check_urdf(plus)
    from lxml import etree

    loops = etree.parse(str(plus)).getroot().findall("loop")
    assert len(loops) == closures
    for lp in loops:
        assert lp.get("type") == "revolute"
        for tag in ("predecessor", "successor"):
            assert lp.find(tag).get("link") and lp.find(tag).find("origin") is not None
        assert np.allclose([float(v) for v in lp.find("axis").get("xyz").split()], [0, 0, 1])
    pybullet_load(d, closures, movable)
    drake_load(main, 2 * closures, len(side["actuators"]))
    isaac = main.with_suffix(".isaac.urdf")  # the tree plus Isaac Sim's <loop_joint>s, when it has loops
    assert isaac.is_file() == (closures > 0)
    if closures:
        check_urdf(isaac)
        yourdfpy_load(isaac, movable)


def open_chain_urdf(build_dir: Path, limb: str) -> None:
    urdf(build_dir, limb, "open_chain/urdf", "open-chain")


def usd(build_dir: Path, limb: str, sub: str = "usd") -> None:
    from pxr import Usd

    from linkforge.check.usd import validation_errors

    [path] = sorted((Path(build_dir) / sub).glob("*.usda"))
    stage = Usd.Stage.Open(str(path))
    assert stage is not None and stage.GetDefaultPrim().IsValid()
    errs = validation_errors(stage)
    assert not errs, errs[:3]


def open_chain_usd(build_dir: Path, limb: str) -> None:
    usd(build_dir, limb, "open_chain/usd")


def pybullet_script(build_dir: Path, limb: str) -> None:
    r = subprocess.run([sys.executable, str(Path(build_dir) / "pybullet" / "load.py"), "--direct"],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr[-2000:]
    assert "with 4 closed loop(s)" in r.stdout, r.stdout


CONSUMERS = {
    "urdf": urdf,
    "open-chain-urdf": open_chain_urdf,
    "usd": usd,
    "open-chain-usd": open_chain_usd,
    "pybullet": pybullet_script,
}
