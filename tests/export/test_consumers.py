"""One test per (limb type x exported format): the file loads in the program that consumes it.

The formats come from the exporter registry, so a new format fails here until it has a consumer.
"""

import pytest

from linkforge.export.registry import load_all
from tests.export import consumers
from tests.export.conftest import LIMBS

FORMATS = sorted(load_all())


@pytest.mark.parametrize("fmt", FORMATS)
@pytest.mark.parametrize("limb", LIMBS)
def test_format_loads_in_its_consumer(builds, limb, fmt):
    if fmt in consumers.ELSEWHERE:
        pytest.skip(consumers.ELSEWHERE[fmt])
    if fmt not in consumers.CONSUMERS:
        reg = load_all()[fmt]
        if getattr(reg.fn, "needs", "model") != "model":
            pytest.skip(f"{fmt} is a print/design file, not a simulator model")
        pytest.fail(f"format {fmt!r} has no consumer test: add one to tests/export/consumers.py")
    consumers.CONSUMERS[fmt](builds(limb), limb)
