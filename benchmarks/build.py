"""Full-robot STL build time, and the mesh work of a rebuild from a warm coacd cache.

full:   `linkforge.build.build(design, out, formats="stl")` end to end (mesh every part, checks,
        contact sweep, mass properties, primitives, STL files and plates), no coacd.
cached: `build_parts(design, collision="hulls")` with the coacd cache already warm (the first,
        cold run is timed once and reported, not counted): the mesh work of a second identical
        build that would otherwise spend tens of seconds in coacd.
Medians over --repeats runs for each limb type, in process CPU time (the build is single-threaded,
and on a shared machine other processes do not count; wall clock beside it). The last line reports
the slowest type: `build: <s> s full, <s> s cached`. Targets: < 5 s full, < 1 s cached.
Run: `make bench` or `python benchmarks/build.py [--repeats R] [--types bennett,planar,spherical]`.
"""

from __future__ import annotations

import argparse
import logging
import statistics
import tempfile
import time
from pathlib import Path

from linkforge.build import build
from linkforge.design import design
from linkforge.mesh import build_parts

TYPES = {"bennett": dict(type="bennett", alpha_deg=30.0), "planar": dict(type="planar"),
         "spherical": dict(type="spherical")}


def timed(fn, *args, **kwargs):
    w, c = time.perf_counter(), time.process_time()
    fn(*args, **kwargs)
    return time.perf_counter() - w, time.process_time() - c


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--types", default=",".join(TYPES))
    args = ap.parse_args()
    logging.basicConfig(level=logging.WARNING)
    worst_full = worst_cached = 0.0
    with tempfile.TemporaryDirectory(prefix="linkforge-bench-") as tmp:
        tmp = Path(tmp)
        cache = tmp / "cache"
        for name in args.types.split(","):
            d = design(**TYPES[name])
            build_parts(d)  # imports and first-call set-up are not part of a build
            full = [timed(build, d, tmp / f"{name}-{i}", formats="stl", cache_dir=cache) for i in range(args.repeats)]
            cold = timed(build_parts, d, cache_dir=cache, collision="hulls")
            cached = [timed(build_parts, d, cache_dir=cache, collision="hulls") for _ in range(args.repeats)]
            fw, fc = statistics.median(w for w, _ in full), statistics.median(c for _, c in full)
            cw, cc = statistics.median(w for w, _ in cached), statistics.median(c for _, c in cached)
            print(f"{name:>10}: full {fc:.2f} s (wall {fw:.2f} s), cached {cc:.2f} s (wall {cw:.2f} s), "
                  f"cold coacd build {cold[0]:.1f} s wall; CPU-time medians of {args.repeats}")
            worst_full, worst_cached = max(worst_full, fc), max(worst_cached, cc)
    print(f"build: {worst_full:.2f} s full, {worst_cached:.2f} s cached")


if __name__ == "__main__":
    main()
