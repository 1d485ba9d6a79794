"""Time to walk: wall-clock minutes of training until the flat-terrain policy's
mean forward speed at a 0.8 m/s command reaches 0.6 m/s with fewer than 5% falls.

Evaluates every checkpoint of a run (each records the training wall time it was written at) on
`--robots` robots for `--seconds` (fixed command, no noise, no randomization) and prints the table
and the first checkpoint that walks. Without --run it trains one first:

    .venv/bin/python benchmarks/train.py --run runs/bennett_flat
    .venv/bin/python benchmarks/train.py --limb bennett --out runs/ttw_bennett   # trains, then measures

Side by side with another commit (`--baseline REV`): for each limb of `--limbs`, the working tree's
code and REV's (checked out into a temporary git worktree) train from scratch at the same time, one
thread each, so both see the machine's load; then both runs are measured with the working tree's
evaluator and the ratio of their times to walk is printed:

    .venv/bin/python benchmarks/train.py --baseline HEAD~3 --limbs bennett,planar,spherical --out runs/ttw_vs

With `--all-cores` the two trees' runs take turns instead, each alone on every core (`--threads 0`, what
`linkforge train` does by default), the baseline's first for each limb:

    .venv/bin/python benchmarks/train.py --baseline HEAD~1 --all-cores --limbs bennett,planar,spherical --iterations 170
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

import torch

from linkforge.rl.evaluate import evaluate
from linkforge.rl.policy import actor_from_checkpoint, make_eval_env

SPEED, TARGET, MAX_FALLS = 0.8, 0.6, 0.05


def measure(run: Path, robots: int, seconds: float, every: int = 1, stop_at_first: bool = False,
            from_iter: int = 0) -> list[dict]:
    cks = sorted((run / "checkpoints").glob("model_*.pt"), key=lambda p: int(p.stem.split("_")[1]))
    cks = [c for c in cks if int(c.stem.split("_")[1]) >= from_iter]
    cks = cks[::every] if every > 1 else cks
    rows, env = [], None
    for ck in cks:
        d = torch.load(ck, map_location="cpu", weights_only=False)
        if env is None:
            env = make_eval_env(d["env_cfg"], num_envs=robots, command=(SPEED, 0.0, 0.0))
        net = actor_from_checkpoint(d).as_jit()
        env.reset()
        env.unstable_count = 0

        def policy(obs, net=net):
            with torch.inference_mode():
                return net(obs["policy"])

        r = evaluate(policy, env, seconds=seconds, warmup_s=2.0)
        row = {"checkpoint": ck.name, "iteration": int(d["iter"]), "wall_min": float(d.get("wall", 0.0)) / 60,
               "steps": int(d.get("total_steps", 0)), "forward_speed": r["mean_forward_speed"],
               "fall_fraction": r["fall_fraction"], "energy_J": r["energy_J"]}
        row["walks"] = row["forward_speed"] >= TARGET and row["fall_fraction"] < MAX_FALLS
        rows.append(row)
        print(f"{row['checkpoint']:>16} it {row['iteration']:>4}  {row['wall_min']:6.1f} min  {row['steps'] / 1e6:5.2f} M steps  "
              f"vx {row['forward_speed']:+.3f} m/s  falls {100 * row['fall_fraction']:5.1f}%  "
              f"{'WALKS' if row['walks'] else ''}", flush=True)
        if stop_at_first and row["walks"]:
            break
    if env is not None:
        env.close()
    return rows


def first_walk(rows: list[dict]) -> dict | None:
    return next((r for r in rows if r["walks"]), None)


def _train_cmd(python: str, limb: str, iterations: int, out: Path, threads: int) -> list[str]:
    return [python, "-m", "linkforge.cli", "train", "--limb", limb, "--terrain", "flat", "--iterations", str(iterations),
            "--threads", str(threads), "--out", str(out), "--quiet"]


def side_by_side(baseline: str, limbs: list[str], out: Path, iterations: int, robots: int, seconds: float,
                 all_cores: bool = False) -> list[dict]:
    """Each limb trained by this tree and by `baseline` at once (one thread each), or one after the other on
    every core (all_cores), then measured alike."""
    import os
    import tempfile

    repo = Path(__file__).resolve().parents[1]
    rows = []
    with tempfile.TemporaryDirectory(prefix="ttw_baseline_") as tmp:
        wt = Path(tmp) / "tree"
        subprocess.run(["git", "-C", str(repo), "worktree", "add", "--detach", str(wt), baseline], check=True,
                       capture_output=True)
        try:
            for limb in limbs:
                runs = {f"baseline {baseline}": (wt, out / f"{limb}_baseline"), "this tree": (repo, out / f"{limb}_this")}
                procs = []
                for tree, run in runs.values():
                    procs.append(subprocess.Popen(_train_cmd(sys.executable, limb, iterations, run.absolute(),
                                                             0 if all_cores else 1),
                                                  cwd=tree, env=dict(os.environ, PYTHONPATH=str(tree))))
                    if all_cores and procs[-1].wait():
                        raise SystemExit(f"a training of {limb} failed")
                if any(p.wait() for p in procs):
                    raise SystemExit(f"a training of {limb} failed")
                walk = {name: first_walk(measure(run, robots, seconds)) for name, (_, run) in runs.items()}
                a, b = walk["this tree"], walk[f"baseline {baseline}"]
                row = {"limb": limb, "this_min": a and a["wall_min"], "baseline_min": b and b["wall_min"],
                       "this_iteration": a and a["iteration"], "baseline_iteration": b and b["iteration"]}
                rows.append(row)
        finally:
            subprocess.run(["git", "-C", str(repo), "worktree", "remove", "--force", str(wt)], check=False)
    how = "one run at a time on every core" if all_cores else "one thread per run, side by side"
    print(f"\ntime to walk, {how}, against {baseline}:")
    print("| limb | this tree (min, iteration) | baseline (min, iteration) | ratio |\n|---|---|---|---|")
    for r in rows:
        ratio = (f"{r['this_min'] / r['baseline_min']:.2f}" if r["this_min"] and r["baseline_min"] else "n/a")
        fmt = lambda m, i: "not reached" if m is None else f"{m:.1f} ({i})"  # noqa: E731
        print(f"| {r['limb']} | {fmt(r['this_min'], r['this_iteration'])} | "
              f"{fmt(r['baseline_min'], r['baseline_iteration'])} | {ratio} |")
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--run", type=Path, default=None, help="An existing run directory to measure.")
    ap.add_argument("--limb", default="bennett")
    ap.add_argument("--out", type=Path, default=Path("runs/ttw_bennett"))
    ap.add_argument("--iterations", type=int, default=400)
    ap.add_argument("--robots", type=int, default=64)
    ap.add_argument("--seconds", type=float, default=8.0)
    ap.add_argument("--every", type=int, default=1, help="Measure every n-th checkpoint.")
    ap.add_argument("--first", action="store_true", help="Stop at the first checkpoint that walks.")
    ap.add_argument("--from-iter", type=int, default=0, help="Skip checkpoints before this iteration.")
    ap.add_argument("--json", type=Path, default=None)
    ap.add_argument("--baseline", default=None, help="A git revision to train side by side with (see above).")
    ap.add_argument("--limbs", default="bennett", help="Limbs of --baseline, comma-separated.")
    ap.add_argument("--all-cores", action="store_true",
                    help="--baseline: the two runs take turns, each on every core, instead of one thread each at once.")
    args = ap.parse_args(argv)
    if args.baseline:
        rows = side_by_side(args.baseline, args.limbs.split(","), args.out, args.iterations, args.robots, args.seconds,
                            args.all_cores)
        if args.json:
            args.json.write_text(json.dumps(rows, indent=1) + "\n")
        return rows
    run = args.run
    if run is None:
        run = args.out
        subprocess.run([sys.executable, "-m", "linkforge.cli", "train", "--limb", args.limb, "--terrain", "flat",
                        "--iterations", str(args.iterations), "--out", str(run), "--quiet"], check=True)
    rows = measure(run, args.robots, args.seconds, args.every, args.first, args.from_iter)
    first = first_walk(rows)
    if first:
        print(f"time to walk: {first['wall_min']:.1f} min of training ({first['steps'] / 1e6:.2f} M robot-steps, "
              f"{first['checkpoint']}): {first['forward_speed']:.2f} m/s at a {SPEED} m/s command, "
              f"{100 * first['fall_fraction']:.1f}% falls")
    else:
        best = max(rows, key=lambda r: r["forward_speed"]) if rows else None
        print("time to walk: not reached" + (f"; best {best['forward_speed']:.2f} m/s ({best['checkpoint']}, "
                                             f"{100 * best['fall_fraction']:.1f}% falls)" if best else ""))
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")
    return rows


if __name__ == "__main__":
    main()
