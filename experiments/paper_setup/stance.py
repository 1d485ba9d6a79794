"""How high each robot of a study stands when its PD holds the default pose (zero actions, flat ground, 2 s):
the repository's masses with its gains (kp 20, kd 0.5) against the same limbs of the controlled study.

    .venv/bin/python experiments/paper_setup/stance.py examples/paper_setup/paper-repository examples/study
"""

from __future__ import annotations

import sys
from pathlib import Path

import torch

from linkforge.rl.policy import make_eval_env


def stance(run: Path, seconds: float = 2.0) -> tuple[float, float, float]:
    """(robot mass kg, base height m, largest joint torque N m) after `seconds` of zero actions."""
    ck = sorted(run.glob("checkpoints/model_*.pt"), key=lambda p: int(p.stem.split("_")[1]))[-1]
    d = torch.load(ck, map_location="cpu", weights_only=False)
    env = make_eval_env(d["env_cfg"], num_envs=2, command=(0.0, 0.0, 0.0))
    try:
        env.reset()
        with torch.inference_mode():
            for _ in range(int(round(seconds / env.dt))):
                env.step(torch.zeros(2, env.num_actions))
        return (float(env.mj_model.body_mass.sum()), float(env.backend.qpos[0, 2]),
                float(torch.as_tensor(env.backend.step_force).abs().max()))
    finally:
        env.close()


def main(argv=None) -> int:
    folders = [Path(a) for a in (argv if argv is not None else sys.argv[1:])]
    print(f"{'study':<40} {'limb':<8} {'mass (kg)':>9} {'base height (m)':>15} {'max torque (N m)':>16}")
    for f in folders:
        for limb in ("bennett", "planar"):
            run = f / "pretrain" / f"{limb}_seed0"
            if run.is_dir():
                m, z, tau = stance(run)
                print(f"{str(f):<40} {limb:<8} {m:>9.2f} {z:>15.3f} {tau:>16.1f}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
