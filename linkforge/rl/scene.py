"""The training scene: the robot that `linkforge build` writes, loaded with mujoco.MjSpec, on a terrain.

The robot is never re-modelled here: robot.xml is loaded as written; the scene only adds the ground
(a plane or the terrain's heightfield), a light, contact sensors for the rewards, and turns the
position actuators into MuJoCo dcmotors that apply the env's PD law within the motor's torque-speed
envelope inside the engine (linkforge.rl.motor).
"""

from __future__ import annotations

import contextlib
import functools
import hashlib
import json
import logging
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from linkforge.errors import LinkforgeError
from linkforge.rl.motor import MotorLaw, is_wheel, law_of, set_dcmotors
from linkforge.terrain import Terrain

log = logging.getLogger(__name__)

LEGS = ("FL", "FR", "RL", "RR")
GROUND = "terrain"


class SceneError(LinkforgeError):
    """The robot model lacks something the env needs (a named joint, actuator or site)."""


def default_cache_dir() -> Path:
    return Path(os.environ.get("LINKFORGE_CACHE", Path.home() / ".cache" / "linkforge")) / "rl"


@functools.cache
def _builder_digest() -> str:
    """A digest of the code that writes robot.xml (design, kinematics, mesh, model, export), so a
    cached build is never reused after that code changed."""
    import linkforge

    root = Path(linkforge.__file__).parent
    h = hashlib.sha1()
    for pkg in ("design", "kinematics", "mesh", "model", "export"):
        for f in sorted((root / pkg).rglob("*.py")):
            h.update(f.read_bytes())
    return h.hexdigest()[:12]


def cached_build_dir(design, model: str = "closed", cache_dir: Path | None = None) -> Path:
    """The cache folder of a RobotDesign's build: named by the design, the model and the code that builds it."""
    from linkforge import __version__

    key = hashlib.sha1(json.dumps([design.to_dict(), model, __version__, _builder_digest()], sort_keys=True,
                                  default=str).encode()).hexdigest()[:10]
    root = Path(cache_dir) if cache_dir is not None else default_cache_dir()
    return root / f"{_safe_name(design.name)}-{model}-{key}"


# each model kind (linkforge.rl.config.MODELS): the build format that writes it and its robot.xml in the build
MODEL_XML = {"closed": ("mjcf", Path("mjcf/robot.xml")),
             "open-chain": ("open-chain", Path("open_chain/mjcf/robot.xml")),
             "cut-chain": ("cut-chain", Path("cut_chain/mjcf/robot.xml"))}


def robot_xml_path(robot, model: str = "closed", cache_dir: Path | None = None) -> Path:
    """Build (once, cached by the design) the MJCF of a robot and return its robot.xml.

    robot: a RobotDesign, or a preset's limb name (bennett, planar, spherical, bennett-wheel).
    Processes sharing a cache build a robot once: the others wait for it."""
    from linkforge.build import build
    from linkforge.design.presets import for_limb

    design = for_limb(robot) if isinstance(robot, str) else robot
    out = cached_build_dir(design, model, cache_dir)
    if model not in MODEL_XML:
        raise SceneError(f"model = {model!r} is unknown: choose one of {', '.join(MODEL_XML)}")
    fmt, rel = MODEL_XML[model]
    if not (out / rel).exists():
        out.parent.mkdir(parents=True, exist_ok=True)
        with cache_lock(out):
            if not (out / rel).exists():  # another process (a study's other training) may have built it meanwhile
                log.info("building %s (%s) into %s", design.name, model, out)
                build(design, out, formats=fmt, force=True)
    if not (out / rel).exists():
        raise SceneError(f"model = {model!r}: the build wrote no {rel} under {out}")
    return out / rel


@contextlib.contextmanager
def cache_lock(out: Path):
    """One process at a time inside, for the cache folder `out` (an advisory lock on the file
    .<out's name>.lock beside it; where the platform has no fcntl, no lock)."""
    try:
        import fcntl
    except ImportError:  # pragma: no cover - not POSIX
        yield
        return
    with open(out.with_name(f".{out.name}.lock"), "a") as fh:
        fcntl.flock(fh, fcntl.LOCK_EX)
        try:
            yield
        finally:
            fcntl.flock(fh, fcntl.LOCK_UN)


def _safe_name(name: str) -> str:
    """A design's name as a cache folder's (a design.json may name it anything): letters, digits, . _ - only."""
    keep = "".join(c if c.isascii() and (c.isalnum() or c in "._-") else "_" for c in name).strip("._")
    return keep[:40] or "robot"


@dataclass
class SceneInfo:
    """Indices into the compiled model that the env reads every step."""

    act_names: list[str]
    act_qpos: np.ndarray  # (A,) qpos address of each actuator's joint
    act_dof: np.ndarray  # (A,) dof address
    act_range: np.ndarray  # (A, 2) joint range (rad), +-inf where unlimited
    is_wheel: np.ndarray  # (A,) bool
    force_sensor: np.ndarray  # (A,) sensordata address of each actuator's force (N m, the step's applied torque)
    foot_sensor: np.ndarray  # (F,) sensordata address of each foot's [found, fx, fy, fz]
    collision_sensor: np.ndarray  # (C,) sensordata address of each penalized body's "found"
    collision_legs: list[str]
    base_sensor: int  # sensordata address of the base's "found"
    base_body: int
    foot_sites: np.ndarray  # (F,) site ids
    foot_motion_sensor: np.ndarray  # (F,) sensordata address of each foot site's [x, y, z, vx, vy, vz] (world);
    # empty unless load_scene(foot_motion=True)
    foot_site_height: np.ndarray  # (F,) m, each foot site's height above the ground when the foot touches it
    home_qpos: np.ndarray  # (nq,) base at the origin on z = 0 ground, loops closed


def _add_contact_sensor(spec, name: str, objtype, objname: str, data: str, reduce: int):
    s = spec.add_sensor()
    s.name = name
    s.type = mujoco.mjtSensor.mjSENS_CONTACT
    s.objtype = objtype
    s.objname = objname
    s.reftype = mujoco.mjtObj.mjOBJ_BODY
    s.refname = "world"  # every ground geom (plane, heightfield, the pieces) and nothing of the robot
    # intprm = [data bits, reduce, num]: data bits found=1, force=2 (mjtConDataField order)
    bits = {"found": 1, "found force": 1 | 2}[data]
    s.intprm[0] = bits
    s.intprm[1] = reduce
    s.intprm[2] = 1
    return s


# MuJoCo option flags a heightfield scene disables (see add_ground).
HFIELD_DISABLE = int(mujoco.mjtDisableBit.mjDSBL_NATIVECCD)


def add_ground(spec: mujoco.MjSpec, terrain: Terrain, friction: float = 1.0) -> list:
    """The terrain's geoms in the world body, all matching terrain.height_at: a plane (flat), one
    heightfield named "terrain" (a terrain without pieces), or its pieces (boxes where the ground is
    planar, heightfields where it is rough: linkforge.terrain.pieces). Returns the geoms."""
    from linkforge.terrain.pieces import Patch

    wb = spec.worldbody
    geoms = []
    if terrain.flat:
        g = wb.add_geom()
        g.name = GROUND
        g.type = mujoco.mjtGeom.mjGEOM_PLANE
        g.size = [0, 0, 0.05]
        geoms.append(g)
    elif not terrain.pieces:
        geoms.append(_add_hfield(spec, terrain, GROUND, 0, terrain.heights.shape[0] - 1, 0,
                                 terrain.heights.shape[1] - 1))
    else:
        for k, p in enumerate(terrain.pieces):
            name = f"{GROUND}_{k}"
            if isinstance(p, Patch):
                geoms.append(_add_hfield(spec, terrain, name, p.i0, p.i1, p.j0, p.j1))
                continue
            centre, half, quat = p.box()
            g = wb.add_geom()
            g.name = name
            g.type = mujoco.mjtGeom.mjGEOM_BOX
            g.pos, g.size, g.quat = centre, half, quat
            geoms.append(g)
    if any(g.type == mujoco.mjtGeom.mjGEOM_HFIELD for g in geoms):
        # MuJoCo collides a convex geom with a heightfield prism by prism; with its native CCD (the default
        # since 3.x) the ball toes sink and catch on the flat grid (the shipped Bennett policy falls in 16
        # of 16 runs walking sideways on an all-zero heightfield, 0 on a plane); libccd's MPR does not
        # (0 of 16). Only heightfield (and mesh) pairs take this path: plane, sphere, capsule and box pairs
        # have analytic colliders, so plane and box ground is unchanged. experiments/heightfield_parity/hfield_parity.py measures it.
        spec.option.disableflags |= HFIELD_DISABLE
    for g in geoms:
        g.friction = [friction, 0.005, 0.0001]
        g.contype = 1
        g.conaffinity = 1
        g.rgba = [0.55, 0.6, 0.65, 1]
    return geoms


def _add_hfield(spec: mujoco.MjSpec, terrain: Terrain, name: str, i0: int, i1: int, j0: int, j1: int):
    """A heightfield geom (and asset) of the samples heights[i0:i1 + 1, j0:j1 + 1]."""
    h = terrain.heights[i0:i1 + 1, j0:j1 + 1]
    hs = terrain.horizontal_scale
    lo, hi = float(h.min()), float(h.max())
    span = max(hi - lo, 1e-3)
    nx, ny = h.shape
    hf = spec.add_hfield()
    hf.name = name
    # MuJoCo: rows run along y, columns along x; elevation = data * size[2] (+ geom z).
    hf.nrow, hf.ncol = ny, nx
    ex, ey = (nx - 1) * hs, (ny - 1) * hs
    hf.size = [ex / 2, ey / 2, span, 0.1]
    hf.userdata = ((h - lo) / span).T.astype(np.float32).ravel().tolist()
    g = spec.worldbody.add_geom()
    g.name = name
    g.type = mujoco.mjtGeom.mjGEOM_HFIELD
    g.hfieldname = name
    g.pos = [terrain.origin[0] + i0 * hs + ex / 2, terrain.origin[1] + j0 * hs + ey / 2, lo]
    return g


def apply_sim_options(m: mujoco.MjModel, sim: dict) -> None:
    """The config's `sim` solver options on a compiled scene, in place: solver ("newton", "cg", "pgs"),
    solver_iterations, ls_iterations, tolerance, cone ("pyramidal", "elliptic"). A missing, empty or
    zero value keeps the model's own (robot.xml's option element, else MuJoCo's default), so a config
    written before these keys existed simulates as it did."""
    solvers = {"newton": mujoco.mjtSolver.mjSOL_NEWTON, "cg": mujoco.mjtSolver.mjSOL_CG,
               "pgs": mujoco.mjtSolver.mjSOL_PGS}
    cones = {"pyramidal": mujoco.mjtCone.mjCONE_PYRAMIDAL, "elliptic": mujoco.mjtCone.mjCONE_ELLIPTIC}
    name = str(sim.get("solver") or "").lower()
    if name:
        if name not in solvers:
            raise SceneError(f"sim.solver = {name!r} is unknown: choose one of {', '.join(solvers)}")
        m.opt.solver = solvers[name]
    cone = str(sim.get("cone") or "").lower()
    if cone:
        if cone not in cones:
            raise SceneError(f"sim.cone = {cone!r} is unknown: choose one of {', '.join(cones)}")
        m.opt.cone = cones[cone]
    if sim.get("solver_iterations"):
        m.opt.iterations = int(sim["solver_iterations"])
    if sim.get("ls_iterations"):
        m.opt.ls_iterations = int(sim["ls_iterations"])
    if sim.get("tolerance"):
        m.opt.tolerance = float(sim["tolerance"])


def _dress(spec: mujoco.MjSpec, ground: list) -> None:
    """For videos only: a sky and a 0.25 m checker on the ground, so that walking shows as motion
    under a tracking camera. Physics is untouched."""
    T = mujoco.mjtTexture
    sky = spec.add_texture(name="linkforge_sky", type=T.mjTEXTURE_SKYBOX, builtin=mujoco.mjtBuiltin.mjBUILTIN_GRADIENT,
                           width=256, height=256)
    sky.rgb1, sky.rgb2 = [0.62, 0.74, 0.86], [0.12, 0.16, 0.22]
    grid = spec.add_texture(name="linkforge_grid", type=T.mjTEXTURE_2D, builtin=mujoco.mjtBuiltin.mjBUILTIN_CHECKER,
                            width=256, height=256)
    grid.rgb1, grid.rgb2 = [0.58, 0.62, 0.66], [0.46, 0.5, 0.54]
    mat = spec.add_material(name="linkforge_grid", texuniform=True, texrepeat=[2.0, 2.0])
    mat.textures[mujoco.mjtTextureRole.mjTEXROLE_RGB] = "linkforge_grid"
    for g in ground:
        g.material = "linkforge_grid"
        g.rgba = [1, 1, 1, 1]


def load_scene(robot_xml: Path, terrain: Terrain, visual: bool = False, motor: MotorLaw | None = None,
               friction: float = 1.0, dt: float | None = None,
               foot_motion: bool = False) -> tuple[mujoco.MjModel, SceneInfo, mujoco.MjSpec]:
    """Compile robot + ground + sensors. motor: the gains of the motors (dcmotors whose inputs are joint
    targets, wheel speeds for wheels); None: robot.xml's own gains at the catalogue stall torque.
    foot_motion: add each foot site's position and velocity sensors (MuJoCo computes them every physics
    step, so only a scene whose rewards read them carries them)."""
    robot_xml = Path(robot_xml)
    if not robot_xml.exists():
        raise SceneError(f"robot model = {str(robot_xml)!r} does not exist: run `linkforge build` first")
    spec = mujoco.MjSpec.from_file(str(robot_xml))
    spec.modelname = "linkforge_rl"
    if dt is not None:
        spec.option.timestep = float(dt)
    if not visual:
        # Training needs no visual meshes: drop them (faster compile and kinematics).
        for g in list(spec.geoms):
            if g.contype == 0 and g.conaffinity == 0 and g.group == 2:
                spec.delete(g)
        used = {g.meshname for g in spec.geoms if g.type == mujoco.mjtGeom.mjGEOM_MESH}
        for m in list(spec.meshes):
            if m.name not in used:
                spec.delete(m)
        spec.meshdir = str((robot_xml.parent / (spec.meshdir or "")).resolve())
    else:
        spec.meshdir = str((robot_xml.parent / (spec.meshdir or "")).resolve())
    wb = spec.worldbody
    ground = add_ground(spec, terrain, friction)
    if visual:
        _dress(spec, ground)
    light = wb.add_light()
    light.pos = [0, 0, 4]
    light.dir = [0, 0, -1]
    light.type = mujoco.mjtLightType.mjLIGHT_DIRECTIONAL

    # The motors inside the engine: each actuator a dcmotor of its motor (linkforge.rl.motor), so that a
    # policy step's physics steps run with no Python between them.
    if not list(spec.actuators):
        raise SceneError(f"{robot_xml} has no actuators: expected {{leg}}_hip, _motor_a, _motor_b")
    set_dcmotors(spec, motor if motor is not None else law_of(spec))
    for a in spec.actuators:  # the force each applied in each physics step (the env's energy, the rewards)
        s = spec.add_sensor()
        s.name, s.type = f"{a.name}_force", mujoco.mjtSensor.mjSENS_ACTUATORFRC
        s.objtype, s.objname = mujoco.mjtObj.mjOBJ_ACTUATOR, a.name

    # Contact sensors against the ground: foot force (netforce), penalized bodies, the base.
    sites = {s.name: s for s in spec.sites}
    foot_bodies = {}
    for leg in LEGS:
        s = sites.get(f"{leg}_foot")
        if s is None:
            raise SceneError(f"{robot_xml} has no site {leg}_foot")
        foot_bodies[leg] = s.parent.name
    B = mujoco.mjtObj.mjOBJ_BODY
    NET, ANY = 3, 0  # contact sensor reduce modes: netforce, none (MJCF reduce="netforce" / default)
    for leg in LEGS:
        _add_contact_sensor(spec, f"{leg}_foot_contact", B, foot_bodies[leg], "found force", NET)
    body_names = {b.name for b in spec.bodies}
    pen = []
    for leg in LEGS:
        for part in ("hip", "link1", "link2", "link3", "link4"):
            n = f"{leg}_{part}"
            if n in body_names and n != foot_bodies[leg]:
                pen.append(n)
                _add_contact_sensor(spec, f"{n}_contact", B, n, "found", ANY)
    if "base" not in body_names:
        raise SceneError(f"{robot_xml} has no body 'base'")
    _add_contact_sensor(spec, "base_contact", B, "base", "found", ANY)
    for leg in LEGS if foot_motion else ():  # where each foot is and how fast it moves
        for name, kind in (("pos", mujoco.mjtSensor.mjSENS_FRAMEPOS), ("vel", mujoco.mjtSensor.mjSENS_FRAMELINVEL)):
            s = spec.add_sensor()
            s.name, s.type = f"{leg}_foot_{name}", kind
            s.objtype, s.objname = mujoco.mjtObj.mjOBJ_SITE, f"{leg}_foot"
    m = spec.compile()
    info = _scene_info(m, pen, foot_motion)
    return m, info, spec


def _scene_info(m: mujoco.MjModel, pen: list[str], foot_motion: bool) -> SceneInfo:
    names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) for i in range(m.nu)]
    jid = m.actuator_trnid[:, 0]
    qadr = m.jnt_qposadr[jid].copy()
    dadr = m.jnt_dofadr[jid].copy()
    rng = np.where(m.jnt_limited[jid, None].astype(bool), m.jnt_range[jid], [-np.inf, np.inf])
    wheel = np.array([is_wheel(n) for n in names])

    def sadr(name):
        i = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, name)
        if i < 0:
            raise SceneError(f"sensor {name} missing from the compiled scene")
        return int(m.sensor_adr[i])

    foot = np.array([sadr(f"{leg}_foot_contact") for leg in LEGS])
    force = np.array([sadr(f"{n}_force") for n in names], dtype=int)
    col = np.array([sadr(f"{n}_contact") for n in pen], dtype=int)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    foot_sites = np.array([mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"{leg}_foot") for leg in LEGS])
    home = m.qpos0.copy()
    # Put the lowest point of the robot on z = 0: the lowest collision geom's bottom (sphere, capsule
    # or box extents along z via the geom AABB in world coordinates).
    low = np.inf
    for gi in range(m.ngeom):
        if m.geom_bodyid[gi] == 0 or (m.geom_contype[gi] == 0 and m.geom_conaffinity[gi] == 0):
            continue
        R = d.geom_xmat[gi].reshape(3, 3)
        aabb = m.geom_aabb[gi]
        c = d.geom_xpos[gi] + R @ aabb[:3]
        ext = np.abs(R) @ aabb[3:]
        low = min(low, c[2] - ext[2])
    free = [j for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE]
    if not free:
        raise SceneError("the robot has no free joint on 'base'")
    home[m.jnt_qposadr[free[0]] + 2] -= low
    foot_height = np.array([_foot_radius(m, sid) for sid in foot_sites])
    motion = np.array([sadr(f"{leg}_foot_pos") for leg in LEGS] if foot_motion else [], dtype=int)
    if foot_motion and not np.all(np.array([sadr(f"{leg}_foot_vel") for leg in LEGS]) == motion + 3):
        raise SceneError("the foot position and velocity sensors are not adjacent in sensordata")
    return SceneInfo(act_names=names, act_qpos=qadr, act_dof=dadr, act_range=rng, is_wheel=wheel, force_sensor=force,
                     foot_sensor=foot, collision_sensor=col, collision_legs=pen, base_sensor=sadr("base_contact"),
                     base_body=mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_BODY, "base"), foot_sites=foot_sites,
                     foot_motion_sensor=motion, foot_site_height=foot_height, home_qpos=home)


def _foot_radius(m: mujoco.MjModel, site: int) -> float:
    """How high a foot site sits above the ground its foot touches: the radius of a ball toe centred on
    it (the legged limbs' toe), else 0 (the site is the contact point)."""
    for g in range(m.ngeom):
        if (m.geom_bodyid[g] == m.site_bodyid[site] and m.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE
                and np.linalg.norm(m.geom_pos[g] - m.site_pos[site]) < 1e-6):
            return float(m.geom_size[g, 0])
    return 0.0


def variants(m: mujoco.MjModel, n: int, friction, added_mass, base_body: int, seed: int) -> list[mujoco.MjModel]:
    """n copies of the model with random ground-contact friction and base mass (index 0 nominal)."""
    rng = np.random.default_rng(seed)
    out = [m]
    for _ in range(max(0, n - 1)):
        mm = _copy_model(m)
        f = rng.uniform(*friction)
        mm.geom_friction[:, 0] = f
        dm = rng.uniform(*added_mass)
        scale = (m.body_mass[base_body] + dm) / m.body_mass[base_body]
        mm.body_mass[base_body] = m.body_mass[base_body] + dm
        mm.body_inertia[base_body] = m.body_inertia[base_body] * scale
        out.append(mm)
    return out


def _copy_model(m):
    import copy

    return copy.deepcopy(m)


def scratch_dir() -> tempfile.TemporaryDirectory:
    return tempfile.TemporaryDirectory(prefix="linkforge-rl-")
