"""Verdicts of the side-by-side report and the written outputs, on hand-made runs."""

import csv
import json

from linkforge.bench.report import DIRECTION, NOT, REPRODUCED, UNMEASURED, claims
from linkforge.bench.traverse import write_outputs

from ._synthetic import synthetic_results

PAPER_LIKE = {
    ("bennett", "forward"): (0.85, 30.0, None),
    ("planar", "forward"): (0.71, 42.0, None),
    ("spherical", "forward"): (0.55, 50.0, None),
    ("bennett", "sideways"): (0.80, 30.0, None),
    ("planar", "sideways"): (0.70, 47.0, None),
    ("spherical", "sideways"): (0.5, 50.0, 700),  # robot 0 falls in the slope block
}


def _verdicts(results):
    return {c["key"]: c["verdict"] for c in claims(results)}


def test_paper_like_run_reproduces_what_it_should():
    v = list(_verdicts(synthetic_results(PAPER_LIKE)).values())
    # speed, time, forward saving, sideways saving, COT, completion, spherical fails the slope
    assert v[0] == UNMEASURED  # the speed claim is judged on top speed, a test the traverse benchmark does not run
    assert v[1:5] == [REPRODUCED] * 4
    assert v[5] == REPRODUCED  # all bennett / planar / forward spherical complete
    assert v[6] == NOT  # only one of the four spherical robots failed the slope


def test_reversed_and_small_effects_are_not_reproduced():
    runs = dict(PAPER_LIKE)
    runs[("bennett", "forward")] = (0.60, 37.0, None)  # slower than planar, 9% less energy per second
    v = list(_verdicts(synthetic_results(runs)).values())
    assert v[1] == NOT  # Bennett now takes longer than planar
    assert v[2] in (DIRECTION, NOT)


def test_missing_runs_are_not_measured():
    v = list(_verdicts(synthetic_results({("bennett", "forward"): (0.8, 30.0, None)})).values())
    assert v[0] == UNMEASURED and v[1] == UNMEASURED and v[6] == UNMEASURED


def test_outputs_written(tmp_path):
    results = synthetic_results(PAPER_LIKE)
    names = write_outputs(results, tmp_path)
    assert set(names) == {"results.json", "results.csv", "trajectories.png", "speed.png", "cot.png", "report.md"}
    for n in names:
        assert (tmp_path / n).stat().st_size > 0
    doc = json.loads((tmp_path / "results.json").read_text())
    assert set(doc["runs"]) == {f"{a}/{b}" for a, b in PAPER_LIKE}
    rows = list(csv.DictReader(open(tmp_path / "results.csv")))
    assert any(r["level"] == "aggregate" and r["ci_lo"] for r in rows)
    md = (tmp_path / "report.md").read_text()
    assert "0.85 vs 0.71 m/s" in md and "35.45 / 38.28 / 44.91 s" in md and "22.4%" in md and "30.6%" in md
    assert "![trajectories.png](trajectories.png)" in md
    assert "**not reproduced**" in md  # the spherical slope claim
    from PIL import Image

    w, h = Image.open(tmp_path / "trajectories.png").size
    assert w > 500 and h > 500


def test_spherical_slope_failure_needs_a_contrast():
    runs = dict(PAPER_LIKE)
    runs[("spherical", "sideways")] = (0.5, 50.0, 100)  # robot 0 falls on flat ground
    res = synthetic_results(runs)
    sph = res["runs"]["spherical/sideways"]
    for r in sph["robots"]:  # make every spherical robot stop before the slope
        r["blocks"]["slope"]["crossed"] = False
    sph["summary"]["blocks"]["slope"]["crossed"] = 0
    assert _verdicts(res)["spherical fails the slope sideways"] == REPRODUCED
    for lb in ("bennett", "planar"):  # nobody climbs: the failure is no contrast
        for r in res["runs"][f"{lb}/sideways"]["robots"]:
            r["blocks"]["slope"]["crossed"] = False
        res["runs"][f"{lb}/sideways"]["summary"]["blocks"]["slope"]["crossed"] = 0
    assert _verdicts(res)["spherical fails the slope sideways"] == NOT


def test_crossings_per_block_are_tabled():
    from linkforge.bench.report import render

    results = synthetic_results(PAPER_LIKE)
    md = render(results)
    table = md.split("### Robots crossing each block")[1].split("###")[0]
    sph = results["runs"]["spherical/sideways"]["summary"]
    row = next(line for line in table.splitlines() if line.startswith("| spherical | sideways |"))
    cells = [c.strip() for c in row.strip("|").split("|")][2:]
    names = results["course"]["block_names"]
    assert cells == [f"{sph['blocks'][n]['crossed']}/{sph['robots']}" for n in names]
    assert cells[-1] != f"{sph['robots']}/{sph['robots']}"  # robot 0 fell in the slope block


def test_report_names_the_heading_gain():
    from linkforge.bench.report import render

    results = synthetic_results(PAPER_LIKE)
    results["meta"]["heading_gain"] = 2.0
    assert "yaw-rate command of 2 /s per rad" in render(results)
