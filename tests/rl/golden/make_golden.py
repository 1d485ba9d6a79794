"""Write tests/rl/golden/golden.npz from the env as it is (run it only when a change to the MDP is
meant to change the figures, and say why in the commit):

    nice -n 19 .venv/bin/python -m tests.rl.golden.make_golden
"""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

import numpy as np

from tests.rl.golden.cases import CASES, record

OUT = Path(__file__).with_name("golden.npz")


def main() -> int:
    arrays = {}
    with tempfile.TemporaryDirectory(prefix="linkforge-golden-") as cache:
        for case in CASES:
            for k, v in record(case, Path(cache)).items():
                arrays[f"{case}/{k}"] = v.astype(np.float32) if v.dtype == np.float64 else v
    tmp = OUT.with_suffix(".tmp.npz")
    np.savez_compressed(tmp, **arrays)
    tmp.replace(OUT)
    print(f"{OUT}: {OUT.stat().st_size / 1024:.0f} KiB, {len(CASES)} cases")
    return 0


if __name__ == "__main__":
    sys.exit(main())
