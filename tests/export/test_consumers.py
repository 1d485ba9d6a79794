"""One test per (limb type x exported format): the file loads in the program that consumes it.

The formats come from the exporter registry, so a new format fails here until it has a consumer.
"""

import pytest

from linkforge.export.registry import load_all
from tests.export import consumers
from tests.export.conftest import LIMBS

FORMATS = sorted(load_all())
HERE = [f for f in FORMATS if f in consumers.CONSUMERS]


def test_every_registered_format_has_a_consumer_test():
    """A new simulator format fails here until a consumer test loads it (here or where named)."""
    reg = load_all()
    for fmt in FORMATS:
        if fmt in consumers.CONSUMERS or fmt in consumers.ELSEWHERE:
            continue
        assert getattr(reg[fmt].fn, "needs", "model") != "model", (
            f"format {fmt!r} has no consumer test: add one to tests/export/consumers.py")


@pytest.mark.parametrize("fmt", HERE)
@pytest.mark.parametrize("limb", LIMBS)
def test_format_loads_in_its_consumer(builds, limb, fmt):
    consumers.CONSUMERS[fmt](builds(limb), limb)
