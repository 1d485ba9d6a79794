"""One build per training limb for the whole session (meshing and writing every format take a few
seconds each), shared by the consumer tests and the checks."""

import pytest

LIMBS = ("bennett", "planar", "spherical", "bennett-wheel")


@pytest.fixture(scope="session")
def builds(tmp_path_factory):
    """limb -> build directory with every registered format, built on first use."""
    from linkforge.build import build
    from linkforge.design import for_limb

    cache = {}

    def get(limb: str):
        if limb not in cache:
            out = tmp_path_factory.mktemp("build") / limb
            build(for_limb(limb), out, formats="all")
            cache[limb] = out
        return cache[limb]

    return get
