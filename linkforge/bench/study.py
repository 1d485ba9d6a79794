"""`linkforge study`: the paper's comparison as one resumable pipeline, judged across trained policies.

Each limb is trained K times (`policies`), policy k on seed + k through the whole recipe; none is chosen
for a verdict. Stages, each skipped when up to date (linkforge.bench.stages), in order:
  build/<limb>                 the preset robot's MJCF into build/<limb>/
  pretrain/<policy>            (train.pretrain iterations > 0) PPO from scratch on flat ground
  train/<policy>               PPO on the training terrain from that policy's own pre-trained weights
                               (linkforge.bench.training_stages)
  capability/<policy>          flat-ground top speed and COT at matched speeds (linkforge.bench.capability)
  traverse/<policy>            the course, both directions; traverse/seed<N>/<policy> its held-out surfaces
  select/<limb>                (select.enabled) a best-of-K deployable policy, reported apart
  wheel                        (wheel.enabled) build + train the wheel-leg robot, then the wheel benchmark
  report                       report.md: verdicts with intervals across policies (linkforge.bench.policy_report)

Presets and their keys: linkforge.bench.presets. Both train on legged_gym's `rough` curriculum, the
paper's training terrain, held out from the benchmark course, whose rough surface has its own seed
(`traverse.course_seed`). Stamps and records name files relative to the study folder, so a folder
copied or committed elsewhere resumes there (docs/study.md).
"""

from __future__ import annotations

import json
import logging
import time
from pathlib import Path

from linkforge.bench.presets import PRESETS, load_study_config
from linkforge.bench.stages import run_stages
from linkforge.bench.study_render import render_study
from linkforge.bench.study_stages import stages_for
from linkforge.bench.training_stages import init_source
from linkforge.export.writer import write_atomic

__all__ = ["PRESETS", "init_source", "load_study_config", "render_study", "run_study", "stages_for"]

log = logging.getLogger(__name__)


def run_study(cfg: dict, out: Path, force: bool = False, progress=None, command_line: str = "") -> list[dict]:
    """Run (or resume) the study in `out`; returns what happened to each stage."""
    say = progress or log.info
    root = Path(out).absolute()
    root.mkdir(parents=True, exist_ok=True)
    cfg = dict(cfg, _command_line=command_line or "linkforge study")
    write_atomic(root / "study.json", json.dumps({k: v for k, v in cfg.items() if not k.startswith("_")},
                                                 indent=1) + "\n")
    t0 = time.time()
    done = run_stages(root, stages_for(root, cfg, say, fresh=force), force=force, progress=say,
                      jobs=int(cfg.get("jobs", 1)))
    say(f"study finished in {time.time() - t0:.0f} s")
    return done
