"""PPO training (rsl_rl 5.x `PPO` through its `OnPolicyRunner`), with atomic checkpoints and resume.

The rollout/update loop is rsl_rl's own (`alg.act`, `process_env_step`, `compute_returns`, `update`);
this module only adds what a CLI needs around it: a progress callback per iteration, tensorboard
scalars, checkpoints written atomically every `save_interval` iterations (tmp file + os.replace),
and `resume` from the newest checkpoint (policy, optimizer, iteration, env RNG and curriculum).
Distributed training (torchrun, WORLD_SIZE > 1) is rsl_rl's: rank 0 writes logs and checkpoints.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import logging
import os
import statistics
import time
from collections import deque
from dataclasses import dataclass, replace
from pathlib import Path

import torch

from linkforge.rl.checkpoints import RunError, atomic_torch_save, atomic_write_text, latest_checkpoint

log = logging.getLogger(__name__)


def rsl_train_cfg(cfg: dict) -> dict:
    t = copy.deepcopy(cfg["train"])
    t.setdefault("logger", "tensorboard")
    t["check_for_nan"] = True
    sym = t.get("algorithm", {}).get("symmetry_cfg")
    if sym is not None and not (sym.get("use_data_augmentation") or sym.get("use_mirror_loss")):
        t["algorithm"]["symmetry_cfg"] = None  # off: rsl_rl would still mirror every batch to log the loss
    return t


def update_threads(cfg: dict) -> int:
    """Torch threads for PPO's update (0: leave torch as the env set it). The env pins torch to
    env.torch_threads (1) while it steps, since torch's workers beside the rollout threads slow the physics;
    the update runs while no physics does, on env.update_threads (0: the run's physics threads)."""
    e = cfg["env"]
    if e["backend"] != "mujoco" or int(e.get("torch_threads", 1)) == 0:
        return 0
    return int(e.get("update_threads", 0)) or int(e["nthread"]) or os.cpu_count() or 1


@contextlib.contextmanager
def _torch_threads(n: int):
    before = torch.get_num_threads()
    if n:
        torch.set_num_threads(n)
    try:
        yield
    finally:
        torch.set_num_threads(before)


class Trainer:
    def __init__(self, env, cfg: dict, run_dir: Path | None, device: str = "cpu"):
        from rsl_rl.runners import OnPolicyRunner

        self.env = env
        self.cfg = cfg
        self.run_dir = Path(run_dir) if run_dir is not None else None
        self.device = device
        buf = io.StringIO()
        with contextlib.redirect_stdout(buf):  # rsl_rl prints the model; keep it in the log instead
            self.rl = OnPolicyRunner(env, rsl_train_cfg(cfg), log_dir=None, device=device)
        log.debug("%s", buf.getvalue())
        self.alg = self.rl.alg
        self.rank = getattr(self.rl, "gpu_global_rank", 0)
        self.iteration = 0  # iterations completed
        self.total_steps = 0
        self.wall = 0.0
        self.writer = None
        self.fresh_episodes = True  # every robot's episode starts now (a new run, or just resumed)
        self.rewbuffer: deque = deque(maxlen=100)
        self.lenbuffer: deque = deque(maxlen=100)
        n = env.num_envs
        self.cur_rew = torch.zeros(n, device=device)
        self.cur_len = torch.zeros(n, device=device)

    # ---------------------------------------------------------------- checkpoints
    def state(self) -> dict:
        d = self.alg.save()
        d.update({
            "iter": self.iteration, "total_steps": self.total_steps, "wall": self.wall,
            "env_cfg": self.cfg, "obs_dim": int(self.env.get_observations()["policy"].shape[1]),
            "critic_obs_dim": int(self.env.get_observations()["critic"].shape[1]),
            "num_actions": int(self.env.num_actions),
            "env_rng": self.env.gen.get_state(), "torch_rng": torch.get_rng_state(),
            "levels": self.env.levels.cpu(),
        })
        return d

    def save(self) -> Path | None:
        if self.run_dir is None or self.rank != 0:
            return None
        path = self.run_dir / "checkpoints" / f"model_{self.iteration}.pt"
        atomic_torch_save(self.state(), path)
        return path

    def load(self, path: Path) -> None:
        d = torch.load(path, weights_only=False, map_location=self.device)
        self.alg.load(d, None, strict=True)
        self.iteration = int(d["iter"])
        self.total_steps = int(d.get("total_steps", 0))
        self.wall = float(d.get("wall", 0.0))
        if "env_rng" in d:
            self.env.gen.set_state(d["env_rng"])
            torch.set_rng_state(d["torch_rng"])
        if "levels" in d and d["levels"].shape == self.env.levels.shape:
            self.env.levels[:] = d["levels"].to(self.env.levels.device)
        # The env was built with every robot on a tile of its starting level: respawn each on a tile of
        # its restored level, so the curriculum judges its next episode on the ground its level names.
        self.env.respawn()
        self.fresh_episodes = True

    # ---------------------------------------------------------------- training
    def _writer(self):
        if self.writer is None and self.run_dir is not None and self.rank == 0:
            from torch.utils.tensorboard import SummaryWriter

            self.writer = SummaryWriter(log_dir=str(self.run_dir / "tb"), flush_secs=10)
        return self.writer

    def learn(self, iterations: int, callback=None, save_interval: int | None = None) -> dict:
        env, alg = self.env, self.alg
        steps = int(self.cfg["train"]["num_steps_per_env"])
        save_every = int(save_interval or self.cfg["train"]["save_interval"])
        if self.fresh_episodes and self.cfg["train"].get("init_at_random_ep_len", True):
            # legged_gym: spread the first episodes' ends so resets are not synchronized (a resumed run's too)
            env.episode_length_buf = torch.randint(0, int(env.max_episode_length), env.episode_length_buf.shape,
                                                   generator=env.gen, device=env.episode_length_buf.device)
        self.fresh_episodes = False
        obs = env.get_observations().to(self.device)
        alg.train_mode()
        if getattr(self.rl, "is_distributed", False):
            alg.broadcast_parameters()
        writer = self._writer()
        stats: dict = {}
        end = self.iteration + int(iterations)
        while self.iteration < end:
            t0 = time.time()
            ep_logs: dict[str, list] = {}
            with torch.inference_mode():
                for _ in range(steps):
                    actions = alg.act(obs)
                    obs, rew, dones, extras = env.step(actions.to(env.device))
                    obs, rew, dones = obs.to(self.device), rew.to(self.device), dones.to(self.device)
                    alg.process_env_step(obs, rew, dones, extras)
                    self.cur_rew += rew
                    self.cur_len += 1
                    done_ids = (dones > 0).nonzero(as_tuple=False).flatten()
                    if done_ids.numel():
                        self.rewbuffer.extend(self.cur_rew[done_ids].cpu().tolist())
                        self.lenbuffer.extend(self.cur_len[done_ids].cpu().tolist())
                        self.cur_rew[done_ids] = 0
                        self.cur_len[done_ids] = 0
                    for k, v in extras.get("log", {}).items():
                        ep_logs.setdefault(k, []).append(float(v.float().mean()) if torch.is_tensor(v) else float(v))
                t1 = time.time()
                alg.compute_returns(obs)
            with _torch_threads(update_threads(self.cfg)):
                loss = alg.update()
            t2 = time.time()
            self.iteration += 1
            n = env.num_envs * steps * int(os.environ.get("WORLD_SIZE", "1"))
            self.total_steps += n
            self.wall += t2 - t0
            stats = {
                "iteration": self.iteration, "end": end, "steps": self.total_steps, "wall_s": self.wall,
                "env_steps_per_s": env.num_envs * steps / max(t1 - t0, 1e-9), "total_steps_per_s": n / max(t2 - t0, 1e-9),
                "collect_s": t1 - t0, "learn_s": t2 - t1,
                "mean_reward": statistics.mean(self.rewbuffer) if self.rewbuffer else float("nan"),
                "mean_episode_length": statistics.mean(self.lenbuffer) if self.lenbuffer else float("nan"),
                "action_std": float(alg.get_policy().output_std.detach().mean()),
                "learning_rate": float(alg.learning_rate),
                "unstable_total": int(env.unstable_count), "falls_total": int(env.fall_count),
            }
            for k, vals in ep_logs.items():
                stats[k.strip("/")] = sum(vals) / len(vals)
            stats.update({f"loss_{k}": float(v) for k, v in loss.items()})
            if writer is not None:
                for k, v in stats.items():
                    if isinstance(v, (int, float)) and k not in ("iteration", "end"):
                        writer.add_scalar(_tb_name(k), v, self.iteration)
            if self.iteration % save_every == 0 or self.iteration == end:
                self.save()
                self._write_status(stats)
            if callback is not None:
                callback(stats)
        if writer is not None:
            writer.flush()
        return stats

    def _write_status(self, stats):
        if self.run_dir is None or self.rank != 0:
            return
        atomic_write_text(self.run_dir / "status.json", json.dumps(
            {k: v for k, v in stats.items() if isinstance(v, (int, float, str))}, indent=1) + "\n")

    def close(self):
        if self.writer is not None:
            self.writer.close()


def _tb_name(k: str) -> str:
    if k.startswith("rew_"):
        return f"Episode/{k}"
    if k.startswith("loss_"):
        return f"Loss/{k[5:]}"
    if k in ("env_steps_per_s", "total_steps_per_s", "collect_s", "learn_s", "wall_s", "steps"):
        return f"Perf/{k}"
    return f"Train/{k}"


@dataclass(frozen=True)
class TrainRequest:
    """One training run, as the CLI, a study or a sweep asks for it.

    design: the robot (a RobotDesign); None: the preset of `limb`. Its limb config (linkforge.rl.robot.limb_of)
    is the TOML the run starts from. A resumed run keeps its recorded robot: a design given with it must equal it.
    init_from: start from another run's actor and critic (linkforge.rl.warmstart); a new run only.
    iterations is the run's total: a resumed run stops where the uninterrupted one would have.
    overrides: config sections merged over the limb's TOML (or `config_path`'s)."""

    limb: str | None = "bennett"
    model: str = "closed"
    terrain: str = "flat"
    envs: int | None = None
    iterations: int | None = None
    backend: str = "mujoco"
    device: str = "cpu"
    seed: int = 0
    out: Path | str = "runs/default"
    resume: bool = False
    overrides: dict | None = None
    config_path: Path | None = None
    cache_dir: Path | None = None
    init_from: Path | str | None = None
    design: object = None

    def distributed(self) -> TrainRequest:
        """Under torchrun (WORLD_SIZE > 1) one process per GPU, each its own worlds and seed (rank 0 logs and
        checkpoints): this process's device and seed."""
        if int(os.environ.get("WORLD_SIZE", "1")) <= 1:
            return self
        rank, local = int(os.environ.get("RANK", "0")), int(os.environ.get("LOCAL_RANK", "0"))
        device = f"cuda:{local}" if self.device in ("cuda", "gpu") else self.device
        return replace(self, device=device, seed=int(self.seed) + rank)


def train(request: TrainRequest | None = None, /, *, callback=None, on_start=None, **fields) -> dict:
    """Train one policy into `request.out` (config.json, design.json, robot.xml, checkpoints/, tb/, status.json).

    The request is a TrainRequest, or its fields as keywords. callback(stats) after each iteration;
    on_start(env, trainer, total) once the robot is built and before the first iteration."""
    if request is None:
        request = TrainRequest(**fields)
    elif fields:
        raise TypeError(f"train() takes a TrainRequest or its fields, not both: {sorted(fields)}")
    req = request.distributed()
    out = Path(req.out)
    if req.resume and req.init_from is not None:
        raise RunError("init-from starts a new run: a resumed run continues from its own checkpoint")
    cfg, source = (_resumed_config(req, out), None) if req.resume else _new_config(req, out)
    if req.iterations is not None:
        cfg["train"]["max_iterations"] = int(req.iterations)
    if int(os.environ.get("WORLD_SIZE", "1")) > 1:
        cfg["env"]["seed"] = int(req.seed)
        cfg["env"]["device"] = req.device
    torch.manual_seed(int(cfg["env"]["seed"]))
    if int(cfg["env"]["nthread"]) > 0:
        # one thread per run on a shared machine: no thread pools spinning against each other
        torch.set_num_threads(int(cfg["env"]["nthread"]))
    env = _build_env(req, cfg, source)
    _open_run_dir(env, out, cfg, req.resume)
    dev = cfg["env"]["device"] if cfg["env"]["backend"] == "warp" else req.device
    trainer = Trainer(env, cfg, out, device=dev)
    _start_from(trainer, req, out)
    total = int(cfg["train"]["max_iterations"])
    if on_start is not None:
        on_start(env, trainer, total)
    try:
        stats = trainer.learn(max(0, total - trainer.iteration), callback=callback) if trainer.iteration < total else {}
    finally:
        trainer.close()
        env.close()
    stats["run_dir"] = str(out)
    return stats


def _resumed_config(req: TrainRequest, out: Path) -> dict:
    """The config a resumed run recorded, refused where the request asks for other envs or another robot."""
    from linkforge.rl.config import ConfigError
    from linkforge.rl.robot import canonical, design_of_env, first_difference

    cfg_file = out / "config.json"
    if not cfg_file.exists():
        raise RunError(f"run = {str(out)!r} has no config.json to resume from (start it without --resume)")
    cfg = json.loads(cfg_file.read_text())
    envs = req.envs
    if envs is not None and int(envs) != cfg["env"]["num_envs"]:
        raise ConfigError(f"envs = {envs} differs from the run's {cfg['env']['num_envs']}: a resumed run keeps its envs")
    if req.design is not None:
        diff = first_difference(canonical(req.design).to_dict(), design_of_env(cfg["env"], "run config").to_dict())
        if diff:
            raise RunError(f"run = {str(out)!r} was trained on another robot ({diff}): a resumed run keeps its "
                           "robot (leave the robot options out, or train a new run)")
    return cfg


def _new_config(req: TrainRequest, out: Path) -> tuple[dict, dict | None]:
    """A new run's config (the robot's limb TOML, the request's choices, its overrides) and the weights it starts
    from (init_from's, read now so a bad source is refused before the run directory exists), or None."""
    from linkforge.rl.config import ConfigError, load_config, merge
    from linkforge.rl.robot import canonical, limb_of

    envs, iterations = req.envs, req.iterations
    if envs is not None and (int(envs) != envs or envs < 1):
        raise ConfigError(f"envs = {envs!r} is invalid: must be an integer >= 1")
    if iterations is not None and iterations < 1:
        raise ConfigError(f"iterations = {iterations!r} is invalid: must be >= 1")
    over = {"env": {"model": req.model, "backend": req.backend, "device": req.device, "seed": int(req.seed)},
            "terrain": {"kind": req.terrain}}
    if envs is not None:
        over["env"]["num_envs"] = int(envs)
    if req.terrain != "flat":
        over["terrain"]["measure_heights"] = True
    if iterations is not None:
        over["train"] = {"max_iterations": int(iterations)}
    design = req.design
    if design is None:
        from linkforge.design.presets import for_limb

        design = for_limb(req.limb or "bennett")
    design = canonical(design)
    cfg = load_config(limb_of(design), merge(over, req.overrides or {}), path=req.config_path)
    cfg["env"]["design"] = design.to_dict()  # what every consumer of the run rebuilds
    if latest_checkpoint(out) is not None:
        raise RunError(f"run = {str(out)!r} already holds checkpoints: pass --resume, or choose another --out")
    if req.init_from is None:
        return cfg, None
    from linkforge.paths import shown
    from linkforge.rl.warmstart import load_weights

    source = load_weights(req.init_from)
    # recorded with the run (and its shipped policy): relative to the run, a shipped policy by its path
    cfg["env"]["init_from"] = shown(req.init_from, out)
    return cfg, source


def _build_env(req: TrainRequest, cfg: dict, source: dict | None):
    """The robots' env, refused where the weights to start from drive another number of motors."""
    from linkforge.rl.env import LinkforgeEnv
    from linkforge.rl.robot import design_of_env

    env = LinkforgeEnv(cfg, cache_dir=req.cache_dir)
    if source is not None and int(source.get("num_actions", env.num_actions)) != env.num_actions:
        env.close()
        raise RunError(f"init-from = {str(req.init_from)!r} was trained on a robot with {source['num_actions']} "
                       f"actions; this robot ({design_of_env(cfg['env']).name}) has {env.num_actions}: a policy "
                       "continues only on a robot with as many motors")
    return env


def _open_run_dir(env, out: Path, cfg: dict, resume: bool) -> None:
    """The run directory, made once the robot is built: the robot recorded, a new run's config.json written
    (with the robot's sha256 and fingerprint); a resumed run on a changed robot is warned about."""
    from linkforge.export.fingerprint import fingerprint_differences, model_fingerprint
    from linkforge.rl.robot import design_of_env

    out.mkdir(parents=True, exist_ok=True)
    # a kill while writing leaves model_N.pt.tmp<pid> (or config.json.tmp<pid>); the complete files stay
    for stale in [*out.glob("*.tmp[0-9]*"), *(out / "checkpoints").glob("model_*.pt.tmp[0-9]*")]:
        stale.unlink(missing_ok=True)
    sha = _record_robot(env, out, design_of_env(cfg["env"]))
    fingerprint = model_fingerprint(env.robot_xml)  # the robot, as play and the benchmarks compare it
    if not resume:
        cfg["env"]["robot_sha256"] = sha
        cfg["env"]["robot_fingerprint"] = fingerprint
        atomic_write_text(out / "config.json", json.dumps(cfg, indent=1) + "\n")
    elif cfg["env"].get("robot_fingerprint"):
        diffs = fingerprint_differences(cfg["env"]["robot_fingerprint"], fingerprint)
        if diffs:
            log.warning("the robot model changed since this run started (%s: %s): resuming on the new one",
                        env.robot_xml, diffs[0])


def _start_from(trainer: Trainer, req: TrainRequest, out: Path) -> None:
    """A resumed run continues from its newest checkpoint; a new one with init_from from those weights."""
    if req.resume:
        ck = latest_checkpoint(out)
        if ck is not None:
            trainer.load(ck)
            log.info("resumed from %s (iteration %d)", ck, trainer.iteration)
    elif req.init_from is not None:
        from linkforge.rl.warmstart import warm_start

        src = warm_start(trainer.alg, req.init_from)
        log.info("initialised from %s (iteration %d, %d observations)", src["file"], src["iteration"], src["obs_dim"])


def _record_robot(env, out: Path, design) -> str:
    """Keep the design (design.json, as `linkforge build` writes it) and the robot.xml the run trains on (and the
    sha256 of its bytes) next to the checkpoints: the exporter may change later. What `play` and the benchmarks
    compare is the model's fingerprint in config.json (linkforge.export.fingerprint)."""
    import hashlib
    import shutil

    from linkforge.rl.robot import DESIGN_FILE, design_doc

    if not (Path(out) / DESIGN_FILE).exists():
        atomic_write_text(Path(out) / DESIGN_FILE, json.dumps(design_doc(design), indent=2) + "\n")
    src = Path(env.robot_xml)
    sha = hashlib.sha256(src.read_bytes()).hexdigest()
    rec = Path(out) / "robot.xml"
    if not rec.exists():
        shutil.copyfile(src, rec)
        atomic_write_text(Path(out) / "robot.sha256", sha + "\n")
    return sha
