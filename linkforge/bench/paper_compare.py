"""The paper's claims under several study folders side by side: the controlled study, the repository's set-up
(linkforge.bench.paper_setup) and each of its choices alone; and, for every claim that appears under the set-up
and not under the controlled study, the verdict each single choice gives it.

A claim "appears" under a study when its verdict there is "reproduced" or "direction only" and is stronger than
the controlled study's. Every study is judged on Bennett and planar only (the repository has no spherical model),
so a controlled study of three limbs is judged as its Bennett and planar policies.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from linkforge.bench.capability import top_speed
from linkforge.bench.claims import DIRECTION, REPRODUCED, UNMEASURED, Verdict, judge, strength
from linkforge.bench.errors import BenchError
from linkforge.bench.paper_setup import CHOICES, LIMBS, NAME
from linkforge.bench.policy_results import StudyResults
from linkforge.paths import shown

CONTROLLED = "controlled"
SHOWN = (REPRODUCED, DIRECTION)


def study_results(root: Path, limbs=LIMBS) -> StudyResults:
    """A study folder's per-policy results, its policies of `limbs` only."""
    from linkforge.bench.policy_report import load_results

    f = Path(root) / "study.json"
    if not f.is_file():
        raise BenchError(f"{str(root)!r} is not a study folder: it has no study.json (run `linkforge study` first)")
    try:
        cfg = json.loads(f.read_text())
        cfg = {**cfg, "limbs": [lb for lb in cfg["limbs"] if lb in limbs]}
    except (ValueError, KeyError, TypeError) as exc:
        raise BenchError(f"{str(f)!r} is not a study's config: {exc}") from None
    return load_results(Path(root), cfg)


def walking_rows(name: str, res: StudyResults) -> list[str]:
    """Per limb: each policy's forward top speed on flat ground and forward completion of the course (a claim
    about a limb whose policies do not walk says nothing about its morphology)."""
    rows = []
    for limb in res.policies:
        tops = [float(top_speed(t.velocity, t.fell, t.speeds, t.tolerance)) for t in res.speed(limb, "forward")]
        done = [float(np.mean(r.completed)) for r in res.course(limb, "forward")]
        rows.append(f"| {name} | {limb} | {', '.join(f'{x:.1f}' for x in tops) or 'n/a'} | "
                    f"{', '.join(f'{100 * x:.0f}%' for x in done) or 'n/a'} |")
    return rows


def appearing(controlled: list[Verdict], setup: list[Verdict]) -> list[str]:
    """The claims (keys) the set-up shows and the controlled study does not, in the paper's order."""
    base = {v.key: v.verdict for v in controlled}
    return [v.key for v in setup if v.verdict in SHOWN and strength(v.verdict) > strength(base.get(v.key, UNMEASURED))]


def _cell(v: Verdict | None) -> str:
    if v is None:
        return "not run"
    if v.verdict == UNMEASURED:  # what it lacks, in place of a figure it has not
        return f"**{v.verdict}**: {v.detail or v.measured}"
    holds = f" ({'; '.join(v.holds)})" if v.holds else ""
    return f"**{v.verdict}**{holds}: {v.measured}"


def render(studies: dict[str, Path], out: Path) -> str:
    """The comparison as markdown; `studies` maps a study's name (CONTROLLED, NAME, NAME-<choice>) to its folder,
    each named in the text relative to `out`, the folder the report is written in."""
    if CONTROLLED not in studies or NAME not in studies:
        raise BenchError(f"the comparison needs the {CONTROLLED!r} and {NAME!r} studies; have {', '.join(studies)}")
    results = {name: study_results(root) for name, root in studies.items()}
    verdicts = {name: judge(res) for name, res in results.items()}
    ctrl, setup = verdicts[CONTROLLED], verdicts[NAME]
    lines = ["# The paper's claims under the repository's set-up", "",
             "Bennett and planar policies only (the repository has no spherical model). Studies: "
             + ", ".join(f"`{n}` (`{shown(p, out)}/report.md`)" for n, p in studies.items()) + ". "
             "Each verdict and its figures are the study report's own (policy-level, two-level bootstrap).", "",
             f"| claim | paper | {CONTROLLED} | {NAME} |", "|---|---|---|---|"]
    lines += [f"| {c.claim} | {c.paper} | {_cell(c)} | {_cell(s)} |" for c, s in zip(ctrl, setup, strict=True)]
    lines += ["", "## Which policies walk", "",
              "Per policy: the top speed forward on flat ground (m/s, the capability test; 0: not even its lowest "
              "speed tracked) and the share of its robots that complete the course forward.", "",
              "| study | limb | top speed forward, per policy | course completed forward, per policy |",
              "|---|---|---|---|"]
    for name, res in results.items():
        lines += walking_rows(name, res)
    shows = appearing(ctrl, setup)
    lines += ["", "## One choice at a time", ""]
    if not shows:
        lines += [f"No claim appears under `{NAME}` that does not under `{CONTROLLED}`, so no single choice is "
                  "tested for one. Where a limb's policies do not walk under a set-up (above), that set-up's verdicts "
                  "on the limb say what this training made of it, not what its morphology can do.", ""]
        return "\n".join(lines) + "\n"
    by_key = {name: {v.key: v for v in vs} for name, vs in verdicts.items()}
    lines += [f"Every claim that appears under `{NAME}` and not under `{CONTROLLED}`, with the verdict of each of "
              "the set-up's choices added alone to the controlled study (`not run`: that study is missing).", "",
              "| claim | " + " | ".join(CHOICES) + " |", "|---|" + "---|" * len(CHOICES)]
    for key in shows:
        cells = [by_key.get(f"{NAME}-{c}", {}).get(key) for c in CHOICES]
        lines.append(f"| {key} | " + " | ".join(f"**{v.verdict}**" if v else "not run" for v in cells) + " |")
    lines.append("")
    return "\n".join(lines) + "\n"
