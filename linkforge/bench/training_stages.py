"""The study's build and training stages: K independent policies per limb, each through the whole recipe.

Policy k of a limb trains on seed + k and is named `<limb>_seed<seed + k>`:
  pretrain/<policy>   (train.pretrain iterations > 0) PPO from scratch on the pre-training terrain (flat)
  train/<policy>      PPO on the training terrain, starting from that policy's own pre-trained weights, or,
                      without a pre-training stage, from train.init_from (then the same policy for all K)
An interrupted run resumes from its last checkpoint (the rl runner checkpoints atomically) when its
inputs are unchanged and starts over when they changed. Every pre-training stage runs before any
fine-tune (stage groups), `jobs` at a time, each in its own process.
"""

from __future__ import annotations

import json
import shutil
import time
from dataclasses import dataclass, field
from pathlib import Path

from linkforge.bench.stages import Stage, hash_json
from linkforge.dicts import deep_merge
from linkforge.export.writer import write_atomic


def init_source(tcfg: dict, limb: str) -> Path | None:
    """The policy a limb's fine-tune starts from when there is no pre-training stage (train.init_from), or None."""
    src = str(tcfg.get("init_from") or "")
    if not src:
        return None
    if src == "shipped":
        from linkforge.paths import SHIPPED

        return SHIPPED / limb
    return Path(src.format(limb=limb)).absolute()


@dataclass(frozen=True)
class Policy:
    limb: str
    seed: int  # its training seed, in every stage

    @property
    def name(self) -> str:
        return f"{self.limb}_seed{self.seed}"


def policies_of(cfg: dict, limb: str) -> list[Policy]:
    return [Policy(limb, int(cfg["seed"]) + k) for k in range(int(cfg["policies"]))]


def all_policies(cfg: dict) -> list[Policy]:
    return [p for limb in cfg["limbs"] for p in policies_of(cfg, limb)]


@dataclass(frozen=True)
class Run:
    """One training run of the study: its stage name is also its folder under the study root."""

    stage: str
    limb: str
    seed: int
    terrain: str
    iterations: int
    init: str | None  # a checkpoint relative to the study folder, an absolute policy path, or None (scratch)
    overrides: dict = field(default_factory=dict)  # this stage's rl config over train.overrides (pretrain.overrides)

    @property
    def checkpoint(self) -> str:
        return f"{self.stage}/checkpoints/model_{self.iterations}.pt"


def pretrain_run(cfg: dict, p: Policy) -> Run | None:
    pre = cfg["train"]["pretrain"]
    if not int(pre["iterations"]):
        return None
    return Run(f"pretrain/{p.name}", p.limb, p.seed, pre["terrain"], int(pre["iterations"]), None,
               pre.get("overrides", {}))


def finetune_run(cfg: dict, p: Policy) -> Run:
    t = cfg["train"]
    pre = pretrain_run(cfg, p)
    init = pre.checkpoint if pre is not None else init_source(t, p.limb)
    return Run(f"train/{p.name}", p.limb, p.seed, t["terrain"], int(t["iterations"]),
               None if init is None else str(init))


def policy_checkpoint(cfg: dict, p: Policy) -> str:
    """The fine-tuned checkpoint every test of the policy runs, relative to the study folder."""
    return finetune_run(cfg, p).checkpoint


def build_stage(root: Path, limb: str) -> Stage:
    from linkforge import __version__
    from linkforge.design.presets import for_limb

    design = for_limb(limb)
    out = f"build/{limb}"

    def run():
        from linkforge.build import build

        build(design, root / out, formats="mjcf", force=True)

    return Stage(f"build/{limb}", lambda: {"design": design.to_dict(), "formats": "mjcf", "version": __version__},
                 [out], run)


def _progress(say, stage: str):
    """The rl runner's callback: every tenth iteration, its reward, pace and time left."""
    from linkforge.progress import duration, time_left

    first = {}  # the first iteration this process ran, and when it ended (its pace gives the time left)

    def cb(st):
        i = st["iteration"]
        if not first:
            first.update(it=i, t=time.time())
        if i == 1 or i % 10 == 0 or i == st["end"]:
            left = duration(time_left(first["it"], i, st["end"], time.time() - first["t"]))
            say(f"{stage}: iteration {i}/{st['end']}, reward {st['mean_reward']:.3g}, "
                f"{st['total_steps_per_s']:.0f} steps/s, {left} left")

    return cb


def train_stage(root: Path, cfg: dict, run: Run, say, fresh: bool = False, nthread: int | None = None) -> Stage:
    """nthread: the run's torch and MuJoCo threads (None: the config's); not an input, since a run's
    result does not depend on it."""
    from linkforge.rl.checkpoints import latest_checkpoint

    tcfg = cfg["train"]
    run_dir = root / run.stage

    def inputs():
        from linkforge.export.fingerprint import fingerprint_key, model_fingerprint
        from linkforge.export.writer import sha256_file
        from linkforge.rl.artifacts import weights_file

        keep = {k: v for k, v in tcfg.items() if k not in ("limb", "pretrain", "terrain", "iterations", "init_from")}
        return {"train": keep, "terrain": run.terrain, "iterations": run.iterations,
                "limb_overrides": tcfg.get("limb", {}).get(run.limb, {}), "seed": run.seed,
                **({"stage_overrides": run.overrides} if run.overrides else {}),
                # the robot, not the bytes of its build: a study resumed on another CPU keeps its trainings
                "robot": fingerprint_key(model_fingerprint(root / "build" / run.limb / "mjcf" / "robot.xml")),
                "init_from": sha256_file(weights_file(root / run.init)) if run.init is not None else None}

    def go():
        from linkforge.rl.runner import train

        marker = run_dir / "study_inputs.json"
        want = hash_json(inputs())
        resume = (not fresh and run_dir.exists() and marker.exists() and json.loads(marker.read_text()).get("inputs") == want
                  and latest_checkpoint(run_dir) is not None)
        if not resume and run_dir.exists():
            shutil.rmtree(run_dir)  # a run with other inputs cannot be continued
        run_dir.mkdir(parents=True, exist_ok=True)
        if not resume:
            write_atomic(marker, json.dumps({"inputs": want}) + "\n")
        else:
            say(f"{run.stage}: resuming from {latest_checkpoint(run_dir).name}")
        over = run_overrides(tcfg, run)
        if nthread is not None:
            over = deep_merge(over, {"env": {"nthread": int(nthread)}})
        train(limb=run.limb, model=tcfg["model"], terrain=run.terrain, envs=int(tcfg["envs"]),
              iterations=run.iterations, backend=tcfg["backend"], device=tcfg["device"], seed=run.seed, out=run_dir,
              resume=resume, overrides=over, callback=_progress(say, run.stage), cache_dir=root / "cache",
              init_from=None if resume or run.init is None else root / run.init)

    child = (_train_in_process, (str(root), cfg, run, fresh))
    return Stage(run.stage, inputs, [run.checkpoint, f"{run.stage}/config.json"], go, child=child,
                 group=run.stage.split("/")[0])


def run_overrides(tcfg: dict, run: Run) -> dict:
    """A run's rl config over its limb's: train.overrides <- the stage's own <- train.limb.<limb>."""
    return deep_merge(deep_merge(tcfg.get("overrides", {}), run.overrides), tcfg.get("limb", {}).get(run.limb, {}))


def check_overrides(cfg: dict) -> None:
    """Each limb's rl config of every stage, validated before anything runs: a typo in train.overrides,
    a stage's overrides or train.limb fails at once, in one line, not hours later at its training."""
    from linkforge.bench.errors import BenchError
    from linkforge.rl.config import ConfigError, load_config

    firsts = [policies_of(cfg, limb)[0] for limb in cfg["limbs"]]
    for run in [r for p in firsts if (r := pretrain_run(cfg, p)) is not None] + [finetune_run(cfg, p) for p in firsts]:
        try:
            load_config(run.limb, deep_merge(run_overrides(cfg["train"], run), {"env": {"model": cfg["train"]["model"]}}))
        except ConfigError as exc:
            raise BenchError(f"train ({run.stage.split('/')[0]}, {run.limb}): {exc}") from None


def _train_in_process(root: str, cfg: dict, run: Run, fresh: bool, threads: int = 1) -> None:
    """A train stage run in its own process (run_stages with jobs > 1) on `threads` threads (0: the config's)."""
    import sys

    def say(msg):
        print(msg, file=sys.stderr, flush=True)

    train_stage(Path(root), cfg, run, say, fresh, nthread=threads or None).run()


def training_stages(root: Path, cfg: dict, say, fresh: bool = False) -> list[Stage]:
    """build/<limb>, then every pre-training stage, then every fine-tune."""
    return ([build_stage(root, limb) for limb in cfg["limbs"]]
            + [train_stage(root, cfg, r, say, fresh) for r in training_runs(cfg)])


def training_runs(cfg: dict) -> list[Run]:
    """Every training run of the study's policies, pre-training first."""
    pols = all_policies(cfg)
    return [r for p in pols if (r := pretrain_run(cfg, p)) is not None] + [finetune_run(cfg, p) for p in pols]
