"""Typed results the claims are judged on: per policy, its robots on the course and in the capability test.

Built from the JSON the benchmarks write (traverse results.json, capability results.json); every
figure is a per-robot array, so the two-level bootstrap (linkforge.bench.bootstrap) can resample robots
within policies. NaN marks a robot a figure does not count (not completed, not crossed, fell).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class CourseRun:
    """One policy's robots on one course in one direction."""

    completed: np.ndarray  # (R,) bool
    time: np.ndarray  # (R,) s to the finish; NaN where not completed
    energy: np.ndarray  # (R,) J to the finish; NaN where not completed
    cot: np.ndarray  # (R,) over the course; NaN where not completed
    flat_speed: np.ndarray  # (R,) m/s over the flat blocks; NaN where a flat block was not crossed
    crossed: dict[str, np.ndarray]  # block -> (R,) bool
    block_cot: dict[str, np.ndarray]  # block -> (R,) COT inside the block; NaN where not crossed

    @property
    def robots(self) -> int:
        return int(self.completed.shape[0])


@dataclass(frozen=True)
class SpeedTest:
    """One policy's capability test in one direction: R robots at each commanded speed (different robots
    at each speed), measured over the window after the warm-up."""

    speeds: tuple[float, ...]  # commanded, m/s, ascending
    velocity: np.ndarray  # (R, S) mean velocity along the command; NaN where the robot fell
    fell: np.ndarray  # (R, S) bool: terminated during the warm-up or the window
    cot: np.ndarray  # (R, S) over the window; NaN where the robot fell
    tolerance: float  # a speed is tracked within this fraction
    matched: tuple[float, ...]  # the speeds COT is compared at

    def packed(self) -> np.ndarray:
        """(R, S, 2): velocity and fell per robot, the top speed's input to the bootstrap."""
        return np.stack([self.velocity, self.fell.astype(float)], axis=-1)

    def matched_cot(self) -> np.ndarray:
        """(R, M): the COT columns of the matched speeds."""
        cols = [self.speeds.index(v) for v in self.matched]
        return self.cot[:, cols]


@dataclass(frozen=True)
class PolicyResult:
    limb: str
    name: str  # its folder under train/ (and capability/, traverse/)
    seed: int | None  # training seed (None: not recorded, as in a traverse benchmark's results)
    course: dict[str, CourseRun]  # direction -> the study's course
    heldout: dict[int, dict[str, CourseRun]] = field(default_factory=dict)  # course seed -> direction -> run
    capability: dict[str, SpeedTest] = field(default_factory=dict)  # direction -> test


@dataclass(frozen=True)
class StudyResults:
    policies: dict[str, list[PolicyResult]]  # limb -> its K policies
    block_names: tuple[str, ...]
    block_kinds: tuple[str, ...]
    draws: int = 2000
    boot_seed: int = 0

    def limb(self, limb: str) -> list[PolicyResult]:
        return self.policies.get(limb, [])

    def course(self, limb: str, direction: str) -> list[CourseRun]:
        """The limb's policies' runs in that direction (empty when any policy lacks one)."""
        runs = [p.course.get(direction) for p in self.limb(limb)]
        return runs if runs and all(r is not None for r in runs) else []

    def speed(self, limb: str, direction: str) -> list[SpeedTest]:
        tests = [p.capability.get(direction) for p in self.limb(limb)]
        return tests if tests and all(t is not None for t in tests) else []

    def blocks_of(self, kind: str) -> list[str]:
        return [n for n, k in zip(self.block_names, self.block_kinds, strict=True) if k == kind]


def _nan(v) -> float:
    return np.nan if v is None else float(v)


def course_run(run: dict, flat_blocks: list[str]) -> CourseRun:
    """A CourseRun from one `runs` entry of a traverse results.json."""
    rs = run["robots"]
    done = np.array([bool(r["completed"]) for r in rs])

    def when_done(key):
        return np.array([_nan(r[key]) if r["completed"] else np.nan for r in rs])

    def flat_speed(r):
        bl = [r["blocks"][n] for n in flat_blocks]
        t = sum(b["time"] for b in bl)
        return sum(b["distance"] for b in bl) / t if bl and all(b["crossed"] for b in bl) and t > 0 else np.nan

    names = list(rs[0]["blocks"]) if rs else []
    crossed = {n: np.array([bool(r["blocks"][n]["crossed"]) for r in rs]) for n in names}
    block_cot = {n: np.array([_nan(r["blocks"][n]["cot"]) if r["blocks"][n]["crossed"] else np.nan for r in rs])
                 for n in names}
    return CourseRun(done, when_done("time"), when_done("energy"), when_done("cot"),
                     np.array([flat_speed(r) for r in rs]), crossed, block_cot)


def course_runs(results: dict, limb: str) -> dict[str, CourseRun]:
    """direction -> CourseRun of one limb in a traverse results.json."""
    c = results["course"]
    flats = [n for n, k in zip(c["block_names"], c["block_kinds"], strict=True) if k == "flat"]
    return {r["direction"]: course_run(r, flats) for r in results["runs"].values() if r["limb"] == limb}


def speed_tests(doc: dict) -> dict[str, SpeedTest]:
    """direction -> SpeedTest from a capability results.json."""
    m, out = doc["meta"], {}
    for d, t in doc["directions"].items():
        out[d] = SpeedTest(tuple(float(s) for s in m["speeds"]), np.array(t["velocity"], dtype=float),
                           np.array(t["fell"], dtype=bool), np.array(t["cot"], dtype=float), float(m["tolerance"]),
                           tuple(float(s) for s in m["matched_speeds"]))
    return out


def from_traverse(results: dict) -> StudyResults:
    """One traverse benchmark (one policy per limb) as StudyResults with K = 1 and no capability test."""
    c = results["course"]
    limbs = list(dict.fromkeys(r["limb"] for r in results["runs"].values()))
    pol = {lb: [PolicyResult(lb, lb, None, course_runs(results, lb))] for lb in limbs}
    return StudyResults(pol, tuple(c["block_names"]), tuple(c["block_kinds"]))
