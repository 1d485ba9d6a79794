"""Built parts are shared between the mesh tests (building is the slow part)."""

from functools import lru_cache

import pytest

from linkforge.design import design
from linkforge.mesh import build_parts

# (type, alpha_deg, wheel): every limb type, Bennett and spherical over sampled twist angles, and
# the wheel variant of each type.
DESIGNS = [
    ("bennett", 45.0, False), ("bennett", 30.0, False), ("bennett", 60.0, False), ("bennett", 75.0, False),
    ("planar", None, False),
    ("spherical", 45.0, False), ("spherical", 35.0, False), ("spherical", 60.0, False),
    ("bennett", 45.0, True), ("planar", None, True), ("spherical", 45.0, True),
]


def ids(d):
    t, a, w = d
    return f"{t}{'' if a is None else f'-a{a:g}'}{'-wheel' if w else ''}"


@lru_cache(maxsize=None)
def parts_for(t, alpha, wheel):
    return build_parts(design(type=t, alpha_deg=alpha, wheel=wheel))


@pytest.fixture(params=DESIGNS, ids=ids)
def any_parts(request):
    return parts_for(*request.param)


@pytest.fixture(params=[("bennett", 45.0, False), ("planar", None, False), ("spherical", 45.0, False)],
                ids=ids)
def preset_parts(request):
    return parts_for(*request.param)
