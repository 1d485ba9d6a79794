"""The study's report.md: how it was run (recipe, stages, trainings), the verdicts and tables across
policies (linkforge.bench.policy_report), the held-out course seeds per policy, the best-of-K export
and the wheel-leg benchmark."""

from __future__ import annotations

import json
import re
from pathlib import Path

from linkforge.bench.training_stages import all_policies, training_runs
from linkforge.export.writer import read_json_or_none

# The robustness bound: completion on a held-out course seed within this of the study's course.
HELDOUT_BOUND_PP = 10.0


def _stamps(root: Path) -> dict[str, dict]:
    """Every readable stage stamp of the study, by stage name, but the report's own (written after it)."""
    out = {}
    for f in sorted((root / ".stamps").glob("*.json")):
        try:
            d = json.loads(f.read_text())
            if d["stage"] != "report":
                out[d["stage"]] = d
        except (OSError, ValueError, KeyError):
            continue
    return out


def _concurrency_note(stamps: dict[str, dict], cfg: dict) -> str:
    """Whether the training stages' last runs overlapped in time (the spans their stamps record)."""
    spans = []
    for r in training_runs(cfg):
        ran = stamps.get(r.stage, {}).get("ran_unix")
        if isinstance(ran, list) and len(ran) == 2:
            spans.append((float(ran[0]), float(ran[1])))
    # the most running at one moment: at each start, the spans that began by then and had not ended
    most = max((sum(s <= a < e for s, e in spans) for a, _ in spans), default=0)
    if most > 1:
        return f" Up to {most} trainings ran at once (`jobs` = {cfg.get('jobs', 1)}), each in its own process."
    return " The trainings ran one after another." if len(spans) > 1 else ""


def recipe(cfg: dict) -> str:
    """The training recipe of every policy, in words."""
    from linkforge.terrain import get as get_terrain

    t, k, s = cfg["train"], int(cfg["policies"]), int(cfg["seed"])
    pre = t["pretrain"]
    where = (f"{t['envs']} robots x 24 steps per iteration ({t['backend']} on {t['device']}, model `{t['model']}`)")
    if int(pre["iterations"]):
        start = (f"{pre['iterations']} PPO iterations from scratch on terrain `{pre['terrain']}`, then {t['iterations']} "
                 f"on `{t['terrain']}` ({get_terrain(t['terrain']).summary}) starting from that policy's own "
                 "pre-trained weights")
    elif t.get("init_from"):
        start = (f"{t['iterations']} PPO iterations on `{t['terrain']}` ({get_terrain(t['terrain']).summary}) starting "
                 f"from the policy `{t['init_from']}`" + (" (examples/policies/<limb>, trained on flat ground)"
                                                          if t["init_from"] == "shipped" else "")
                 + f": **one starting policy shared by all {k}**, so the policies differ only from the fine-tune on")
    else:
        start = f"{t['iterations']} PPO iterations from scratch on `{t['terrain']}` ({get_terrain(t['terrain']).summary})"
    cmd = t.get("overrides", {}).get("commands", {})
    cmds = (f" Training commands: forward {cmd['lin_vel_x']} m/s, sideways {cmd['lin_vel_y']} m/s."
            if "lin_vel_x" in cmd and "lin_vel_y" in cmd else "")
    return (f"{k} policies per limb, policy k on training seed {s} + k through every stage: {start}; {where}."
            + cmds)


def _training_table(root: Path, cfg: dict) -> list[str]:
    """Each training run as its status.json left it: budget, wall time, curriculum level reached."""
    lines = ["## Training", "", "| run | iterations | robots | robot-steps | wall time (s) | mean terrain level "
             "(of levels 0..L-1) | mean episode (steps) |", "|---|---|---|---|---|---|---|"]
    runs = [r.stage for r in training_runs(cfg)] + (["train/bennett-wheel"] if cfg["wheel"]["enabled"] else [])
    for name in runs:
        st, rc = read_json_or_none(root / name / "status.json"), read_json_or_none(root / name / "config.json")
        if st is None or rc is None:
            continue
        levels = rc.get("terrain", {}).get("levels")
        lvl = st.get("terrain_level")
        lines.append(f"| `{name}` | {st.get('iteration')} | {rc['env']['num_envs']} | {st.get('steps', 0) / 1e6:.2f} M | "
                     f"{st.get('wall_s', float('nan')):.0f} | "
                     + (f"{lvl:.2f} (L = {levels})" if isinstance(lvl, (int, float)) and rc["terrain"]["kind"] != "flat"
                        else "n/a") + f" | {st.get('mean_episode_length', float('nan')):.0f} |")
    lines += ["", "Wall time as the run's status records it (a resumed run adds its earlier part); the training "
              "log of each run is its tensorboard folder `<run>/tb`.", ""]
    return lines


def _heldout_table(root: Path, cfg: dict) -> list[str]:
    """Per policy: completion on the study's course next to the same course with other rough surfaces."""
    from linkforge.bench.aggregate import completion_p

    seeds = [int(n) for n in cfg["traverse"].get("heldout_seeds", [])]
    rows = []
    for p in all_policies(cfg):
        base = read_json_or_none(root / "traverse" / p.name / "results.json")
        docs = [d for n in seeds if (d := read_json_or_none(root / f"traverse_seed{n}" / p.name / "results.json"))]
        if base is None or len(docs) != len(seeds) or not docs:
            continue
        for key, run in base["runs"].items():
            n = run["summary"]["robots"]
            c = [run["summary"]["completed"]] + [d["runs"][key]["summary"]["completed"] for d in docs]
            diff = max(abs(x - c[0]) for x in c[1:]) * 100.0 / n
            pv = min(completion_p(c[0], x, n) for x in c[1:])
            rows.append(f"| `{p.name}` | {run['direction']} | " + " | ".join(f"{x}/{n}" for x in c)
                        + f" | {diff:.0f} | {'yes' if diff <= HELDOUT_BOUND_PP else 'no'} | {pv:.2g} |")
    if not rows:
        return []
    c0 = cfg["traverse"].get("course_seed")
    return ["## Held-out course seeds", "",
            f"Each policy on the same course with other rough surfaces (course seed {c0} is the study's): completed "
            f"robots, and the largest difference from the study's course in percentage points (bound: "
            f"{HELDOUT_BOUND_PP:g}). p: the smallest two-sided Fisher exact p of a held-out seed's completions "
            "against the study course's.", "",
            "| policy | direction | course seed " + " | course seed ".join(str(x) for x in [c0, *seeds])
            + " | max difference (pp) | within | p |", "|---|---|" + "---|" * (len(seeds) + 4), *rows, ""]


def _part(root: Path, part: str) -> list[str]:
    """A part's report.md, its headings one level down and its links as this folder names them."""
    from linkforge.paths import rebase

    f = root / part / "report.md"
    if not f.exists():
        return []
    txt = re.sub(r"!\[([^\]]*)\]\(([^)/]+\.png)\)", rf"![\1]({part}/\2)", f.read_text())
    txt = re.sub(r"`(\.\./[^`\s]+)`", lambda m: f"`{rebase(m.group(1), part)}`", txt)
    return [re.sub(r"^# ", "## ", txt, flags=re.M)]


def render_study(root: Path, cfg: dict) -> str:
    """The study's report."""
    from linkforge.bench.policy_report import load_results, render_policy_level
    from linkforge.bench.selection import selection_table

    stamps = _stamps(root)
    lines = ["# linkforge study", "",
             f"Preset `{cfg['preset']}`, limbs {', '.join(cfg['limbs'])}, seed {cfg['seed']}. " + recipe(cfg)
             + _concurrency_note(stamps, cfg), ""]
    lines += render_policy_level(load_results(root, cfg), cfg)
    lines += _heldout_table(root, cfg)
    lines += selection_table(root, cfg)
    if cfg["wheel"]["enabled"]:
        lines += _part(root, "wheel")
    lines += ["## Stages", "", "Every policy's own reports: `capability/<policy>/report.md`, "
              "`traverse/<policy>/report.md` (figures over its robots), `traverse_seed<N>/<policy>/report.md`.", "",
              "| stage | wall time of its last run (s) |", "|---|---|"]
    lines += [f"| {k} | {float(d.get('wall_s', 0.0)):.0f} |" for k, d in stamps.items()] + [""]
    lines += _training_table(root, cfg)
    return "\n".join(lines) + "\n"
