"""`linkforge view` on the command line: a bad PATH is one line and exit 2 before any server starts;
a good one prints its URL, serves the page, and stops cleanly on Ctrl-C (SIGINT)."""

from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
import urllib.request

import pytest
from click.testing import CliRunner

from linkforge.cli import cli
from tests.view._pages import free_port


def _one_line_error(res, *needles):
    assert res.exit_code == 2, (res.exit_code, res.stdout, res.stderr)
    lines = res.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("linkforge: error: "), res.stderr
    assert "Traceback" not in res.stderr
    for n in needles:
        assert n in lines[0], (n, lines[0])


@pytest.mark.parametrize("make, needles", [
    (lambda tmp: tmp / "missing", ("does not exist",)),
    (lambda tmp: (tmp / "notes.txt").write_text("x") and tmp / "notes.txt", ("is not a design.json",)),
    (lambda tmp: (tmp / "d.json").write_text("{not json") and tmp / "d.json", ("cannot be read as a design",)),
    (lambda tmp: (tmp / "d.json").write_text(json.dumps({"x": 1})) and tmp / "d.json", ("is not a linkforge design",)),
    (lambda tmp: tmp, ("neither a build directory",)),
])
def test_bad_path_is_one_line_and_exit_2(tmp_path, make, needles):
    _one_line_error(CliRunner().invoke(cli, ["view", str(make(tmp_path))]), *needles)


def test_a_build_without_mjcf_is_refused(tmp_path):
    (tmp_path / "design.json").write_text("{}")
    _one_line_error(CliRunner().invoke(cli, ["view", str(tmp_path)]), "without mjcf/robot.xml")


def test_busy_port_is_refused():
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        _one_line_error(CliRunner().invoke(cli, ["view", "--port", str(port)]), f"port = {port} is in use")


def test_serves_until_ctrl_c():
    port = free_port()
    from tests.conftest import sigint_default

    proc = subprocess.Popen([sys.executable, "-m", "linkforge.cli", "view", "--port", str(port)],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, preexec_fn=sigint_default)
    try:
        first = proc.stdout.readline()
        assert first.startswith("linkforge view (design): http://127.0.0.1:") and first.strip().endswith(str(port))
        html = urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=30).read().decode()
        assert "<html" in html.lower()
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err[-2000:]
    assert "stopped" in out and "Traceback" not in err


@pytest.mark.slow
def test_unknown_replay_terrain_is_one_line(tmp_path):
    from tests.conftest import ROOT

    res = subprocess.run([sys.executable, "-m", "linkforge.cli", "view", str(ROOT / "examples" / "policies" / "bennett"),
                          "--terrain", "nope", "--port", str(free_port())], capture_output=True, text=True, timeout=300)
    assert res.returncode == 2, res.stderr[-2000:]
    errs = [ln for ln in res.stderr.splitlines() if ln.startswith("linkforge:")]
    assert errs == [errs[0]] and "terrain = 'nope' is unknown" in errs[0]
    assert "Traceback" not in res.stderr and res.stdout == ""
