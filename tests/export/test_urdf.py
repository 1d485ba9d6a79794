"""The URDF's kinematics are the analytic solver's, the sidecar's frames close the loops, and the
xacro templates render what the model holds."""

import json

import numpy as np
import pytest

from linkforge.export.urdf import URDFExportError, render, rpy, rpy_matrix
from tests.export.conftest import LIMBS
from tests.export.poses import solver_poses


def _random_rotations(n, seed=0):
    from scipy.spatial.transform import Rotation

    R = list(Rotation.random(n, random_state=seed).as_matrix())
    # gimbal lock (pitch = +-90 deg) and the identity
    R += [rpy_matrix(np.array([0.3, np.pi / 2, -0.2])), rpy_matrix(np.array([0.3, -np.pi / 2, 0.5])), np.eye(3)]
    return R


def test_rpy_round_trip():
    for R in _random_rotations(200):
        assert np.allclose(rpy_matrix(rpy(R)), R, atol=1e-9)


def _load(build_dir, sub="urdf"):
    import yourdfpy

    d = build_dir / sub
    side = json.loads(next(d.glob("*.closures.json")).read_text())
    return yourdfpy.URDF.load(str(d / side["urdf"]), load_meshes=False), side


@pytest.mark.parametrize("limb", LIMBS)
def test_urdf_foot_matches_solver_and_loops_close(builds, limb):
    """yourdfpy's forward kinematics at motor angles q (passive angles from the loop solver) put
    every foot where CoaxialLimb.fk says, and the sidecar's two frames of each closure coincide."""
    from linkforge.design import for_limb
    from linkforge.kinematics.limb import MIRROR, CoaxialLimb

    u, side = _load(builds(limb))
    ck = CoaxialLimb(for_limb(limb).limb)
    for q, cfg in solver_poses(limb, side, n=5, seed=1):
        u.update_cfg({k: v for k, v in cfg.items() if k in u.actuated_joint_names})
        for lg in side["legs"]:
            foot = u.get_transform(lg["foot_site"], "base")[:3, 3]
            f = ck.fk(q)
            exp = np.asarray(lg["hip_point"]) + (f @ MIRROR if lg["mirrored"] else f)
            assert np.linalg.norm(foot - exp) < 1e-9, (lg["name"], q)
        for c in side["closures"]:
            T = []
            for fr in c["frames"]:
                F = np.eye(4)
                F[:3, :3], F[:3, 3] = rpy_matrix(np.asarray(fr["rpy"])), fr["xyz"]
                T.append(u.get_transform(fr["link"], "base") @ F)
            assert np.linalg.norm(T[0][:3, 3] - T[1][:3, 3]) < 1e-9
            assert np.allclose(T[0][:3, 2], T[1][:3, 2], atol=1e-9)  # the common revolute axis


def test_urdfplus_loops_match_sidecar(builds):
    from lxml import etree

    d = builds("bennett") / "urdf"
    side = json.loads(next(d.glob("*.closures.json")).read_text())
    root = etree.parse(str(d / side["urdf"].replace(".urdf", ".urdfplus.urdf"))).getroot()
    loops = {lp.get("name"): lp for lp in root.findall("loop")}
    assert sorted(loops) == sorted(c["name"] for c in side["closures"])
    for c in side["closures"]:
        lp = loops[c["name"]]
        for tag, fr in zip(("predecessor", "successor"), c["frames"], strict=True):
            el = lp.find(tag)
            assert el.get("link") == fr["link"]
            assert np.allclose([float(v) for v in el.find("origin").get("xyz").split()], fr["xyz"], atol=1e-10)
            assert np.allclose(rpy_matrix([float(v) for v in el.find("origin").get("rpy").split()]),
                               rpy_matrix(fr["rpy"]), atol=1e-10)
    # the plain URDF has no loop elements (check_urdf and yourdfpy read a tree)
    assert etree.parse(str(d / side["urdf"])).getroot().find("loop") is None


@pytest.mark.parametrize("limb", ["planar", "bennett-wheel"])
def test_urdf_and_usd_carry_the_same_masses(builds, limb):
    """Every body's mass and principal moments agree between the URDF and the USD (the frame links
    of the URDF's foot sites, 1e-5 kg each, have no USD rigid body)."""
    from pxr import Usd, UsdPhysics

    from linkforge.export.urdf import SITE_MASS

    u, side = _load(builds(limb))
    [usda] = sorted((builds(limb) / "usd").glob("*.usda"))
    stage = Usd.Stage.Open(str(usda))
    usd = {p.GetName(): UsdPhysics.MassAPI(p) for p in stage.Traverse() if p.HasAPI(UsdPhysics.MassAPI)}
    sites = {s["name"] for s in side["sites"]}
    urdf = {n: link.inertial for n, link in u.link_map.items() if n not in sites}
    assert sorted(urdf) == sorted(usd)
    for n, i in urdf.items():
        assert usd[n].GetMassAttr().Get() == pytest.approx(i.mass, rel=1e-6)
        assert sorted(usd[n].GetDiagonalInertiaAttr().Get()) == pytest.approx(
            sorted(np.diag(i.inertia)), rel=1e-5, abs=1e-12)
    total = sum(link.inertial.mass for link in u.link_map.values())
    assert total == pytest.approx(sum(usd[n].GetMassAttr().Get() for n in usd) + SITE_MASS * len(sites), rel=1e-6)


def test_missing_templates_is_a_linkforge_error(tmp_path):
    from types import SimpleNamespace

    model = SimpleNamespace(name="x", bodies=(), joints=(), sites=(), actuators=())
    with pytest.raises(URDFExportError, match="robot.urdf.xacro"):
        render(model, templates=tmp_path)


def test_consumer_wrappers_reject_broken_files(builds, tmp_path):
    """The consumer checks can fail: a joint naming a missing link fails check_urdf, a mesh path
    that does not resolve fails the yourdfpy check."""
    from tests.export.consumers import check_urdf, yourdfpy_load

    d = builds("bennett") / "urdf"
    text = next(p for p in d.glob("*.urdf") if not p.name.endswith("urdfplus.urdf")).read_text()
    bad = tmp_path / "bad.urdf"
    bad.write_text(text.replace('<child link="FL_link3"/>', '<child link="nowhere"/>', 1))
    with pytest.raises(AssertionError, match="check_urdf"):
        check_urdf(bad)
    moved = tmp_path / "moved.urdf"  # no meshes/ beside it
    moved.write_text(text)
    with pytest.raises(AssertionError):
        yourdfpy_load(moved, 20)
