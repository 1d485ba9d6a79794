"""The rough fine-tune's cost: wall time of a study's rough fine-tunes against what they complete on the
validation courses (the traverse course's layout with rough surfaces 7 and 8, never a benchmark's seed),
beside a reference study read from git (by default the study committed when the training-cost target
was set: two 400-iteration fine-tunes per limb from the shipped flat policies, the one completing more
on courses 7 and 8 chosen).

For every fine-tune of `--study` (a `linkforge study` folder): its final checkpoint runs both validation
courses in both directions (the study's own traverse settings: robots, time limit, speed, steering),
and its training wall time, iterations and robot-steps come from its status.json. The reference's
completions are its committed `select/<limb>/selection.json`, its wall times its fine-tunes'
status.json. Per limb it prints whether any (and how many) of the study's policies complete at least
as many validation robots as the reference's chosen policy, and the ratio of their fine-tune wall
times (the target: <= 0.5). Both studies' trainings ran two at a time on one thread each on the 2-core
machine; the reference's robot is the one of its commit (the leg before the paper's geometry).

    .venv/bin/python benchmarks/finetune.py --study examples/study [--reference 1ad343e:examples/study] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
REFERENCE = "1ad343e:examples/study"
COURSES = (7, 8)


def _git_json(rev_path: str) -> dict:
    out = subprocess.run(["git", "-C", str(REPO), "show", rev_path], check=True, capture_output=True, text=True)
    return json.loads(out.stdout)


def reference_rows(ref: str) -> list[dict]:
    """The reference study's fine-tunes: validation completions (its selection stage) and wall times."""
    rev, folder = ref.split(":", 1)
    study = _git_json(f"{rev}:{folder}/study.json")
    rows = []
    for limb in study["limbs"]:
        sel = _git_json(f"{rev}:{folder}/select/{limb}/selection.json")
        for c in sel["candidates"]:
            st = _git_json(f"{rev}:{folder}/{c['run']}/status.json")
            per = {d: sum(c["completed"][str(v)][d] for v in COURSES) for d in sel["directions"]}
            rows.append({"limb": limb, "policy": Path(c["run"]).name, "chosen": c["checkpoint"] == sel["chosen"],
                         "iterations": int(st["iteration"]), "steps": int(st["steps"]), "wall_min": st["wall_s"] / 60,
                         "completed": per, "total": sum(per.values()), "of": 2 * int(sel["robots"]) * len(per)})
    return rows


def study_rows(root: Path) -> list[dict]:
    """Every fine-tune of the study on the validation courses, measured now."""
    from linkforge.bench.selection import validation_runs
    from linkforge.bench.training_stages import finetune_run, policies_of

    cfg = json.loads((root / "study.json").read_text())
    dirs = list(cfg["traverse"]["directions"])
    of = 2 * int(cfg["traverse"]["robots"]) * len(dirs)
    rows = []
    with tempfile.TemporaryDirectory(prefix="finetune_validation_") as tmp:
        for limb in cfg["limbs"]:
            cands = validation_runs(root, cfg, limb, Path(tmp), COURSES, Path(tmp) / "cache", False,
                                    "benchmarks/finetune.py")
            for p, c in zip(policies_of(cfg, limb), cands, strict=True):
                done = {d: sum(c["completed"][str(v)][d] for v in COURSES) for d in dirs}
                st = json.loads((root / finetune_run(cfg, p).stage / "status.json").read_text())
                row = {"limb": p.limb, "policy": p.name, "iterations": int(st["iteration"]), "steps": int(st["steps"]),
                       "wall_min": st["wall_s"] / 60, "completed": done, "total": c["total"], "of": of}
                rows.append(row)
                print(f"  {p.name}: {row['completed']} of {row['of'] // len(dirs)} per direction, "
                      f"fine-tune {row['wall_min']:.1f} min", file=sys.stderr, flush=True)
    return rows


def _line(r: dict) -> str:
    c = " / ".join(str(r["completed"][d]) for d in ("forward", "sideways") if d in r["completed"])
    return (f"| {r['limb']} | {r['policy']}{' (chosen)' if r.get('chosen') else ''} | {r['iterations']} | "
            f"{r['steps'] / 1e6:.2f} M | {r['wall_min']:.1f} | {c} (of {r['of'] // 2} each) | {r['total']} |")


def verdicts(now: list[dict], ref: list[dict]) -> list[dict]:
    out = []
    for limb in dict.fromkeys(r["limb"] for r in now):
        mine = [r for r in now if r["limb"] == limb]
        theirs = [r for r in ref if r["limb"] == limb]
        chosen = next((r for r in theirs if r["chosen"]), None)
        if chosen is None:
            continue
        reach = [r for r in mine if r["total"] >= chosen["total"]]
        fastest = min(reach, key=lambda r: r["wall_min"]) if reach else None
        out.append({"limb": limb, "reference_total": chosen["total"], "reference_min": chosen["wall_min"],
                    "reached": len(reach), "of": len(mine), "min": fastest and fastest["wall_min"],
                    "ratio": fastest and fastest["wall_min"] / chosen["wall_min"]})
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--study", type=Path, default=REPO / "examples" / "study")
    ap.add_argument("--reference", default=REFERENCE, help="REV:FOLDER of a study committed with a selection stage")
    ap.add_argument("--json", type=Path, default=None)
    args = ap.parse_args(argv)
    ref = reference_rows(args.reference)
    now = study_rows(args.study)
    head = ("| limb | policy | fine-tune iterations | robot-steps | wall min | validation courses 7 + 8 forward / "
            "sideways | total |\n|---|---|---|---|---|---|---|")
    print(f"reference {args.reference}:\n{head}")
    print("\n".join(_line(r) for r in ref))
    print(f"\n{args.study.name} (validation courses run now):\n{head}")
    print("\n".join(_line(r) for r in now))
    ver = verdicts(now, ref)
    print("\nper limb: policies completing at least the reference's chosen total, and the fine-tune wall-time ratio "
          "(target <= 0.5):")
    for v in ver:
        tail = (f"fastest {v['min']:.1f} min against {v['reference_min']:.1f} min, ratio {v['ratio']:.2f}"
                if v["reached"] else f"not reached (reference {v['reference_min']:.1f} min)")
        print(f"  {v['limb']}: {v['reached']} of {v['of']} reach {v['reference_total']}; {tail}")
    if args.json:
        args.json.write_text(json.dumps({"reference": ref, "study": now, "verdicts": ver}, indent=1) + "\n")
    return ver


if __name__ == "__main__":
    main()
