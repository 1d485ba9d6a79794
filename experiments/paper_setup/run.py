"""Run the study under the paper's repository's set-up, the controlled study beside it, and each of the
set-up's choices alone (linkforge/bench/configs/paper-repository*.toml), one study folder each.

    .venv/bin/python experiments/paper_setup/run.py --print          # the commands, nothing run
    .venv/bin/python experiments/paper_setup/run.py [--preset gpu] [--only paper-repository] [--out studies/paper_setup]
    .venv/bin/python experiments/paper_setup/run.py --out examples/paper_setup --report --controlled examples/study

Each study resumes where it stopped (linkforge study's stages), so the script can be rerun after an interruption.
--report runs nothing: it writes <out>/report.md, the claims of every study found under <out> side by side
(linkforge.bench.paper_compare), the controlled one from --controlled where given (a CPU-preset study of all
three limbs serves: its Bennett and planar policies are the ones the `controlled` study trains).
"""

from __future__ import annotations

import argparse
import shlex
import subprocess
import sys
from pathlib import Path

from linkforge.bench.paper_setup import CHOICES, LIMBS, NAME, config_path


def studies() -> dict[str, list[str]]:
    """name -> the `linkforge study` options of that study (the controlled one: no set-up file)."""
    runs = {"controlled": ["--limbs", ",".join(LIMBS)], NAME: ["--config", str(config_path())]}
    runs.update({f"{NAME}-{c}": ["--config", str(config_path(c))] for c in CHOICES})
    return runs


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--preset", default="cpu", choices=("cpu", "gpu"))
    ap.add_argument("--out", type=Path, default=Path("studies/paper_setup"))
    ap.add_argument("--only", action="append", choices=sorted(studies()), help="only these studies (repeatable)")
    ap.add_argument("--print", action="store_true", help="print the commands and run nothing")
    ap.add_argument("--report", action="store_true", help="write <out>/report.md from the studies there, run nothing")
    ap.add_argument("--controlled", type=Path, help="the controlled study's folder (default: <out>/controlled)")
    a = ap.parse_args(argv)
    if a.report:
        return report(a.out, a.controlled)
    for name, opts in studies().items():
        if a.only and name not in a.only:
            continue
        cmd = [sys.executable, "-m", "linkforge.cli", "study", "--preset", a.preset, *opts, "--out", str(a.out / name)]
        print(shlex.join(cmd), flush=True)
        if not a.print and subprocess.run(cmd).returncode != 0:
            return 1
    return 0


def report(out: Path, controlled: Path | None) -> int:
    from linkforge.bench.errors import BenchError
    from linkforge.bench.paper_compare import CONTROLLED, render
    from linkforge.rl.checkpoints import atomic_write_text

    found = {name: out / name for name in studies() if (out / name / "study.json").is_file()}
    if controlled is not None:
        found = {CONTROLLED: controlled, **{k: v for k, v in found.items() if k != CONTROLLED}}
    try:
        text = render(found, out)
    except BenchError as exc:
        print(f"linkforge: {exc}", file=sys.stderr)
        return 2
    atomic_write_text(out / "report.md", text)
    print(out / "report.md")
    return 0


if __name__ == "__main__":
    sys.exit(main())
