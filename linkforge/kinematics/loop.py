"""The exact 4R loop solver: one closed form for Bennett, planar and spherical loops.

Loop order (a, alpha), (b, beta), (a, alpha), (b, beta), all d = 0, input theta1.
branch 0 (crossed):  theta3 = -theta1, theta4 = -theta2, tan(theta1/2) tan(theta2/2) = K,
                     K = sin((beta+alpha)/2) / sin((beta-alpha)/2)   [planar: (b+a)/(b-a)]
branch 1 (parallel): theta3 = theta1, theta4 = theta2, tan(theta1/2) tan(theta2/2) = K',
                     K' = cos((beta+alpha)/2) / cos((beta-alpha)/2)  [planar: 1]

`solve_loop` works through its input in cache-sized chunks with preallocated buffers: per input
angle it evaluates one sine and one cosine (of theta1 / 2) and one arctan2; cos and sin of
theta1 and theta2 follow from the half-angle identities, and the closure residual multiplies
T1 T2 by T3 T4, the second built from the first by the theta3 = -+theta1, theta4 = -+theta2
structure of the branch.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from linkforge.design.params import LoopDesign
from linkforge.errors import SingularityError

SINGULAR_TOL = 1e-6  # rad: input angles this close to 0 or pi (mod 2 pi) are refused
CHUNK = 8192  # input angles per block: the 32 float64 work buffers (2 MiB) stay in the L2/L3 caches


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
    """Input angles where the loop lies flat: theta1 = 0 or pi (mod 2 pi), within SINGULAR_TOL.

    Planar and spherical loops: there the crossed and the parallel assembly branches meet (a
    bifurcation: the output angle is not locally unique). A skew Bennett loop has only one
    branch and its loop Jacobian keeps rank 3 there, but all four joint points are collinear and
    the links fold onto each other, which the physical limb cannot reach; it is refused as well,
    so that every type has the same valid input ranges (0, 180) and (180, 360) deg.
    """
    w = np.mod(np.asarray(theta1, dtype=float), np.pi)
    return np.minimum(w, np.pi - w) < SINGULAR_TOL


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


def _singular_error(loop: LoopDesign, value_rad: float) -> SingularityError:
    v = float(np.degrees(value_rad))
    why = ("two assembly branches meet" if loop.type != "bennett"
           else "all four joints are collinear and the links fold onto each other")
    return SingularityError(
        f"input-angle = {v:g} deg is singular for the {loop.type} loop (flat at theta1 = 0 or 180 deg: {why}): "
        f"it must lie in (0, 180) or (180, 360) deg, mod 360"
    )


class _Kernel:
    """Buffers and constants for one loop design; `run` solves one chunk into its outputs."""

    def __init__(self, loop: LoopDesign, n: int):
        self.loop = loop
        self.K = loop.K
        self.sign = -1.0 if loop.branch == 0 else 1.0
        self.const = (loop.a, loop.b, np.cos(loop.alpha), np.sin(loop.alpha), np.cos(loop.beta), np.sin(loop.beta))
        self.buf = np.empty((32, n))

    def run(self, t1, th_out, dth_out, res_out, check_singular: bool):
        mul, add, sub = np.multiply, np.add, np.subtract
        B = self.buf[:, : t1.shape[0]]
        K, sg = self.K, self.sign
        h, s, c, kc, D, w, c1, s1, c2, s2 = B[:10]
        if check_singular:
            np.mod(t1, np.pi, out=w)
            sub(np.pi, w, out=D)
            np.minimum(w, D, out=w)
            bad = np.less(w, SINGULAR_TOL)
            if bad.any():
                raise _singular_error(self.loop, t1[np.argmax(bad)])
        # theta2 = 2 atan2(K cos(theta1/2), sin(theta1/2)); theta3 = sg theta1, theta4 = sg theta2.
        mul(t1, 0.5, out=h)
        np.sin(h, out=s)
        np.cos(h, out=c)
        mul(c, K, out=kc)
        np.arctan2(kc, s, out=w)
        th_out[:, 0] = t1
        mul(w, 2.0, out=th_out[:, 1])
        mul(t1, sg, out=th_out[:, 2])
        mul(w, 2.0 * sg, out=th_out[:, 3])
        # d theta2 / d theta1 = -K / (s^2 + K^2 c^2)
        mul(s, s, out=c2)  # s^2, kept for cos(theta2) below
        mul(kc, kc, out=w)  # K^2 c^2
        add(c2, w, out=D)
        np.divide(-K, D, out=dth_out[:, 1])
        dth_out[:, 0] = 1.0
        dth_out[:, 2] = sg
        mul(dth_out[:, 1], sg, out=dth_out[:, 3])
        if res_out is None:
            return
        # cos and sin of theta1 and theta2 from the half angle (tan(theta2/2) = K c / s).
        mul(c2, -2.0, out=c1)
        add(c1, 1.0, out=c1)  # cos theta1 = 1 - 2 s^2
        mul(s, c, out=s1)
        mul(s1, 2.0, out=s1)  # sin theta1 = 2 s c
        sub(c2, w, out=c2)
        np.divide(c2, D, out=c2)  # cos theta2 = (s^2 - K^2 c^2) / D
        mul(kc, s, out=s2)
        mul(s2, 2.0, out=s2)
        np.divide(s2, D, out=s2)  # sin theta2 = 2 K c s / D
        self._residual(B, c1, s1, c2, s2, res_out)

    def _residual(self, B, c1, s1, c2, s2, res_out):
        """max |T1 T2 T3 T4 - I| with M = T1 T2 and T3 T4 = D M D, D = diag(1, sg, sg) (sg = -1 on
        the crossed branch: theta -> -theta is conjugation by Rx(pi)), so that
        (T1 T2 T3 T4)_rk = M_r0 M_0k + sg (M_r1 M_1k + M_r2 M_2k) (times D_k) (+ M_r3 for k = 3)."""
        mul, add, sub = np.multiply, np.add, np.subtract
        a, b, ca, sa, cb, sb = self.const
        sg = self.sign
        # N = Tx(a) Rx(alpha) Rz(theta2) Tx(b) Rx(beta), 3 x 4.
        n01, n02, n03, n10, n11, n12, n13, n20, n21, n22, n23, tmp, q = B[10:23]
        mul(s2, -cb, out=n01)
        mul(s2, sb, out=n02)
        mul(c2, b, out=n03)
        add(n03, a, out=n03)
        mul(s2, ca, out=n10)
        mul(c2, ca * cb, out=n11)
        add(n11, -sa * sb, out=n11)
        mul(c2, -ca * sb, out=n12)
        add(n12, -sa * cb, out=n12)
        mul(n10, b, out=n13)
        mul(s2, sa, out=n20)
        mul(c2, sa * cb, out=n21)
        add(n21, ca * sb, out=n21)
        mul(c2, -sa * sb, out=n22)
        add(n22, ca * cb, out=n22)
        mul(n20, b, out=n23)
        N0, N1 = (c2, n01, n02, n03), (n10, n11, n12, n13)
        # M = Rz(theta1) N: rows c1 N0 - s1 N1, s1 N0 + c1 N1, N2.
        M0, M1 = B[23:27], B[27:31]
        for j in range(4):
            mul(c1, N0[j], out=M0[j])
            sub(M0[j], mul(s1, N1[j], out=tmp), out=M0[j])
            mul(s1, N0[j], out=M1[j])
            add(M1[j], mul(c1, N1[j], out=tmp), out=M1[j])
        M = (M0, M1, (n20, n21, n22, n23))
        res_out[:] = 0.0
        combine = add if sg > 0 else sub
        for r in range(3):
            for k in range(4):
                mul(M[r][1], M[1][k], out=q)
                add(q, mul(M[r][2], M[2][k], out=tmp), out=q)
                combine(mul(M[r][0], M[0][k], out=tmp), q, out=q)
                if k == 3:
                    add(q, M[r][3], out=q)
                elif k == r:
                    sub(q, 1.0 if k == 0 else sg, out=q)
                np.abs(q, out=q)
                np.maximum(res_out, q, out=res_out)


def solve_loop(loop: LoopDesign, theta1, check_singular: bool = True, residual: bool = True) -> LoopSolution:
    """Joint angles of the closed loop for input angles theta1 (radians, any shape).

    check_singular: raise SingularityError if any input angle is at a flat (singular) pose.
    residual: compute max |T1 T2 T3 T4 - I| per input (NaN when False).
    """
    t1 = np.asarray(theta1, dtype=float)
    shape = t1.shape
    flat = np.ascontiguousarray(t1.reshape(-1))
    n = flat.shape[0]
    theta = np.empty((n, 4))
    dtheta = np.empty((n, 4))
    res = np.empty(n) if residual else np.full(n, np.nan)
    kern = _Kernel(loop, min(max(n, 1), CHUNK))
    for i in range(0, n, CHUNK):
        j = min(i + CHUNK, n)
        kern.run(flat[i:j], theta[i:j], dtheta[i:j], res[i:j] if residual else None, check_singular)
    return LoopSolution(theta=theta.reshape(shape + (4,)), residual=res.reshape(shape),
                        dtheta=dtheta.reshape(shape + (4,)))
