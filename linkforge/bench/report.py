"""report.md: the measured figures next to the paper's, and a plain verdict on each claim.

Verdicts: "reproduced" (the claim holds in this run: the ordering, significant, and the size where
the paper states one - at least 22% energy saving, at least 15% more flat speed for the paper's
"20% faster"), "direction only" (the ordering holds and is significant, the size does not),
"not reproduced", or "not measured" (the run lacks the limb, direction or completions it needs).
Orderings are called significant with Welch's t-test at p < 0.05 over robots.
"""

from __future__ import annotations

import math

import numpy as np

from linkforge.bench.aggregate import mean_ci

# The paper's figures (paper.tex, Results, "Comparing Limb Morphology in Locomotion Efficiency").
PAPER = {
    "flat_speed": {"bennett": 0.85, "planar": 0.71},  # m/s, forward, flat terrain
    "forward_time": {"bennett": 35.45, "planar": 38.28, "spherical": 44.91},  # s
    "energy_saving": {"forward": 0.224, "sideways": 0.306},  # Bennett over planar
    "headline_saving": 0.22,  # "saving at least 22% mechanical energy"
}
# "20% faster" (0.85 / 0.71 = +19.7%): a gain of at least this much counts as the claim's size.
SPEED_GAIN_BOUND = 0.15

REPRODUCED, DIRECTION, NOT, UNMEASURED = "reproduced", "direction only", "not reproduced", "not measured"


def _welch_less(a, b) -> float:
    """One-sided p-value of mean(a) < mean(b) (Welch); NaN if either has fewer than 2 samples."""
    from scipy import stats

    a = np.asarray([v for v in a if v is not None and math.isfinite(v)], dtype=float)
    b = np.asarray([v for v in b if v is not None and math.isfinite(v)], dtype=float)
    if len(a) < 2 or len(b) < 2:
        return math.nan
    if np.ptp(a) == 0 and np.ptp(b) == 0:
        return 0.0 if a[0] < b[0] else 1.0
    return float(stats.ttest_ind(a, b, equal_var=False, alternative="less").pvalue)


def _run(results, limb, direction):
    return results["runs"].get(f"{limb}/{direction}")


def flat_speeds(run: dict, course: dict) -> list[float]:
    """Per robot: distance over time across all flat blocks it crossed."""
    flats = [n for n, k in zip(course["block_names"], course["block_kinds"], strict=False) if k == "flat"]
    out = []
    for r in run["robots"]:
        bl = [r["blocks"][n] for n in flats]
        if all(b["crossed"] for b in bl):
            t = sum(b["time"] for b in bl)
            if t > 0:
                out.append(sum(b["distance"] for b in bl) / t)
    return out


def _fmt(e, unit="", digits=2):
    if e is None or e.n == 0 or not math.isfinite(e.mean):
        return "n/a"
    if e.n < 2:
        return f"{e.mean:.{digits}f}{unit} (n=1)"
    return f"{e.mean:.{digits}f}{unit} [{e.lo:.{digits}f}, {e.hi:.{digits}f}] (n={e.n})"


def _pct(x):
    return "n/a" if x is None or not math.isfinite(x) else f"{100 * x:.1f}%"


def claims(results: dict) -> list[dict]:
    """Each claim of the paper: its statement, the paper's figure, this run's figure, a verdict."""
    course = results["course"]
    out = []

    # 1. flat speed, Bennett faster than planar (0.85 vs 0.71 m/s)
    b, p = _run(results, "bennett", "forward"), _run(results, "planar", "forward")
    c = {"key": "flat speed", "claim": "Bennett is faster than planar on flat ground walking forward (0.85 vs 0.71 m/s, +20%)",
         "paper": "0.85 vs 0.71 m/s"}
    if b and p and flat_speeds(b, course) and flat_speeds(p, course):
        sb, sp = flat_speeds(b, course), flat_speeds(p, course)
        eb, ep = mean_ci(sb), mean_ci(sp)
        pv = _welch_less(sp, sb)
        gain = eb.mean / ep.mean - 1.0
        c["measured"] = f"{_fmt(eb, ' m/s')} vs {_fmt(ep, ' m/s')} ({'+' if gain >= 0 else ''}{_pct(gain)})"
        c["verdict"] = (REPRODUCED if pv < 0.05 and gain >= SPEED_GAIN_BOUND else DIRECTION if pv < 0.05 else NOT)
        c["detail"] = f"Welch p = {pv:.3g}" if math.isfinite(pv) else "too few robots for a test"
    else:
        c.update(measured="n/a", verdict=UNMEASURED, detail="needs forward runs of bennett and planar")
    out.append(c)

    # 2. forward completion time ordering 35.45 < 38.28 < 44.91 s
    c = {"key": "forward completion time", "claim": "Forward completion time: Bennett < planar < spherical (35.45 / 38.28 / 44.91 s)",
         "paper": "35.45 / 38.28 / 44.91 s"}
    runs = {lb: _run(results, lb, "forward") for lb in ("bennett", "planar", "spherical")}
    times = {lb: [r["time"] for r in run["robots"] if r["completed"]] for lb, run in runs.items() if run}
    if len(times) == 3 and all(len(v) for v in times.values()):
        est = {lb: mean_ci(v) for lb, v in times.items()}
        c["measured"] = " / ".join(_fmt(est[lb], " s", 1) for lb in ("bennett", "planar", "spherical"))
        p1, p2 = _welch_less(times["bennett"], times["planar"]), _welch_less(times["planar"], times["spherical"])
        ordered = est["bennett"].mean < est["planar"].mean < est["spherical"].mean
        c["verdict"] = REPRODUCED if ordered and p1 < 0.05 and p2 < 0.05 else NOT
        c["detail"] = f"Welch p (B<P) = {p1:.3g}, (P<S) = {p2:.3g}"
    else:
        c.update(measured="n/a", verdict=UNMEASURED,
                 detail="needs completed forward runs of all three limbs")
    out.append(c)

    # 3-4. energy saving of Bennett over planar
    for direction in ("forward", "sideways"):
        b, p = _run(results, "bennett", direction), _run(results, "planar", direction)
        paper = PAPER["energy_saving"][direction]
        c = {"key": f"energy saving {direction}", "claim": f"Bennett needs at least 22% less mechanical energy than planar to complete the course "
                      f"walking {direction} (paper: {_pct(paper)})", "paper": _pct(paper)}
        eb_v = [r["energy"] for r in b["robots"] if r["completed"]] if b else []
        ep_v = [r["energy"] for r in p["robots"] if r["completed"]] if p else []
        if eb_v and ep_v:
            eb, ep = mean_ci(eb_v), mean_ci(ep_v)
            s = 1.0 - eb.mean / ep.mean
            pv = _welch_less(eb_v, ep_v)
            c["measured"] = f"{_pct(s)} (Bennett {_fmt(eb, ' J', 0)}, planar {_fmt(ep, ' J', 0)})"
            c["verdict"] = (REPRODUCED if pv < 0.05 and s >= PAPER["headline_saving"]
                            else DIRECTION if pv < 0.05 and s > 0 else NOT)
            c["detail"] = f"Welch p = {pv:.3g}" if math.isfinite(pv) else "too few robots for a test"
        else:
            c.update(measured="n/a", verdict=UNMEASURED,
                     detail=f"needs completed {direction} runs of bennett and planar")
        out.append(c)

    # 5. Bennett has the lowest COT on every block, both directions
    c = {"key": "lowest COT", "claim": "Bennett has the lowest COT on every block, forward and sideways", "paper": "Fig. 4F"}
    worse, checked = [], 0
    for direction in ("forward", "sideways"):
        rb = _run(results, "bennett", direction)
        if not rb:
            continue
        for name in course["block_names"]:
            cb = rb["summary"]["blocks"][name]["cot"]["mean"]
            for other in ("planar", "spherical"):
                ro = _run(results, other, direction)
                if not ro:
                    continue
                co = ro["summary"]["blocks"][name]["cot"]["mean"]
                if cb is None or co is None:
                    continue
                checked += 1
                if not cb < co:
                    worse.append(f"{direction} {name} vs {other} ({cb:.3g} >= {co:.3g})")
    if checked:
        c["measured"] = f"{checked - len(worse)} of {checked} block comparisons lowest"
        c["verdict"] = REPRODUCED if not worse else NOT
        c["detail"] = "; ".join(worse) if worse else "lowest in every comparison with data"
    else:
        c.update(measured="n/a", verdict=UNMEASURED, detail="needs bennett and another limb")
    out.append(c)

    # 6. completion: Bennett and planar complete both ways, spherical completes forward
    c = {"key": "completion", "claim": "All Bennett and planar robots complete the course forward and sideways; all spherical "
                  "robots complete it forward", "paper": "30/30 each"}
    parts, ok, any_run = [], True, False
    for limb, dirs in (("bennett", ("forward", "sideways")), ("planar", ("forward", "sideways")),
                       ("spherical", ("forward",))):
        for d in dirs:
            r = _run(results, limb, d)
            if not r:
                continue
            any_run = True
            s = r["summary"]
            parts.append(f"{limb} {d} {s['completed']}/{s['robots']}")
            ok = ok and s["completed"] == s["robots"]
    c["measured"] = ", ".join(parts) if parts else "n/a"
    c["verdict"] = (REPRODUCED if ok else NOT) if any_run else UNMEASURED
    c["detail"] = ""
    out.append(c)

    # 7. spherical fails the slope sideways
    c = {"key": "spherical fails the slope sideways", "claim": "Spherical robots walking sideways fail to climb the slope", "paper": "0/30 cross the slope"}
    r = _run(results, "spherical", "sideways")
    slope = [n for n, k in zip(course["block_names"], course["block_kinds"], strict=False) if k == "slope"]
    if r and slope:
        crossed = r["summary"]["blocks"][slope[0]]["crossed"]
        c["measured"] = f"{crossed}/{r['summary']['robots']} cross the slope"
        # the claim is a contrast: the spherical limb fails where Bennett and planar limbs climb
        others = {lb: _run(results, lb, "sideways") for lb in ("bennett", "planar")}
        climbed = {lb: o["summary"]["blocks"][slope[0]]["crossed"] for lb, o in others.items() if o}
        if crossed:
            c["verdict"], c["detail"] = NOT, ""
        elif climbed and not any(climbed.values()):
            c["verdict"] = NOT
            c["detail"] = ("no limb climbed the slope sideways in this run (" + ", ".join(
                f"{lb} {n}/{others[lb]['summary']['robots']}" for lb, n in climbed.items())
                + "), so the spherical limb's failure is no contrast")
        else:
            c["verdict"] = REPRODUCED
            c["detail"] = ", ".join(f"{lb} sideways: {n}/{others[lb]['summary']['robots']} cross the slope"
                                    for lb, n in climbed.items()) or "no bennett or planar sideways run to contrast"
        c["measured"] += "".join(f"; {lb} {n}/{others[lb]['summary']['robots']}" for lb, n in climbed.items())
    else:
        c.update(measured="n/a", verdict=UNMEASURED, detail="needs a sideways spherical run")
    out.append(c)
    return out


def _block_table(results: dict, key: str, unit: str, digits: int) -> list[str]:
    course = results["course"]
    names = course["block_names"]
    lines = ["| limb | direction | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for _k, run in results["runs"].items():
        cells = []
        for n in names:
            e = run["summary"]["blocks"][n][key]
            if e["mean"] is None:
                cells.append("n/a")
            elif e["lo"] is None:
                cells.append(f"{e['mean']:.{digits}f} (n={e['n']})")
            else:
                cells.append(f"{e['mean']:.{digits}f} ± {(e['hi'] - e['lo']) / 2:.{digits}f}")
        lines.append(f"| {run['limb']} | {run['direction']} | " + " | ".join(cells) + " |")
    return lines


def _crossed_table(results: dict) -> list[str]:
    """Per run and block: how many robots crossed it (the course's per-terrain success)."""
    names = results["course"]["block_names"]
    lines = ["| limb | direction | " + " | ".join(names) + " |", "|---|---|" + "---|" * len(names)]
    for run in results["runs"].values():
        s = run["summary"]
        cells = [f"{s['blocks'][n]['crossed']}/{s['robots']}" for n in names]
        lines.append(f"| {run['limb']} | {run['direction']} | " + " | ".join(cells) + " |")
    return lines


def render(results: dict, plots: list[str] | None = None) -> str:
    """The report as markdown."""
    cl = claims(results)
    meta = results["meta"]
    lines = [
        "# Traverse benchmark: this run next to the paper",
        "",
        f"Course: {' + '.join(results['course']['block_names'])} "
        f"({' / '.join(f'{x:g}' for x in np.diff(results['course']['edges']))} m), commanded "
        f"{meta['command_speed']:g} m/s, {meta['robots']} robots per limb and direction from the same pose, "
        f"time limit {meta['time_limit']:g} s (a robot gaining under 0.25 m in {meta.get('stall_time', 0):g} s "
        f"is stuck and stops), heading held at 0 by a yaw-rate command of {meta.get('heading_gain', 0.5):g} /s per rad "
        f"of heading error, simulation seed {meta['seed']}, course seed {results['course'].get('seed', 'n/a')} "
        f"(the rough block's surface). Figures are means over robots with "
        f"95% t-intervals; completion time and total energy over the robots that completed, block figures "
        f"over the robots that crossed the block.",
        "",
    ]
    stale = [f"{r['limb']} {r['direction']}" for r in results["runs"].values() if r.get("model_matches_policy") is False]
    if stale:
        lines += [f"**Warning**: the robot model simulated for {', '.join(stale)} is not the one its policy was trained "
                  "on (robot.xml changed after training); those figures measure a policy on a robot it has not seen.",
                  ""]
    lines += [
        "## The paper's claims",
        "",
        "| claim | paper | this run | verdict |",
        "|---|---|---|---|",
    ]
    for c in cl:
        lines.append(f"| {c['claim']} | {c['paper']} | {c['measured']} | **{c['verdict']}** |")
    lines += ["", "Details:", ""]
    for c in cl:
        if c.get("detail"):
            lines.append(f"- {c['key']}: {c['detail']}")
    rep = [c["key"] for c in cl if c["verdict"] == REPRODUCED]
    nrep = [f"{c['key']}" + (" - direction only" if c["verdict"] == DIRECTION else "")
            for c in cl if c["verdict"] in (NOT, DIRECTION)]
    unm = [c["key"] for c in cl if c["verdict"] == UNMEASURED]
    lines += ["", f"In plain words: this run reproduces {len(rep)} of the paper's {len(cl)} claims"
              + (f" ({'; '.join(rep)})" if rep else "") + ", and does not reproduce "
              + (f"{len(nrep)} ({'; '.join(nrep)})" if nrep else "any other")
              + (f"; {len(unm)} could not be measured in this run ({'; '.join(unm)})." if unm else "."), ""]
    lines += ["## Per run", "",
              "| limb | direction | policy | mass (kg) | completed | reached (m) | time (s) | energy (J) | COT |",
              "|---|---|---|---|---|---|---|---|---|"]
    for run in results["runs"].values():
        s = run["summary"]

        def f(e, d):
            if e["mean"] is None:
                return "n/a"
            return f"{e['mean']:.{d}f}" + (f" ± {(e['hi'] - e['lo']) / 2:.{d}f}" if e["lo"] is not None else "")

        lines.append(f"| {run['limb']} | {run['direction']} | `{run['policy']}` | {run['mass']:.3f} | "
                     f"{s['completed']}/{s['robots']} | {f(s['progress'], 1)} | {f(s['time'], 1)} | {f(s['energy'], 0)} | {f(s['cot'], 3)} |")
    lines += ["", "### Robots crossing each block", ""] + _crossed_table(results)
    lines += ["", "### Speed per block (m/s, mean ± 95% CI half-width)", ""] + _block_table(results, "speed", "", 3)
    lines += ["", "### COT per block (mean ± 95% CI half-width)", ""] + _block_table(results, "cot", "", 3)
    lines += ["", "### Energy per block (J)", ""] + _block_table(results, "energy", "", 1)
    if plots:
        lines += ["", "## Plots (cf. the paper's Fig. 4)", ""]
        for p in plots:
            lines.append(f"![{p}]({p})")
    lines += ["", "## How this run was made", "", f"- command: `{meta.get('command', 'n/a')}`",
              f"- linkforge {meta.get('linkforge_version', '?')}, wall time {meta.get('wall_time_s', float('nan')):.0f} s"
              f" on {meta.get('machine', '?')}", ""]
    for run in results["runs"].values():
        match = run.get("model_matches_policy")
        note = {True: "the robot model is the one the policy was trained on",
                False: "**the robot model differs from the one the policy was trained on** (the model changed "
                       "after training; the policy meets a robot it has not seen)",
                None: "the policy does not record its training model"}[match]
        lines.append(f"- {run['limb']} {run['direction']}: policy `{run['policy']}`, mass {run['mass']:.3f} kg "
                     f"(from the model), control dt {run['dt']:g} s; {note}")
    lines.append("")
    return "\n".join(lines)
