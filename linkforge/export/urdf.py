"""URDF from the intermediate model, rendered from the xacro templates in `templates/`.

    urdf/<robot>.urdf            the spanning tree (URDF has no loops); check_urdf, yourdfpy, PyBullet;
                                 plus what other consumers read: <transmission> per actuator and
                                 <ros2_control> (ROS, Drake), two <drake:ball_constraint> per closure
    urdf/<robot>.closures.json   the cut joints (schema "linkforge.closures/1", docs/formats.md)
    urdf/<robot>.urdfplus.urdf   the same tree plus one URDF+ <loop> per closure
    urdf/<robot>.isaac.urdf      the same tree plus Isaac Sim's <loop_joint>s (Drake rejects those,
                                 so they cannot share the main file); only when the model has loops
    urdf/meshes/*.stl            meshes, referenced by paths relative to the URDF file

The model's pose data is written to a YAML (JSON) document that `templates/robot.urdf.xacro`
expands with the xacro package (no ROS). Inertial frames are the principal axes at the COM, so
every consumer reads the tensor as given. URDF has no capsule: a capsule becomes a cylinder and
two spheres. Foot sites become massless-in-effect frame links (1e-5 kg) on fixed joints.
"""

from __future__ import annotations

import json
import tempfile
from pathlib import Path

import numpy as np

from linkforge.errors import LinkforgeError
from linkforge.export.mjcf import CLOSURE_SPAN
from linkforge.export.registry import register


def _templates_dir() -> Path:
    """templates/ of a source checkout, else the copy a wheel installs under <prefix>/share/linkforge."""
    import sys

    src = Path(__file__).resolve().parents[2] / "templates"
    return src if src.is_dir() else Path(sys.prefix) / "share" / "linkforge" / "templates"


TEMPLATES = _templates_dir()
SIDECAR_SCHEMA = "linkforge.closures/1"
SITE_MASS = 1e-5  # kg, a frame link's mass (PyBullet gives links without <inertial> 1 kg)
SITE_INERTIA = 1e-10  # kg m^2
PASSIVE_VELOCITY = 100.0  # rad/s, URDF <limit velocity> of an undriven joint (informative)
DRAKE_NS = "http://drake.mit.edu"
ROS2_CONTROL_PLUGIN = "mock_components/GenericSystem"  # ros2_control's placeholder hardware
# Isaac Sim's URDF importer turns only spherical <loop_joint>s into joints (others it skips with a
# warning), so each closure is two spherical loop joints on the cut axis: together a revolute.
ISAAC_LOOP_TYPE = "spherical"


class URDFExportError(LinkforgeError):
    """The URDF could not be rendered from the templates."""


# ---- numbers -------------------------------------------------------------------------------
def fmt(v) -> str:
    arr = np.atleast_1d(np.asarray(v, dtype=float))
    arr = np.where(np.abs(arr) < 1e-15, 0.0, arr)
    return " ".join(f"{x:.12g}" for x in arr)


def rpy(R: np.ndarray) -> np.ndarray:
    """URDF roll-pitch-yaw of a rotation matrix: R = Rz(yaw) Ry(pitch) Rx(roll)."""
    R = np.asarray(R, dtype=float)
    pitch = np.arctan2(-R[2, 0], np.hypot(R[0, 0], R[1, 0]))
    if np.hypot(R[0, 0], R[1, 0]) < 1e-10:  # gimbal lock: put everything in roll
        return np.array([np.arctan2(-R[1, 2], R[1, 1]), pitch, 0.0])
    return np.array([np.arctan2(R[2, 1], R[2, 2]), pitch, np.arctan2(R[1, 0], R[0, 0])])


def rpy_matrix(r: np.ndarray) -> np.ndarray:
    """The inverse of rpy(): Rz(y) Ry(p) Rx(r)."""
    cr, sr, cp, sp, cy, sy = np.cos(r[0]), np.sin(r[0]), np.cos(r[1]), np.sin(r[1]), np.cos(r[2]), np.sin(r[2])
    return np.array([
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ])


def floats(v) -> list[float]:
    """JSON numbers of a vector, with round-off below 1e-15 written as 0."""
    arr = np.atleast_1d(np.asarray(v, dtype=float))
    return [0.0 if abs(x) < 1e-15 else float(x) for x in arr]


def pose_strings(T: np.ndarray) -> dict:
    return {"xyz": fmt(T[:3, 3]), "rpy": fmt(rpy(T[:3, :3]))}


def principal(inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(principal moments, rotation whose columns are the principal axes, det +1)."""
    w, V = np.linalg.eigh(0.5 * (inertia + inertia.T))
    if np.linalg.det(V) < 0:
        V[:, 2] = -V[:, 2]
    return w, V


# ---- model -> template data ----------------------------------------------------------------
def _inertial(i) -> dict:
    w, V = principal(i.inertia)
    w = np.maximum(w, 1e-12)
    T = np.eye(4)
    T[:3, :3], T[:3, 3] = V, i.com
    return {**pose_strings(T), "mass": f"{i.mass:.10g}", "ixx": f"{w[0]:.10g}", "ixy": "0", "ixz": "0",
            "iyy": f"{w[1]:.10g}", "iyz": "0", "izz": f"{w[2]:.10g}"}


def _geoms(g, materials: dict, visual: bool, mesh_dir: str) -> list[dict]:
    """One model geom as URDF geoms (a capsule is a cylinder and two spheres)."""
    out = []
    base = {"name": g.name}
    if visual:
        rgba = tuple(float(v) for v in g.rgba)
        base["material"] = materials.setdefault(rgba, f"rgba_{len(materials)}")
    if g.kind == "mesh":
        out.append({**base, **pose_strings(g.pose), "type": "mesh", "filename": f"{mesh_dir}/{g.mesh}.stl",
                    "scale": "1 1 1"})
    elif g.kind == "box":
        out.append({**base, **pose_strings(g.pose), "type": "box", "size": fmt(2.0 * np.asarray(g.size))})
    elif g.kind == "sphere":
        out.append({**base, **pose_strings(g.pose), "type": "sphere", "radius": fmt(g.size[0])})
    elif g.kind == "cylinder":
        out.append({**base, **pose_strings(g.pose), "type": "cylinder", "radius": fmt(g.size[0]),
                    "length": fmt(2.0 * g.size[1])})
    elif g.kind == "capsule":
        r, h = float(g.size[0]), float(g.size[1])
        out.append({**base, **pose_strings(g.pose), "type": "cylinder", "radius": fmt(r), "length": fmt(2 * h)})
        for k, s in enumerate((-1.0, 1.0)):
            T = g.pose.copy()
            T[:3, 3] = g.pose[:3, 3] + s * h * g.pose[:3, 2]
            out.append({**base, "name": f"{g.name}_end{k}", **pose_strings(T), "type": "sphere", "radius": fmt(r)})
    else:
        raise URDFExportError(f"geom kind = {g.kind!r} ({g.name}) has no URDF form: expected box, sphere, "
                              "cylinder, capsule or mesh")
    return out


def _joint(j, actuators: dict) -> dict:
    d = {"name": j.name, "type": j.type, "parent": j.parent, "child": j.child, **pose_strings(j.origin)}
    if j.type == "fixed":
        return d
    d["axis"] = fmt(np.asarray(j.axis) / np.linalg.norm(j.axis))
    a = actuators.get(j.name)
    effort = f"{a.torque_limit:.6g}" if a else "0"
    velocity = f"{a.velocity_limit:.6g}" if a else f"{PASSIVE_VELOCITY:g}"
    if j.type == "revolute" and j.limits is not None:
        lo, hi = j.limits
        d["limit"] = {"lower": f"{lo:.10g}", "upper": f"{hi:.10g}", "effort": effort, "velocity": velocity}
    else:  # continuous, or a revolute joint without limits (URDF's revolute needs them)
        d["type"] = "continuous"
        d["limit"] = {"effort": effort, "velocity": velocity}
    d["dynamics"] = {"damping": f"{j.damping:.6g}", "friction": f"{j.frictionloss:.6g}"}
    return d


def closure_points(c, span: float = CLOSURE_SPAN) -> list[tuple[np.ndarray, np.ndarray]]:
    """The closure's two pairs of coincident points (frames in body_a, body_b): its origin moved
    -span/2 and +span/2 along the cut axis (the MJCF's connect sites, PyBullet's point pairs)."""
    out = []
    for s in (-0.5, 0.5):
        Ta, Tb = c.frame_a.copy(), c.frame_b.copy()
        Ta[:3, 3] = c.frame_a[:3, 3] + s * span * c.frame_a[:3, 2]
        Tb[:3, 3] = c.frame_b[:3, 3] + s * span * c.frame_b[:3, 2]
        out.append((Ta, Tb))
    return out


def _closure_data(model) -> tuple[list[dict], list[dict]]:
    """(Drake ball constraints, Isaac loop joints): two of each per closure, on its axis."""
    balls, loops = [], []
    for c in model.closures:
        for k, (Ta, Tb) in enumerate(closure_points(c)):
            balls.append({"body_a": c.body_a, "body_b": c.body_b, "p_ap": fmt(Ta[:3, 3]), "p_bq": fmt(Tb[:3, 3])})
            loops.append({"name": f"{c.name}_{k}", "type": ISAAC_LOOP_TYPE,
                          "link1": {"link": c.body_a, **pose_strings(Ta)}, "link2": {"link": c.body_b, **pose_strings(Tb)}})
    return balls, loops


def _control_data(model) -> tuple[list[dict], dict]:
    """(<transmission>s, the <ros2_control> system) for the model's actuators."""
    trans, joints = [], []
    for a in model.actuators:
        j = model.joint(a.joint)
        t = {"name": f"{a.name}_transmission", "joint": a.joint, "actuator": a.name, "reduction": f"{a.gear:.6g}",
             "p": f"{a.kp:.6g}", "d": f"{a.kd:.6g}"}
        if j.armature > 0:
            t["rotor_inertia"] = f"{j.armature / a.gear ** 2:.6g}"
        trans.append(t)
        lim = a.ctrl_range if a.mode == "position" and a.ctrl_range is not None else j.limits
        position = {} if lim is None else {"min": f"{lim[0]:.10g}", "max": f"{lim[1]:.10g}"}
        v = a.velocity_limit
        joints.append({"name": a.joint, "position": position, "velocity": {"min": f"{-v:.6g}", "max": f"{v:.6g}"},
                       "initial": f"{model.home.get(a.joint, 0.0):.10g}"})
    return trans, {"name": model.name, "plugin": ROS2_CONTROL_PLUGIN, "joints": joints}


def tree_data(model, mesh_dir: str = "meshes", isaac: bool = False) -> dict:
    """The document templates/robot.urdf.xacro expands: links, joints, materials, transmissions,
    ros2_control and closures as strings; loop_joints only for the Isaac variant (isaac=True)."""
    materials: dict = {}
    links = []
    for b in model.bodies:
        links.append({
            "name": b.name,
            "inertial": _inertial(b.inertial),
            "visuals": [x for g in b.visuals for x in _geoms(g, materials, True, mesh_dir)],
            "collisions": [x for g in b.collisions for x in _geoms(g, materials, False, mesh_dir)],
        })
    acts = {a.joint: a for a in model.actuators}
    joints = [_joint(j, acts) for j in model.joints if j.type != "free"]
    site_inertial = {"xyz": "0 0 0", "rpy": "0 0 0", "mass": f"{SITE_MASS:g}", "ixx": f"{SITE_INERTIA:g}",
                     "ixy": "0", "ixz": "0", "iyy": f"{SITE_INERTIA:g}", "iyz": "0", "izz": f"{SITE_INERTIA:g}"}
    for s in model.sites:
        links.append({"name": s.name, "inertial": site_inertial, "visuals": [], "collisions": []})
        joints.append({"name": f"{s.name}_fixed", "type": "fixed", "parent": s.body, "child": s.name,
                       **pose_strings(s.pose)})
    mats = [{"name": n, "rgba": fmt(rgba)} for rgba, n in materials.items()]
    trans, ros2 = _control_data(model)
    balls, loops = _closure_data(model)
    return {"links": links, "joints": joints, "materials": mats, "transmissions": trans, "ros2_control": ros2,
            "ball_constraints": balls, "loop_joints": loops if isaac else []}


def render(model, mesh_dir: str = "meshes", templates: Path = TEMPLATES, isaac: bool = False) -> str:
    """The URDF text of the model's tree, expanded from the xacro templates (isaac=True: with
    Isaac Sim's <loop_joint>s)."""
    import xacro

    top = Path(templates) / "robot.urdf.xacro"
    if not top.is_file():
        raise URDFExportError(f"templates = {str(templates)!r} has no robot.urdf.xacro: reinstall linkforge "
                              "from its source tree (pip install -e .)")
    with tempfile.TemporaryDirectory(prefix="linkforge-urdf-") as tmp:
        data = Path(tmp) / "tree.yaml"
        data.write_text(json.dumps(tree_data(model, mesh_dir, isaac)))  # JSON is YAML
        try:
            doc = xacro.process_file(str(top), mappings={"name": model.name, "model": str(data)})
        except Exception as exc:  # xacro raises XacroException and plain Python errors alike
            raise URDFExportError(f"xacro failed on {top.name} for {model.name}: {exc}") from exc
    for node in list(doc.childNodes):  # xacro's banner names this machine's template path
        if node.nodeType == node.COMMENT_NODE:
            doc.removeChild(node)
    from linkforge import __version__

    doc.insertBefore(doc.createComment(f" generated by linkforge {__version__} from templates/robot.urdf.xacro "),
                     doc.documentElement)
    return doc.toprettyxml(indent="  ")


# ---- closures --------------------------------------------------------------------------------
def closure_doc(model, urdf_name: str) -> dict:
    """The closure sidecar (schema linkforge.closures/1, documented in docs/formats.md)."""
    closures = []
    for c in model.closures:
        closures.append({
            "name": c.name,
            "type": c.type,
            "links": [c.body_a, c.body_b],
            "frames": [
                {"link": c.body_a, "xyz": floats(c.frame_a[:3, 3]), "rpy": floats(rpy(c.frame_a[:3, :3]))},
                {"link": c.body_b, "xyz": floats(c.frame_b[:3, 3]), "rpy": floats(rpy(c.frame_b[:3, :3]))},
            ],
            "axis": [0.0, 0.0, 1.0],
            "leg": c.leg,
        })
    return {
        "schema": SIDECAR_SCHEMA,
        "robot": model.name,
        "urdf": urdf_name,
        "variant": model.variant,
        "floating": bool(model.floating),
        "base_height": float(model.base_height),
        "closures": closures,
        "home": {k: float(v) for k, v in model.home.items()},
        "actuators": [
            {"name": a.name, "joint": a.joint, "mode": a.mode, "kp": a.kp, "kd": a.kd,
             "torque_limit": a.torque_limit, "velocity_limit": a.velocity_limit,
             "ctrl_range": None if a.ctrl_range is None else [float(v) for v in a.ctrl_range]}
            for a in model.actuators
        ],
        "legs": [
            {"name": lg.name, "hip_point": floats(lg.hip_point), "mirrored": bool(lg.mirrored),
             "motor_joints": list(lg.motor_joints), "foot_site": lg.foot_site}
            for lg in model.legs
        ],
        "sites": [
            {"name": s.name, "link": s.body, "kind": s.kind, "radius": float(s.radius),
             "xyz": floats(s.pose[:3, 3]), "rpy": floats(rpy(s.pose[:3, :3]))}
            for s in model.sites
        ],
    }


def urdfplus(urdf_text: str, model) -> bytes:
    """The URDF tree with one URDF+ <loop name type> per closure: <predecessor link>, <successor
    link>, each with the closure frame as <origin> in that link, and <axis> in the closure frame.
    The transmissions, ros2_control and drake: elements of the main URDF are left out."""
    from lxml import etree

    root = etree.fromstring(urdf_text.encode())
    for el in list(root):  # URDF+ is the tree plus <loop>s: drop the other consumers' additions
        if isinstance(el.tag, str) and (el.tag in ("transmission", "ros2_control") or el.tag.startswith(f"{{{DRAKE_NS}}}")):
            root.remove(el)
    etree.cleanup_namespaces(root)
    for c in model.closures:
        loop = etree.SubElement(root, "loop", name=c.name, type=c.type)
        for tag, link, F in (("predecessor", c.body_a, c.frame_a), ("successor", c.body_b, c.frame_b)):
            el = etree.SubElement(loop, tag, link=link)
            etree.SubElement(el, "origin", **pose_strings(F))
        etree.SubElement(loop, "axis", xyz="0 0 1")
    etree.indent(root, space="  ")
    return etree.tostring(root, xml_declaration=True, encoding="utf-8", pretty_print=True)


# ---- files -----------------------------------------------------------------------------------
def write_urdf(model, out: Path) -> list[Path]:
    """Write <robot>.urdf, <robot>.urdfplus.urdf, <robot>.closures.json, meshes/ and, when the
    model has loops, <robot>.isaac.urdf into `out`."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for name, mesh in sorted(model.meshes.items()):
        p = out / "meshes" / f"{name}.stl"
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(mesh.export(file_type="stl"))
        written.append(p)
    text = render(model, "meshes")
    main = out / f"{model.name}.urdf"
    main.write_text(text)
    plus = out / f"{model.name}.urdfplus.urdf"
    plus.write_bytes(urdfplus(text, model))
    side = out / f"{model.name}.closures.json"
    side.write_text(json.dumps(closure_doc(model, main.name), indent=2) + "\n")
    written += [main, plus, side]
    if model.closures:
        isaac = out / f"{model.name}.isaac.urdf"
        isaac.write_text(render(model, "meshes", isaac=True))
        written.append(isaac)
    return written


def find_urdf(directory: Path) -> tuple[Path, dict]:
    """The URDF and its closure sidecar in a directory written by write_urdf (or its parent)."""
    d = Path(directory)
    for cand in (d, d / "urdf"):
        sides = sorted(cand.glob("*.closures.json"))
        if sides:
            doc = json.loads(sides[0].read_text())
            return cand / doc["urdf"], doc
    raise URDFExportError(f"dir = {str(d)!r} holds no <robot>.closures.json (nor urdf/ below it): "
                          "build it with `linkforge build --formats urdf`")


@register("urdf", "URDF tree from xacro templates, closure sidecar JSON and URDF+ <loop> variant")
def export_urdf(ctx, out: Path) -> list[Path]:
    return write_urdf(ctx.model, Path(out) / "urdf")


@register("open-chain-urdf", "Pseudo-open-chain URDF (no loops; for Isaac Gym), in open_chain/urdf/")
def export_open_chain_urdf(ctx, out: Path) -> list[Path]:
    from linkforge.export.open_chain import open_chain_model

    return write_urdf(open_chain_model(ctx), Path(out) / "open_chain" / "urdf")
