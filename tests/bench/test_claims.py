"""The claims registry on hand-made typed results: each claim's function reproduces, refuses or cannot
measure as its rule says, and says for how many policies of each limb it holds."""

import numpy as np

from linkforge.bench.claims import CLAIMS, DIRECTION, NOT, REPRODUCED, UNMEASURED, judge
from linkforge.bench.policy_results import CourseRun, PolicyResult, SpeedTest, StudyResults

BLOCKS = ("flat_1", "flat_2", "slope", "rough_slope")
KINDS = ("flat", "flat", "slope", "rough_slope")
SPEEDS = (0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0)
R = 6


def _noisy(value, rng, rel=0.01):
    return value * (1 + rel * rng.standard_normal(R))


def course(rng, done=1.0, time=30.0, energy=1000.0, cot=2.0, slope=1.0) -> CourseRun:
    completed = np.arange(R) < round(done * R)
    crossed = {b: np.ones(R, bool) for b in BLOCKS} | {"slope": np.arange(R) < round(slope * R)}
    return CourseRun(completed, np.where(completed, _noisy(time, rng), np.nan),
                     np.where(completed, _noisy(energy, rng), np.nan), np.where(completed, cot, np.nan),
                     np.full(R, 1.0), crossed, {b: np.where(crossed[b], _noisy(cot, rng), np.nan) for b in BLOCKS})


def speed(rng, top=1.2, cot=2.0) -> SpeedTest:
    sp = np.array(SPEEDS)
    v = np.where(sp <= top + 1e-9, sp, 0.5 * sp)[None, :] * (1 + 0.01 * rng.standard_normal((R, len(sp))))
    return SpeedTest(SPEEDS, v, np.zeros((R, len(sp)), bool), np.full((R, len(sp)), cot) * (1 + 0.01 * v), 0.1,
                     (0.4, 0.6, 0.8, 1.0))


def study(limbs: dict, k=3) -> StudyResults:
    """limbs: {limb: {"course": {direction: kwargs or [kwargs per policy]}, "speed": {direction: kwargs}}}."""
    rng = np.random.default_rng(0)

    def each(x, i):
        return x[i] if isinstance(x, list) else x

    pol = {lb: [PolicyResult(lb, f"{lb}_seed{i}", i,
                             {d: course(rng, **each(kw, i)) for d, kw in spec.get("course", {}).items()},
                             capability={d: speed(rng, **each(kw, i)) for d, kw in spec.get("speed", {}).items()})
                for i in range(k)] for lb, spec in limbs.items()}
    return StudyResults(pol, BLOCKS, KINDS, draws=500)


BOTH = ("forward", "sideways")
PAPER_LIKE = {
    "bennett": {"course": {d: {"time": 30.0, "energy": 700.0, "cot": 1.5} for d in BOTH},
                "speed": {d: {"top": 1.6, "cot": 1.0} for d in BOTH}},
    "planar": {"course": {d: {"time": 36.0, "energy": 1000.0, "cot": 2.0} for d in BOTH},
               "speed": {d: {"top": 1.2, "cot": 1.5} for d in BOTH}},
    "spherical": {"course": {"forward": {"time": 44.0, "energy": 1100.0, "cot": 2.5},
                             "sideways": {"time": 44.0, "energy": 1100.0, "cot": 2.5, "slope": 0.0, "done": 0.0}}},
}


def _by_key(res):
    return {v.key: v for v in judge(res)}


def test_the_registry_holds_the_papers_seven_claims_in_order():
    assert [fn.__name__ for fn in CLAIMS] == ["faster", "forward_time", "energy_saving_forward",
                                              "energy_saving_sideways", "lowest_cot", "completion", "spherical_slope"]


def test_a_paper_like_study_reproduces_every_claim_for_every_policy():
    v = _by_key(study(PAPER_LIKE))
    assert {k: x.verdict for k, x in v.items()} == dict.fromkeys(v, REPRODUCED)
    assert v["top speed"].holds == ("bennett 3 of 3", "planar 3 of 3") and "+33.3%" in v["top speed"].measured
    assert v["energy saving forward"].holds == ("bennett 3 of 3, planar 3 of 3 on the course",
                                                "bennett 3 of 3, planar 3 of 3 at matched speeds")
    assert v["completion"].holds == ("bennett 3 of 3", "planar 3 of 3", "spherical 3 of 3")
    assert v["spherical fails the slope sideways"].holds == ("spherical 3 of 3",)
    assert "K=3" in v["forward completion time"].measured  # the spread over policies is shown


def test_nothing_is_measured_without_runs():
    v = judge(study({"bennett": {}}))
    assert [x.verdict for x in v] == [UNMEASURED] * 7 and all(x.detail.startswith("needs") for x in v)


def test_sizes_and_orderings():
    spec = {**PAPER_LIKE, "bennett": {"course": PAPER_LIKE["bennett"]["course"],
                                      "speed": {d: {"top": 1.6, "cot": 1.6} for d in BOTH}},
            "planar": {**PAPER_LIKE["planar"], "speed": {d: {"top": 1.4, "cot": 1.5} for d in BOTH}}}
    v = _by_key(study(spec))
    assert v["top speed"].verdict == DIRECTION  # faster for every draw, by 14% (< the 15% of "20% faster")
    spec["bennett"]["speed"] = {d: {"top": 1.4, "cot": 1.6} for d in BOTH}
    v = _by_key(study(spec))
    assert v["top speed"].verdict == NOT and v["top speed"].holds == ("bennett 0 of 3", "planar 0 of 3")
    # the course saves 30% but at matched speeds Bennett costs more: the energy verdict is the weaker one
    assert v["energy saving forward"].verdict == NOT
    assert v["energy saving forward"].holds == ("bennett 3 of 3, planar 3 of 3 on the course",
                                                "bennett 0 of 3, planar 0 of 3 at matched speeds")
    m = v["energy saving forward"].measured
    assert m.startswith("course energy: 30.") and "COT at 0.4/0.6/0.8/1 m/s: 6.7% *more*" in m


def test_one_slow_policy_breaks_the_top_speed_ordering_across_policies():
    """Two Bennett policies far faster, one slower than planar: the interval over policies spans 0."""
    spec = {**PAPER_LIKE, "bennett": {"speed": {"forward": [{"top": 2.0}, {"top": 2.0}, {"top": 0.8}]}}}
    v = _by_key(study(spec))
    assert v["top speed"].verdict == NOT and v["top speed"].holds == ("bennett 2 of 3", "planar 3 of 3")


def test_completion_names_the_policies_that_miss_and_by_how_much():
    for last, verdict in ((5 / 6, REPRODUCED), (4 / 6, NOT)):  # planar forward: mean 94% or 89% over policies
        spec = {**PAPER_LIKE, "planar": {"course": {"forward": [{}, {}, {"done": last}], "sideways": {}}}}
        v = _by_key(study(spec))["completion"]
        assert v.verdict == verdict and "planar 2 of 3" in v.holds
        short = round(100 * (0.9 - last))
        assert v.detail == f"policies under 90%: planar_seed2 forward {100 * last:.1f}% ({short} pp short)"


def test_the_spherical_slope_failure_needs_a_contrast():
    spec = {lb: {"course": {"sideways": {"slope": 0.0}}} for lb in ("bennett", "planar", "spherical")}
    v = _by_key(study(spec))["spherical fails the slope sideways"]
    assert v.verdict == NOT and "no contrast" in v.detail
    spec["spherical"]["course"]["sideways"] = [{"slope": 0.0}, {"slope": 0.0}, {"slope": 0.5}]
    v = _by_key(study(spec | {"bennett": {"course": {"sideways": {}}}}))["spherical fails the slope sideways"]
    assert v.verdict == NOT and v.holds == ("spherical 2 of 3",)  # 17% of its robots cross: more than 10%


def test_lowest_cot_names_the_blocks_where_bennett_is_not_lowest():
    spec = {**PAPER_LIKE, "planar": {"course": {"forward": {"cot": 1.2}, "sideways": {}}}}
    v = _by_key(study(spec))["lowest COT"]
    assert v.verdict == NOT and v.measured == "11 of 15 block comparisons lower" and v.holds == ("bennett 0 of 3",)
    assert v.detail.count("forward") == 4 and "vs planar" in v.detail
