"""Properties of the exact 4R loop solver over the whole valid parameter space."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from kin_strategies import bennett_loops, input_angles, loops, spherical_loops, wrap

from linkforge.design.params import LoopDesign
from linkforge.errors import SingularityError
from linkforge.kinematics import loop as loopmod
from linkforge.kinematics.loop import closure_residual, dh_rows, singular_mask, solve_loop, theta2_of

FAST = settings(max_examples=60, deadline=None, database=None)


def dh(theta, a, alpha):
    """Standard DH T = Rz(theta) Tx(a) Rx(alpha), written out here (d = 0)."""
    c, s, ca, sa = np.cos(theta), np.sin(theta), np.cos(alpha), np.sin(alpha)
    T = np.zeros(np.shape(theta) + (4, 4))
    T[..., 0, :] = np.stack([c, -s * ca, s * sa, a * c], -1)
    T[..., 1, :] = np.stack([s, c * ca, -c * sa, a * s], -1)
    T[..., 2, :] = np.stack([0 * c, 0 * c + sa, 0 * c + ca, 0 * c], -1)
    T[..., 3, 3] = 1.0
    return T


def loop_product(loop: LoopDesign, theta):
    a, al = dh_rows(loop)
    P = dh(theta[..., 0], a[0], al[0])
    for i in range(1, 4):
        P = P @ dh(theta[..., i], a[i], al[i])
    return P


@FAST
@given(loops, input_angles())
def test_every_solution_closes(loop, t1):
    sol = solve_loop(loop, t1)
    assert sol.theta.shape == t1.shape + (4,)
    assert np.all(sol.residual < 1e-9)
    # the reported residual is max |T1 T2 T3 T4 - I| of the reported angles
    prod = loop_product(loop, sol.theta)
    direct = np.abs(prod - np.eye(4)).max(axis=(-2, -1))
    assert np.all(direct < 1e-9)
    # both are rounding noise of the same product: agree to the scale of the loop
    np.testing.assert_allclose(sol.residual, closure_residual(loop, sol.theta), atol=1e-14 * (1 + loop.a + loop.b))


@FAST
@given(loops, st.integers(0, 2**32 - 1))
def test_fast_residual_equals_the_definition_off_the_loop(loop, seed):
    """The solver's residual kernel, fed angles that do NOT close, agrees with the 4 x 4 product."""
    rng = np.random.default_rng(seed)
    t1, t2 = rng.uniform(-np.pi, np.pi, (2, 257))
    sg = -1.0 if loop.branch == 0 else 1.0
    kern = loopmod._Kernel(loop, t1.size)
    out = np.empty(t1.size)
    kern._residual(kern.buf, np.cos(t1), np.sin(t1), np.cos(t2), np.sin(t2), out)
    theta = np.stack([t1, t2, sg * t1, sg * t2], -1)
    expect = np.abs(loop_product(loop, theta) - np.eye(4)).max(axis=(-2, -1))
    np.testing.assert_allclose(out, expect, rtol=1e-9, atol=1e-12)


@FAST
@given(bennett_loops(), input_angles())
def test_bennett_identities(loop, t1):
    sol = solve_loop(loop, t1)
    th = sol.theta
    np.testing.assert_array_equal(th[..., 2], -th[..., 0])
    np.testing.assert_array_equal(th[..., 3], -th[..., 1])
    K = math.sin((loop.beta + loop.alpha) / 2) / math.sin((loop.beta - loop.alpha) / 2)
    # tan(t1/2) tan(t2/2) = K, in the form that stays finite: sin sin = K cos cos
    h1, h2 = th[..., 0] / 2, th[..., 1] / 2
    lhs, rhs = np.sin(h1) * np.sin(h2), K * np.cos(h1) * np.cos(h2)
    np.testing.assert_allclose(lhs, rhs, atol=1e-12 * max(1.0, abs(K)))
    ok = np.abs(np.cos(h1)) > 0.1
    ok &= np.abs(np.cos(h2)) > 0.1
    np.testing.assert_allclose((np.tan(h1) * np.tan(h2))[ok], K, rtol=1e-9)


@FAST
@given(bennett_loops(), input_angles(n=16))
def test_the_other_sign_of_K_does_not_close(loop, t1):
    th2 = 2 * np.arctan2(-loop.K * np.cos(t1 / 2), np.sin(t1 / 2))
    wrong = np.stack([t1, th2, -t1, -th2], -1)
    assert np.all(closure_residual(loop, wrong) > 1e-6)


@settings(max_examples=25, deadline=None, database=None)
@given(st.floats(0.02, 1.0), st.floats(0.02, 1.0), input_angles(n=32, margin=0.05))
def test_planar_limit_of_bennett(a, b, t1):
    """alpha, beta -> 0 with a / sin(alpha) = b / sin(beta) = R -> infinity: the antiparallelogram."""
    if abs(a - b) < 0.05 * max(a, b):
        b = a * 1.5 if a < 0.6 else a / 1.5
    planar = solve_loop(LoopDesign("planar", a, b, 0.0, 0.0, 0), t1).theta
    errs = []
    for R in (10 * max(a, b), 1e2 * max(a, b), 1e3 * max(a, b), 1e4 * max(a, b)):
        ben = LoopDesign("bennett", a, b, math.asin(a / R), math.asin(b / R), 0)
        th = solve_loop(ben, t1).theta
        errs.append(np.abs(wrap(th - planar)).max())
    assert errs[-1] < 1e-6
    assert all(e1 < e0 for e0, e1 in zip(errs, errs[1:], strict=False)) or errs[0] < 1e-12


@FAST
@given(spherical_loops(), input_angles(n=32))
def test_spherical_limit_of_bennett(sph, t1):
    """a, b -> 0 with the twists fixed: the Bennett loop becomes the spherical one."""
    if sph.branch != 0:
        sph = LoopDesign("spherical", 0.0, 0.0, sph.alpha, sph.beta, 0)
    ref = solve_loop(sph, t1)
    joints = []
    for eps in (1e-1, 1e-3, 1e-6):
        ben = LoopDesign("bennett", eps * math.sin(sph.alpha), eps * math.sin(sph.beta), sph.alpha, sph.beta, 0)
        sol = solve_loop(ben, t1)
        np.testing.assert_allclose(wrap(sol.theta - ref.theta), 0.0, atol=1e-9)
        # the joint points (origins of DH frames 1..3) shrink onto the common centre
        a, al = dh_rows(ben)
        T = dh(sol.theta[..., 0], a[0], al[0])
        p1 = T[..., :3, 3]
        p2 = (T @ dh(sol.theta[..., 1], a[1], al[1]))[..., :3, 3]
        joints.append(max(np.abs(p1).max(), np.abs(p2).max()))
    assert joints[0] > joints[1] > joints[2]
    assert joints[-1] < 1e-5


@FAST
@given(loops, input_angles(n=32, margin=1e-2))
def test_dtheta_matches_finite_differences(loop, t1):
    h = 1e-6
    sol = solve_loop(loop, t1)
    fd = wrap(solve_loop(loop, t1 + h).theta - solve_loop(loop, t1 - h).theta) / (2 * h)
    np.testing.assert_allclose(sol.dtheta, fd, rtol=1e-5, atol=1e-5)


@pytest.mark.parametrize("loop", [
    LoopDesign("bennett", 0.134, 0.134, math.radians(45), math.radians(135)),
    LoopDesign("planar", 0.1, 0.2, 0.0, 0.0, 0),
    LoopDesign("planar", 0.1, 0.2, 0.0, 0.0, 1),
    LoopDesign("spherical", 0.0, 0.0, math.radians(40), math.radians(100), 0),
    LoopDesign("spherical", 0.0, 0.0, math.radians(40), math.radians(100), 1),
], ids=lambda lp: f"{lp.type}-{lp.branch}")
def test_flat_poses_are_singular(loop):
    flat = np.array([0.0, math.pi, -math.pi, 2 * math.pi, 3 * math.pi + 5e-7])
    assert singular_mask(loop, flat).all()
    assert not singular_mask(loop, flat + 1e-4).any()
    for v in flat:
        with pytest.raises(SingularityError, match="input-angle = .* deg is singular"):
            solve_loop(loop, v)
    # one bad angle among good ones is still refused, and its value is named
    t = np.linspace(0.1, 3.0, 10000)
    t[7777] = math.pi
    with pytest.raises(SingularityError, match="input-angle = 180 deg"):
        solve_loop(loop, t)
    # not refused when the caller opts out, and it still closes there
    sol = solve_loop(loop, flat, check_singular=False)
    assert np.all(sol.residual < 1e-9)


@FAST
@given(loops)
def test_planar_and_spherical_crossings_are_branch_points(loop):
    """At theta1 = 0 both branches of a planar / spherical loop give the same pose; away from it they differ."""
    if loop.type == "bennett" or (loop.type == "spherical" and abs(loop.alpha + loop.beta - math.pi) < 1e-3):
        return
    if loop.type == "planar" and abs(loop.a - loop.b) < 1e-3 * max(loop.a, loop.b):
        return
    other = LoopDesign(loop.type, loop.a, loop.b, loop.alpha, loop.beta, 1 - loop.branch)
    at = [solve_loop(lp, 0.0, check_singular=False).theta for lp in (loop, other)]
    np.testing.assert_allclose(wrap(at[0] - at[1]), 0.0, atol=1e-9)
    away = [solve_loop(lp, 1.0).theta for lp in (loop, other)]
    assert np.abs(wrap(away[0] - away[1])).max() > 1e-3


def test_chunking_and_shapes():
    loop = LoopDesign("bennett", 0.1, 0.1, math.radians(30), math.radians(150))
    n = 2 * loopmod.CHUNK + 17
    t = np.linspace(0.01, 6.2, n)
    t = np.where(singular_mask(loop, t), t + 0.01, t)
    sol = solve_loop(loop, t.reshape(1, -1, 1))
    assert sol.theta.shape == (1, n, 1, 4) and sol.residual.shape == (1, n, 1)
    th2, dth2 = theta2_of(loop, t)
    np.testing.assert_array_equal(sol.theta.reshape(n, 4)[:, 1], th2)
    np.testing.assert_allclose(sol.dtheta.reshape(n, 4)[:, 1], dth2, rtol=1e-14)
    np.testing.assert_allclose(sol.residual.reshape(n), closure_residual(loop, sol.theta.reshape(n, 4)), atol=1e-14)
    one = solve_loop(loop, 1.0)
    assert one.theta.shape == (4,) and one.residual.shape == ()
    assert np.isnan(solve_loop(loop, [1.0, 2.0], residual=False).residual).all()
    empty = solve_loop(loop, np.zeros(0))
    assert empty.theta.shape == (0, 4)


@pytest.mark.parametrize("loop,K", [
    (LoopDesign("planar", 0.1, 0.3, 0.0, 0.0, 0), (0.3 + 0.1) / (0.3 - 0.1)),
    (LoopDesign("planar", 0.1, 0.3, 0.0, 0.0, 1), 1.0),
    (LoopDesign("spherical", 0.0, 0.0, 0.5, 2.0, 0), math.sin(1.25) / math.sin(0.75)),
    (LoopDesign("spherical", 0.0, 0.0, 0.5, 2.0, 1), math.cos(1.25) / math.cos(0.75)),
])
def test_K_formulas(loop, K):
    assert loop.K == pytest.approx(K, rel=1e-14)
