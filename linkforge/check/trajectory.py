"""The motor trajectory the checks drive: a smooth, slow sweep that covers each motor's range and
the loop's input-angle range, starting and ending at the home pose (all motors 0)."""

from __future__ import annotations

import numpy as np

DURATION = 12.0  # s
RAMP = 1.0  # s, blend in from and out to the home pose
COVER = 0.9  # fraction of each range swept (stay clear of the joint limits)


def sweep(t, lo: float, hi: float, periods: float, duration: float = DURATION) -> np.ndarray:
    """COVER of [lo, hi] swept as a sine, `periods` times over duration."""
    mid, amp = 0.5 * (lo + hi), 0.5 * COVER * (hi - lo)
    return mid + amp * np.sin(2.0 * np.pi * periods * np.asarray(t) / duration)


def motor_trajectory(t, hip: tuple, motor_a: tuple, motor_b: tuple, d: tuple,
                     duration: float = DURATION) -> np.ndarray:
    """Motor angles (n, 3) = (q0, qA, qB) at times t: q0 sweeps the hip range, qA motor A's, and
    d = qB - qA the loop input angle's range relative to home; qB is clipped to motor B's range."""
    t = np.asarray(t, dtype=float)
    q0 = sweep(t, *hip, 1.0, duration)
    qa = sweep(t, *motor_a, 2.0, duration)
    dd = sweep(t, *d, 3.0, duration)
    qb = np.clip(qa + dd, motor_b[0], motor_b[1])
    q = np.stack([q0, qa, qb], axis=-1)
    s = np.clip(np.minimum(t, duration - t) / RAMP, 0.0, 1.0)
    s = s * s * (3.0 - 2.0 * s)  # smoothstep
    return q * s[..., None]
