"""The pseudo-open-chain models (for simulators without loop closures) and their mapping:

    open_chain/mjcf/robot.xml, scene.xml, assets/   the serial-chain robot in MJCF
    open_chain/mapping.json                         motor angles <-> chain angles, torque mapping

The chain comes from `linkforge.model.open_chain.build_open_chain(ctx.model)`; other formats of
the open chain (URDF, USD) are written into the same `open_chain/` directory by their exporters.
"""

from __future__ import annotations

import json
from pathlib import Path

from linkforge.export.mjcf import write_mjcf
from linkforge.export.registry import register
from linkforge.model.open_chain import build_open_chain, mapping_doc


def open_chain_model(ctx):
    """The open-chain model of a build, computed once per BuildContext."""
    if "open_chain_model" not in ctx.extras:
        ctx.extras["open_chain_model"] = build_open_chain(ctx.model)
    return ctx.extras["open_chain_model"]


def write_mapping(model, out: Path) -> Path:
    p = Path(out) / "mapping.json"
    p.parent.mkdir(parents=True, exist_ok=True)
    p.write_text(json.dumps(mapping_doc(model), indent=2) + "\n")
    return p


@register("open-chain", "Pseudo-open-chain MJCF and the motor <-> chain mapping (for Isaac Gym-like simulators)")
def export_open_chain(ctx, out: Path) -> list[Path]:
    base = Path(out) / "open_chain"
    written = write_mjcf(open_chain_model(ctx), base / "mjcf")
    return written + [write_mapping(ctx.model, base)]
