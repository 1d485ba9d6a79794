"""Training configuration: legged_gym's defaults, overridden per limb by `configs/<limb>.toml`.

A config is a plain nested dict (it is saved as JSON next to every run and travels with shipped
policies). `load_config(limb, overrides)` merges defaults <- limb TOML <- overrides. A TOML may
start with `extends = "NAME"` (configs/NAME.toml, or a path relative to it ending in .toml): it is
merged over that one, so the limb configs list only what differs from the legged base,
configs/legged.toml.

The MDP's terms (linkforge/rl/mdp/) read their weights, scales, noise and parameters from these
sections: rewards.scales.<term> is a reward's weight (0: off), observations.terms lists the
observation terms in order, obs_scales and noise hold the keys the observation terms name.
"""

from __future__ import annotations

import copy
from pathlib import Path

from linkforge.dicts import deep_merge
from linkforge.errors import LinkforgeError
from linkforge.terrain import TerrainError, require_training
from linkforge.terrain import names as terrain_names

LIMBS = ("bennett", "planar", "spherical", "bennett-wheel")
MODELS = ("closed", "open-chain", "cut-chain")  # linkforge.rl.scene.MODEL_XML
TERRAINS = terrain_names("train")  # linkforge.terrain's registry: flat, rough, course-types
BACKENDS = ("mujoco", "warp")
SOLVERS = ("", "newton", "cg", "pgs")  # sim.solver ("": the model's)
CONES = ("", "pyramidal", "elliptic")  # sim.cone ("": the model's)
IMUS = ("", "bno055-uart")  # hardware.imu: none, or a source linkforge.deploy.imu reads and emulates
CONFIG_DIR = Path(__file__).parent / "configs"


class ConfigError(LinkforgeError, ValueError):
    """A training option is invalid: the message names it, its value and the valid range."""


DEFAULTS: dict = {
    "env": {
        "limb": "bennett",
        "model": "closed",
        "num_envs": 256,
        "episode_length_s": 20.0,
        "seed": 0,
        "backend": "mujoco",
        "device": "cpu",
        "nthread": 0,  # physics threads, 0: one per core
        "torch_threads": 1,  # torch threads with the CPU backend (0: torch's default)
        # torch threads of PPO's update with the CPU backend, while no physics runs (0: the run's physics threads,
        # env.nthread, i.e. every core unless --threads says otherwise; ignored with torch_threads = 0)
        "update_threads": 0,
        "send_timeouts": True,
    },
    "sim": {
        "dt": 0.005,  # s, physics step (legged_gym)
        "decimation": 4,  # physics steps per policy step: 50 Hz policy
        "substeps": 1,  # physics steps per dt (a smaller step for the same policy rate when a model needs it)
        "solver_iterations": 0,  # 0: keep the model's
        # MuJoCo solver options (linkforge.rl.scene.apply_sim_options); "" / 0 keep the model's (robot.xml's,
        # else MuJoCo's: Newton, 50 line-search iterations, tolerance 1e-8, pyramidal cone).
        # docs/training.md "Physics speed and fidelity" measures each (benchmarks/physics.py).
        "solver": "",  # "", "newton", "cg" or "pgs"
        "ls_iterations": 0,
        "tolerance": 0.0,
        "cone": "",  # "", "pyramidal" or "elliptic"
        "max_joint_vel": 100.0,  # rad/s; beyond it a robot counts as unstable and is reset
        "max_base_vel": 20.0,  # m/s
    },
    "control": {
        "stiffness": 20.0,  # kp, N m / rad (legged_gym / repository)
        "damping": 0.5,  # kd, N m s / rad
        "action_scale": 0.25,
        "clip_actions": 100.0,
        "torque_scale": 1.0,  # x the motor's stall torque (the paper raised it 50% for the wheel-leg robot)
        "wheel_damping": 0.5,  # wheel velocity gain, N m s / rad
        "wheel_action_scale": 10.0,  # rad/s per unit action
        # policy steps between an action and the joint targets it sets: 0, or 1 (one control period, as on
        # a servo bus, where the targets written after a cycle's reads act until the next cycle's)
        "action_latency": 0,
        # hold each joint target inside its joint's range (less 0.02 rad), as deploy holds it on the servos
        "clip_targets": False,
        # the motors as hard clips instead of the catalogue motor (linkforge.rl.motor): effort_limit > 0 N m is a
        # torque clip with no torque-speed envelope; velocity_limit > 0 rad/s clamps every leg joint's speed after
        # each physics step (linkforge.rl.robot_setup). 0: the motor's stall torque and envelope, no clamp.
        "effort_limit": 0.0,
        "velocity_limit": 0.0,
    },
    # kg of each body of a part (base; hip, link1..link4 of every leg), its inertia scaled with it about the
    # same centre of mass; 0 keeps the model's (linkforge.rl.robot_setup)
    "masses": {"base": 0.0, "hip": 0.0, "link1": 0.0, "link2": 0.0, "link3": 0.0, "link4": 0.0},
    "init": {
        "base_height_margin": 0.02,  # m above the feet touching the ground
        "joint_noise": 0.0,  # rad, uniform
        "yaw_range": 0.0,  # rad, uniform +-
    },
    "terrain": {
        "kind": "flat",
        "levels": 5,
        "columns": 20,
        "tile_size": 8.0,
        "horizontal_scale": 0.1,
        "proportions": [],  # weights of the terrain's tile types; empty: its own (rough: 0.1/0.1/0.35/0.25/0.2)
        "border": 4.0,
        "difficulty_scale": 1.0,
        # m, +- noise of the rough-slope tiles at difficulty 0 and 1 (linear between); legged_gym: 0.05 at every level
        "rough_noise": [0.05, 0.05],
        "curriculum": True,
        "max_init_level": 0,
        "spawn_radius": 1.0,  # m, random offset of the spawn point inside a tile
        "measure_heights": False,
        "measured_points_x": [-0.8, -0.7, -0.6, -0.5, -0.4, -0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6,
                              0.7, 0.8],
        "measured_points_y": [-0.5, -0.4, -0.3, -0.2, -0.1, 0.0, 0.1, 0.2, 0.3, 0.4, 0.5],
        "friction": 1.0,
        "seed": 0,
    },
    "commands": {
        "resampling_time": 10.0,  # s
        "heading_command": True,  # yaw rate from the heading error
        "heading_gain": 0.5,  # 1/s: yaw rate = clip(gain x heading error, -1, 1) (legged_gym's 0.5)
        "lin_vel_x": [-1.0, 1.0],  # m/s
        "lin_vel_y": [-1.0, 1.0],  # m/s
        "ang_vel_yaw": [-1.0, 1.0],  # rad/s (when heading_command is off)
        "heading": [-1.0, 1.0],  # rad
        "zero_below": 0.2,  # m/s: smaller xy commands become 0 (stand still)
        "fixed": None,  # [vx, vy, heading or yaw rate]: no resampling (benchmarks, play)
    },
    "rewards": {
        "only_positive_rewards": True,
        "tracking_sigma": 0.25,
        "soft_dof_pos_limit": 0.9,
        "soft_dof_vel_limit": 0.9,
        "soft_torque_limit": 0.9,
        "base_height_target": 0.26,
        "max_contact_force": 100.0,
        "feet_air_time_target": 0.5,
        "feet_clearance_target": 0.06,  # m, swing height of the feet_clearance term
        "scales": {
            "termination": -0.0,
            "tracking_lin_vel": 1.0,
            "tracking_ang_vel": 0.5,
            "lin_vel_z": -2.0,
            "ang_vel_xy": -0.05,
            "orientation": -0.0,
            "torques": -0.0,  # the paper excludes the joint-torque penalty
            "dof_vel": -0.0,
            "dof_acc": -2.5e-7,
            "base_height": -0.0,
            "feet_air_time": 1.0,
            "feet_clearance": -0.0,  # not in the paper; rewards.feet_clearance_target is its swing height
            "collision": -1.0,
            "feet_stumble": -0.0,
            "action_rate": -0.01,
            "stand_still": -0.0,
            "dof_pos_limits": -0.0,
            "dof_vel_limits": -0.0,
            "torque_limits": -0.0,
            "feet_contact_forces": -0.0,
        },
    },
    "termination": {
        "base_contact": True,
        "max_tilt_cos": 0.3,  # terminate when the body's up axis is this close to horizontal
        "min_base_height": 0.05,  # m above the ground under the base
    },
    "randomization": {
        "friction": [0.5, 1.25],
        "added_mass": [-0.2, 0.5],  # kg on the base (scaled for a 3.8 kg robot)
        "push_interval_s": 15.0,
        "max_push_vel_xy": 0.5,  # m/s
        "model_variants": 16,  # distinct friction / mass draws, robots take one at reset
        # per model variant: every body's mass and inertia x U[lo, hi], every motor's torque x U[lo, hi]
        # ([1, 1]: off; the hardware configs, configs/*-hardware.toml, turn them on)
        "link_mass_scale": [1.0, 1.0],
        "motor_strength": [1.0, 1.0],
        "enabled": True,
    },
    "noise": {
        "enabled": True,
        "level": 1.0,
        "dof_pos": 0.01,
        "dof_vel": 1.5,
        "lin_vel": 0.1,
        "ang_vel": 0.2,
        "gravity": 0.05,
        "height": 0.1,
    },
    "observations": {
        # the policy's and critic's inputs, concatenated in this order (linkforge/rl/mdp/observations.py
        # declares each one's scale and noise); height_scan only when terrain.measure_heights is on
        "terms": ["base_lin_vel", "base_ang_vel", "projected_gravity", "velocity_commands", "joint_pos",
                  "joint_vel", "actions", "height_scan"],
    },
    # The robot a policy is deployed on (`linkforge deploy`): its orientation and gyro source, "" for none
    # (a simulator-only policy). linkforge.deploy.imu lists the sources it reads and emulates.
    "hardware": {"imu": ""},
    "obs_scales": {"lin_vel": 2.0, "ang_vel": 0.25, "dof_pos": 1.0, "dof_vel": 0.05, "height": 5.0,
                   "clip": 100.0},
    "train": {
        "num_steps_per_env": 24,
        "max_iterations": 300,
        "save_interval": 25,
        "obs_groups": {"actor": ["policy"], "critic": ["critic"]},
        "actor": {"class_name": "MLPModel", "hidden_dims": [256, 128, 64], "activation": "elu",
                  "obs_normalization": True,
                  "distribution_cfg": {"class_name": "GaussianDistribution", "init_std": 1.0,
                                       "std_type": "scalar"}},
        "critic": {"class_name": "MLPModel", "hidden_dims": [256, 128, 64], "activation": "elu",
                   "obs_normalization": True},
        "algorithm": {"class_name": "PPO", "num_learning_epochs": 5, "num_mini_batches": 4,
                      "clip_param": 0.2, "gamma": 0.99, "lam": 0.95, "value_loss_coef": 1.0,
                      "entropy_coef": 0.01, "learning_rate": 1.0e-3, "max_grad_norm": 1.0,
                      "schedule": "adaptive", "desired_kl": 0.01, "use_clipped_value_loss": True,
                      # rsl_rl's symmetry augmentation with the robot's left-right mirror (linkforge.rl.symmetry);
                      # off unless one of the two switches is on
                      "symmetry_cfg": {"use_data_augmentation": False, "use_mirror_loss": False,
                                       "mirror_loss_coeff": 0.0,
                                       "data_augmentation_func": "linkforge.rl.symmetry:augment"}},
    },
}


# What a config written before observations were listed (shipped policies, older runs) observed:
# these terms in this order. Never change it: those policies read exactly this vector.
OBSERVATIONS_BEFORE_TERMS = ("base_lin_vel", "base_ang_vel", "projected_gravity", "velocity_commands", "joint_pos",
                             "joint_vel", "actions", "height_scan")


def with_observations(cfg: dict) -> dict:
    """`cfg`, with the observation terms it was trained with when it predates observations.terms
    (added in place, so the config saved or exported from it records them)."""
    cfg.setdefault("observations", {"terms": list(OBSERVATIONS_BEFORE_TERMS)})
    return cfg


def merge(base: dict, over: dict) -> dict:
    """Recursive dict merge; `over` wins; a fixed command is replaced whole. Unknown top-level sections are
    refused by validate()."""
    return deep_merge(base, over, atomic=("fixed",))


def limb_file(limb: str) -> Path:
    return CONFIG_DIR / f"{limb}.toml"


BASE_KEY = "extends"


def _base_file(name, f: Path) -> Path:
    if not isinstance(name, str) or not name:
        raise ConfigError(f"config {str(f)!r}: {BASE_KEY} = {name!r} is invalid: give a config name "
                          f"(one of configs/: {', '.join(sorted(p.stem for p in CONFIG_DIR.glob('*.toml')))}) "
                          "or a .toml path")
    if name.endswith(".toml"):
        return (f.parent / name).resolve()
    base = CONFIG_DIR / f"{name}.toml"
    if not base.is_file():
        raise ConfigError(f"config {str(f)!r}: {BASE_KEY} = {name!r} is unknown: choose one of "
                          f"{', '.join(sorted(p.stem for p in CONFIG_DIR.glob('*.toml')))}")
    return base


def read_config_file(f: Path, _seen: tuple[Path, ...] = ()) -> dict:
    """A TOML config merged over the configs it extends (checked: known keys and term names only)."""
    from linkforge.inputs import InputFileError, read_toml

    f = Path(f)
    if f.resolve() in _seen:
        raise ConfigError(f"config {str(f)!r}: {BASE_KEY} loops back to itself "
                          f"({' -> '.join(p.name for p in (*_seen, f.resolve()))})")
    try:
        doc = read_toml(f, "config")
    except InputFileError as exc:
        raise ConfigError(str(exc)) from None
    base = {}
    if BASE_KEY in doc:
        base = read_config_file(_base_file(doc.pop(BASE_KEY), f), (*_seen, f.resolve()))
    try:
        check_config_doc(doc)
    except ConfigError as exc:
        raise ConfigError(f"config {str(f)!r}: {exc}") from None
    return merge(base, doc)


# keys a run adds to its config.json (never set by a user's TOML)
# env.design: the robot trained (RobotDesign.to_dict()), checked against the design schema where it is read
RUN_KEYS = {"env": {"init_from": "", "robot_sha256": "", "robot_fingerprint": None, "design": None}}
MAX_ENVS = 65536  # robots stepped together: 2**16 (the paper's GPU runs use 4096)
MAX_SEED = 2**32 - 1  # numpy's legacy seeding range, which torch and the terrain generators accept
MAX_ITERATIONS = 10**7


def schema() -> dict:
    """The config's schema: DEFAULTS' keys and value types, plus the keys a run records."""
    return merge(DEFAULTS, RUN_KEYS)


def _unknown_term(kind: str, where: str, name, valid) -> ConfigError:
    import difflib

    close = difflib.get_close_matches(str(name), list(valid), n=1, cutoff=0.5)
    hint = f"did you mean {close[0]!r}?" if close else f"valid terms are {', '.join(valid)}"
    return ConfigError(f"{where}: {kind} term {name!r} is unknown: {hint}")


def check_terms(doc: dict) -> None:
    """Reward and observation term names must be known: the names config.DEFAULTS declares, which
    tests/rl/test_terms.py holds equal to linkforge/rl/mdp's registries (this module stays free of
    torch, so the CLI checks a config before it imports the env)."""
    def section(name: str, key: str):
        sec = doc.get(name)
        return sec.get(key) if isinstance(sec, dict) else None

    scales = section("rewards", "scales")
    for name in scales if isinstance(scales, dict) else ():
        if name not in DEFAULTS["rewards"]["scales"]:
            raise _unknown_term("reward", f"rewards.scales.{name}", name, DEFAULTS["rewards"]["scales"])
    terms = section("observations", "terms")
    for name in terms if isinstance(terms, list) else ():
        if name not in DEFAULTS["observations"]["terms"]:
            raise _unknown_term("observation", "observations.terms", name, DEFAULTS["observations"]["terms"])
    if isinstance(terms, list) and len(set(map(str, terms))) != len(terms):
        raise ConfigError(f"observations.terms = {terms!r} is invalid: a term is listed twice")


def check_config_doc(doc: dict, where: str = "config") -> None:
    """A TOML (or config.json) document: known keys only, each of the expected type, known term
    names, and no terrain kind that the command line would then silently replace."""
    from linkforge.inputs import SchemaError, check_schema

    if isinstance(doc, dict):
        check_terms(doc)
    try:
        check_schema(doc, schema(), error=ConfigError)
    except SchemaError as exc:  # pragma: no cover - error=ConfigError
        raise ConfigError(str(exc)) from None
    kind = (doc.get("terrain") or {}).get("kind")
    if kind is not None and kind not in TERRAINS:
        raise ConfigError(f"terrain.kind = {kind!r} is unknown: choose one of {', '.join(TERRAINS)}")


def load_config(limb: str = "bennett", overrides: dict | None = None, path: Path | None = None) -> dict:
    """Defaults <- configs/<limb>.toml (or `path`) <- overrides, validated."""
    if limb not in LIMBS:
        raise ConfigError(f"limb = {limb!r} is unknown: choose one of {', '.join(LIMBS)}")
    cfg = copy.deepcopy(DEFAULTS)
    f = Path(path) if path is not None else limb_file(limb)
    if f.exists() or path is not None:
        cfg = merge(cfg, read_config_file(f))
    cfg["env"]["limb"] = limb
    cfg = merge(cfg, overrides or {})
    validate(cfg)
    return cfg


def _int_in(name: str, v, lo: int, hi: int) -> None:
    if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
        raise ConfigError(f"{name} = {v!r} is invalid: it must be an integer in [{lo}, {hi}]")


def _positive(name: str, v, zero_ok: bool = False) -> None:
    import math

    ok = isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v) and (v >= 0 if zero_ok else v > 0)
    if not ok:
        raise ConfigError(f"{name} = {v!r} is invalid: it must be a finite number {'>=' if zero_ok else '>'} 0")


def validate(cfg: dict) -> None:
    from linkforge.inputs import check_schema

    unknown = set(cfg) - set(DEFAULTS)
    if unknown:
        from linkforge.inputs import nearest

        k = sorted(unknown)[0]
        raise ConfigError(f"config section = {k!r} is unknown: {nearest(k, DEFAULTS)}")
    check_schema(cfg, schema(), error=ConfigError)
    e, c = cfg["env"], cfg["control"]
    if e["limb"] not in LIMBS:
        raise ConfigError(f"limb = {e['limb']!r} is unknown: choose one of {', '.join(LIMBS)}")
    if e["model"] not in MODELS:
        raise ConfigError(f"model = {e['model']!r} is unknown: choose one of {', '.join(MODELS)}")
    if e["backend"] not in BACKENDS:
        raise ConfigError(f"backend = {e['backend']!r} is unknown: choose one of {', '.join(BACKENDS)}")
    if e["backend"] == "mujoco" and not str(e["device"]).startswith("cpu"):
        raise ConfigError(f"device = {e['device']!r} is invalid for backend mujoco: it steps on the CPU "
                          "(use --device cpu, or --backend warp --device cuda)")
    _int_in("envs", e["num_envs"], 1, MAX_ENVS)
    _int_in("seed", e["seed"], 0, MAX_SEED)
    _int_in("env.nthread", e["nthread"], 0, 4096)
    _int_in("env.torch_threads", e["torch_threads"], 0, 4096)
    _int_in("env.update_threads", e["update_threads"], 0, 4096)
    _positive("env.episode_length_s", e["episode_length_s"])
    if cfg["terrain"]["kind"] != "custom":  # custom: a Terrain handed to the env
        try:
            require_training(cfg["terrain"]["kind"])
        except TerrainError as exc:
            raise ConfigError(str(exc)) from exc
    tr = cfg["terrain"]
    _int_in("terrain.levels", tr["levels"], 1, 1000)
    _int_in("terrain.columns", tr["columns"], 1, 1000)
    _int_in("terrain.seed", tr["seed"], 0, MAX_SEED)
    for k in ("tile_size", "horizontal_scale"):
        _positive(f"terrain.{k}", tr[k])
    if tr["levels"] * tr["columns"] * (tr["tile_size"] / tr["horizontal_scale"]) ** 2 > 2e8:
        raise ConfigError(f"terrain = {tr['levels']} x {tr['columns']} tiles of {tr['tile_size']} m at "
                          f"{tr['horizontal_scale']} m is too large: at most 2e8 height samples")
    s = cfg["sim"]
    _positive("sim.dt", s["dt"])
    _int_in("sim.decimation", s["decimation"], 1, 1000)
    _int_in("sim.substeps", s["substeps"], 1, 1000)
    _int_in("sim.solver_iterations", s["solver_iterations"], 0, 100000)
    _int_in("sim.ls_iterations", s["ls_iterations"], 0, 100000)
    _positive("sim.tolerance", s["tolerance"], zero_ok=True)
    if s["solver"] not in SOLVERS:
        raise ConfigError(f"sim.solver = {s['solver']!r} is unknown: choose one of {', '.join(map(repr, SOLVERS))}")
    if s["cone"] not in CONES:
        raise ConfigError(f"sim.cone = {s['cone']!r} is unknown: choose one of {', '.join(map(repr, CONES))}")
    check_terms(cfg)
    # .get: a run's config.json from before these keys (a shipped policy, a resumed run) has none of them
    _int_in("control.action_latency", c.get("action_latency", 0), 0, 1)
    imu = cfg.get("hardware", {}).get("imu", "")
    if imu not in IMUS:
        raise ConfigError(f"hardware.imu = {imu!r} is unknown: choose one of {', '.join(map(repr, IMUS))}")
    for k in ("effort_limit", "velocity_limit"):
        _positive(f"control.{k}", c.get(k, 0.0), zero_ok=True)
    for k, v in cfg.get("masses", {}).items():
        _positive(f"masses.{k}", v, zero_ok=True)
    r = cfg["randomization"]
    for k in ("link_mass_scale", "motor_strength"):
        v = r.get(k, [1.0, 1.0])
        if not (len(v) == 2 and all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in v)
                and 0 < v[0] <= v[1] < 10):
            raise ConfigError(f"randomization.{k} = {v!r} is invalid: give [lo, hi] with 0 < lo <= hi < 10")
    t = cfg["train"]
    _int_in("train.num_steps_per_env", t["num_steps_per_env"], 1, 100000)
    _int_in("train.save_interval", t["save_interval"], 1, MAX_ITERATIONS)
    _int_in("train.max_iterations", t["max_iterations"], 1, MAX_ITERATIONS)
    a = t["algorithm"]
    # 0 is valid: the update then changes nothing (a warm start is checked that way)
    _positive("train.algorithm.learning_rate", a["learning_rate"], zero_ok=True)
    _int_in("train.algorithm.num_learning_epochs", a["num_learning_epochs"], 1, 1000)
    _int_in("train.algorithm.num_mini_batches", a["num_mini_batches"], 1, 100000)
    if e["num_envs"] * t["num_steps_per_env"] < a["num_mini_batches"]:
        raise ConfigError(f"train.algorithm.num_mini_batches = {a['num_mini_batches']} is invalid: it must be <= "
                          f"envs x num_steps_per_env = {e['num_envs'] * t['num_steps_per_env']}")
