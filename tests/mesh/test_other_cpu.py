"""The printed parts do not depend on the last bit of numpy's trig (which differs between CPUs): a
division count computed from a length that is an exact integer number of steps stays that integer."""

import numpy as np

from linkforge.design import for_limb
from linkforge.mesh.parts import build_parts
from linkforge.mesh.solids import ceil_count
from tests.other_cpu import other_cpu


def test_ceil_count():
    assert [ceil_count(x) for x in (67.0, 67.00000000000001, 66.99999999999999, 67.001, 0.2, 3)] == \
        [67, 67, 67, 68, 1, 3]


def test_parts_meshed_with_other_last_bits_are_the_same(monkeypatch):
    design = for_limb("bennett")  # the paper's twisted limb: 0.134 m bars in 2 mm steps
    a = build_parts(design)
    rng = np.random.default_rng(0)
    monkeypatch.setattr(np, "sin", other_cpu(np.sin, rng))
    b = build_parts(design)
    monkeypatch.undo()
    for name, part in a.parts.items():  # (the booleans may triangulate a face another way: same solid)
        assert abs(b.parts[name].mesh.volume / part.mesh.volume - 1) < 1e-9, name
        assert np.abs(b.parts[name].mesh.center_mass - part.mesh.center_mass).max() < 1e-9, name
