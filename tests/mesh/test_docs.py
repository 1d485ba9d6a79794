"""docs/printing.md's bill of hardware is the one the hardware table generates today."""

import re

from linkforge.design import for_limb
from linkforge.mesh.bom import bom_markdown
from tests.conftest import ROOT


def _block(text, key):
    m = re.search(rf"<!-- {key}:start -->\n(.*?)\n<!-- {key}:end -->", text, re.S)
    assert m, key
    return m.group(1)


def test_printing_md_bill_of_hardware_is_generated_from_the_table():
    text = (ROOT / "docs" / "printing.md").read_text()
    assert _block(text, "bom") == bom_markdown(for_limb("bennett"))
    assert _block(text, "bom-wheel") == bom_markdown(for_limb("bennett-wheel"))
    for name in ("bennett", "planar", "spherical", "wheel"):
        assert (ROOT / "docs" / "img" / f"parts_{name}.png").stat().st_size > 10_000
