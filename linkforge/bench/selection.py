"""A best-of-K deployable policy per limb, chosen on validation courses held out from the benchmark.

The study's verdicts use all K policies of a limb (linkforge.bench.claims) and none is chosen for
them. For deployment one policy is still wanted: with `select.enabled`, stage `select/<limb>` runs every
policy of the limb on the validation courses (the traverse course's layout with rough surfaces,
`select.course_seeds`, that the benchmark never reports, so the course and its held-out seeds stay
unseen by the choice), keeps the one completing the most robots (a tie goes to the lower seed) and
exports it to `select/<limb>/policy/` (`linkforge export-policy`). The report lists it apart from the
verdicts. One PPO run is one draw: the choice is a best-of-K, not the limb's typical policy.

Stage `select/<limb>` writes `select/<limb>/selection.json`, one traverse benchmark per policy and
validation course (`select/<limb>/<policy>_course<N>/`) and the exported policy.
"""

from __future__ import annotations

import json
from pathlib import Path

from linkforge.bench.stages import Stage, hash_outputs
from linkforge.export.writer import write_atomic


def choose(scores: list[int]) -> int:
    """The index of the candidate with the most completions; the first (lowest seed) of a tie."""
    return max(range(len(scores)), key=lambda i: (scores[i], -i))


def validation_runs(root: Path, cfg: dict, limb: str, out: Path, course_seeds, cache_dir: Path, plots: bool,
                    command_line: str) -> list[dict]:
    """Every policy of the limb (its checkpoint under the study folder `root`) on every course of `course_seeds`
    with the study's traverse settings, each benchmark written to `out/<policy>_course<N>/`: its completions
    per course and direction."""
    from linkforge.bench.steering import HEADING_GAIN
    from linkforge.bench.training_stages import policies_of, policy_checkpoint
    from linkforge.bench.traverse import run_traverse

    tv = cfg["traverse"]
    cands = []
    for p in policies_of(cfg, limb):
        done = {}
        for v in course_seeds:
            res = run_traverse(limbs=[limb], policies={limb: root / policy_checkpoint(cfg, p)},
                               robots=int(tv["robots"]), directions=list(tv["directions"]), seed=int(cfg["seed"]),
                               out=out / f"{p.name}_course{v}", time_limit=float(tv["time_limit"]),
                               command_speed=float(tv["speed"]), stall_time=float(tv.get("stall_time", 20.0)),
                               course_seed=int(v), heading_gain=float(tv.get("heading_gain", HEADING_GAIN)),
                               force=True, command_line=command_line, cache_dir=cache_dir, plots=plots)
            done[str(v)] = {d: res["runs"][f"{limb}/{d}"]["summary"]["completed"] for d in tv["directions"]}
        cands.append({"policy": p.name, "training_seed": p.seed, "checkpoint": policy_checkpoint(cfg, p),
                      "completed": done, "total": sum(n for per in done.values() for n in per.values())})
    return cands


def _validation_runs(root: Path, cfg: dict, limb: str, folder: str) -> list[dict]:
    """The selection stage's runs: the study's validation courses, written under its folder."""
    from linkforge.bench.presets import traverse_plots

    return validation_runs(root, cfg, limb, root / folder, cfg["select"]["course_seeds"], root / "cache",
                           traverse_plots(cfg["traverse"]), "linkforge study (select)")


def selection_stage(root: Path, cfg: dict, limb: str) -> Stage:
    """select/<limb>: every policy on every validation course, both of the study's directions; the best
    exported to select/<limb>/policy/."""
    from linkforge.bench.training_stages import policies_of, policy_checkpoint

    tv = cfg["traverse"]
    folder = f"select/{limb}"

    def inputs():
        from linkforge import __version__

        bench = {k: tv[k] for k in ("robots", "directions", "time_limit", "speed", "stall_time", "heading_gain")
                 if k in tv}
        return {"bench": bench, "course_seeds": cfg["select"]["course_seeds"], "seed": cfg["seed"],
                "version": __version__, "policies": {p.name: hash_outputs(root, [policy_checkpoint(cfg, p)])
                                                     for p in policies_of(cfg, limb)}}

    def run():
        from linkforge.export.writer import atomic_output_dir
        from linkforge.rl.export import export_policy
        from linkforge.terrain.course import COURSE_SEED

        cands = _validation_runs(root, cfg, limb, folder)
        best = cands[choose([c["total"] for c in cands])]
        with atomic_output_dir(root / folder / "policy", force=True) as tmp:
            export_policy(root / best["checkpoint"], tmp)
        doc = {"limb": limb, "course_seeds": cfg["select"]["course_seeds"], "robots": int(tv["robots"]),
               "directions": list(tv["directions"]), "benchmark_course_seed": int(tv.get("course_seed", COURSE_SEED)),
               "candidates": cands, "chosen": best["checkpoint"], "exported": f"{folder}/policy",
               "rule": "most robots completed over the validation courses and directions; a tie goes to the lower "
                       "training seed"}
        write_atomic(root / folder / "selection.json", json.dumps(doc, indent=1) + "\n")

    return Stage(folder, inputs, [f"{folder}/selection.json", f"{folder}/policy"], run)


def selection_table(root: Path, cfg: dict) -> list[str]:
    """The report's account of each limb's best-of-K export: every policy's validation completions."""
    docs = [json.loads(f.read_text()) for limb in cfg["limbs"]
            if (f := Path(root) / "select" / limb / "selection.json").is_file()]
    if not cfg["select"]["enabled"] or not docs:
        return []
    d0 = docs[0]
    cols = [f"course {v} {d}" for v in d0["course_seeds"] for d in d0["directions"]]
    lines = ["## Best-of-K deployable policy (not used for any verdict)", "",
             f"Every policy of a limb on validation courses {', '.join(str(v) for v in d0['course_seeds'])} (the "
             f"course's layout with rough surfaces the benchmark never reports; {d0['robots']} robots per direction); "
             "the one completing the most is exported to `select/<limb>/policy/` for deployment, a tie going to the "
             "lower seed. A best-of-K is not the limb's typical policy: the verdicts use all K.", "",
             "| limb | policy | training seed | " + " | ".join(cols) + " | total | exported |",
             "|---|---|---|" + "---|" * (len(cols) + 2)]
    for d in docs:
        n = d["robots"]
        for c in d["candidates"]:
            cells = [f"{c['completed'][str(v)][di]}/{n}" for v in d["course_seeds"] for di in d["directions"]]
            lines.append(f"| {d['limb']} | `{c['policy']}` | {c['training_seed']} | " + " | ".join(cells)
                         + f" | {c['total']} | {'yes' if c['checkpoint'] == d['chosen'] else ''} |")
    return lines + [""]
