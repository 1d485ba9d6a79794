"""The paper's claims, judged at the level of trained policies: a registry of one function per claim.

Each function takes StudyResults (linkforge.bench.policy_results: per limb, its K policies and their
robots) and returns a Verdict. A limb's figure is the mean over its policies; its interval and every
between-limb difference come from the two-level bootstrap of linkforge.bench.bootstrap (policies, then
robots within each). An ordering holds when the 95% interval of the difference of limb means excludes 0
on the claimed side. Verdicts: "reproduced" (the ordering holds, and the size where the paper states
one: at least 22% energy saving, at least 15% more top speed for "20% faster"), "direction only" (the
ordering holds, the size does not), "not reproduced", "not measured" (a limb, direction or test the
claim needs is missing). Each verdict also says, per limb, for how many of its K policies the claim's
ordering holds against the mean of the other limb's policies (point figures, no test).

The speed claim is judged on the top speed of the capability test; the energy claims on the course's
energy and on the COT at matched speeds (both must hold; the verdict is the weaker of the two measured).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from linkforge.bench.bootstrap import Interval, difference, limb_interval, nanmean, robot_mean
from linkforge.bench.capability import top_speed
from linkforge.bench.policy_results import StudyResults

# The paper's figures (paper.tex, Results, "Comparing Limb Morphology in Locomotion Efficiency").
PAPER = {
    "flat_speed": {"bennett": 0.85, "planar": 0.71},  # m/s, forward, flat terrain
    "forward_time": {"bennett": 35.45, "planar": 38.28, "spherical": 44.91},  # s
    "energy_saving": {"forward": 0.224, "sideways": 0.306},  # Bennett over planar
    "headline_saving": 0.22,  # "saving at least 22% mechanical energy"
}
SPEED_GAIN_BOUND = 0.15  # "20% faster" (0.85 / 0.71 = +19.7%): a gain of at least this counts as its size
COMPLETION_BOUND = 0.9  # "all robots complete": the mean completion over a limb's policies reaches this
FAIL_BOUND = 0.1  # "fail to climb": at most this share of the spherical robots crosses the slope

REPRODUCED, DIRECTION, NOT, UNMEASURED = "reproduced", "direction only", "not reproduced", "not measured"
_STRENGTH = {NOT: 0, DIRECTION: 1, REPRODUCED: 2}


@dataclass(frozen=True)
class Verdict:
    key: str
    claim: str
    paper: str
    measured: str = "n/a"
    verdict: str = UNMEASURED
    detail: str = ""
    holds: tuple[str, ...] = ()  # per limb: "bennett 2 of 3"


CLAIMS: list[Callable[[StudyResults], Verdict]] = []


def register(fn: Callable[[StudyResults], Verdict]) -> Callable[[StudyResults], Verdict]:
    CLAIMS.append(fn)
    return fn


def judge(results: StudyResults) -> list[Verdict]:
    """Every registered claim's verdict, in the paper's order."""
    return [fn(results) for fn in CLAIMS]


# ----------------------------------------------------------------------------------------- helpers

def pct(x: float) -> str:
    return "n/a" if x is None or not math.isfinite(x) else f"{100 * x:.1f}%"


def fmt(iv: Interval, unit: str = "", digits: int = 2) -> str:
    """mean [95% CI] and, over several policies, min-max of the policies' figures."""
    if not iv.measured:
        return "n/a"
    s = f"{iv.mean:.{digits}f}{unit}"
    if math.isfinite(iv.lo):
        s += f" [{iv.lo:.{digits}f}, {iv.hi:.{digits}f}]"
    lo, hi = iv.spread
    k, n = len(iv.per_policy), sum(1 for x in iv.per_policy if math.isfinite(x))
    return s + (f" (policies {lo:.{digits}f}-{hi:.{digits}f}, K={k}" + (f", {n} with data" if n < k else "") + ")"
                if k > 1 else "")


def k_of(values, ok) -> str:
    """How many of the policies' figures satisfy ok: "k of K" (those without a figure fail)."""
    return f"{sum(1 for v in values if math.isfinite(v) and ok(v))} of {len(values)}"


def _ci(d: Interval, unit: str = "", digits: int = 2) -> str:
    return f"{d.mean:+.{digits}f}{unit}, 95% CI [{d.lo:.{digits}f}, {d.hi:.{digits}f}]"


def _pair(r: StudyResults, key: str, a, b, stat=robot_mean) -> tuple[Interval, Interval, Interval]:
    kw = {"stat": stat, "draws": r.draws, "seed": r.boot_seed}
    return (limb_interval(a, f"{key}/a", **kw), limb_interval(b, f"{key}/b", **kw), difference(a, b, key, **kw))


def strength(verdict: str) -> int:
    """A verdict's rank: not measured < not reproduced < direction only < reproduced."""
    return -1 if verdict == UNMEASURED else _STRENGTH[verdict]


def _weakest(verdicts: list[str]) -> str:
    return min(verdicts, key=_STRENGTH.__getitem__) if verdicts else UNMEASURED


def top_speed_stat(speeds, tolerance):
    """The bootstrap statistic of SpeedTest.packed() resamples: (B, R, S, 2) -> (B,) top speeds."""
    return lambda x: top_speed(x[..., 0], x[..., 1] > 0.5, speeds, tolerance)


def matched_cot_stat(x: np.ndarray) -> np.ndarray:
    """(B, R, M) COT at the matched speeds -> (B,): the mean over speeds of the mean over robots."""
    return np.mean(nanmean(x, axis=1), axis=-1)


# ------------------------------------------------------------------------------------------ claims

@register
def faster(r: StudyResults) -> Verdict:
    v = Verdict("top speed", "Bennett is faster than planar on flat ground walking forward (0.85 vs 0.71 m/s, "
                "+20%), judged on top speed", "0.85 vs 0.71 m/s")
    b, p = r.speed("bennett", "forward"), r.speed("planar", "forward")
    if not (b and p):
        return replace(v, detail="needs the forward capability test (top speed) of bennett and planar")
    stat = top_speed_stat(b[0].speeds, b[0].tolerance)
    ib, ip, d = _pair(r, "top speed forward", [t.packed() for t in b], [t.packed() for t in p], stat)
    gain = ib.mean / ip.mean - 1.0 if ip.mean > 0 else math.nan
    verdict = (REPRODUCED if d.lo > 0 and gain >= SPEED_GAIN_BOUND else DIRECTION if d.lo > 0 else NOT)
    return replace(v, measured=f"{fmt(ib, ' m/s', 1)} vs {fmt(ip, ' m/s', 1)} ({'+' if gain >= 0 else ''}{pct(gain)})",
                   verdict=verdict, detail=f"top speed difference {_ci(d, ' m/s')}",
                   holds=(f"bennett {k_of(d.per_policy, lambda x: x > 0)}",
                          f"planar {k_of(ip.per_policy, lambda x: x < ib.mean)}"))


@register
def forward_time(r: StudyResults) -> Verdict:
    v = Verdict("forward completion time", "Forward completion time: Bennett < planar < spherical "
                "(35.45 / 38.28 / 44.91 s)", "35.45 / 38.28 / 44.91 s")
    runs = {lb: r.course(lb, "forward") for lb in ("bennett", "planar", "spherical")}
    if not all(runs.values()):
        return replace(v, detail="needs forward runs of all three limbs")
    t = {lb: [x.time for x in rs] for lb, rs in runs.items()}
    ib, ip, d1 = _pair(r, "forward time b-p", t["bennett"], t["planar"])
    _, isph, d2 = _pair(r, "forward time p-s", t["planar"], t["spherical"])
    if not (ib.measured and ip.measured and isph.measured):
        return replace(v, detail="needs completed forward robots of all three limbs")
    ok = d1.hi < 0 and d2.hi < 0
    return replace(v, measured=" / ".join(fmt(x, " s", 1) for x in (ib, ip, isph)), verdict=REPRODUCED if ok else NOT,
                   detail=f"bennett - planar {_ci(d1, ' s', 1)}; planar - spherical {_ci(d2, ' s', 1)}",
                   holds=(f"bennett {k_of(d1.per_policy, lambda x: x < 0)}",
                          f"planar {k_of(d2.per_policy, lambda x: x < 0)}"))


def _saving(r: StudyResults, key: str, a, b, stat=robot_mean, digits: int = 0) -> tuple[str, str, str]:
    """(verdict, text, holds) of Bennett's figure against planar's: less, and by at least 22%; holds: for
    how many policies of each limb the ordering holds against the other limb's mean."""
    ia, ib, d = _pair(r, key, a, b, stat)
    if not (ia.measured and ib.measured):
        return UNMEASURED, "n/a", ""
    s = 1.0 - ia.mean / ib.mean
    verdict = (REPRODUCED if d.hi < 0 and s >= PAPER["headline_saving"] else DIRECTION if d.hi < 0 else NOT)
    more = f"{pct(s)} less" if s >= 0 else f"{pct(-s)} *more*"
    holds = f"bennett {k_of(d.per_policy, lambda x: x < 0)}, planar {k_of(ib.per_policy, lambda x: x > ia.mean)}"
    return verdict, f"{more} (Bennett {fmt(ia, '', digits)}, planar {fmt(ib, '', digits)})", holds


def _energy(direction: str) -> Callable[[StudyResults], Verdict]:
    def energy_saving(r: StudyResults) -> Verdict:
        paper = PAPER["energy_saving"][direction]
        v = Verdict(f"energy saving {direction}", f"Bennett needs at least 22% less mechanical energy than planar "
                    f"walking {direction} (paper: {pct(paper)} on the course)", pct(paper))
        parts, texts, holds = [], [], []
        b, p = r.course("bennett", direction), r.course("planar", direction)
        if b and p:
            verdict, text, held = _saving(r, f"course energy {direction}", [x.energy for x in b], [x.energy for x in p])
            if verdict != UNMEASURED:
                parts.append(verdict)
                texts.append(f"course energy: {text}")
                holds.append(f"{held} on the course")
        b, p = r.speed("bennett", direction), r.speed("planar", direction)
        if b and p:
            verdict, text, held = _saving(r, f"matched COT {direction}", [t.matched_cot() for t in b],
                                          [t.matched_cot() for t in p], matched_cot_stat, 3)
            if verdict != UNMEASURED:
                parts.append(verdict)
                speeds = "/".join(f"{x:g}" for x in b[0].matched)
                texts.append(f"COT at {speeds} m/s: {text}")
                holds.append(f"{held} at matched speeds")
        if not parts:
            return replace(v, detail=f"needs completed {direction} course runs or {direction} capability tests "
                                     "of bennett and planar")
        return replace(v, measured="; ".join(texts), verdict=_weakest(parts), holds=tuple(holds),
                       detail="verdict: the weaker of " + " and ".join(t.split(":")[0] for t in texts))

    energy_saving.__name__ = f"energy_saving_{direction}"
    return energy_saving


register(_energy("forward"))
register(_energy("sideways"))


@register
def lowest_cot(r: StudyResults) -> Verdict:
    v = Verdict("lowest COT", "Bennett has the lowest COT on every block, forward and sideways", "Fig. 4F")
    worse, checked, per_policy = [], 0, []
    for direction in ("forward", "sideways"):
        b = r.course("bennett", direction)
        for other in ("planar", "spherical"):
            o = r.course(other, direction)
            if not (b and o):
                continue
            for name in r.block_names:
                ib, io, d = _pair(r, f"block COT {direction} {name} {other}", [x.block_cot[name] for x in b],
                                  [x.block_cot[name] for x in o])
                if not (ib.measured and io.measured):
                    continue
                checked += 1
                per_policy.append(d.per_policy)
                if not d.hi < 0:
                    worse.append(f"{direction} {name} vs {other} ({ib.mean:.3g} vs {io.mean:.3g}, "
                                 f"difference CI [{d.lo:.3g}, {d.hi:.3g}])")
    if not checked:
        return replace(v, detail="needs course runs of bennett and another limb")
    k = len(per_policy[0])
    lowest = sum(1 for i in range(k) if all(math.isfinite(c[i]) and c[i] < 0 for c in per_policy))
    return replace(v, measured=f"{checked - len(worse)} of {checked} block comparisons lower", verdict=NOT if worse
                   else REPRODUCED, detail="; ".join(worse) if worse else "lower in every comparison with data",
                   holds=(f"bennett {lowest} of {k}",))


COMPLETES = (("bennett", ("forward", "sideways")), ("planar", ("forward", "sideways")), ("spherical", ("forward",)))


@register
def completion(r: StudyResults) -> Verdict:
    v = Verdict("completion", "All Bennett and planar robots complete the course forward and sideways; all "
                f"spherical robots complete it forward (judged: mean completion over policies >= "
                f"{COMPLETION_BOUND:.0%})", "30/30 each")
    parts, misses, holds, ok = [], [], [], True
    for limb, dirs in COMPLETES:
        rates = {}
        for d in dirs:
            runs = r.course(limb, d)
            if not runs:
                continue
            iv = limb_interval([x.completed.astype(float) for x in runs], f"completion {limb} {d}", draws=r.draws,
                               seed=r.boot_seed)
            rates[d] = iv.per_policy
            parts.append(f"{limb} {d} {pct(iv.mean)} [{pct(iv.lo)}, {pct(iv.hi)}]")
            ok = ok and iv.mean >= COMPLETION_BOUND
            misses += [f"{p.name} {d} {pct(x)} ({100 * (COMPLETION_BOUND - x):.0f} pp short)"
                       for p, x in zip(r.limb(limb), iv.per_policy, strict=True) if x < COMPLETION_BOUND]
        if rates:
            k = len(r.limb(limb))
            good = sum(1 for i in range(k) if all(per[i] >= COMPLETION_BOUND for per in rates.values()))
            holds.append(f"{limb} {good} of {k}")
    if not parts:
        return replace(v, detail="needs course runs of bennett, planar or spherical")
    return replace(v, measured=", ".join(parts), verdict=REPRODUCED if ok else NOT, holds=tuple(holds),
                   detail=(f"policies under {COMPLETION_BOUND:.0%}: " + "; ".join(misses)) if misses
                   else f"every policy completes at least {COMPLETION_BOUND:.0%}")


@register
def spherical_slope(r: StudyResults) -> Verdict:
    v = Verdict("spherical fails the slope sideways", "Spherical robots walking sideways fail to climb the slope "
                f"(judged: at most {FAIL_BOUND:.0%} cross it, fewer than Bennett's and planar's)", "0/30 cross the slope")
    slope = r.blocks_of("slope")
    s = r.course("spherical", "sideways")
    if not (s and slope):
        return replace(v, detail="needs a sideways spherical run on a course with a slope")
    crossed = [x.crossed[slope[0]].astype(float) for x in s]
    isph = limb_interval(crossed, "slope crossed spherical", draws=r.draws, seed=r.boot_seed)
    texts, contrasts = [f"spherical {pct(isph.mean)} [{pct(isph.lo)}, {pct(isph.hi)}] cross"], []
    for other in ("bennett", "planar"):
        o = r.course(other, "sideways")
        if o:
            _, io, d = _pair(r, f"slope crossed spherical-{other}", crossed, [x.crossed[slope[0]].astype(float) for x in o])
            contrasts.append(d.hi < 0)
            texts.append(f"{other} {pct(io.mean)}")
    fails = isph.mean <= FAIL_BOUND
    verdict = REPRODUCED if fails and contrasts and all(contrasts) else NOT
    detail = ("" if not fails else "no bennett or planar sideways run to contrast" if not contrasts else
              "" if all(contrasts) else "the other limbs do not cross significantly more, so the failure is no contrast")
    return replace(v, measured="; ".join(texts), verdict=verdict, detail=detail,
                   holds=(f"spherical {k_of(isph.per_policy, lambda x: x <= FAIL_BOUND)}",))


def claims_section(verdicts: list[Verdict], scope: str) -> list[str]:
    """The report's claims table, its details and a sentence in plain words; scope: what the intervals span."""
    lines = ["## The paper's claims", "",
             f"Limb figures are means over policies with 95% two-level bootstrap intervals ({scope}); an ordering "
             "holds when the interval of the difference excludes 0. \"holds for\": the policies of a limb for "
             "which the claim's ordering holds against the other limb's mean.", "",
             "| claim | paper | this run | holds for | verdict |", "|---|---|---|---|---|"]
    for c in verdicts:
        lines.append(f"| {c.claim} | {c.paper} | {c.measured} | {'; '.join(c.holds) or '-'} | **{c.verdict}** |")
    lines += ["", "Details:", ""] + [f"- {c.key}: {c.detail}" for c in verdicts if c.detail]
    rep = [c.key for c in verdicts if c.verdict == REPRODUCED]
    nrep = [c.key + (" - direction only" if c.verdict == DIRECTION else "") for c in verdicts
            if c.verdict in (NOT, DIRECTION)]
    unm = [c.key for c in verdicts if c.verdict == UNMEASURED]
    lines += ["", f"In plain words: this run reproduces {len(rep)} of the paper's {len(verdicts)} claims"
              + (f" ({'; '.join(rep)})" if rep else "") + ", and does not reproduce "
              + (f"{len(nrep)} ({'; '.join(nrep)})" if nrep else "any other")
              + (f"; {len(unm)} could not be measured in this run ({'; '.join(unm)})." if unm else "."), ""]
    return lines
