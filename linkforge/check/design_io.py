"""Read a build directory's design back (design.json) for the checks."""

from __future__ import annotations

import json
import math
from pathlib import Path

from linkforge.design.params import BodyDesign, LimbDesign, LoopDesign, RobotDesign
from linkforge.errors import LinkforgeError


def design_from_dict(d: dict) -> RobotDesign:
    lp = d["limb"]["loop"]
    loop = LoopDesign(lp["type"], lp["a"], lp["b"], math.radians(lp["alpha_deg"]), math.radians(lp["beta_deg"]),
                      lp["branch"])
    limb_kw = {k: v for k, v in d["limb"].items() if k != "loop" and k in LimbDesign.__dataclass_fields__}
    limb = LimbDesign(loop=loop, **limb_kw)
    body = BodyDesign(**{k: v for k, v in d["body"].items() if k in BodyDesign.__dataclass_fields__})
    kw = {k: d[k] for k in ("preset", "material", "link_thickness", "link_width") if k in d}
    return RobotDesign(name=d["name"], limb=limb, body=body, **kw)


def load_design(build_dir: Path) -> RobotDesign:
    p = Path(build_dir) / "design.json"
    try:
        doc = json.loads(p.read_text())
        return design_from_dict(doc["design"])
    except (OSError, KeyError, ValueError) as exc:
        raise LinkforgeError(f"design = {str(p)!r} cannot be read back: {exc}") from exc
