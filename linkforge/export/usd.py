"""USD (.usda) with UsdPhysics, for Isaac Sim / PhysX, from the intermediate model.

    usd/<robot>.usda

Layout (Z up, metres, kilograms; defaultPrim = the robot):
    /<robot>                      Xform
      /<body>                     Xform, RigidBodyAPI + MassAPI (mass, centerOfMass, diagonalInertia,
                                  principalAxes); the base also has ArticulationRootAPI
        /visuals/<geom>           Mesh (referencing /<robot>/meshes/<asset>) or primitive
        /collisions/<geom>        Cube/Sphere/Cylinder/Capsule/Mesh with CollisionAPI (purpose guide)
        /<site>                   Xform (foot frames)
                                  FilteredPairsAPI: a leg's bodies never collide with each other
      /joints/<joint>             RevoluteJoint (axis Z of the joint frame); actuated ones with an
                                  angular DriveAPI (stiffness/damping per degree, maxForce)
      /joints/<closure>           RevoluteJoint with physics:excludeFromArticulation = true, no drive
                                  (joints also carry PhysxJointAPI armature / friction / max speed)
      /meshes/<asset>             `class` Mesh prims (not rendered), referenced by the visuals
Bodies are siblings (no nested rigid bodies), posed at home with the base at base_height. USD
angles are degrees, so drive gains are converted from the model's per-radian figures.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from linkforge.errors import LinkforgeError, require
from linkforge.export.registry import register

INSTALL = "pip install usd-core"
DEG = math.pi / 180.0


class USDExportError(LinkforgeError):
    """The model cannot be written as USD."""


def _pxr():
    require("pxr", INSTALL)
    from pxr import Gf, Sdf, Usd, UsdGeom, UsdPhysics

    return Gf, Sdf, Usd, UsdGeom, UsdPhysics


def quat_wxyz(R: np.ndarray) -> np.ndarray:
    from scipy.spatial.transform import Rotation

    x, y, z, w = Rotation.from_matrix(np.asarray(R, dtype=float)).as_quat()
    return np.array([w, x, y, z])


def _z_to(axis) -> np.ndarray:
    """A rotation taking +z to the unit vector `axis` (the joint frame's z becomes the joint axis)."""
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    z = np.array([0.0, 0.0, 1.0])
    v, c = np.cross(z, a), float(z @ a)
    if np.linalg.norm(v) < 1e-12:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    K = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])
    return np.eye(3) + K + K @ K / (1.0 + c)


def _ident(name: str) -> str:
    from pxr import Tf

    return Tf.MakeValidIdentifier(name)


class _Writer:
    def __init__(self, model, stage):
        self.Gf, self.Sdf, self.Usd, self.UsdGeom, self.UsdPhysics = _pxr()
        self.model, self.stage = model, stage
        self.root = "/" + _ident(model.name)
        self.poses = model.poses()

    # ---- helpers -------------------------------------------------------------------------
    def path(self, *parts) -> str:
        return "/".join([self.root, *(_ident(p) for p in parts)])

    def quatf(self, R):
        w, x, y, z = quat_wxyz(R)
        return self.Gf.Quatf(float(w), float(x), float(y), float(z))

    def vec3f(self, v):
        return self.Gf.Vec3f(*(float(x) for x in v))

    def place(self, xformable, T: np.ndarray, scale=None) -> None:
        UsdGeom = self.UsdGeom
        x = UsdGeom.Xformable(xformable)
        x.AddTranslateOp(UsdGeom.XformOp.PrecisionDouble).Set(self.Gf.Vec3d(*(float(v) for v in T[:3, 3])))
        w, qx, qy, qz = quat_wxyz(T[:3, :3])
        x.AddOrientOp(UsdGeom.XformOp.PrecisionDouble).Set(self.Gf.Quatd(float(w), float(qx), float(qy), float(qz)))
        if scale is not None:
            x.AddScaleOp(UsdGeom.XformOp.PrecisionDouble).Set(self.Gf.Vec3d(*(float(v) for v in scale)))

    # ---- stage ---------------------------------------------------------------------------
    def write(self) -> None:
        UsdGeom, Usd = self.UsdGeom, self.Usd
        st = self.stage
        UsdGeom.SetStageUpAxis(st, UsdGeom.Tokens.z)
        UsdGeom.SetStageMetersPerUnit(st, 1.0)
        self.UsdPhysics.SetStageKilogramsPerUnit(st, 1.0)
        robot = UsdGeom.Xform.Define(st, str(self.root))
        st.SetDefaultPrim(robot.GetPrim())
        Usd.ModelAPI(robot.GetPrim()).SetKind("component")
        self.meshes()
        for b in self.model.bodies:
            self.body(b)
        UsdGeom.Scope.Define(st, self.path("joints"))
        if not self.model.floating:
            self.fixed_root()
        for j in self.model.joints:
            if j.type in ("revolute", "continuous", "fixed"):
                self.joint(j)
        for c in self.model.closures:
            self.closure(c)
        self.filter_leg_contacts()

    def filter_leg_contacts(self) -> None:
        """A leg's links never collide with each other (they touch by design at their joints; the
        MJCF does the same): FilteredPairsAPI on each leg body names the leg's other bodies.
        Jointed pairs are filtered by PhysX already (physics:collisionEnabled defaults to false)."""
        legs: dict = {}
        for b in self.model.bodies:
            if b.leg is not None or (not self.model.floating and b.name != self.model.root):
                legs.setdefault(b.leg, []).append(b.name)
        for names in legs.values():
            for i, n in enumerate(names[:-1]):
                prim = self.stage.GetPrimAtPath(self.path(n))
                api = self.UsdPhysics.FilteredPairsAPI.Apply(prim)
                api.CreateFilteredPairsRel().SetTargets([self.Sdf.Path(self.path(o)) for o in names[i + 1:]])

    def meshes(self) -> None:
        from pxr import Vt

        if not self.model.meshes:
            return
        self.stage.CreateClassPrim(self.path("meshes"))
        for name, m in sorted(self.model.meshes.items()):
            prim = self.stage.CreateClassPrim(self.path("meshes", name))
            prim.SetTypeName("Mesh")
            mesh = self.UsdGeom.Mesh(prim)
            v = np.asarray(m.vertices, dtype=float)
            f = np.asarray(m.faces, dtype=int)
            mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(np.ascontiguousarray(v, dtype=np.float32)))
            mesh.CreateFaceVertexCountsAttr(Vt.IntArray.FromNumpy(np.full(len(f), 3, dtype=np.int32)))
            mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(np.ascontiguousarray(f.reshape(-1), dtype=np.int32)))
            mesh.CreateSubdivisionSchemeAttr(self.UsdGeom.Tokens.none)
            lo, hi = v.min(axis=0), v.max(axis=0)
            mesh.CreateExtentAttr([self.vec3f(lo), self.vec3f(hi)])

    def body(self, b) -> None:
        UsdGeom, UsdPhysics = self.UsdGeom, self.UsdPhysics
        T = self.poses[b.name]  # poses() puts a floating root at base_height
        x = UsdGeom.Xform.Define(self.stage, self.path(b.name))
        self.place(x, T)
        prim = x.GetPrim()
        UsdPhysics.RigidBodyAPI.Apply(prim)
        if b.name == self.model.root:
            UsdPhysics.ArticulationRootAPI.Apply(prim)
        from linkforge.export.urdf import principal

        w, V = principal(b.inertial.inertia)
        mass = UsdPhysics.MassAPI.Apply(prim)
        mass.CreateMassAttr(float(b.inertial.mass))
        mass.CreateCenterOfMassAttr(self.Gf.Vec3f(*map(float, b.inertial.com)))
        mass.CreateDiagonalInertiaAttr(self.Gf.Vec3f(*map(float, np.maximum(w, 1e-12))))
        mass.CreatePrincipalAxesAttr(self.quatf(V))
        if b.visuals:
            UsdGeom.Scope.Define(self.stage, self.path(b.name, "visuals"))
            for g in b.visuals:
                self.geom(g, self.path(b.name, "visuals", g.name), collision=False)
        if b.collisions:
            UsdGeom.Scope.Define(self.stage, self.path(b.name, "collisions"))
            for g in b.collisions:
                self.geom(g, self.path(b.name, "collisions", g.name), collision=True)
        for s in self.model.sites:
            if s.body == b.name:
                self.place(UsdGeom.Xform.Define(self.stage, self.path(b.name, s.name)), s.pose)

    def geom(self, g, path: str, collision: bool) -> None:
        UsdGeom, UsdPhysics = self.UsdGeom, self.UsdPhysics
        st = self.stage
        scale = None
        if g.kind == "mesh":
            gp = UsdGeom.Mesh.Define(st, path)
            gp.GetPrim().GetReferences().AddInternalReference(self.Sdf.Path(self.path("meshes", g.mesh)))
        elif g.kind == "box":
            gp = UsdGeom.Cube.Define(st, path)
            gp.CreateSizeAttr(2.0)
            scale = [float(s) for s in g.size]
            gp.CreateExtentAttr([self.vec3f([-1, -1, -1]), self.vec3f([1, 1, 1])])
        elif g.kind == "sphere":
            gp = UsdGeom.Sphere.Define(st, path)
            r = float(g.size[0])
            gp.CreateRadiusAttr(r)
            gp.CreateExtentAttr([self.vec3f([-r] * 3), self.vec3f([r] * 3)])
        elif g.kind in ("cylinder", "capsule"):
            cls = UsdGeom.Cylinder if g.kind == "cylinder" else UsdGeom.Capsule
            gp = cls.Define(st, path)
            r, h = float(g.size[0]), float(g.size[1])
            gp.CreateRadiusAttr(r)
            gp.CreateHeightAttr(2.0 * h)
            gp.CreateAxisAttr(UsdGeom.Tokens.z)
            hz = h + (r if g.kind == "capsule" else 0.0)
            gp.CreateExtentAttr([self.vec3f([-r, -r, -hz]), self.vec3f([r, r, hz])])
        else:
            raise USDExportError(f"geom kind = {g.kind!r} ({g.name}) has no USD form")
        self.place(gp, g.pose, scale)
        gp.CreateDisplayColorAttr([self.Gf.Vec3f(*map(float, g.rgba[:3]))])
        if collision:
            gp.CreatePurposeAttr(UsdGeom.Tokens.guide)
            UsdPhysics.CollisionAPI.Apply(gp.GetPrim())
            if g.kind == "mesh":
                # "hulls": each mesh is one convex hull already. "mesh": PhysX cannot collide a
                # moving body's triangle mesh, so it decomposes it into convex pieces.
                mc = UsdPhysics.MeshCollisionAPI.Apply(gp.GetPrim())
                exact = getattr(self.model, "collision", "primitives") == "mesh"
                mc.CreateApproximationAttr(UsdPhysics.Tokens.convexDecomposition if exact
                                           else UsdPhysics.Tokens.convexHull)

    # ---- joints --------------------------------------------------------------------------
    def _frames(self, joint, T0: np.ndarray, T1: np.ndarray) -> None:
        joint.CreateLocalPos0Attr(self.Gf.Vec3f(*map(float, T0[:3, 3])))
        joint.CreateLocalRot0Attr(self.quatf(T0[:3, :3]))
        joint.CreateLocalPos1Attr(self.Gf.Vec3f(*map(float, T1[:3, 3])))
        joint.CreateLocalRot1Attr(self.quatf(T1[:3, :3]))

    def fixed_root(self) -> None:
        """A fixed-base model (one limb on its mount): weld the root to the world."""
        UsdPhysics = self.UsdPhysics
        fj = UsdPhysics.FixedJoint.Define(self.stage, self.path("joints", "world_fixed"))
        fj.CreateBody1Rel().SetTargets([self.Sdf.Path(self.path(self.model.root))])
        T = self.poses[self.model.root]
        self._frames(fj, T, np.eye(4))

    def joint(self, j) -> None:
        UsdPhysics = self.UsdPhysics
        path = self.path("joints", j.name)
        A = np.eye(4)
        if j.type == "fixed":
            js = UsdPhysics.FixedJoint.Define(self.stage, path)
        else:
            js = UsdPhysics.RevoluteJoint.Define(self.stage, path)
            js.CreateAxisAttr(UsdPhysics.Tokens.z)
            A[:3, :3] = _z_to(j.axis)
            if j.type == "revolute" and j.limits is not None:
                js.CreateLowerLimitAttr(float(j.limits[0] / DEG))
                js.CreateUpperLimitAttr(float(j.limits[1] / DEG))
        js.CreateBody0Rel().SetTargets([self.Sdf.Path(self.path(j.parent))])
        js.CreateBody1Rel().SetTargets([self.Sdf.Path(self.path(j.child))])
        self._frames(js, j.origin @ A, A)
        act = next((a for a in self.model.actuators if a.joint == j.name), None)
        if j.type != "fixed":
            self.physx_joint(js.GetPrim(), j, act)
        if act is not None and j.type != "fixed":
            drive = UsdPhysics.DriveAPI.Apply(js.GetPrim(), UsdPhysics.Tokens.angular)
            drive.CreateTypeAttr(UsdPhysics.Tokens.force)
            drive.CreateStiffnessAttr(float(act.kp * DEG))  # N m / deg
            drive.CreateDampingAttr(float(act.kd * DEG))  # N m s / deg
            drive.CreateMaxForceAttr(float(act.torque_limit))
            if act.mode == "position":
                drive.CreateTargetPositionAttr(float(self.model.home.get(j.name, 0.0) / DEG))
            else:
                drive.CreateTargetVelocityAttr(0.0)

    def physx_joint(self, prim, j, act) -> None:
        """PhysX's joint attributes (PhysxSchema.PhysxJointAPI, which usd-core does not ship, so
        they are authored by name): the reflected rotor inertia, friction, and the motor's speed."""
        if not (j.armature or j.frictionloss or act is not None):
            return
        Sdf = self.Sdf
        prim.AddAppliedSchema("PhysxJointAPI")
        prim.CreateAttribute("physxJoint:armature", Sdf.ValueTypeNames.Float).Set(float(j.armature))
        prim.CreateAttribute("physxJoint:jointFriction", Sdf.ValueTypeNames.Float).Set(float(j.frictionloss))
        if act is not None:
            prim.CreateAttribute("physxJoint:maxJointVelocity", Sdf.ValueTypeNames.Float).Set(
                float(act.velocity_limit / DEG))  # deg/s

    def closure(self, c) -> None:
        UsdPhysics = self.UsdPhysics
        if c.type != "revolute":
            raise USDExportError(f"closure {c.name!r} type = {c.type!r} is unsupported: only revolute closures")
        js = UsdPhysics.RevoluteJoint.Define(self.stage, self.path("joints", c.name))
        js.CreateAxisAttr(UsdPhysics.Tokens.z)
        js.CreateBody0Rel().SetTargets([self.Sdf.Path(self.path(c.body_a))])
        js.CreateBody1Rel().SetTargets([self.Sdf.Path(self.path(c.body_b))])
        self._frames(js, c.frame_a, c.frame_b)
        js.CreateExcludeFromArticulationAttr(True)


def write_usd(model, out: Path) -> list[Path]:
    """Write <robot>.usda into `out` (created); returns the written path."""
    _pxr()
    from pxr import Usd

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{model.name}.usda"
    layer_stage = Usd.Stage.CreateInMemory(path.name)
    _Writer(model, layer_stage).write()
    layer_stage.GetRootLayer().Export(str(path))
    return [path]


@register("usd", "USD (.usda) with UsdPhysics: articulation, drives, loop-cut joint excluded from the articulation")
def export_usd(ctx, out: Path) -> list[Path]:
    return write_usd(ctx.model, Path(out) / "usd")


@register("open-chain-usd", "Pseudo-open-chain USD (no loops), in open_chain/usd/")
def export_open_chain_usd(ctx, out: Path) -> list[Path]:
    from linkforge.export.open_chain import open_chain_model

    return write_usd(open_chain_model(ctx), Path(out) / "open_chain" / "usd")
