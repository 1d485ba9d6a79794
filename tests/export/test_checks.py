"""`linkforge check` for PyBullet and USD passes on every training limb, and each check fails when
the property it measures is broken."""

import json
import shutil

import pytest

from linkforge.check.registry import failed, run_checks
from tests.export.conftest import LIMBS


@pytest.mark.parametrize("limb", LIMBS)
def test_pybullet_check_passes(builds, limb):
    rows = run_checks(builds(limb), ["pybullet"])
    metrics = {r.metric for r in rows}
    assert {"closure_error", "foot_error", "dof", "passive_drift", "hold_creep"} <= metrics
    assert sum(r.metric == "dof" and r.model == "closed" for r in rows) == 4
    assert sum(r.metric == "foot_vs_closed" and r.model == "open-chain" for r in rows) == 4
    assert not failed(rows), [(r.limb, r.metric, r.value, r.bound) for r in failed(rows)]


@pytest.mark.parametrize("limb", LIMBS)
def test_usd_check_passes(builds, limb):
    rows = run_checks(builds(limb), ["usd"])
    assert {r.model for r in rows} == {"closed", "open-chain"}
    excluded = [r for r in rows if r.metric == "excluded_joints" and r.model == "closed"]
    assert len(excluded) == 4 and all(r.value == 1 for r in excluded)
    drives = [r for r in rows if r.metric == "drives"]
    assert all(r.value == (16 if limb.endswith("wheel") else 12) for r in drives)
    assert not failed(rows), [(r.model, r.metric, r.value, r.note) for r in failed(rows)]


def _copy(src, dst, parts=("design.json", "urdf", "usd")):
    dst.mkdir()
    for p in parts:
        s = src / p
        (shutil.copytree if s.is_dir() else shutil.copy)(s, dst / p)
    return dst


def test_pybullet_dof_check_sees_missing_closures(builds, tmp_path):
    """Without the sidecar's closures every leg has its 5 tree joints free: the dof row fails."""
    import pybullet as p

    from linkforge.check.pybullet import _Robot
    from linkforge.export.pybullet import load_robot

    d = _copy(builds("bennett"), tmp_path / "open")
    side = next((d / "urdf").glob("*.closures.json"))
    doc = json.loads(side.read_text())
    side.write_text(json.dumps({**doc, "closures": []}))
    client = p.connect(p.DIRECT)
    try:
        rb = _Robot(p, load_robot(d / "urdf", client, fixed_base=True))
        assert rb.leg_dof("FL") == (5, 5)
    finally:
        p.disconnect(physicsClientId=client)


def test_usd_check_fails_on_broken_stage(builds, tmp_path):
    """A loop-cut joint kept in the articulation, a massless body, a moved joint frame and a leg
    whose links may collide with each other all fail, and nothing else does."""
    from pxr import Gf, Usd, UsdPhysics

    from linkforge.check.usd import check_stage
    from linkforge.model import LEGS

    d = _copy(builds("planar"), tmp_path / "broken")
    [path] = sorted((d / "usd").glob("*.usda"))
    stage = Usd.Stage.Open(str(path))
    root = stage.GetDefaultPrim().GetPath()
    UsdPhysics.Joint(stage.GetPrimAtPath(root.AppendPath("joints/FL_j3"))).GetExcludeFromArticulationAttr().Set(False)
    UsdPhysics.MassAPI(stage.GetPrimAtPath(root.AppendPath("RR_link1"))).GetMassAttr().Set(0.0)
    j = UsdPhysics.Joint(stage.GetPrimAtPath(root.AppendPath("joints/RL_j2")))
    j.GetLocalPos0Attr().Set(j.GetLocalPos0Attr().Get() + Gf.Vec3f(0.001, 0, 0))
    UsdPhysics.FilteredPairsAPI(stage.GetPrimAtPath(root.AppendPath("FR_hip"))).GetFilteredPairsRel().ClearTargets(True)
    stage.Save()
    bad = {(r.limb, r.metric) for r in check_stage(path, "closed", LEGS, 12, 1) if r.passed is False}
    assert bad == {("FL", "excluded_joints"), ("robot", "massless_bodies"), ("robot", "joint_frame_error"),
                   ("FR", "unfiltered_leg_pairs")}


def test_usd_validation_reports_missing_metadata(tmp_path):
    from pxr import Usd, UsdGeom

    from linkforge.check.usd import validation_errors

    stage = Usd.Stage.CreateNew(str(tmp_path / "bare.usda"))
    UsdGeom.Xform.Define(stage, "/robot")
    names = " ".join(validation_errors(stage))
    assert "MissingDefaultPrim" in names and "MissingMetersPerUnitMetadata" in names
