"""The exact 4R loop solver: one closed form for Bennett, planar and spherical loops.

Loop order (a, alpha), (b, beta), (a, alpha), (b, beta), all d = 0, input theta1.
branch 0 (crossed):  theta3 = -theta1, theta4 = -theta2, tan(theta1/2) tan(theta2/2) = K,
                     K = sin((beta+alpha)/2) / sin((beta-alpha)/2)   [planar: (b+a)/(b-a)]
branch 1 (parallel): theta3 = theta1, theta4 = theta2, tan(theta1/2) tan(theta2/2) = K',
                     K' = cos((beta+alpha)/2) / cos((beta-alpha)/2)  [planar: 1]
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from linkforge.design.params import LoopDesign
from linkforge.errors import SingularityError

SINGULAR_TOL = 1e-6  # rad: input angles this close to 0 or pi (mod 2 pi) are refused where singular


@dataclass(frozen=True)
class LoopSolution:
    theta: np.ndarray  # (..., 4) joint angles in loop order, radians
    residual: np.ndarray  # (...,) max |T1 T2 T3 T4 - I|
    dtheta: np.ndarray  # (..., 4) d theta_i / d theta1


def dh_rows(loop: LoopDesign) -> tuple[np.ndarray, np.ndarray]:
    """(a_i, alpha_i) of the four links in loop order."""
    a = np.array([loop.a, loop.b, loop.a, loop.b])
    alpha = np.array([loop.alpha, loop.beta, loop.alpha, loop.beta])
    return a, alpha


def singular_mask(loop: LoopDesign, theta1) -> np.ndarray:
    """Input angles where two assembly branches meet (the flat, folded loop): theta1 = 0 or pi.

    For a skew Bennett loop only one branch exists, but at theta1 = 0 links 1 and 4 fold onto
    each other (and 2 onto 3), which the physical limb cannot reach either; both are refused.
    """
    w = np.mod(np.asarray(theta1, dtype=float), np.pi)
    near = np.minimum(w, np.pi - w) < SINGULAR_TOL
    if loop.type == "bennett":
        w2 = np.mod(np.asarray(theta1, dtype=float), 2 * np.pi)
        near = np.minimum(w2, 2 * np.pi - w2) < SINGULAR_TOL
    return near


def theta2_of(loop: LoopDesign, theta1) -> tuple[np.ndarray, np.ndarray]:
    """theta2 and d theta2 / d theta1 on the loop's branch, vectorized."""
    t = np.asarray(theta1, dtype=float)
    K = loop.K
    h = t * 0.5
    s, c = np.sin(h), np.cos(h)
    # tan(theta2/2) = K cot(theta1/2)  ->  theta2 = 2 atan2(K c, s), continuous through theta1 = 0.
    th2 = 2.0 * np.arctan2(K * c, s)
    dth2 = -K / (s * s + (K * c) ** 2)
    return th2, dth2


def closure_residual(loop: LoopDesign, theta: np.ndarray) -> np.ndarray:
    """max |T1 T2 T3 T4 - I| for joint angles (..., 4), computed element-wise (no batched matmul)."""
    a, alpha = dh_rows(loop)
    theta = np.asarray(theta, dtype=float)
    # Running product M = [R | p]; start with T1.
    M = None
    for i in range(4):
        c, s = np.cos(theta[..., i]), np.sin(theta[..., i])
        ca, sa = np.cos(alpha[i]), np.sin(alpha[i])
        # T_i rotation columns: [c, s, 0], [-s ca, c ca, sa], [s sa, -c sa, ca]; translation a [c, s, 0]
        Ti = (
            (c, -s * ca, s * sa, a[i] * c),
            (s, c * ca, -c * sa, a[i] * s),
            (0.0, sa, ca, 0.0),
        )
        if M is None:
            M = Ti
            continue
        M = tuple(
            tuple(
                M[r][0] * Ti[0][k] + M[r][1] * Ti[1][k] + M[r][2] * Ti[2][k] + (M[r][3] if k == 3 else 0.0)
                for k in range(4)
            )
            for r in range(3)
        )
    ident = ((1.0, 0.0, 0.0, 0.0), (0.0, 1.0, 0.0, 0.0), (0.0, 0.0, 1.0, 0.0))
    res = np.zeros(theta.shape[:-1])
    for r in range(3):
        for k in range(4):
            res = np.maximum(res, np.abs(np.asarray(M[r][k]) - ident[r][k]))
    return res


def solve_loop(loop: LoopDesign, theta1, check_singular: bool = True, residual: bool = True) -> LoopSolution:
    """Joint angles of the closed loop for input angles theta1 (radians, any shape)."""
    t1 = np.asarray(theta1, dtype=float)
    if check_singular:
        bad = singular_mask(loop, t1)
        if np.any(bad):
            v = float(np.degrees(np.atleast_1d(t1)[np.atleast_1d(bad)][0]))
            raise SingularityError(
                f"input angle = {v:g} deg is singular for the {loop.type} loop: the loop is flat there "
                f"(theta1 = 0 or 180 deg); choose theta1 in (0, 180) or (180, 360) deg"
            )
    th2, dth2 = theta2_of(loop, t1)
    sign = -1.0 if loop.branch == 0 else 1.0
    theta = np.stack([t1, th2, sign * t1, sign * th2], axis=-1)
    one = np.ones_like(t1)
    dtheta = np.stack([one, dth2, sign * one, sign * dth2], axis=-1)
    res = closure_residual(loop, theta) if residual else np.full(t1.shape, np.nan)
    return LoopSolution(theta=theta, residual=res, dtheta=dtheta)
