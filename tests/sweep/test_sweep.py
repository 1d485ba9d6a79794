"""Sweeps on a local Ray with real builds, training and evaluation at tiny sizes: the two-design smoke command,
resume (of finished trials, and of a sweep whose driver was terminated mid-trial), a failed row, the walking criterion
stopping training, and a trial whose worker is killed mid-run."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import threading
import time

import pytest
from click.testing import CliRunner

from linkforge.sweep.config import load_sweep_config
from linkforge.sweep.grid import DESIGN_COLUMNS
from linkforge.sweep.pipeline import run_sweep
from tests.sweep.conftest import tiny_config

pytestmark = pytest.mark.usefixtures("local_ray")


def _cli(args):
    from linkforge.cli import cli

    res = CliRunner().invoke(cli, [str(a) for a in args])
    return res.exit_code, res.stdout, res.stderr


def _rows(out):
    with open(out / "results.csv", newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def two_designs(tmp_path_factory, local_ray):
    out = tmp_path_factory.mktemp("sweep") / "two"
    rc, stdout, err = _cli(["sweep", "--type", "bennett", "--alpha", "20,40", "--envs", "4", "--iterations", "1",
                            "--robots", "1", "--out", out])
    return out, rc, stdout, err


@pytest.mark.slow
def test_two_design_sweep_writes_one_row_per_design(two_designs):
    import matplotlib.image as mpimg

    from linkforge.rl.policy import load_policy

    out, rc, stdout, err = two_designs
    assert rc == 0, err
    rows = _rows(out)
    with open(out / "results.csv", newline="") as fh:
        header = next(csv.reader(fh))
    assert tuple(header[:6]) == DESIGN_COLUMNS and "alpha_deg" in header
    assert [float(r["alpha_deg"]) for r in rows] == [20.0, 40.0]
    assert [float(r["beta_deg"]) for r in rows] == [160.0, 140.0]  # the equilateral Bennett's derived twist
    for r in rows:
        assert r["status"] == "ok" and r["type"] == "bennett" and r["motor"] == "XW540-T140"
        for k in ("forward_0.5", "forward_0.8", "sideways_0.5", "sideways_0.8"):
            assert float(r[f"{k}_speed"]) > 0.0 and float(r[f"{k}_cot"]) > 0.0 and r[f"{k}_falls"] == "0"
        assert r["iterations"] == "1" and r["attempts"] == "1" and r["node_id"]
    doc = json.loads((out / "results.json").read_text())
    assert [d["alpha_deg"] for d in doc["rows"]] == [20.0, 40.0] and doc["columns"] == header
    # each trial's run is a training run every consumer reads: its checkpoint is the design's policy
    for r in rows:
        fn, cfg = load_policy(out / "trials" / r["trial"] / "run")
        assert cfg["env"]["design"]["limb"]["loop"]["alpha_deg"] == pytest.approx(float(r["alpha_deg"]))
    report = (out / "report.md").read_text()
    images = [line.split("](")[1].rstrip(")") for line in report.splitlines() if line.startswith("![")]
    assert sorted(images) == ["cot_vs_alpha_deg.png", "speed_vs_alpha_deg.png"]
    for name in images:
        assert mpimg.imread(out / name).shape[0] > 100
    assert "2/2 done, 0 running, 0 failed" in err  # the progress line's last state


@pytest.mark.slow
def test_rerun_skips_finished_trials(two_designs):
    out = two_designs[0]
    before = {p: p.stat().st_mtime_ns for p in out.glob("trials/*/**/*") if p.is_file()}
    rows = _rows(out)
    rc, stdout, err = _cli(["sweep", "--type", "bennett", "--alpha", "20,40", "--envs", "4", "--iterations", "1",
                            "--robots", "1", "--out", out])
    assert rc == 0, err
    assert "0 run, 2 skipped" in stdout
    assert {p: p.stat().st_mtime_ns for p in out.glob("trials/*/**/*") if p.is_file()} == before
    assert _rows(out) == rows


def test_a_design_refused_inside_its_trial_is_a_failed_row(tmp_path):
    # alpha = 80 deg passes the checks that need no meshing; the mesher then finds link 2 meeting the body
    out = tmp_path / "s"
    rc, stdout, err = _cli(["sweep", "--type", "bennett", "--alpha", "45,80", "--envs", "4", "--iterations", "1",
                            "--robots", "1", "--out", out, "--quiet"])
    assert rc == 1, err
    ok, bad = _rows(out)
    assert ok["status"] == "ok" and ok["paper"] == "bennett"  # the sweep went on: the paper's limb finished
    assert bad["status"] == "failed" and float(bad["alpha_deg"]) == 80.0 and "intersect" in bad["error"]
    assert bad["attempts"] == "1"  # a LinkforgeError is the design's answer: not retried
    assert "InterferenceError" in (out / "trials" / bad["trial"] / "error-1.txt").read_text()
    assert "## Failed trials" in (out / "report.md").read_text()
    assert "1 failed" in stdout


def test_the_walking_criterion_stops_training(tmp_path):
    # target -2 m/s: the first check walks (no robot falls), so training stops at iteration 1 of 3
    cfg = load_sweep_config(tiny_config(tmp_path, iterations=3, every=1, target=-2.0))
    res = run_sweep(cfg, tmp_path / "walks")
    (r,) = res["rows"]
    assert r["walked"] is True and r["walked_at"] == 1 and r["iterations"] == 1
    run = tmp_path / "walks" / "trials" / r["trial"] / "run"
    assert sorted(p.name for p in (run / "checkpoints").glob("model_*.pt")) == ["model_1.pt"]
    # 2 m/s is out of reach: checks every 2 iterations and at the last, the whole budget trained; with the traverse
    f = tiny_config(tmp_path, iterations=3, every=2, target=2.0)
    f.write_text(f.read_text() + "[traverse]\nenabled = true\nrobots = 1\ntime_limit = 3.0\ndirections = ['forward']\n")
    (r,) = run_sweep(load_sweep_config(f), tmp_path / "never")["rows"]
    trial = tmp_path / "never" / "trials" / r["trial"]
    checks = json.loads((trial / "walk.json").read_text())
    assert [c["iteration"] for c in checks] == [2, 3] and not any(c["walks"] for c in checks)
    assert r["walked"] is False and r["iterations"] == 3 and r["walk_speed"] == checks[-1]["forward_speed"]
    # the course is 24 m: no robot finishes it in 3 s, and the row says so from the benchmark's own results
    bench = json.loads((trial / "traverse" / "results.json").read_text())
    assert bench["meta"]["robots"] == 1 and bench["runs"]["bennett/forward"]["summary"]["completed"] == 0
    assert r["traverse_forward_completion"] == 0.0 and r["traverse_forward_cot"] is None
    assert "traverse_forward_cot" in _rows(tmp_path / "never")[0]
    assert "| bennett alpha=30 | 0% | - | - |" in (tmp_path / "never" / "report.md").read_text()


@pytest.mark.slow
def test_a_trial_killed_mid_run_is_retried_and_resumes(tmp_path):
    cfg = load_sweep_config(tiny_config(tmp_path, iterations=40, every=5, target=2.0, retries=1))
    out = tmp_path / "killed"
    result, errors = {}, []

    def run():
        try:
            result.update(run_sweep(cfg, out))
        except BaseException as exc:  # noqa: BLE001 - reported by the test below
            errors.append(exc)

    th = threading.Thread(target=run)
    th.start()
    # hang guards, not timings: a loaded 2-core machine (two trainings beside) took 223 s to the first check
    deadline = time.time() + 900
    killed = None
    while time.time() < deadline and killed is None and th.is_alive():
        for d in out.glob("trials/*"):
            w = d / "worker.json"
            if w.is_file() and (d / "run" / "checkpoints" / "model_5.pt").is_file():
                info = json.loads(w.read_text())
                if info["attempt"] == 1:
                    os.kill(info["pid"], signal.SIGKILL)
                    killed = info
        time.sleep(0.2)
    th.join(timeout=900)
    assert not th.is_alive(), "the sweep did not finish within 900 s of the kill"
    assert not errors, errors
    assert killed is not None, "the trial never reached its first checkpoint"
    (r,) = result["rows"]
    rec = json.loads((out / "trials" / r["trial"] / "result.json").read_text())
    first, second = rec["attempts"]
    assert first["status"] == "failed" and first["node_id"] == killed["node_id"]
    assert "Worker" in first["error"] or "died" in first["error"], first["error"]
    assert second["status"] == "ok" and rec["status"] == "ok" and rec["attempt"] == 2
    assert rec["training"]["resumed_from"] >= 5 and rec["training"]["iterations"] == 40
    checks = json.loads((out / "trials" / r["trial"] / "walk.json").read_text())
    assert sorted({c["iteration"] for c in checks}) == list(range(5, 41, 5))


def test_no_node_fits_a_trial_refused_before_anything_is_written(tmp_path):
    from linkforge.sweep.errors import SweepError

    cfg = load_sweep_config(tiny_config(tmp_path), gpus_per_trial=1)  # this Ray has no GPU
    with pytest.raises(SweepError, match="no node of the Ray cluster fits one trial"):
        run_sweep(cfg, tmp_path / "gpu")
    assert not (tmp_path / "gpu").exists()


@pytest.mark.slow
def test_a_terminated_sweep_resumes(tmp_path, local_ray):
    # the driver is a CLI process of its own, joining this module's Ray by its address (as a cluster's driver
    # does); the rerun is this process
    cfg_file = tiny_config(tmp_path, iterations=12, every=4, target=2.0)
    out = tmp_path / "s"
    address = local_ray.get_runtime_context().gcs_address
    p = subprocess.Popen([sys.executable, "-m", "linkforge.cli", "sweep", "--config", str(cfg_file), "--out", str(out),
                          "--address", address, "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 180
    while time.time() < deadline and p.poll() is None and not list(out.glob("trials/*/run/checkpoints/model_4.pt")):
        time.sleep(0.2)
    assert p.poll() is None, p.communicate()
    p.send_signal(signal.SIGTERM)
    stdout, stderr = p.communicate(timeout=60)
    assert p.returncode == 143, stderr
    assert stderr.strip().splitlines()[-1] == "linkforge: terminated", stderr
    (row,) = json.loads((out / "results.json").read_text())["rows"]
    assert row["status"] == "pending"
    res = run_sweep(load_sweep_config(cfg_file), out)
    rec = json.loads((out / "trials" / res["rows"][0]["trial"] / "result.json").read_text())
    assert rec["status"] == "ok" and rec["training"]["resumed_from"] >= 4 and rec["training"]["iterations"] == 12
