"""Builds of the training limbs for the check tests (MJCF and open chain only: fast)."""

from pathlib import Path

from linkforge.build import build
from linkforge.design import for_limb

FORMATS = "mjcf,open-chain"


def make_build(limb: str, root: Path) -> Path:
    out = Path(root) / limb
    if not out.exists():
        build(for_limb(limb), out, formats=FORMATS)
    return out
