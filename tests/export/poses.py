"""Joint configurations of the whole robot for URDF tests: motor angles drawn in half their range, the loop's
passive angles from the solver, the same angles on all four legs (named as in a closures sidecar)."""

import numpy as np


def solver_poses(limb: str, side: dict, n: int, seed: int) -> list[tuple[np.ndarray, dict]]:
    """n pairs (q, cfg): q = (hip, motor_a, motor_b) and cfg = {joint name: angle} for every leg in `side`."""
    from linkforge.design import for_limb
    from linkforge.kinematics.limb import CoaxialLimb
    from linkforge.model.limb import loop_joint_angles

    ck = CoaxialLimb(for_limb(limb).limb)
    rng = np.random.default_rng(seed)
    lim = ck.default_limits()
    out = []
    for _ in range(n):
        q = rng.uniform(lim[:, 0] * 0.5, lim[:, 1] * 0.5)
        j2, j4 = loop_joint_angles(ck, q)
        cfg = {}
        for lg in side["legs"]:
            p = lg["name"]
            cfg.update({f"{p}_hip": q[0], f"{p}_motor_a": q[1], f"{p}_motor_b": q[2], f"{p}_j2": float(j2),
                        f"{p}_j4": float(j4)})
        out.append((q, cfg))
    return out
