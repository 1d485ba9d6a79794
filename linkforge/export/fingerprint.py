"""Which robot a model file describes, compared with a tolerance instead of byte for byte.

A trained policy records the robot it was trained on, and `play`, the benchmarks and the shipped
policies' test compare today's build with it. The bytes of robot.xml are not a machine-independent
record: numpy's trigonometric kernels differ in the last bit between CPUs (on x86 its AVX-512
kernels are not its AVX2 ones), and some numbers amplify it (a quaternion entry of 0 becomes 5e-9, a
fitted collision box may come out turned by 180 degrees about one of its axes, which is the same box;
until linkforge.mesh.solids.ceil_count, a bar's division count flipped and moved a link's mass by
4e-5). So the record is a fingerprint of the compiled MuJoCo model: counts,
masses, principal inertias, body and inertial frames' positions, joint axes and ranges, geom sizes
(sorted, so a box's equivalent orientations agree), actuator gears and limits and the loop-closure
data, compared at a relative tolerance of `RTOL` (1e-3: a link 0.1% heavier, a part 0.1 mm off on a
10 cm link, is another robot; 1e-5 is not). Geoms that collide with nothing (contype and conaffinity 0:
the visual meshes) are left out of the geom comparison: they carry no mass of their own here (the
bodies' masses and inertias are compared) and touch nothing. Their compiled frames were not
machine-independent before the MJCF asked for exact mesh inertia (linkforge.export.mjcf): MuJoCo's
legacy mesh inertia moved the spherical link2's frame by 0.4 mm when another CPU's last bits
retriangulated the same solid, and the shipped policies' fingerprints were recorded with those
frames. `GEOM_MASK` records which geoms collide; a fingerprint recorded before it existed is compared
with the mask of the other side.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

RTOL = 1e-3
ATOL = 1e-6  # m, kg, rad: below this a quantity counts as zero
ATOL_INERTIA = 1e-10  # kg m^2 (a 5 g ball toe: 4.5e-7)
COUNTS = ("nbody", "njnt", "ngeom", "nu", "neq", "nq", "nv")
GEOM_MASK = "geom_collides"  # 1 for a geom that collides with something, 0 for a visual one
PER_GEOM = ("geom_pos", "geom_size")


def _atol(key: str) -> float:
    return ATOL_INERTIA if key == "body_inertia" else ATOL


def _colliding_only(key: str, a: np.ndarray, keep) -> np.ndarray:
    """A per-geom array without its visual geoms' rows (keep: the colliding mask, or None to keep all)."""
    return a[keep] if key in PER_GEOM and keep is not None and len(a) == len(keep) else a


def _arrays(m) -> dict[str, np.ndarray]:
    return {
        "body_mass": m.body_mass,
        "body_inertia": np.sort(m.body_inertia, axis=1),
        "body_pos": m.body_pos,
        "body_ipos": m.body_ipos,
        "jnt_axis": m.jnt_axis,
        "jnt_range": m.jnt_range,
        "geom_size": np.sort(m.geom_size, axis=1),
        "geom_pos": m.geom_pos,
        "actuator_gear": m.actuator_gear[:, :1],
        "actuator_forcerange": m.actuator_forcerange,
        "actuator_ctrlrange": m.actuator_ctrlrange,
        "eq_data": m.eq_data,
        "opt_timestep": np.array([m.opt.timestep]),
    }


def model_fingerprint(xml_path) -> dict:
    """The fingerprint of a MuJoCo model file (JSON-able: counts and nested lists of floats)."""
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(Path(xml_path)))
    out: dict = {k: int(getattr(m, k)) for k in COUNTS}
    out.update({k: np.asarray(v, float).tolist() for k, v in _arrays(m).items()})
    out[GEOM_MASK] = [int(c or a) for c, a in zip(m.geom_contype, m.geom_conaffinity, strict=True)]
    return out


def fingerprint_differences(a: dict, b: dict) -> list[str]:
    """What differs between two fingerprints beyond the tolerance (empty: the same robot)."""
    diffs = [f"{k} {a.get(k)} != {b.get(k)}" for k in COUNTS if a.get(k) != b.get(k)]
    if diffs:
        return diffs
    masks = [np.asarray(fp[GEOM_MASK], bool) for fp in (a, b) if GEOM_MASK in fp]
    if len(masks) == 2 and (masks[0] != masks[1]).any():
        return [f"{GEOM_MASK}: the colliding geoms differ ({int((masks[0] != masks[1]).sum())} geoms)"]
    keep = masks[0] if masks else None
    for k in sorted((set(a) | set(b)) - set(COUNTS) - {GEOM_MASK}):
        if k not in a or k not in b:
            diffs.append(f"{k} recorded on one side only")
            continue
        x, y = np.asarray(a[k], float), np.asarray(b[k], float)
        if x.shape == y.shape:
            x, y = _colliding_only(k, x, keep), _colliding_only(k, y, keep)  # the visual geoms are not compared
        if x.shape != y.shape:
            diffs.append(f"{k} shape {x.shape} != {y.shape}")
            continue
        bad = ~np.isclose(x, y, rtol=RTOL, atol=_atol(k))
        if bad.any():
            i = np.unravel_index(int(np.argmax(bad)), x.shape)
            diffs.append(f"{k}{list(i)} {x[i]:.6g} != {y[i]:.6g} ({int(bad.sum())} entries)")
    return diffs


def fingerprint_key(fp: dict) -> str:
    """A hash of the fingerprint at 4 significant digits (every |x| below the tolerance's floor as 0), for
    what needs equality rather than a tolerance (a study stage's inputs): a build on another CPU gives the
    same key unless a number sits on a rounding boundary to within its last bits. As in the comparison,
    the visual geoms' frames and sizes are left out (the mask itself is hashed): a study folder carried to
    a CPU whose tessellation moves a visual mesh keeps its trainings."""
    import hashlib
    import json

    keep = np.asarray(fp[GEOM_MASK], bool) if GEOM_MASK in fp else None

    def r(k, v):
        a = _colliding_only(k, np.asarray(v, float), keep)
        a = np.where(np.abs(a) < _atol(k), 0.0, a)
        return [float(f"{x:.3e}") for x in a.ravel()] + [list(a.shape)]

    doc = {k: (v if k in COUNTS or k == GEOM_MASK else r(k, v)) for k, v in sorted(fp.items())}
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()
