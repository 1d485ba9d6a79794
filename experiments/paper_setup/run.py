"""Run the study under the paper's repository's set-up, the controlled study beside it, and each of the
set-up's choices alone (linkforge/bench/configs/paper-repository*.toml), one study folder each.

    .venv/bin/python experiments/paper_setup/run.py --print          # the commands, nothing run
    .venv/bin/python experiments/paper_setup/run.py [--preset gpu] [--only paper-repository] [--out studies/paper_setup]

Each study resumes where it stopped (linkforge study's stages), so the script can be rerun after an interruption.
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
    a = ap.parse_args(argv)
    for name, opts in studies().items():
        if a.only and name not in a.only:
            continue
        cmd = [sys.executable, "-m", "linkforge.cli", "study", "--preset", a.preset, *opts, "--out", str(a.out / name)]
        print(shlex.join(cmd), flush=True)
        if not a.print and subprocess.run(cmd).returncode != 0:
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
