"""Hypothesis strategies over the whole valid 4R loop parameter space, shared by the kinematics tests."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import strategies as st

from linkforge.design.params import LoopDesign

EDGE = math.radians(0.2)  # keep twists this far from 0, 180 deg and from each other
lengths = st.floats(1e-3, 10.0, allow_nan=False, allow_infinity=False)
twists = st.floats(EDGE, math.pi - EDGE, allow_nan=False, allow_infinity=False)


@st.composite
def bennett_loops(draw) -> LoopDesign:
    alpha = draw(twists)
    beta = draw(twists.filter(lambda b: abs(b - alpha) > EDGE))
    a = draw(lengths)
    return LoopDesign("bennett", a, a * math.sin(beta) / math.sin(alpha), alpha, beta, 0)


@st.composite
def planar_loops(draw) -> LoopDesign:
    a, b = draw(lengths), draw(lengths)
    branch = draw(st.sampled_from([0, 1]))
    if branch == 0 and abs(a - b) < 1e-3 * max(a, b):
        b = a * 1.5
    return LoopDesign("planar", a, b, 0.0, 0.0, branch)


@st.composite
def spherical_loops(draw) -> LoopDesign:
    alpha = draw(twists)
    beta = draw(twists.filter(lambda b: abs(b - alpha) > EDGE))
    branch = draw(st.sampled_from([0, 1]))
    if branch == 1 and abs(alpha + beta - math.pi) < EDGE:
        branch = 0
    return LoopDesign("spherical", 0.0, 0.0, alpha, beta, branch)


loops = st.one_of(bennett_loops(), planar_loops(), spherical_loops())


@st.composite
def input_angles(draw, n: int = 64, margin: float = 1e-3) -> np.ndarray:
    """n input angles over several turns, at least `margin` rad from the flat poses 0 and pi."""
    seed = draw(st.integers(0, 2**32 - 1))
    t = np.random.default_rng(seed).uniform(-3 * math.pi, 3 * math.pi, n)
    w = np.mod(t, math.pi)
    near = np.minimum(w, math.pi - w) < margin
    return np.where(near, t + 2 * margin, t)


def wrap(x):
    """Angles to (-pi, pi]."""
    return np.angle(np.exp(1j * np.asarray(x)))
