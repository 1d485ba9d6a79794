"""The design mode's Build button: a full `linkforge build` into a folder, atomically, replacing
only a folder that an earlier linkforge build wrote."""

from __future__ import annotations

import json
from pathlib import Path

from linkforge.export.writer import OutputExistsError


def _is_linkforge_build(p: Path) -> bool:
    try:
        return "linkforge_version" in json.loads((p / "manifest.json").read_text())
    except (OSError, ValueError, TypeError):
        return False


def build_to(design, out: Path, force: bool, cache_dir=None) -> list[Path]:
    """Every format of `design` into `out` (linkforge.build.build); returns the written paths."""
    from linkforge.build import build

    out = Path(out)
    if out.exists() and not force:
        raise OutputExistsError(f"out = {str(out.absolute())!r} already exists: tick 'replace a previous build' "
                                "to replace it")
    if out.exists() and not _is_linkforge_build(out):
        raise OutputExistsError(f"out = {str(out.absolute())!r} exists and is not a linkforge build (no "
                                "manifest.json): choose another folder")
    return build(design, out, force=force, cache_dir=cache_dir)
