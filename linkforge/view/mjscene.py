"""A MuJoCo model drawn in viser: every body a frame posed from mjData each update, its visual and
collision geoms as meshes under it, plus the loop-closure sites, centres of mass and joint axes.

The robot and replay modes both draw through this, so what the page shows is what MuJoCo loaded
from the build (robot.xml and its meshes), not a second model of the robot.
"""

from __future__ import annotations

import numpy as np
import trimesh

from linkforge.view import scenekit as K

VISUAL_GROUP, COLLISION_GROUP, CLOSURE_GROUP = 2, 3, 4  # linkforge's MJCF geom/site groups
LAYERS = ("visual", "collision", "closures", "com", "axes")


def _mesh_of(m, g: int) -> trimesh.Trimesh | None:
    """The geom's shape as a mesh in the geom's frame, or None for the ground."""
    import mujoco

    t, size = int(m.geom_type[g]), m.geom_size[g]
    G = mujoco.mjtGeom
    if t == G.mjGEOM_MESH:
        i = int(m.geom_dataid[g])
        va, vn = int(m.mesh_vertadr[i]), int(m.mesh_vertnum[i])
        fa, fn = int(m.mesh_faceadr[i]), int(m.mesh_facenum[i])
        return trimesh.Trimesh(m.mesh_vert[va:va + vn].copy(), m.mesh_face[fa:fa + fn].copy(), process=False)
    if t == G.mjGEOM_BOX:
        return trimesh.creation.box(extents=2 * size)
    if t == G.mjGEOM_SPHERE:
        return trimesh.creation.icosphere(subdivisions=2, radius=float(size[0]))
    if t == G.mjGEOM_CAPSULE:
        return trimesh.creation.capsule(height=2 * float(size[1]), radius=float(size[0]), count=[12, 12])
    if t == G.mjGEOM_CYLINDER:
        return trimesh.creation.cylinder(radius=float(size[0]), height=2 * float(size[1]), sections=24)
    if t == G.mjGEOM_ELLIPSOID:
        s = trimesh.creation.icosphere(subdivisions=2)
        s.apply_scale(size)
        return s
    return None  # plane, heightfield: the mode draws the ground itself


def _rgb(rgba) -> tuple[int, int, int]:
    return tuple(int(round(255 * float(c))) for c in rgba[:3])


class MjScene:
    """Draws model `m` under scene node `root` of viser server `server`."""

    def __init__(self, server, m, root: str = "/robot", layers=("visual",)):
        import mujoco

        self.server, self.m, self.root = server, m, root
        self.shown = {k: k in layers for k in LAYERS}
        self.bodies = list(range(1, m.nbody))  # the world body (ground, lights) is drawn by the mode
        self.frames = {}
        self.layer_nodes = {k: [] for k in ("visual", "collision")}
        sc = server.scene
        with server.atomic():
            for b in self.bodies:
                name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_BODY, b) or f"body{b}"
                self.frames[b] = sc.add_frame(f"{root}/{name}", show_axes=False)
            for g in range(m.ngeom):
                b, grp = int(m.geom_bodyid[g]), int(m.geom_group[g])
                layer = "visual" if grp == VISUAL_GROUP else "collision" if grp == COLLISION_GROUP else None
                if layer is None or b not in self.frames:
                    continue
                mesh = _mesh_of(m, g)
                if mesh is None:
                    continue
                name = mujoco.mj_id2name(m, mujoco.mjtObj.mjOBJ_GEOM, g) or f"geom{g}"
                color = _rgb(m.geom_rgba[g]) if layer == "visual" else K.COLLISION_RGB
                h = sc.add_mesh_simple(f"{self.frames[b].name}/{name}", mesh.vertices, mesh.faces, color=color,
                                       opacity=None if layer == "visual" else 0.5, position=m.geom_pos[g],
                                       wxyz=m.geom_quat[g], visible=self.shown[layer],
                                       cast_shadow=False, receive_shadow=False)
                self.layer_nodes[layer].append(h)
        self.closure_sites = [s for s in range(m.nsite) if int(m.site_group[s]) == CLOSURE_GROUP]
        self.closure_pairs = [(int(m.eq_obj1id[e]), int(m.eq_obj2id[e])) for e in range(m.neq)
                              if int(m.eq_type[e]) == mujoco.mjtEq.mjEQ_CONNECT
                              and int(m.eq_objtype[e]) == mujoco.mjtObj.mjOBJ_SITE]
        self.hinges = [j for j in range(m.njnt) if int(m.jnt_type[j]) == mujoco.mjtJoint.mjJNT_HINGE]
        self._overlays = {}

    def show(self, layer: str, on: bool) -> None:
        self.shown[layer] = bool(on)
        for h in self.layer_nodes.get(layer, []):
            h.visible = bool(on)
        if layer in self._overlays:
            self._overlays[layer].visible = bool(on)

    def closure_gap(self, d) -> float:
        """The largest distance between the two sites of a loop-closure constraint, metres."""
        if not self.closure_pairs:
            return 0.0
        a, b = np.array(self.closure_pairs).T
        return float(np.linalg.norm(d.site_xpos[a] - d.site_xpos[b], axis=1).max())

    def update(self, d) -> None:
        """Pose everything from mjData d (after mj_kinematics or a step)."""
        sc = self.server.scene
        with self.server.atomic():
            for b, h in self.frames.items():
                h.position = d.xpos[b]
                h.wxyz = d.xquat[b]
            if self.shown["closures"] and self.closure_sites:
                s = self.closure_sites
                q = np.array([K.wxyz(d.site_xmat[i].reshape(3, 3)) for i in s])
                self._overlays["closures"] = sc.add_batched_axes(
                    f"{self.root}_closures", batched_wxyzs=q, batched_positions=d.site_xpos[s].copy(),
                    axes_length=0.025, axes_radius=0.0015)
            if self.shown["com"]:
                self._overlays["com"] = sc.add_point_cloud(
                    f"{self.root}_com", d.xipos[self.bodies].astype(np.float32), colors=(230, 30, 160),
                    point_size=0.012, point_shape="circle")
            if self.shown["axes"] and self.hinges:
                j = self.hinges
                seg = np.stack([d.xanchor[j] - 0.03 * d.xaxis[j], d.xanchor[j] + 0.03 * d.xaxis[j]], axis=1)
                self._overlays["axes"] = sc.add_line_segments(f"{self.root}_axes", seg, K.AXIS_RGB, thickness=0.002)
