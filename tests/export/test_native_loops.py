"""The loops and motors that the tree URDF carries for Drake and ROS, and the <loop_joint>s of
<robot>.isaac.urdf for Isaac Sim's URDF importer, against the closure sidecar and the solver."""

import json

import numpy as np
import pytest
from lxml import etree

from linkforge.export.mjcf import CLOSURE_SPAN
from linkforge.export.urdf import DRAKE_NS, rpy_matrix
from tests.export.conftest import LIMBS
from tests.export.poses import solver_poses

NS = {"drake": DRAKE_NS}
# The joint types Isaac Sim's URDF parser knows (parseJointType); its importer builds a joint
# from a <loop_joint> only when the type is spherical.
ISAAC_JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical")


def _files(build_dir):
    d = build_dir / "urdf"
    side = json.loads(next(d.glob("*.closures.json")).read_text())
    main = d / side["urdf"]
    return main, main.with_suffix(".isaac.urdf"), side


def _pose(xyz, rpy) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = rpy_matrix(np.asarray(rpy, dtype=float)), xyz
    return T


def _floats(text: str | None) -> list[float]:
    return [0.0, 0.0, 0.0] if text is None else [float(v) for v in text.split()]


def isaac_loop_joints(path) -> list[dict]:
    """<loop_joint>s read as Isaac Sim's importer reads them (parseLoopJoints): children of
    <robot>, a name, a type, and <link1>, <link2> each with link= and optional xyz=, rpy= (zero
    when absent) giving that link's joint frame."""
    out = []
    for el in etree.parse(str(path)).getroot().findall("loop_joint"):
        assert el.get("name"), "the importer rejects an unnamed loop joint"
        frames = []
        for tag in ("link1", "link2"):
            link = el.find(tag)
            assert link is not None and link.get("link"), f"{el.get('name')}: no {tag} link (the importer stops)"
            frames.append((link.get("link"), _pose(_floats(link.get("xyz")), _floats(link.get("rpy")))))
        out.append({"name": el.get("name"), "type": el.get("type"), "frames": frames})
    return out


def drake_balls(path) -> list[tuple[str, str, np.ndarray, np.ndarray]]:
    out = []
    for el in etree.parse(str(path)).getroot().findall("drake:ball_constraint", NS):
        a, b, p, q = (el.find(f"drake:ball_constraint_{k}", NS) for k in ("body_A", "body_B", "p_AP", "p_BQ"))
        out.append((a.get("name"), b.get("name"), np.array(_floats(p.get("value"))), np.array(_floats(q.get("value")))))
    return out


def _solver_poses(limb, side, n=4, seed=3):
    """Joint configurations (all four legs) at random motor angles, passive angles from the solver; home first."""
    return [{}] + [cfg for _, cfg in solver_poses(limb, side, n, seed)]


def _sidecar_points(side):
    """Per closure, the two point pairs (link_a, p in a, link_b, p in b) on its axis, span apart."""
    out = {}
    for c in side["closures"]:
        Fa, Fb = (_pose(f["xyz"], f["rpy"]) for f in c["frames"])
        out[c["name"]] = [(Fa[:3, 3] + s * CLOSURE_SPAN * Fa[:3, 2], Fb[:3, 3] + s * CLOSURE_SPAN * Fb[:3, 2])
                          for s in (-0.5, 0.5)]
    return out


@pytest.mark.parametrize("limb", LIMBS)
def test_isaac_loop_joints_close_the_loops(builds, limb):
    """Two spherical loop joints per closure, on its axis CLOSURE_SPAN apart (together a revolute),
    whose two frames coincide at home and at every solver pose (yourdfpy's forward kinematics of
    the tree); the main URDF has none (Drake would reject it)."""
    import yourdfpy

    main, isaac, side = _files(builds(limb))
    loops = isaac_loop_joints(isaac)
    assert not isaac_loop_joints(main)
    assert len(loops) == 2 * len(side["closures"]) == 8
    assert all(lp["type"] in ISAAC_JOINT_TYPES and lp["type"] == "spherical" for lp in loops)
    pts = _sidecar_points(side)
    by_closure = {c["name"]: c for c in side["closures"]}
    for lp in loops:
        cname, k = lp["name"].rsplit("_", 1)
        (la, Fa), (lb, Fb) = lp["frames"]
        assert [la, lb] == by_closure[cname]["links"]
        assert np.allclose(Fa[:3, 3], pts[cname][int(k)][0], atol=1e-10)
        assert np.allclose(Fb[:3, 3], pts[cname][int(k)][1], atol=1e-10)
    u = yourdfpy.URDF.load(str(isaac), load_meshes=False)
    for cfg in _solver_poses(limb, side):
        u.update_cfg({j: cfg.get(j, 0.0) for j in u.actuated_joint_names})
        for lp in loops:
            (la, Fa), (lb, Fb) = lp["frames"]
            Ta, Tb = u.get_transform(la, "base") @ Fa, u.get_transform(lb, "base") @ Fb
            assert np.linalg.norm(Ta[:3, 3] - Tb[:3, 3]) < 1e-9, (lp["name"], cfg)
            if not cfg:  # at home the two joint frames coincide entirely (the importer's rest pose)
                assert np.allclose(Ta[:3, :3], Tb[:3, :3], atol=1e-9), lp["name"]


@pytest.mark.parametrize("limb", LIMBS)
def test_drake_ball_constraints_close_the_loops(builds, limb):
    """Two ball constraints per closure at the sidecar's points, coincident at every solver pose."""
    import yourdfpy

    main, _, side = _files(builds(limb))
    balls = drake_balls(main)
    assert len(balls) == 2 * len(side["closures"]) == 8
    pairs = [pair for c in side["closures"] for pair in _sidecar_points(side)[c["name"]]]
    links = [c["links"] for c in side["closures"] for _ in range(2)]
    for (a, b, p, q), (pa, pb), lk in zip(balls, pairs, links, strict=True):
        assert [a, b] == lk
        assert np.allclose(p, pa, atol=1e-10) and np.allclose(q, pb, atol=1e-10)
    u = yourdfpy.URDF.load(str(main), load_meshes=False)
    for cfg in _solver_poses(limb, side):
        u.update_cfg({j: cfg.get(j, 0.0) for j in u.actuated_joint_names})
        for a, b, p, q in balls:
            Pa = u.get_transform(a, "base") @ np.append(p, 1.0)
            Pb = u.get_transform(b, "base") @ np.append(q, 1.0)
            assert np.linalg.norm(Pa - Pb) < 1e-9, (a, cfg)


@pytest.mark.parametrize("limb", LIMBS)
def test_drake_gets_the_loops_and_motors(builds, limb):
    """pydrake: 8 ball constraints, 12 actuators (16 with wheels), each with the motor's effort
    limit, velocity limit and PD gains from the sidecar, and the rotor inertia as the joint armature."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    main, _, side = _files(builds(limb))
    armature = {j.get("name"): float(j.get("armature")) for j in
                etree.parse(str(builds(limb) / "mjcf" / "robot.xml")).getroot().iter("joint")}
    plant = MultibodyPlant(time_step=0.005)
    Parser(plant).AddModels(str(main))
    plant.Finalize()
    assert plant.num_constraints() == 8
    assert plant.num_actuators() == (16 if limb.endswith("wheel") else 12)
    acts = {a["joint"]: a for a in side["actuators"]}
    seen = set()
    for i in plant.GetJointActuatorIndices():
        act = plant.get_joint_actuator(i)
        j = act.joint()
        a = acts[j.name()]
        seen.add(j.name())
        assert act.effort_limit() == pytest.approx(a["torque_limit"], rel=1e-5)
        assert j.velocity_upper_limits()[0] == pytest.approx(a["velocity_limit"], rel=1e-5)
        assert act.has_controller()
        assert act.get_controller_gains().p == pytest.approx(a["kp"])
        assert act.get_controller_gains().d == pytest.approx(a["kd"])
        assert act.default_rotor_inertia() * act.default_gear_ratio() ** 2 == pytest.approx(armature[j.name()])
    assert seen == set(acts)


def test_drake_rejects_loop_joints(builds):
    """Why Isaac's loop joints live in their own file: Drake refuses any URDF holding one."""
    from pydrake.multibody.parsing import Parser
    from pydrake.multibody.plant import MultibodyPlant

    _, isaac, _ = _files(builds("bennett"))
    plant = MultibodyPlant(time_step=0.005)
    with pytest.raises(RuntimeError, match="loop joints are not supported"):
        Parser(plant).AddModels(str(isaac))


@pytest.mark.parametrize("limb", LIMBS)
def test_ros2_control_lists_the_actuated_joints_only(builds, limb):
    """One <ros2_control> system: the placeholder hardware, and for every actuator's joint (no
    passive loop joint) position and velocity commands and position, velocity, effort states, with
    the motor's limits; one <transmission> per actuator."""
    main, _, side = _files(builds(limb))
    root = etree.parse(str(main)).getroot()
    [rc] = root.findall("ros2_control")
    assert rc.get("type") == "system"
    assert rc.find("hardware/plugin").text.strip() == "mock_components/GenericSystem"
    acts = {a["joint"]: a for a in side["actuators"]}
    joints = {j.get("name"): j for j in rc.findall("joint")}
    assert set(joints) == set(acts)
    assert not any(n.endswith(("_j2", "_j4")) for n in joints)
    for name, j in joints.items():
        assert [c.get("name") for c in j.findall("command_interface")] == ["position", "velocity"]
        assert [s.get("name") for s in j.findall("state_interface")] == ["position", "velocity", "effort"]
        vel = {p.get("name"): float(p.text) for p in j.find("command_interface[@name='velocity']").findall("param")}
        assert vel == pytest.approx({"min": -acts[name]["velocity_limit"], "max": acts[name]["velocity_limit"]},
                                    rel=1e-5)
        pos = {p.get("name"): float(p.text) for p in j.find("command_interface[@name='position']").findall("param")}
        if acts[name]["mode"] == "position":
            rng = acts[name]["ctrl_range"]
            assert pos == pytest.approx({"min": rng[0], "max": rng[1]}, abs=1e-9)
        else:  # the wheel: a continuous joint, no position bounds
            assert pos == {} and name.endswith("_wheel")
    trans = {t.find("joint").get("name") for t in root.findall("transmission")}
    assert trans == set(acts)
