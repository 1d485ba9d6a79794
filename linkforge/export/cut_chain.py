"""The cut-chain model (the paper's repository's way of cutting the loop: links 3 and 4 dropped,
the knee driven directly; linkforge.model.cut_chain) in MJCF:

    cut_chain/mjcf/robot.xml, scene.xml, assets/

Not part of a default build: `--formats cut-chain`, or a training with `--model cut-chain`.
"""

from __future__ import annotations

from pathlib import Path

from linkforge.export.mjcf import write_mjcf
from linkforge.export.registry import register
from linkforge.model.cut_chain import build_cut_chain


@register("cut-chain", "Cut-chain MJCF: the loop cut as in the paper's repository, links 3 and 4 dropped",
          default=False)
def export_cut_chain(ctx, out: Path) -> list[Path]:
    return write_mjcf(build_cut_chain(ctx.model), Path(out) / "cut_chain" / "mjcf")
