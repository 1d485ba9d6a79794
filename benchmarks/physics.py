"""Physics speed against fidelity for the closed-loop Bennett quadruped: which solver, contact, closure and
timestep settings step faster while the loops stay closed and the gait stays the reference's.

For each setting tried (a solver option, a contact filter, a closure form, a timestep, rollout threads or
batch), on flat ground (a plane) and on the rough training terrain (a heightfield), one table line with

  speed     physics steps of `mujoco.rollout` replaying WALKING: the shipped Bennett policy is run in the
            env with today's settings (64 robots, eight commands: forward, back, sideways, diagonal) and
            every physics step's full state, motor input (the joint targets the scene's dcmotors take) and
            applied torque is recorded; the rollout then starts from those recorded states and plays the
            recorded inputs open loop in chunks of --chunk physics steps (0.2 s); a setting with the former
            Python motor ("python motor": torque inputs) plays the recorded torques. With today's model
            the replay reproduces the walk (the drift at a chunk's end is printed); a setting with another
            timestep replays the same torques held (or averaged) on its grid. Each setting is timed in
            adjacent pairs with today's on the same chunks, one rollout thread, as simulated seconds per
            CPU second of this process (the machine is shared with a training run: CPU time does not count
            the time the scheduler gives the other jobs; settings with more threads count wall time), and
            "x today" is the median of --repeats pairs' ratios.
  fidelity  against a tight reference (physics step dt/10, Newton, 1000 iterations, tolerance 1e-10,
            everything else today's), with the policy closed-loop through the env's own step (its motors
            every physics step of the setting: the scene's dcmotors, or the former Python law):
            closure   worst gap (mm) between the two sides of any loop's cut joint (both connect
                      points), over a scripted trot in the air (base held, 2 s) and the policy walks;
            foot gait worst foot-point error (mm) along the scripted trot against the reference's;
            foot walk worst foot-point error (mm) over --horizon policy steps (0.1 s) started from
                      states along the reference's policy walk, with the reference's actions (robots
                      that fall within the horizon in either are left out);
            base 5 s  mean distance (cm) between the base positions after 5 s of closed-loop walking
                      from the same start, robots that fell in either left out (chaotic: the line
                      "reference, start +1 um" is the floor a perfect setting would show);
            contacts  mean contacts per robot along the setting's own walk (the reference's in its line).
  A setting is within the bounds when closure < 1 mm and both foot errors < 2 mm on both terrains.

The model levers (contact filters, the closure form) are applied to a copy of robot.xml in a temporary
folder; the solver and timestep levers are the env's `sim` config keys (linkforge.rl.config); "python motor"
is the env before the motor moved into MuJoCo (benchmarks/motor_fidelity.py). Nothing here changes a
default. The last line names the fastest setting within the bounds among those that step on today's
thread count (one rollout thread; a setting with more threads is a line of the table, never the verdict):

    physics: flat <R>x, rough <R>x at equal fidelity, 1 thread each (<setting>)

    .venv/bin/python benchmarks/physics.py --repeats 7          # the full table (about 30 min loaded)
    .venv/bin/python benchmarks/physics.py --settings today,cg,cg+feet --repeats 3 --json out.json
    .venv/bin/python benchmarks/physics.py --tiny               # a smoke run (tests/bench)
"""

from __future__ import annotations

import argparse
import copy
import json
import math
import os
import platform
import statistics
import tempfile
import time
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import mujoco
import numpy as np
import torch

from linkforge.rl.env import LinkforgeEnv, terrain_from_cfg
from linkforge.rl.former_motor import PythonMotorEnv, python_law, torque_inputs
from linkforge.rl.motor import MotorLaw, motor_limits
from linkforge.rl.policy import eval_config, load_policy
from linkforge.rl.replay import Replay, chunks, record
from linkforge.rl.scene import LEGS, apply_sim_options, load_scene

ROOT = Path(__file__).resolve().parents[1]
POLICY = ROOT / "examples" / "policies" / "bennett"
COMMANDS = ((0.8, 0.0), (-0.8, 0.0), (0.0, 0.8), (0.0, -0.8), (0.6, 0.4), (0.6, -0.4), (0.3, 0.0), (-0.4, 0.4))
BOUNDS = {"closure_mm": 1.0, "foot_mm": 2.0}
REFERENCE = {"substeps": 10, "solver": "newton", "solver_iterations": 1000, "ls_iterations": 100, "tolerance": 1e-10}
LEG_BITS = {leg: 1 << (1 + i) for i, leg in enumerate(LEGS)}  # linkforge/export/mjcf.py: bit 1 + i leg i
WORLD_BIT = 1
PARTNER = {"FL": "FR", "FR": "FL", "RL": "RR", "RR": "RL"}


@dataclass(frozen=True)
class Setting:
    """One line of the table: env `sim` overrides, model levers (a robot.xml copy), rollout levers."""

    name: str
    sim: dict = field(default_factory=dict)
    # "all", or comma-separated filters: no-leg-leg | left-right (a leg meets only its left/right partner) |
    # feet-ground (only the feet and the base meet the ground)
    collision: str = "all"
    closure: str = "two"  # two connects per cut joint (as built) | one connect at their midpoint
    opt: dict = field(default_factory=dict)  # other MjOption fields, set on the compiled scene (benchmark only)
    nthread: int = 0  # rollout threads (0: all cores)
    batch: int = 0  # rows per rollout call (0: all recorded chunks at once)
    chunk_size: int = 0  # rollout's thread-pool chunk (0: its default)
    motor: str = "engine"  # the scene's dcmotors (today) | "python": the former law, computed every physics step

    @property
    def model_same_as_today(self) -> bool:
        return (not self.sim and not self.opt and self.collision == "all" and self.closure == "two"
                and self.motor == "engine")

    @property
    def threads(self) -> int:
        return self.nthread or 1


SETTINGS = [
    Setting("today"),
    Setting("cg", {"solver": "cg"}),
    Setting("newton it 10", {"solver_iterations": 10}),
    Setting("newton it 4", {"solver_iterations": 4}),
    Setting("newton ls 10", {"ls_iterations": 10}),
    Setting("newton tol 1e-6", {"tolerance": 1e-6}),
    Setting("elliptic cone", {"cone": "elliptic"}),
    Setting("ccd tol 1e-4", opt={"ccd_tolerance": 1e-4}),
    Setting("ccd it 10", opt={"ccd_iterations": 10}),
    Setting("native ccd on hfield", opt={"disableflags": 0}),  # before linkforge.rl.scene.HFIELD_DISABLE
    Setting("no leg-leg", collision="no-leg-leg"),
    Setting("left-right legs", collision="left-right"),
    Setting("feet on ground", collision="feet-ground"),
    Setting("feet only", collision="feet-ground,no-leg-leg"),
    Setting("feet, left-right", collision="feet-ground,left-right"),
    Setting("one connect", closure="one"),
    Setting("dt 10 ms", {"dt": 0.01, "decimation": 2}),
    Setting("dt 2.5 ms", {"substeps": 2}),
    Setting("feet, left-right, one connect", collision="feet-ground,left-right", closure="one"),
    Setting("left-right, one connect", collision="left-right", closure="one"),
    Setting("feet, left-right, one connect, ls 10", {"ls_iterations": 10}, collision="feet-ground,left-right",
            closure="one"),
    Setting("today, 2 threads", nthread=2),
    Setting("today, batch 64", batch=64),
    Setting("python motor", motor="python"),
]
TINY = ["today", "newton it 10", "feet only", "python motor"]


# ----------------------------------------------------------------------------- model variants
def variant_xml(robot_xml: Path, folder: Path, collision: str, closure: str) -> Path:
    """A copy of robot.xml with the contact filter and closure form of a setting (the meshes stay where
    they are). collision: which contype/conaffinity pairs remain (see Setting); closure "one": the two
    connects of each cut joint replaced by one at the midpoint of their anchors."""
    if collision == "all" and closure == "two":
        return robot_xml
    tree = ET.parse(robot_xml)
    root = tree.getroot()
    comp = root.find("compiler")
    if comp is not None and comp.get("meshdir"):
        comp.set("meshdir", str((robot_xml.parent / comp.get("meshdir")).resolve()))
    leg_mask = sum(LEG_BITS.values())
    flags = set(collision.split(",")) - {"all"}
    if flags - {"no-leg-leg", "left-right", "feet-ground"}:
        raise SystemExit(f"collision = {collision!r}: unknown filter {sorted(flags)}")
    for g in root.iter("geom"):
        leg = g.get("name", "")[:2]
        if leg not in LEG_BITS or g.get("contype") is None:
            continue
        aff = int(g.get("conaffinity"))
        if "no-leg-leg" in flags:
            aff &= ~(leg_mask & ~LEG_BITS[leg])
        if "left-right" in flags:
            aff &= ~(leg_mask & ~(LEG_BITS[leg] | LEG_BITS[PARTNER[leg]]))
        if "feet-ground" in flags and g.get("class") != "foot":
            aff &= ~WORLD_BIT
        g.set("conaffinity", str(aff))
    if closure == "one":
        sites = {s.get("name"): (s, parent) for parent in root.iter() for s in parent.findall("site")}
        eq = root.find("equality")
        for c in list(eq.findall("connect")):
            name = c.get("name")
            if name.endswith("_1"):
                eq.remove(c)
                continue
            mids = []
            for key in ("site1", "site2"):
                s0, parent = sites[c.get(key)]
                s1, _ = sites[c.get(key)[:-1] + "1"]
                p = (np.array(s0.get("pos").split(), float) + np.array(s1.get("pos").split(), float)) / 2
                mid = ET.SubElement(parent, "site", name=c.get(key)[:-1] + "m", pos=" ".join(f"{x:.10g}" for x in p))
                mid.set("class", s0.get("class", "closure"))
                mids.append(mid.get("name"))
            c.set("site1", mids[0])
            c.set("site2", mids[1])
    out = folder / f"robot_{collision.replace(',', '+')}_{closure}.xml"
    tree.write(out)
    return out


def setting_config(base_cfg: dict, s: Setting, robots: int) -> dict:
    cfg = copy.deepcopy(base_cfg)
    cfg["env"]["num_envs"] = robots
    cfg["env"]["nthread"] = 1  # one thread: worlds keep their data (warm start), runs are repeatable
    cfg["sim"].update(s.sim)
    return cfg


# ----------------------------------------------------------------------------- geometry read-outs
class Probe:
    """Foot points, loop-closure gaps and contact counts of states of one compiled scene."""

    def __init__(self, m: mujoco.MjModel):
        self.m, self.d = m, mujoco.MjData(m)
        sid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, n)  # noqa: E731
        self.feet = np.array([sid(f"{leg}_foot") for leg in LEGS])
        pairs = []
        for leg in LEGS:
            for k in (0, 1):
                a, b = sid(f"{leg}_j3_a{k}"), sid(f"{leg}_j3_b{k}")
                if a < 0 or b < 0:
                    raise SystemExit(f"the robot has no closure sites {leg}_j3_a{k} / {leg}_j3_b{k}")
                pairs.append((a, b))
        self.pairs = np.array(pairs)

    def _set(self, qpos):
        self.d.qpos[:] = qpos
        mujoco.mj_kinematics(self.m, self.d)

    def feet_gaps(self, qpos: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """qpos (..., nq) -> foot points (..., 4, 3) m, worst closure gap (...) m."""
        flat = qpos.reshape(-1, qpos.shape[-1])
        feet = np.empty((len(flat), len(self.feet), 3))
        gaps = np.empty(len(flat))
        for i, q in enumerate(flat):
            self._set(q)
            x = self.d.site_xpos
            feet[i] = x[self.feet]
            gaps[i] = np.linalg.norm(x[self.pairs[:, 0]] - x[self.pairs[:, 1]], axis=1).max()
        return feet.reshape(*qpos.shape[:-1], len(self.feet), 3), gaps.reshape(qpos.shape[:-1])

    def contacts(self, qpos: np.ndarray, qvel: np.ndarray) -> float:
        """Mean number of contacts over states."""
        flat, vel = qpos.reshape(-1, qpos.shape[-1]), qvel.reshape(-1, qvel.shape[-1])
        n = 0
        for q, v in zip(flat, vel, strict=True):
            self.d.qpos[:], self.d.qvel[:] = q, v
            mujoco.mj_fwdPosition(self.m, self.d)
            n += self.d.ncon
        return n / max(len(flat), 1)

    def contact_classes(self, qpos: np.ndarray) -> tuple[dict[str, int], dict[tuple[str, str], int]]:
        """Contacts by kind over states (foot-ground, link-ground, base-ground, leg-leg, leg-base), and by
        geom pair (names)."""
        m, d = self.m, self.d
        leg_of = {}
        for g in range(m.ngeom):
            b = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, m.geom_bodyid[g]) or ""
            leg_of[g] = b[:2] if b[:2] in LEG_BITS else ("base" if b == "base" else "world")
        foot_geoms = {g for g in range(m.ngeom) if (mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or "").endswith("_foot")}
        out = dict.fromkeys(("foot-ground", "link-ground", "base-ground", "leg-leg", "leg-base"), 0)
        pairs: dict[tuple[str, str], int] = {}
        name = lambda g: mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or str(g)  # noqa: E731
        for q in qpos.reshape(-1, qpos.shape[-1]):
            d.qpos[:] = q
            mujoco.mj_fwdPosition(m, d)
            for c in d.contact[: d.ncon]:
                kinds = {leg_of[c.geom1], leg_of[c.geom2]}
                if "world" in kinds:
                    other = c.geom2 if leg_of[c.geom1] == "world" else c.geom1
                    key = "base-ground" if "base" in kinds else ("foot-ground" if other in foot_geoms else "link-ground")
                else:
                    key = "leg-base" if "base" in kinds else "leg-leg"
                out[key] += 1
                pair = (name(c.geom1), name(c.geom2))
                pairs[pair] = pairs.get(pair, 0) + 1
        return out, pairs


def contacts_lost(m: mujoco.MjModel, pairs: dict[tuple[str, str], int]) -> int:
    """How many of the contacts counted in `pairs` (geom names) a scene's contype/conaffinity filter drops."""
    gid = lambda n: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, n)  # noqa: E731
    lost = 0
    for (a, b), k in pairs.items():
        g1, g2 = gid(a), gid(b)
        if not ((m.geom_contype[g1] & m.geom_conaffinity[g2]) or (m.geom_contype[g2] & m.geom_conaffinity[g1])):
            lost += k
    return lost


# ----------------------------------------------------------------------------- closed-loop walks
def set_opt(m: mujoco.MjModel, opt: dict) -> None:
    for k, v in opt.items():
        setattr(m.opt, k, v)


def make_env(cfg: dict, terrain, xml: Path, commands=COMMANDS, opt: dict | None = None,
             motor: str = "engine") -> LinkforgeEnv:
    env = (PythonMotorEnv if motor == "python" else LinkforgeEnv)(cfg, terrain=terrain, robot_xml=xml)
    for mm in env.models:  # the backend steps these very models
        set_opt(mm, opt or {})
    env.reset()
    n = env.num_envs
    cmd = torch.tensor([commands[i % len(commands)] for i in range(n)], dtype=env.commands.commands.dtype)
    env.commands.commands[:, 0:2] = cmd
    return env


def walk(env: LinkforgeEnv, policy, seconds: float, start_shift: float = 0.0) -> dict:
    """Closed-loop policy walk: per policy step the state before it, the action, and who fell."""
    if start_shift:
        q = env.backend.qpos.clone()
        q[:, 0] += start_shift
        env.backend.set_state(torch.arange(env.num_envs), q, env.backend.qvel.clone())
    steps = int(round(seconds / env.dt))
    qp, qv, act, done = [], [], [], []
    obs = env.get_observations()
    for _ in range(steps):
        a = policy(obs)
        qp.append(env.backend.qpos.numpy().copy())
        qv.append(env.backend.qvel.numpy().copy())
        act.append(a.numpy().copy())
        obs, _, dones, _ = env.step(a)
        done.append(dones.numpy() > 0)
    qp.append(env.backend.qpos.numpy().copy())
    qv.append(env.backend.qvel.numpy().copy())
    return {"qpos": np.stack(qp, 1), "qvel": np.stack(qv, 1), "actions": np.stack(act, 1),
            "done": np.stack(done, 1)}


def local_error(env: LinkforgeEnv, ref: dict, probe: Probe, ref_probe: Probe, horizon: int, every: int) -> dict:
    """Foot-point errors (m) after `horizon` policy steps from states along the reference walk, with the
    reference's actions; env holds one robot per sampled state. Returns per-sample worst-foot errors
    against the reference ("err"), the feet reached ("feet", sample x foot x 3) and who stayed up ("ok")."""
    n_rob, n_steps = ref["actions"].shape[:2]
    ks = list(range(every, n_steps - horizon, every))
    idx = [(r, k) for k in ks for r in range(n_rob) if not ref["done"][r, k:k + horizon].any()]
    idx = idx[: env.num_envs]
    r, k = np.array(idx, dtype=int).reshape(-1, 2).T
    n = len(idx)
    env.backend.set_state(torch.arange(n), torch.as_tensor(ref["qpos"][r, k]), torch.as_tensor(ref["qvel"][r, k]))
    ok = np.ones(n, dtype=bool)
    full = torch.zeros(env.num_envs, env.num_actions)
    for h in range(horizon):
        full[:n] = torch.as_tensor(ref["actions"][r, k + h])
        _, _, dones, _ = env.step(full)
        ok &= ~(dones.numpy()[:n] > 0)
    mine, _ = probe.feet_gaps(env.backend.qpos.numpy()[:n])
    theirs, _ = ref_probe.feet_gaps(ref["qpos"][r, k + horizon])
    return {"err": np.linalg.norm(mine - theirs, axis=-1).max(-1), "feet": mine, "ok": ok}


# ----------------------------------------------------------------------------- scripted trot in the air
def gait_in_air(xml: Path, cfg: dict, terrain, seconds: float = 2.0, sample_dt: float = 0.01,
                hold: int = 1, opt: dict | None = None, motor: str = "engine") -> np.ndarray:
    """qpos of the robot hung by its base (free joint removed, 1 m up), the legs driven through the env's
    motors (kp, kd, stall-torque and torque-speed envelope: the scene's dcmotors, or the former law in
    Python) to a 2 Hz trot: hip +-0.1 rad, motors +-0.3 rad a quarter period apart, diagonal legs in
    phase; sampled every sample_dt."""
    s = cfg["sim"]
    dt = float(s["dt"]) / int(s["substeps"])
    _, info, spec = load_scene(xml, terrain, dt=dt, motor=MotorLaw.from_control(cfg["control"]))
    base = spec.body("base")
    for j in list(base.joints):
        spec.delete(j)
    base.pos = [0, 0, 1.0]
    m = spec.compile()
    apply_sim_options(m, s)
    set_opt(m, opt or {})
    stall, no_load = motor_limits(m)
    stall = stall * float(cfg["control"]["torque_scale"])
    if motor == "python":
        torque_inputs(m, stall)
    d = mujoco.MjData(m)
    jid = m.actuator_trnid[:, 0]
    qadr, dadr = m.jnt_qposadr[jid], m.jnt_dofadr[jid]
    home = info.home_qpos[7:]  # the hinges' qpos after the free joint's 7
    d.qpos[:] = home
    mujoco.mj_forward(m, d)
    names = [mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_ACTUATOR, i) for i in range(m.nu)]
    phase = np.array([0.0 if n[:2] in ("FL", "RR") else math.pi for n in names])
    amp = np.array([0.1 if n.endswith("_hip") else 0.3 for n in names])
    lag = np.array([math.pi / 2 if n.endswith("_motor_b") else 0.0 for n in names])
    law = python_law(cfg["control"], np.zeros(m.nu, dtype=bool), stall, no_load)
    every = max(1, int(round(sample_dt / dt)))
    out = []
    for i in range(int(round(seconds / dt))):
        if i % hold == 0:
            t = i * dt
            target = home[qadr] + amp * np.sin(2 * math.pi * 2.0 * t + phase + lag)
            d.ctrl[:] = law(target, d.qpos[qadr], d.qvel[dadr])[0] if motor == "python" else target
        mujoco.mj_step(m, d)
        if (i + 1) % every == 0:
            out.append(np.concatenate([[0, 0, 1.0, 1, 0, 0, 0], d.qpos]))  # as a free-base qpos, for the Probe
    return np.array(out)


# ----------------------------------------------------------------------------- recording and replay
# ----------------------------------------------------------------------------- the benchmark
@dataclass
class Case:
    """One terrain's shared material: the terrain, the recording, the reference runs."""

    name: str
    cfg: dict
    terrain: object
    built: Path
    probe0: Probe
    rec: dict
    ref: dict
    ref_probe: Probe
    ref_gait_feet: np.ndarray


def fidelity(s: Setting, case: Case, xml: Path, policy, robots: int, seconds: float, horizon: int, gait_s: float,
             today: dict | None) -> tuple[dict, dict]:
    """The fidelity figures of one setting on one terrain, and its local-error detail (for the next settings)."""
    cfg_s = setting_config(case.cfg, s, robots)
    env = make_env(cfg_s, case.terrain, xml, opt=s.opt, motor=s.motor)
    probe = Probe(env.mj_model)
    mine = walk(env, policy, seconds)
    env.close()
    every = 25  # policy steps between the sampled reference states (0.5 s)
    n_loc = robots * max(1, (case.ref["actions"].shape[1] - horizon) // every)
    env = make_env(setting_config(case.cfg, s, n_loc), case.terrain, xml, opt=s.opt, motor=s.motor)
    loc = local_error(env, case.ref, probe, case.ref_probe, horizon, every)
    env.close()
    feet, gap = probe.feet_gaps(gait_in_air(xml, cfg_s, case.terrain, gait_s, opt=s.opt, motor=s.motor))
    _, gap_w = probe.feet_gaps(mine["qpos"])
    ok = loc["ok"] & (today["ok"] if today else True)
    err = loc["err"][ok] if ok.any() else np.array([np.nan])
    row = {"closure_mm": 1e3 * float(max(gap.max(), gap_w.max())),
           "foot_gait_mm": 1e3 * float(np.linalg.norm(feet - case.ref_gait_feet, axis=-1).max()),
           "foot_walk_mm": 1e3 * float(np.percentile(err, 90)), "foot_walk_median_mm": 1e3 * float(np.median(err)),
           "foot_walk_max_mm": 1e3 * float(err.max()), "samples": int(ok.sum())}
    if today is not None:
        d = np.linalg.norm(loc["feet"] - today["feet"], axis=-1).max(-1)[ok]
        row["foot_walk_vs_today_mm"] = 1e3 * float(d.max()) if d.size else float("nan")
    row["base_5s_cm"], row["falls"] = base_diff(mine, case.ref)
    row["base_5s_cm"] *= 100
    if today is not None:
        row["base_vs_today_cm"] = 100 * base_diff(mine, today["walk"])[0]
    row["contacts"] = probe.contacts(mine["qpos"][:, ::2], mine["qvel"][:, ::2])
    loc["walk"] = mine
    return row, loc


def prepare(tname: str, pcfg: dict, policy, built: Path | None, robots: int, record_robots: int, record_s: float,
            seconds: float, gait_s: float, log) -> Case:
    cfg0 = eval_config(pcfg, record_robots, (0.8, 0.0, 0.0), tname, 1e6)
    cfg0["terrain"]["measure_heights"] = False  # the shipped policy is blind (flat-trained)
    T = terrain_from_cfg(cfg0["terrain"])
    env0 = make_env(cfg0, T, built)  # today's env and threads: record walking
    built = Path(env0.robot_xml)
    rec = record(env0, policy, 1.0, record_s)
    env0.close()
    probe0 = Probe(load_scene(built, T, dt=rec["dt"])[0])
    t0 = time.perf_counter()
    cfg_r = setting_config(cfg0, Setting("reference", REFERENCE), robots)
    env = make_env(cfg_r, T, built)
    ref_probe = Probe(env.mj_model)
    ref = walk(env, policy, seconds)
    env.close()
    env = make_env(cfg_r, T, built)
    shifted = walk(env, policy, seconds, start_shift=1e-6)
    env.close()
    gait_feet, gait_gap = ref_probe.feet_gaps(gait_in_air(built, cfg_r, T, gait_s))
    _, gap = ref_probe.feet_gaps(ref["qpos"])
    case = Case(tname, cfg0, T, built, probe0, rec, ref, ref_probe, gait_feet)
    case.ref_row = {"closure_mm": 1e3 * float(max(gait_gap.max(), gap.max())),
                    "base_5s_cm": 100 * base_diff(shifted, ref)[0], "falls": int(ref["done"].any(1).sum()),
                    "contacts": ref_probe.contacts(ref["qpos"][:, ::2], ref["qvel"][:, ::2]),
                    "seconds": time.perf_counter() - t0}
    return case


def run(settings: list[Setting], terrains: list[str], robots: int, record_robots: int, record_s: float,
        seconds: float, chunk: int, repeats: int, unit: int, horizon: int, gait_s: float, log=print) -> dict:
    torch.set_num_threads(1)
    policy, pcfg = load_policy(POLICY)
    res: dict = {"settings": [s.name for s in settings], "terrains": terrains, "rows": {s.name: {} for s in settings},
                 "reference": {}, "contact_kinds": {}, "replay_drift_cm": {}, "horizon_s": None}
    replays: dict = {}
    built = None
    with tempfile.TemporaryDirectory(prefix="linkforge-physics-") as tmp:
        for tname in terrains:
            case = prepare(tname, pcfg, policy, built, robots, record_robots, record_s, seconds, gait_s, log)
            built = case.built
            rec = case.rec
            init, ctrl, end, _ = chunks(rec, chunk)
            log(f"{tname}: recorded {rec['ctrl'].shape[0]} robots x {rec['ctrl'].shape[1]} physics steps of walking; "
                f"{len(init)} replay chunks of {chunk} steps ({chunk * rec['dt']:.2f} s)")
            sub = rec["state"][:, ::8, 1:1 + case.probe0.m.nq]
            res["contact_kinds"][tname], pairs = case.probe0.contact_classes(sub)
            res.setdefault("contact_pairs", {})[tname] = {f"{a} / {b}": k for (a, b), k in sorted(pairs.items())}
            log(f"  contacts by kind over {sub.shape[0] * sub.shape[1]} recorded states (today's model): "
                + ", ".join(f"{k} {v}" for k, v in res["contact_kinds"][tname].items()))
            res["reference"][tname] = case.ref_row
            log(f"  reference ({case.ref_row['seconds']:.0f} s): closure {case.ref_row['closure_mm']:.3f} mm, "
                f"falls {case.ref_row['falls']}/{robots}, base after {seconds:g} s from a start 1 um away "
                f"{case.ref_row['base_5s_cm']:.2f} cm")
            today_loc = None
            for s in settings:
                row = res["rows"][s.name].setdefault(tname, {})
                xml = variant_xml(built, Path(tmp), s.collision, s.closure)
                if s.model_same_as_today and s.name != "today" and "today" in res["rows"]:
                    row.update(res["rows"]["today"][tname])
                    row["same_model_as_today"] = True
                    env = make_env(setting_config(case.cfg, s, 1), case.terrain, xml, opt=s.opt, motor=s.motor)
                else:
                    t0 = time.perf_counter()
                    fid, loc = fidelity(s, case, xml, policy, robots, seconds, horizon, gait_s, today_loc)
                    if s.name == "today":
                        today_loc = loc
                    row.update(fid)
                    row["fidelity_s"] = time.perf_counter() - t0
                    env = make_env(setting_config(case.cfg, s, 1), case.terrain, xml, opt=s.opt, motor=s.motor)
                m_s = copy.deepcopy(env.mj_model)
                env.close()
                row["contacts_lost"] = contacts_lost(m_s, pairs)
                inputs = ctrl if s.motor == "engine" else chunks(rec, chunk, "torque")[1]
                replays[(s.name, tname)] = Replay(m_s, init, inputs, rec["dt"], case.probe0.m, nthread=s.nthread,
                                                  batch=s.batch, chunk_size=s.chunk_size)
                if s.name == "today":
                    res["replay_drift_cm"][tname] = 100 * replays[(s.name, tname)].drift(end)
                log(f"  {s.name:<22} " + ", ".join(f"{k} {v:.3g}" for k, v in row.items() if isinstance(v, float)))
            log(f"  replay of today's model against the recording, base drift at a chunk's end: "
                f"{res['replay_drift_cm'].get(tname, float('nan')):.3f} cm")
        timings(res, replays, settings, terrains, repeats, unit, log)
        for r in replays.values():
            r.close()
    return res


def timings(res: dict, replays: dict, settings: list[Setting], terrains: list[str], repeats: int, unit: int,
            log) -> None:
    """Each setting timed against today's in adjacent pairs (today, setting) on the same `unit` chunks, the
    chunks moving on each round, the settings' order rotating: per pair the ratio of simulated seconds per
    CPU second of this process (one rollout thread: the study's load slows both sides of a pair alike and
    CPU time does not count the time the scheduler gives the study), or per wall second for settings that
    use more threads. The medians over the rounds are the table's figures."""
    others = [s for s in settings if s.name != "today"]
    n = len(replays[("today", terrains[0])].init)
    unit = min(unit, n)
    for rep in range(repeats):
        lo = (rep * unit) % max(1, n - unit + 1)
        k = rep % max(1, len(others))
        for t in terrains:
            base = replays[("today", t)]
            for s in others[k:] + others[:k] or [settings[0]]:
                r = replays[(s.name, t)]
                a = base.time_rows(lo, unit)
                b = r.time_rows(lo, unit)
                wall = s.nthread > 1
                ia, ib = (2, 2) if wall else (1, 1)
                ra = a[0] * base.m.opt.timestep / a[ia]
                rb = b[0] * r.m.opt.timestep / b[ib]
                rows = res["rows"]
                rows["today"][t].setdefault("rates", []).append(a[0] / a[1])
                rows["today"][t].setdefault("wall_rates", []).append(a[0] / a[2])
                if s.name != "today":
                    rows[s.name][t].setdefault("rates", []).append(b[0] / b[ib])
                    rows[s.name][t].setdefault("wall_rates", []).append(b[0] / b[2])
                    rows[s.name][t].setdefault("ratios", []).append(rb / ra)
                    rows[s.name][t]["timed_by"] = "wall" if wall else "cpu"
        for r in replays.values():
            r._buffers(False)
        log(f"timing round {rep + 1}/{repeats} done (load average {os.getloadavg()[0]:.1f})")
    for t in terrains:
        for s in settings:
            row = res["rows"][s.name][t]
            row["dt"] = replays[(s.name, t)].m.opt.timestep
            row["rate"] = statistics.median(row["rates"])
            row["wall_rate"] = statistics.median(row["wall_rates"])
            row["ratio"] = statistics.median(row["ratios"]) if s.name != "today" else 1.0
            row.setdefault("timed_by", "cpu")


def base_diff(a: dict, b: dict) -> tuple[float, int]:
    """Mean distance (m) of base xy after the walk between two runs, robots that fell in either left
    out; and how many fell."""
    fell = a["done"].any(1) | b["done"].any(1)
    d = np.linalg.norm(a["qpos"][:, -1, :2] - b["qpos"][:, -1, :2], axis=1)
    return (float(d[~fell].mean()) if (~fell).any() else float("nan")), int(fell.sum())


def _finite(*v) -> bool:
    return all(x is not None and math.isfinite(x) for x in v)


def judge(rows: dict, today: dict, robots: int = 8) -> str:
    """'bounds': closure < 1 mm and foot errors < 2 mm on every terrain; 'today': closure < 1 mm and the
    foot errors no more than 10% (and 0.1 mm) above today's where today's exceed 2 mm; else 'no'. Either
    way the setting must keep every contact today's walk makes (a filter may only drop pairs that never
    touched in the recorded walk) and lose no more robots than today's walk plus one (or 10%)."""
    verdict = "bounds"
    for t, r in rows.items():
        vals = (r.get("closure_mm"), r.get("foot_gait_mm"), r.get("foot_walk_mm"))
        if not _finite(*vals) or r["closure_mm"] >= BOUNDS["closure_mm"]:
            return "no"
        if r.get("contacts_lost", 0) > 0 or r.get("falls", 0) > today[t].get("falls", 0) + max(1, robots // 10):
            return "no"
        for k in ("foot_gait_mm", "foot_walk_mm"):
            if r[k] < BOUNDS["foot_mm"]:
                continue
            verdict = "today"
            if r[k] > max(BOUNDS["foot_mm"], today[t][k] * 1.1, today[t][k] + 0.1):
                return "no"
    return verdict


def _cell(row: dict, key: str, fmt: str) -> str:
    v = row.get(key)
    return fmt.format(v) if isinstance(v, (int, float)) and math.isfinite(v) else "-"


def table(res: dict) -> list[str]:
    ts = res["terrains"]
    names = " / ".join(ts)
    lines = [f"| setting | {names} physics steps per CPU-s | {names} x today | closure mm | foot gait mm | "
             f"foot walk p90 mm | vs today max mm | base {res.get('seconds', 5):g} s cm (falls) | vs today cm | "
             "contacts | contacts lost | fidelity |",
             "|" + "---|" * 12]
    today = res["rows"]["today"]
    for name in res["settings"]:
        rows = res["rows"][name]

        def pair(key, fmt, rows=rows):
            return " / ".join(_cell(rows[t], key, fmt) for t in ts)

        same = " (today's model)" if rows[ts[0]].get("same_model_as_today") else ""
        same += " (wall time)" if rows[ts[0]].get("timed_by") == "wall" else ""
        closure = max(rows[t].get("closure_mm", float("nan")) for t in ts)
        gait = max(rows[t].get("foot_gait_mm", float("nan")) for t in ts)
        falls = " / ".join(f"{_cell(rows[t], 'base_5s_cm', '{:.1f}')} ({rows[t].get('falls', '-')})" for t in ts)
        lines.append(f"| {name}{same} | {pair('rate', '{:,.0f}')} | {pair('ratio', '{:.2f}')} | {closure:.3f} | "
                     f"{gait:.2f} | {pair('foot_walk_mm', '{:.2f}')} | {pair('foot_walk_vs_today_mm', '{:.2f}')} | "
                     f"{falls} | {pair('base_vs_today_cm', '{:.1f}')} | {pair('contacts', '{:.2f}')} | "
                     f"{pair('contacts_lost', '{:d}')} | {judge(rows, today, res.get('robots', 8))} |")
    ref = res.get("reference", {})
    if ref:
        falls = " / ".join(f"{_cell(ref[t], 'base_5s_cm', '{:.1f}')} ({ref[t]['falls']})" for t in ts)
        lines.append(f"| reference: dt/10, Newton 1000 it, tol 1e-10 | - | - | "
                     f"{max(ref[t]['closure_mm'] for t in ts):.3f} | 0 | 0 | - | {falls} from a start 1 um away | - | "
                     + " / ".join(_cell(ref[t], "contacts", "{:.2f}") for t in ts) + " | - | - |")
    return lines


def verdict(res: dict) -> str:
    """The fastest setting within the bounds among those stepping on today's thread count (one rollout
    thread): a setting with more threads buys its speed with cores, not physics, so it is no candidate."""
    ts = res["terrains"]
    today = res["rows"]["today"]
    by_name = {s.name: s for s in SETTINGS}
    threads = by_name["today"].threads
    same = [n for n in res["settings"] if n not in by_name or by_name[n].threads == threads]
    ok = [n for n in same if judge(res["rows"][n], today, res.get("robots", 8)) != "no"]
    each = f"{threads} thread{'s' if threads > 1 else ''} each"
    if not ok:
        return f"physics: no setting keeps today's fidelity at {each}"
    best = max(ok, key=lambda n: math.prod(res["rows"][n][t]["ratio"] for t in ts))
    parts = ", ".join(f"{t} {res['rows'][best][t]['ratio']:.2f}x" for t in ts)
    return f"physics: {parts} at equal fidelity, {each} ({best})"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--settings", default="all", help="comma-separated setting names (default all: "
                    + "; ".join(s.name for s in SETTINGS) + ")")
    ap.add_argument("--terrains", default="flat,rough")
    ap.add_argument("--robots", type=int, default=8, help="robots in each fidelity walk")
    ap.add_argument("--record-robots", type=int, default=64, help="robots whose walk is recorded for the replay")
    ap.add_argument("--record-seconds", type=float, default=2.0)
    ap.add_argument("--seconds", type=float, default=5.0, help="length of the closed-loop fidelity walks")
    ap.add_argument("--chunk", type=int, default=40, help="physics steps per replayed chunk")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--unit", type=int, default=144, help="replayed chunks per timing (a pair times two units)")
    ap.add_argument("--horizon", type=int, default=1, help="policy steps of the local foot error")
    ap.add_argument("--gait-seconds", type=float, default=2.0)
    ap.add_argument("--tiny", action="store_true", help="a smoke run: three settings, a few robots, short walks")
    ap.add_argument("--json", default=None)
    a = ap.parse_args(argv)
    names = TINY if a.tiny else ([s.name for s in SETTINGS] if a.settings == "all" else a.settings.split(","))
    by_name = {s.name: s for s in SETTINGS}
    unknown = [n for n in names if n not in by_name]
    if unknown:
        raise SystemExit(f"physics.py: setting {unknown[0]!r} is unknown: choose from {', '.join(by_name)}")
    if "today" not in names:
        names = ["today", *names]
    if a.tiny:
        a.robots, a.record_robots, a.record_seconds, a.seconds = 2, 4, 0.2, 0.4
        a.repeats, a.unit, a.horizon, a.gait_seconds, a.chunk = 1, 4, 1, 0.1, 10
        a.seconds = 0.6
    terrains = a.terrains.split(",")
    print(f"machine: {platform.processor() or platform.machine()}, {os.cpu_count()} cores, load average "
          f"{os.getloadavg()[0]:.1f}; mujoco {mujoco.__version__}; policy {POLICY.relative_to(ROOT)}")
    t0 = time.time()
    res = run([by_name[n] for n in names], terrains, a.robots, a.record_robots, a.record_seconds, a.seconds,
              a.chunk, a.repeats, a.unit, a.horizon, a.gait_seconds)
    res["seconds"], res["robots"] = a.seconds, a.robots
    res["machine"] = {"cpu": platform.processor() or platform.machine(), "cores": os.cpu_count(),
                      "load_end": os.getloadavg()[0], "mujoco": mujoco.__version__, "wall_s": time.time() - t0}
    print()
    for line in table(res):
        print(line)
    print()
    line = verdict(res)
    print(line)
    res["verdict"] = line
    if "python motor" in res["rows"]:  # the motor inside MuJoCo judged with the former Python law as the baseline
        rows = res["rows"]
        res["motor_verdict"] = judge(rows["today"], rows["python motor"], a.robots)
        print(f"motor: today's (MuJoCo's dcmotors) against the former Python motor law by the same rule: "
              f"{res['motor_verdict']}")
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1, default=float) + "\n")
    return res


if __name__ == "__main__":
    main()
