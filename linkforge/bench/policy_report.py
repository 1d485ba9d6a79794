"""The study's verdicts and tables at the policy level: every figure per policy, then per limb its mean
over policies with the two-level bootstrap interval (linkforge.bench.bootstrap) and the min-max over
policies, the claims registry's verdicts (linkforge.bench.claims), and which policies miss the
completion bound and by how much."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from linkforge.bench.bootstrap import Interval, limb_interval
from linkforge.bench.capability import top_speed
from linkforge.bench.claims import (
    COMPLETION_BOUND,
    claims_section,
    fmt,
    judge,
    matched_cot_stat,
    pct,
    top_speed_stat,
)
from linkforge.bench.policy_results import PolicyResult, StudyResults, course_runs, speed_tests
from linkforge.export.writer import read_json_or_none

DIRECTIONS = ("forward", "sideways")


def load_results(root: Path, cfg: dict) -> StudyResults:
    """The study folder's per-policy results as StudyResults (a policy whose course run is missing is left out)."""
    from linkforge.bench.training_stages import policies_of

    pols, blocks, kinds = {}, (), ()
    for limb in cfg["limbs"]:
        out = []
        for p in policies_of(cfg, limb):
            doc = read_json_or_none(root / "traverse" / p.name / "results.json")
            if doc is None:
                continue
            blocks, kinds = tuple(doc["course"]["block_names"]), tuple(doc["course"]["block_kinds"])
            held = {int(n): course_runs(d, limb) for n in cfg["traverse"].get("heldout_seeds", [])
                    if (d := read_json_or_none(root / f"traverse_seed{int(n)}" / p.name / "results.json"))}
            cap = read_json_or_none(root / "capability" / p.name / "results.json")
            out.append(PolicyResult(limb, p.name, p.seed, course_runs(doc, limb), held,
                                    speed_tests(cap) if cap else {}))
        if out:
            pols[limb] = out
    b = cfg.get("bootstrap", {})
    return StudyResults(pols, blocks, kinds, draws=int(b.get("draws", 2000)), boot_seed=int(b.get("seed", 0)))


def _iv(res: StudyResults, key: str, groups, stat=None) -> Interval:
    kw = {"draws": res.draws, "seed": res.boot_seed}
    return limb_interval(groups, key, **kw) if stat is None else limb_interval(groups, key, stat, **kw)


def _top_speeds(res: StudyResults, limb: str, d: str) -> Interval | None:
    tests = res.speed(limb, d)
    if not tests:
        return None
    t0 = tests[0]
    return _iv(res, f"top speed {limb} {d}", [t.packed() for t in tests], top_speed_stat(t0.speeds, t0.tolerance))


def _section(title: str, intro: str, columns: list[str]) -> list[str]:
    """A report section's heading, its one-paragraph reading guide and its table's header rows."""
    return [f"## {title}", "", intro, "", "| " + " | ".join(columns) + " |", "|" + "---|" * len(columns)]


def _limb_rows(res: StudyResults) -> list[str]:
    lines = _section("Figures across policies",
                     "Per limb and direction: the mean over its policies [95% two-level bootstrap interval] (policies: "
                     "the lowest and highest policy's figure). Completion time, energy and COT over the robots that "
                     "completed the course; flat speed over the flat blocks; top speed and COT on flat ground "
                     "(capability test).",
                     ["limb", "direction", "completed", "time (s)", "energy (J)", "course COT",
                      "flat-block speed (m/s)", "top speed (m/s)", "COT at matched speeds"])
    for limb in res.policies:
        for d in DIRECTIONS:
            runs = res.course(limb, d)
            if not runs:
                continue
            k = f"{limb} {d}"
            comp = _iv(res, f"completion {k}", [r.completed.astype(float) for r in runs])
            cells = [f"{pct(comp.mean)} [{pct(comp.lo)}, {pct(comp.hi)}] (policies {pct(comp.spread[0])}-"
                     f"{pct(comp.spread[1])})"]
            for name, attr, digits in (("time", "time", 1), ("energy", "energy", 0), ("cot", "cot", 3),
                                       ("flat speed", "flat_speed", 2)):
                cells.append(fmt(_iv(res, f"{name} {k}", [getattr(r, attr) for r in runs]), "", digits))
            top = _top_speeds(res, limb, d)
            tests = res.speed(limb, d)
            cells.append(fmt(top, "", 1) if top else "n/a")
            cells.append(fmt(_iv(res, f"matched COT {k}", [t.matched_cot() for t in tests], matched_cot_stat), "", 3)
                         if tests else "n/a")
            lines.append(f"| {limb} | {d} | " + " | ".join(cells) + " |")
    return lines + [""]


def _completion(res: StudyResults) -> list[str]:
    lines = ["## Completion across policies", "",
             f"Mean completion over each limb's policies, and every policy under {COMPLETION_BOUND:.0%} with how far "
             "short it is (percentage points).", ""]
    for limb in res.policies:
        for d in DIRECTIONS:
            runs = res.course(limb, d)
            if not runs:
                continue
            rates = [float(r.completed.mean()) for r in runs]
            miss = [f"`{p.name}` {pct(x)} ({100 * (COMPLETION_BOUND - x):.0f} pp short)"
                    for p, x in zip(res.limb(limb), rates, strict=True) if x < COMPLETION_BOUND]
            lines.append(f"- {limb} {d}: {pct(float(np.mean(rates)))} over {len(rates)} policies; "
                         + (("under the bound: " + ", ".join(miss)) if miss else "every policy reaches the bound"))
    return lines + [""]


def _matched_table(res: StudyResults) -> list[str]:
    rows = []
    for limb in res.policies:
        for d in DIRECTIONS:
            tests = res.speed(limb, d)
            if not tests:
                continue
            m = tests[0].matched
            cells = [fmt(_iv(res, f"COT at {v:g} {limb} {d}", [t.matched_cot()[:, j] for t in tests]), "", 3)
                     for j, v in enumerate(m)]
            rows.append((m, f"| {limb} | {d} | " + " | ".join(cells) + " |"))
    if not rows:
        return []
    m = rows[0][0]
    return (["## COT at matched speeds (flat ground)", "",
             "COT over the measured window of the robots that did not fall, per commanded speed: mean over policies "
             "[95% two-level bootstrap interval] (policies: min-max).", "",
             "| limb | direction | " + " | ".join(f"{v:g} m/s" for v in m) + " |", "|---|---|" + "---|" * len(m)]
            + [r for _, r in rows] + [""])


def _policy_cells(p: PolicyResult, d: str) -> list[str]:
    r = p.course[d]

    def mean(x, digits):
        v = float(np.nanmean(x)) if np.isfinite(x).any() else math.nan
        return "n/a" if not math.isfinite(v) else f"{v:.{digits}f}"

    held = " / ".join(f"{int(h[d].completed.sum())}" for _, h in sorted(p.heldout.items()) if d in h) or "-"
    t = p.capability.get(d)
    top = f"{float(top_speed(t.velocity, t.fell, t.speeds, t.tolerance)):.1f}" if t else "n/a"
    cot = mean(t.matched_cot().mean(axis=1) if t else np.array([np.nan]), 3)
    return [f"{int(r.completed.sum())}/{r.robots}", mean(r.time, 1), mean(r.energy, 0), mean(r.cot, 3), held, top, cot]


def _policy_table(res: StudyResults) -> list[str]:
    lines = _section("Per policy",
                     "Each policy's figures: means over its robots (completion time, energy and COT over those that "
                     "completed); held-out: completed on the held-out course seeds; top speed and mean COT at the "
                     "matched speeds on flat ground.",
                     ["policy", "training seed", "direction", "completed", "time (s)", "energy (J)", "course COT",
                      "held-out completed", "top speed (m/s)", "COT at matched speeds"])
    for pols in res.policies.values():
        for p in pols:
            for d in DIRECTIONS:
                if d in p.course:
                    lines.append(f"| `{p.name}` | {p.seed} | {d} | " + " | ".join(_policy_cells(p, d)) + " |")
    return lines + [""]


def render_policy_level(res: StudyResults, cfg: dict) -> list[str]:
    """The report's verdicts and tables across policies."""
    if not res.policies:
        return ["No policy has a course run yet.", ""]
    k = ", ".join(f"{limb} {len(p)}" for limb, p in res.policies.items())
    scope = (f"policies per limb: {k}; each draw resamples a limb's policies, then each drawn policy's robots, "
             f"{res.draws} draws from numpy's generator seeded with {res.boot_seed} and the figure's name")
    if int(cfg["train"]["pretrain"]["iterations"]) == 0 and cfg["train"].get("init_from"):
        scope += "; every policy of a limb fine-tunes the same starting policy, so the spread is the fine-tune's only"
    return (claims_section(judge(res), scope) + _completion(res) + _limb_rows(res) + _matched_table(res)
            + _policy_table(res))
