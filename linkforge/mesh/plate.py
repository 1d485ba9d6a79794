"""Print plates: every part laid flat on a face of its hull, turned to its smallest footprint,
and packed without overlap inside the bed. Parts that only fit along the bed's diagonal go first,
one diagonal row per plate; the rest fill every plate bottom-left on a 5 mm grid around the
outlines already placed (shapely). Plates are in millimetres, z = 0 on the bed."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import trimesh

from linkforge.mesh.errors import PlateError

MM = 1000.0
MIN_GAP = 0.002  # m between parts on a plate: touching parts would print (and mesh) as one


@dataclass
class Placement:
    name: str
    transform: np.ndarray  # 4x4, part body frame (m) -> plate (mm)
    footprint: tuple[float, float]  # mm, after placement (x, y) extent of its oriented rectangle


def _rot_to(n: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Rotation taking unit vector n onto unit vector target."""
    v = np.cross(n, target)
    c = float(np.dot(n, target))
    if np.linalg.norm(v) < 1e-12:
        if c > 0:
            return np.eye(3)
        a = np.array([1.0, 0.0, 0.0]) if abs(n[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
        axis = np.cross(n, a)
        axis /= np.linalg.norm(axis)
        return 2 * np.outer(axis, axis) - np.eye(3)
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    return np.eye(3) + vx + vx @ vx / (1 + c)


def flat_orientations(mesh: trimesh.Trimesh):
    """Resting orientations, lowest first and computed lazily: (height mm, 4x4 part->plate,
    (w, h) mm), each resting on a hull face, turned to its minimum-area rectangle, long side on x."""
    hull = mesh.convex_hull
    v = hull.vertices * MM
    normals = np.unique(np.round(hull.face_normals, 6), axis=0)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    proj = v @ normals.T
    heights = proj.max(axis=0) - proj.min(axis=0)
    for i in np.argsort(heights, kind="stable"):
        R = _rot_to(normals[i], np.array([0.0, 0.0, -1.0]))
        p = v @ R.T
        T2, ext = trimesh.bounds.oriented_bounds_2D(p[:, :2])
        R2 = np.eye(3)
        R2[:2, :2] = T2[:2, :2]
        if ext[1] > ext[0]:
            R2 = np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]) @ R2
            ext = ext[::-1]
        Rf = R2 @ R
        q = v @ Rf.T
        T = np.eye(4)
        T[:3, :3] = Rf * MM
        T[:3, 3] = -q.min(axis=0)
        yield float(heights[i]), T, (float(ext[0]), float(ext[1]))


def choose_orientation(mesh: trimesh.Trimesh, bx: float, by: float):
    """(T, (w, h), diagonal) of the lowest orientation that fits the bed, square-on or along its
    diagonal; None when nothing fits."""
    for _, T, e in flat_orientations(mesh):
        if _fits(e[0], e[1], bx, by):
            return T, e, False
        if _fits_diagonal(e[0], e[1], bx, by):
            return T, e, True
    return None


def _fits(w, h, bx, by) -> bool:
    return w <= bx + 1e-9 and h <= by + 1e-9


def _fits_diagonal(w, h, bx, by) -> bool:
    phi = math.atan2(by, bx)
    c, s = math.cos(phi), math.sin(phi)
    return w * c + h * s <= bx + 1e-9 and w * s + h * c <= by + 1e-9


def _footprint(mesh: trimesh.Trimesh, T: np.ndarray):
    """The placed part's outline on the bed: convex hull of its vertices projected to z = 0."""
    import shapely

    v = mesh.convex_hull.vertices @ T[:3, :3].T + T[:3, 3]
    return shapely.convex_hull(shapely.MultiPoint(v[:, :2]))


def _bottom_left(occupied, w, h, bx, by, step):
    """Lowest, then leftmost grid position where a w x h box clears `occupied`, or None."""
    import shapely

    xs = np.arange(0.0, bx - w + 1e-9, step)
    ys = np.arange(0.0, by - h + 1e-9, step)
    if xs.size == 0 or ys.size == 0:
        return None
    if occupied is None:
        return 0.0, 0.0
    gx, gy = np.meshgrid(xs, ys)
    gx, gy = gx.ravel(), gy.ravel()  # row-major: y outer, so the first free one is bottom-left
    boxes = shapely.box(gx, gy, gx + w, gy + h)
    shapely.prepare(occupied)
    free = ~shapely.intersects(occupied, boxes)
    if not free.any():
        return None
    i = int(np.argmax(free))
    return float(gx[i]), float(gy[i])


def _fill(plates, occupied, items, meshes, bx, by, gap, step=5.0):
    """Place items (largest first) bottom-left into the first plate with room, opening new plates."""
    import shapely

    for name, T, (w, h) in sorted(items, key=lambda it: -it[2][0] * it[2][1]):
        placed = False
        for k in range(len(plates) + 1):
            if k == len(plates):
                plates.append([])
                occupied.append(None)
            for turn in (False, True):
                ww, hh = (h, w) if turn else (w, h)
                pos = _bottom_left(occupied[k], ww, hh, bx, by, step)
                if pos is None:
                    continue
                R = np.eye(4)
                if turn:  # quarter turn about z, back into the positive quadrant
                    R[:2, :2] = [[0.0, -1.0], [1.0, 0.0]]
                    R[0, 3] = h
                M = np.eye(4)
                M[:3, 3] = [pos[0], pos[1], 0.0]
                Tp = M @ R @ T
                plates[k].append(Placement(name, Tp, (ww, hh)))
                fp = _footprint(meshes[name], Tp).buffer(gap - 1e-6, join_style="mitre")
                occupied[k] = fp if occupied[k] is None else shapely.union(occupied[k], fp)
                placed = True
                break
            if placed:
                break
    return plates


def _diagonal(items, bx, by, gap):
    """Long parts along the bed diagonal, rows centred on it, alternating to either side."""
    phi = math.atan2(by, bx)
    Rz = np.eye(4)
    Rz[:2, :2] = [[math.cos(phi), -math.sin(phi)], [math.sin(phi), math.cos(phi)]]
    centre = np.array([bx / 2, by / 2, 0.0])
    plates = []
    todo = sorted(items, key=lambda it: -it[2][0])
    while todo:
        plate, v_hi, v_lo, rest = [], 0.0, 0.0, []
        first = True
        for name, T, (w, h) in todo:
            if first:
                vc = 0.0
                v_hi, v_lo = h / 2, -h / 2
            elif v_hi <= -v_lo:
                vc = v_hi + gap + h / 2
            else:
                vc = v_lo - gap - h / 2
            # the rectangle [-w/2, w/2] x [vc - h/2, vc + h/2] in the diagonal frame must lie in the bed
            corners = np.array([[sx * w / 2, vc + sy * h / 2, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
            xy = corners @ Rz[:3, :3].T + centre
            if np.all(xy[:, 0] >= -1e-9) and np.all(xy[:, 0] <= bx + 1e-9) and np.all(xy[:, 1] >= -1e-9) \
                    and np.all(xy[:, 1] <= by + 1e-9):
                M = np.eye(4)
                M[:3, 3] = [-w / 2, vc - h / 2, 0.0]
                Mc = np.eye(4)
                Mc[:3, 3] = centre
                plate.append(Placement(name, Mc @ Rz @ M @ T, (w, h)))
                if not first:
                    if vc > 0:
                        v_hi = vc + h / 2
                    else:
                        v_lo = vc - h / 2
                first = False
            else:
                rest.append((name, T, (w, h)))
        if not plate:  # pragma: no cover - guarded by _fits_diagonal
            raise PlateError(f"part {todo[0][0]} does not fit the bed diagonally")
        plates.append(plate)
        todo = rest
    return plates


def layout(meshes: dict[str, trimesh.Trimesh], bed=(0.25, 0.25), spacing: float = 0.005) -> list[list[Placement]]:
    """Plates (lists of placements) holding every mesh once, inside the bed (metres given), parts at
    least `spacing` (>= MIN_GAP) apart so that a slicer keeps them separate."""
    if not spacing >= MIN_GAP:
        raise PlateError(f"plate spacing = {spacing * MM:g} mm is invalid: parts on a plate need a gap of at least "
                         f"{MIN_GAP * MM:g} mm")
    bx, by = bed[0] * MM, bed[1] * MM
    gap = spacing * MM
    flat, diag, seen = [], [], {}
    for name, m in meshes.items():
        key = hash(m.vertices.tobytes()) ^ hash(m.faces.tobytes())
        if key not in seen:
            seen[key] = choose_orientation(m, bx, by)
        pick = seen[key]
        if pick is None:
            e = next(flat_orientations(m))[2]
            raise PlateError(f"part {name} ({e[0]:.0f} x {e[1]:.0f} mm lying flat) does not fit the bed "
                             f"{bx:.0f} x {by:.0f} mm in any orientation: pass a larger bed")
        T, e, on_diagonal = pick
        (diag if on_diagonal else flat).append((name, T, e))
    import shapely

    plates = _diagonal(diag, bx, by, gap)
    occupied = [shapely.union_all([_footprint(meshes[p.name], p.transform).buffer(gap - 1e-6, join_style="mitre")
                                   for p in plate]) for plate in plates]
    return _fill(plates, occupied, flat, meshes, bx, by, gap)


def plate_mesh(meshes: dict[str, trimesh.Trimesh], plate: list[Placement]) -> trimesh.Trimesh:
    """The plate's parts in one mesh (mm), each as the float32 STL file will hold it.

    A part turned onto the bed diagonal gets new coordinates, and a boolean's nanometre-apart
    vertices that were distinct at the part's own origin can merge in float32 there: each placed
    part is quantised and cleaned again (linkforge.mesh.clean.stl_safe), so the plate read back is
    watertight. Parts lie >= MIN_GAP apart (layout), so none share a vertex after the merge.
    """
    from linkforge.mesh.clean import stl_safe

    parts = []
    for p in plate:
        m = meshes[p.name].copy()
        m.apply_transform(p.transform)
        m = stl_safe(m.apply_scale(1.0 / MM), p.name).apply_scale(MM)  # stl_safe quantises metres x 1000
        parts.append(m)
    return trimesh.util.concatenate(parts)


def plate_names(n: int) -> list[str]:
    return ["plate.stl"] + [f"plate_{i}.stl" for i in range(2, n + 1)]
