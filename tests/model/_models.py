"""Cached parts and models of the four training limbs (meshing takes a second or two each)."""

from functools import lru_cache

LIMBS = ("bennett", "planar", "spherical", "bennett-wheel")
# wheel variants of the other two types (no training preset of their own)
WHEEL_VARIANTS = ("planar-wheel", "spherical-wheel")


@lru_cache(maxsize=None)
def design_for(limb: str):
    from linkforge.design import design, for_limb
    from linkforge.design.presets import PRESET_OF_TYPE

    if limb in WHEEL_VARIANTS:
        t = limb.split("-")[0]
        return design(type=t, preset=PRESET_OF_TYPE[t], wheel=True)
    return for_limb(limb)


@lru_cache(maxsize=None)
def parts_for(limb: str):
    from linkforge.mesh import build_parts

    return build_parts(design_for(limb))


@lru_cache(maxsize=None)
def robot_for(limb: str):
    from linkforge.model import build_robot

    return build_robot(design_for(limb), parts_for(limb))


@lru_cache(maxsize=None)
def open_chain_for(limb: str):
    from linkforge.model.open_chain import build_open_chain

    return build_open_chain(robot_for(limb))
