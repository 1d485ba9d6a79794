"""The study's presets and their validation: a TOML file (same keys as PRESETS) is merged over a preset,
then command-line values over both.

Keys every preset has:
  limbs, seed, jobs   the limbs compared, the study seed, trainings at once (each its own process)
  policies            K: independent policies per limb; policy k trains on seed + k through the whole recipe
  train               the recipe of one policy: `pretrain` (terrain, iterations: a stage from scratch; 0
                      iterations: none, the fine-tune starts from `init_from`, the same policy for all K),
                      then `iterations` on `terrain` starting from that policy's own pre-trained weights;
                      `overrides` (any linkforge.rl config section, every limb and both stages), `limb`
  capability          flat-ground tests per policy (linkforge.bench.capability): top speed and COT at matched speeds
  traverse            the course per policy (30 robots, both directions) and its held-out course seeds;
                      `plots = false` leaves out each benchmark's figures (not an input: no stage reruns for it)
  select              (enabled) the best-of-K policy on validation courses, exported; never used for a verdict
  bootstrap           draws and RNG seed of the two-level bootstrap behind every interval of the report
  wheel               (enabled) the wheel-leg robot's training and benchmark
"""

from __future__ import annotations

import copy
from pathlib import Path

from linkforge.bench import capability
from linkforge.bench.errors import BenchError
from linkforge.bench.steering import HEADING_GAIN
from linkforge.dicts import deep_merge
from linkforge.terrain.course import COURSE_SEED

# the capability test reaches 2 m/s forward and sideways: training commands must cover it (the rl
# config's default is +-1 m/s, where every limb tracks the course's 1 m/s)
WIDE_COMMANDS = {"commands": {"lin_vel_x": [-2.0, 2.0], "lin_vel_y": [-2.0, 2.0]}}
NARROW_COMMANDS = {"commands": {"lin_vel_x": [-1.0, 1.0], "lin_vel_y": [-1.0, 1.0]}}
# keys a study TOML may set that the presets leave out (their defaults below), so that a study's config and its
# stages' inputs stay as they were where they are not set
OPTIONAL = {"traverse": {"plots": True}}


def traverse_plots(tv: dict) -> bool:
    """Whether a study's course benchmarks draw their figures (`traverse.plots`, OPTIONAL's default)."""
    return bool(tv.get("plots", OPTIONAL["traverse"]["plots"]))

TRAVERSE = {"robots": 30, "directions": ["forward", "sideways"], "time_limit": 60.0, "speed": 1.0, "stall_time": 20.0,
            "course_seed": COURSE_SEED, "heading_gain": HEADING_GAIN, "heldout_seeds": [1, 2]}
# validation surfaces for the best-of-K export: the course's layout with rough surfaces neither the
# study's course (0) nor its held-out seeds (1, 2) use
SELECT = {"enabled": False, "course_seeds": [7, 8]}
BOOTSTRAP = {"draws": 2000, "seed": 0}
LIMBS = ["bennett", "planar", "spherical"]

PRESETS: dict = {
    "cpu": {
        "limbs": list(LIMBS),
        "seed": 0,
        # trainings at once, each in its own process on one thread (on 2 cores two one-thread runs do
        # about 1.5x the work of one run on both); a run that starts with no other left gets every core
        "jobs": 2,
        "policies": 3,
        "train": {
            "terrain": "rough",  # legged_gym's mixture, the paper's training terrain; held out from the course
            "model": "closed",
            "envs": 512,
            # the budget of one policy: from scratch on flat ground at the rl config's +-1 m/s commands (all
            # nine pre-trainings of the committed study first walk at iterations 100-160: benchmarks/train.py;
            # 250 leaves 90 past the slowest), then the rough fine-tune at the tested command range
            "pretrain": {"terrain": "flat", "iterations": 250, "overrides": copy.deepcopy(NARROW_COMMANDS)},
            "iterations": 150,
            "backend": "mujoco",
            "device": "cpu",
            # with pretrain iterations 0: "shipped" fine-tunes examples/policies/<limb>, a path (may contain
            # {limb}) starts from that policy, "" trains from scratch
            "init_from": "shipped",
            # PPO's learning rate, both stages, pinned here so the study's recipe does not move with the rl
            # config's base (legged.toml's, 1e-3 too): at 5e-4, 6 of 9 flat pre-trainings still stood at 150
            # iterations; at 1e-3 all nine walk (docs/experiments.md)
            "overrides": deep_merge(WIDE_COMMANDS, {"train": {"algorithm": {"learning_rate": 1.0e-3}}}),
            "limb": {},  # per-limb overrides, e.g. {"planar": {"rewards": {...}}}
        },
        "capability": copy.deepcopy(capability.DEFAULT),
        "traverse": copy.deepcopy(TRAVERSE),
        "select": copy.deepcopy(SELECT),
        "bootstrap": copy.deepcopy(BOOTSTRAP),
        "wheel": {"enabled": False, "terrain": "rough", "iterations": 300, "robots": 10, "speed": 0.6,
                  "duration": 10.0, "difficulty": 0.4},
    },
    "gpu": {
        "limbs": list(LIMBS),
        "seed": 0,
        "jobs": 1,  # one GPU: one training at a time
        "policies": 5,
        "train": {
            "terrain": "rough",
            "model": "closed",
            "envs": 2048,
            "pretrain": {"terrain": "flat", "iterations": 0},  # the paper trains from scratch on the curriculum
            "iterations": 1500,
            "backend": "warp",
            "device": "cuda",
            "init_from": "",
            "overrides": deep_merge(WIDE_COMMANDS, {"terrain": {"levels": 10, "columns": 20,
                                                                "proportions": [0.1, 0.1, 0.35, 0.25, 0.2]}}),
            "limb": {},
        },
        "capability": dict(copy.deepcopy(capability.DEFAULT), robots=30),
        "traverse": copy.deepcopy(TRAVERSE),
        "select": dict(copy.deepcopy(SELECT), enabled=True),
        "bootstrap": copy.deepcopy(BOOTSTRAP),
        "wheel": {"enabled": True, "terrain": "rough", "iterations": 1500, "robots": 30, "speed": 0.6,
                  "duration": 10.0, "difficulty": 0.4},
    },
}


def load_study_config(preset: str = "cpu", path: Path | None = None, limbs=None, iterations=None, envs=None,
                      robots=None, seed=None, device=None, jobs=None) -> dict:
    """The preset <- TOML file <- command-line values, validated. iterations sets every training stage's
    budget (a pre-training stage of 0 iterations stays off); robots every benchmark's robots."""
    if preset not in PRESETS:
        raise BenchError(f"preset = {preset!r} is unknown: choose one of {', '.join(PRESETS)}")
    cfg = copy.deepcopy(PRESETS[preset])
    if path is not None:
        from linkforge.inputs import read_toml

        path = Path(path)
        if not path.is_file():
            raise BenchError(f"config = {str(path)!r} does not exist")
        over = read_toml(path, "config")  # not text, not TOML, or absurdly nested: one line
        unknown = set(over) - set(cfg)
        if unknown:
            raise BenchError(f"config key = {sorted(unknown)[0]!r} is unknown: valid keys are {', '.join(cfg)}")
        cfg = deep_merge(cfg, over)
    if limbs is not None:
        from linkforge.bench.traverse import parse_limbs

        cfg["limbs"] = parse_limbs(limbs, allowed=tuple(LIMBS))
    if iterations is not None:
        cfg["train"]["iterations"] = cfg["wheel"]["iterations"] = iterations
        if cfg["train"]["pretrain"].get("iterations"):
            cfg["train"]["pretrain"]["iterations"] = iterations
    if envs is not None:
        cfg["train"]["envs"] = envs
    if robots is not None:
        cfg["traverse"]["robots"] = cfg["wheel"]["robots"] = cfg["capability"]["robots"] = robots
    if seed is not None:
        cfg["seed"] = seed
    if jobs is not None:
        cfg["jobs"] = jobs
    if device is not None:
        # the device picks the physics, as for the benchmarks: native MuJoCo on the CPU (MuJoCo Warp
        # runs there too, but compiles for minutes and then steps far slower), MuJoCo Warp on a GPU
        cfg["train"]["device"] = device
        cfg["train"]["backend"] = "mujoco" if str(device).startswith("cpu") else "warp"
    cfg["preset"] = preset
    validate(cfg)
    return cfg


def _int_in(name: str, v, lo: int, hi: int, what: str = "") -> None:
    if not (isinstance(v, int) and not isinstance(v, bool) and lo <= v <= hi):
        raise BenchError(f"{name} = {v!r} is invalid: it must be an integer in [{lo}, {hi}]{what}")


def _validate_train(cfg: dict) -> None:
    from linkforge.terrain import TerrainError, require_training

    t = cfg["train"]
    for k in ("envs", "iterations"):
        _int_in(f"train {k}", t[k], 1, 10**7)
    pre = t.get("pretrain")
    if not (isinstance(pre, dict) and {"terrain", "iterations"} <= set(pre) <= {"terrain", "iterations", "overrides"}
            and isinstance(pre.get("overrides", {}), dict)):
        raise BenchError(f"train pretrain = {pre!r} is invalid: it must be a table of terrain, iterations and "
                         "(optional) overrides, a table of rl config sections")
    _int_in("train pretrain iterations", pre["iterations"], 0, 10**7, " (0: no pre-training stage)")
    if not pre["iterations"]:
        for limb in cfg["limbs"]:
            from linkforge.bench.training_stages import init_source

            src = init_source(t, limb)
            if src is not None and not src.exists():
                raise BenchError(f"train init_from = {str(src)!r} does not exist for {limb}: give a policy folder or "
                                 f"run, \"shipped\", or \"\" to train from scratch")
    for where, name in (("train terrain", t["terrain"]), ("train pretrain terrain", pre["terrain"]),
                        ("wheel terrain", cfg["wheel"]["terrain"])):
        try:
            require_training(name)
        except TerrainError as exc:
            raise BenchError(f"{where}: {exc}") from exc


def _validate_traverse(tv: dict) -> None:
    from linkforge.bench.traverse import parse_directions

    _int_in("traverse robots", tv["robots"], 1, 10000)
    for d in tv["directions"]:
        parse_directions(d)
    cs = tv.get("course_seed", COURSE_SEED)
    _int_in("traverse course_seed", cs, 0, 2**32 - 1)
    hs = tv.get("heldout_seeds", [])
    if not (isinstance(hs, list) and all(isinstance(x, int) and not isinstance(x, bool) and x >= 0 for x in hs)
            and len(set(hs)) == len(hs) and cs not in hs):
        raise BenchError(f"traverse heldout_seeds = {hs!r} is invalid: it must list distinct integers >= 0 "
                         f"other than the course seed {cs!r}")
    if not isinstance(tv.get("plots", OPTIONAL["traverse"]["plots"]), bool):
        raise BenchError(f"traverse plots = {tv['plots']!r} is invalid: it must be true or false")
    hg = tv.get("heading_gain", HEADING_GAIN)
    if not (isinstance(hg, (int, float)) and not isinstance(hg, bool) and 0 < hg <= 20):
        raise BenchError(f"traverse heading_gain = {hg!r} is invalid: it must lie in (0, 20] /s")


def _validate_select(cfg: dict) -> None:
    """The best-of-K export's validation courses: never a course seed the benchmark reports."""
    sel = cfg["select"]
    if not isinstance(sel.get("enabled"), bool):
        raise BenchError(f"select enabled = {sel.get('enabled')!r} is invalid: it must be true or false")
    vs = sel.get("course_seeds")
    tv = cfg["traverse"]
    scored = [tv.get("course_seed")] + list(tv.get("heldout_seeds", []))
    if not (isinstance(vs, list) and all(isinstance(x, int) and not isinstance(x, bool) and x >= 0 for x in vs)
            and len(set(vs)) == len(vs) and (vs or not sel["enabled"])):
        raise BenchError(f"select course_seeds = {vs!r} is invalid: it must list distinct integers >= 0 "
                         "(at least one when select is enabled)")
    seen = sorted(set(vs) & set(scored))
    if seen:
        raise BenchError(f"select course_seeds = {vs!r} is invalid: course seed {seen[0]} is one the benchmark "
                         "reports (traverse course_seed / heldout_seeds); choosing on it would train on the test")


def validate(cfg: dict) -> None:
    """One `linkforge:` line naming the first invalid value of a study config."""
    from linkforge.bench.traverse import parse_limbs

    parse_limbs(cfg["limbs"], allowed=tuple(LIMBS))
    _int_in("jobs", cfg.get("jobs", 1), 1, 64, " (trainings at once)")
    _int_in("policies", cfg.get("policies"), 1, 16, " (independently trained policies per limb)")
    _validate_train(cfg)
    _validate_traverse(cfg["traverse"])
    capability.validate(cfg["capability"])
    b = cfg["bootstrap"]
    _int_in("bootstrap draws", b.get("draws"), 100, 100000)
    _int_in("bootstrap seed", b.get("seed"), 0, 2**32 - 1)
    _validate_select(cfg)
    from linkforge.bench.training_stages import check_overrides

    check_overrides(cfg)  # every limb's rl config of every stage (the model kind included)
