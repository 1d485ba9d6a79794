"""Vectorized 4R loop solves per second on one core, against scipy.optimize.root.

linkforge: `solve_loop` on N input angles (singularity check and the closure residual included),
the paper's Bennett limb. scipy: `scipy.optimize.root(method="lm")` on the twelve loop-closure
equations (T1 T2 T3 T4 - I)[:3, :] in the unknowns theta2..theta4, one call per input angle, on a
sample of the same inputs (per-solve time extrapolated), started 0.2 rad from the answer. Both are
timed side by side in every repeat; the figures are medians, in process CPU time by default
(single-threaded, so one core; other processes on a shared machine do not count) and in wall
time. Run: `make bench` or `python benchmarks/solve.py [--n N] [--sample M] [--repeats R] [--clock wall]`.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS", "NUMEXPR_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import statistics  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from scipy.optimize import root  # noqa: E402

from linkforge.design import design  # noqa: E402
from linkforge.kinematics.loop import closure_residual, dh_rows, solve_loop  # noqa: E402


def pin_one_core() -> str:
    cpu = min(os.sched_getaffinity(0))
    os.sched_setaffinity(0, {cpu})
    return f"pinned to cpu {cpu}"


class Clock:
    """Wall-clock and CPU time of this (single-threaded) process for one timed block."""

    def __enter__(self):
        self.w, self.c = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc):
        self.wall, self.cpu = time.perf_counter() - self.w, time.process_time() - self.c


def input_angles(n: int, seed: int = 0) -> np.ndarray:
    t = np.random.default_rng(seed).uniform(0.0, 2 * np.pi, n)
    w = np.mod(t, np.pi)
    return np.where(np.minimum(w, np.pi - w) < 1e-3, t + 0.01, t)


def closure_equations(loop):
    a, al = dh_rows(loop)
    ca, sa = np.cos(al), np.sin(al)

    def T(i, th):
        c, s = np.cos(th), np.sin(th)
        return np.array([[c, -s * ca[i], s * sa[i], a[i] * c], [s, c * ca[i], -c * sa[i], a[i] * s],
                         [0.0, sa[i], ca[i], 0.0], [0.0, 0.0, 0.0, 1.0]])

    def f(x, t1):
        P = T(0, t1) @ T(1, x[0]) @ T(2, x[1]) @ T(3, x[2])
        return (P - np.eye(4))[:3, :].ravel()

    return f


def scipy_solves(loop, t1: np.ndarray, start: np.ndarray) -> tuple[Clock, np.ndarray, np.ndarray]:
    f = closure_equations(loop)
    out = np.empty((len(t1), 3))
    res = np.empty(len(t1))
    with Clock() as clk:
        for i, t in enumerate(t1):
            sol = root(f, start[i], args=(t,), method="lm", options={"xtol": 1e-13, "ftol": 1e-13})
            out[i] = sol.x
            res[i] = np.abs(sol.fun).max()
    return clk, out, res


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=2_000_000, help="input angles per linkforge solve")
    ap.add_argument("--sample", type=int, default=200, help="input angles per scipy repeat")
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--pin", action="store_true", help="pin the process to one CPU (default: one thread, unpinned)")
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu",
                    help="time for the last line: process CPU time (default; a shared machine's other load "
                         "does not count) or wall clock")
    args = ap.parse_args(argv)
    where = pin_one_core() if args.pin else "unpinned"
    loop = design().loop  # the paper's equilateral Bennett limb, a = b = 0.134 m, 45 / 135 deg
    t = input_angles(args.n)
    sample = t[: args.sample]
    exact = solve_loop(loop, sample).theta
    start = exact[:, 1:] + 0.2
    print(f"{loop.type} loop a = {loop.a:g} m, alpha = {np.degrees(loop.alpha):g} deg; "
          f"{args.n} inputs, scipy sample {args.sample}, {args.repeats} repeats, one thread, {where}")
    solve_loop(loop, t[:100_000])  # warm-up
    ours, theirs = [], []
    for _ in range(args.repeats):
        with Clock() as clk:
            sol = solve_loop(loop, t)
        ours.append(clk)
        sclk, x, res = scipy_solves(loop, sample, start)
        theirs.append(sclk)
    worst = float(sol.residual.max())
    agree = float(np.abs(np.angle(np.exp(1j * (x - exact[:, 1:])))).max())
    assert worst < 1e-9, worst
    assert agree < 1e-6, f"scipy converged elsewhere (max {agree:.2e} rad)"
    assert np.allclose(closure_residual(loop, sol.theta[:1000]), sol.residual[:1000], atol=1e-13)
    med = {}
    for clock in ("cpu", "wall"):
        o = [getattr(c, clock) for c in ours]
        s = [getattr(c, clock) / len(sample) for c in theirs]
        med[clock] = (args.n / statistics.median(o), statistics.median(s))
        print(f"[{clock:4}] linkforge solve_loop: median {statistics.median(o) * 1e3:.1f} ms per {args.n} "
              f"(min {min(o) * 1e3:.1f}, max {max(o) * 1e3:.1f}) = {med[clock][0]:.3g} configs/s; "
              f"scipy root: median {med[clock][1] * 1e6:.0f} us per solve; ratio {med[clock][0] * med[clock][1]:.0f}x")
    print(f"closure residual: linkforge worst {worst:.2e}; scipy worst {res.max():.2e}, "
          f"max |theta - closed form| {agree:.2e} rad")
    rate, per_scipy = med[args.clock]
    speedup = rate * per_scipy
    for kind in ("planar", "spherical"):
        lp = design(type=kind).loop
        solve_loop(lp, t[:100_000])
        times = []
        for _ in range(3):
            with Clock() as clk:
                solve_loop(lp, t)
            times.append(getattr(clk, args.clock))
        print(f"  {kind} loop: {args.n / statistics.median(times):.3g} configs/s ({args.clock})")
    print(f"solve: {rate:.0f} configs/s, {speedup:.0f}x faster than scipy root")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
