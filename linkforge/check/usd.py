"""Static USD checks with pxr (no PhysX here) of usd/<robot>.usda and open_chain/usd/<robot>.usda.

  validation_errors   errors from pxr.UsdValidation (all registered validators: stage metadata,
                      UsdPhysics articulation / joint / rigid-body / collider checkers, ...), == 0
  articulation_roots  prims with ArticulationRootAPI, == 1, on a rigid body
  massless_bodies     rigid bodies without MassAPI mass > 0 and a positive diagonalInertia, == 0
  colliders           prims with CollisionAPI: at least one
  excluded_joints     per leg, joints with physics:excludeFromArticulation = true: 1 per loop
                      (0 in the open chain), none of them driven
  drives              joints with an angular DriveAPI, == the design's motors (12, 16 with wheels)
  unfiltered_leg_pairs  per leg, pairs of its bodies PhysX would let collide (neither jointed nor in a
                      FilteredPairsAPI), == 0: the loop's links touch by design
  joint_frame_error   max over joints of |body0 * localPose0 - body1 * localPose1| at the authored
                      pose (position, m, plus the joint axes' misalignment times 0.1 m), < 1e-6
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from linkforge.check.design_io import load_design
from linkforge.check.registry import register_checker, row
from linkforge.errors import require
from linkforge.export.usd import INSTALL
from linkforge.model.robot import LEGS

SIM = "usd"
FRAME_BOUND = 1e-6  # m
AXIS_LEVER = 0.1  # m, axis misalignment (rad) is reported as the displacement at this distance


def _pxr():
    require("pxr", INSTALL)
    from pxr import Gf, Usd, UsdGeom, UsdPhysics, UsdValidation

    return Gf, Usd, UsdGeom, UsdPhysics, UsdValidation


def validation_errors(stage) -> list[str]:
    """Messages of every error (not warning) pxr.UsdValidation reports on the stage."""
    *_, UsdValidation = _pxr()
    reg = UsdValidation.ValidationRegistry()
    ctx = UsdValidation.ValidationContext(reg.GetOrLoadAllValidators())
    return [f"{e.GetName()}: {e.GetMessage()}" for e in ctx.Validate(stage)
            if e.GetType() == UsdValidation.ValidationErrorType.Error]


def _matrix(gf) -> np.ndarray:
    return np.array(gf, dtype=float).T  # Gf matrices act on row vectors


def _local(Gf, pos, rot) -> np.ndarray:
    T = np.eye(4)
    q = Gf.Quatd(float(rot.GetReal()), Gf.Vec3d(*rot.GetImaginary()))
    T[:3, :3] = _matrix(Gf.Matrix3d(q))
    T[:3, 3] = list(pos)
    return T


def joint_frame_error(stage) -> tuple[float, str]:
    """The worst mismatch between a joint's two frames (see the module docstring) and its joint."""
    Gf, Usd, UsdGeom, UsdPhysics, _ = _pxr()
    cache = UsdGeom.XformCache(Usd.TimeCode.Default())
    axis_of = {"X": 0, "Y": 1, "Z": 2}
    worst, where = 0.0, ""
    for prim in stage.Traverse():
        if not prim.IsA(UsdPhysics.Joint):
            continue
        j = UsdPhysics.Joint(prim)
        poses = []
        for rel, pos, rot in ((j.GetBody0Rel(), j.GetLocalPos0Attr(), j.GetLocalRot0Attr()),
                              (j.GetBody1Rel(), j.GetLocalPos1Attr(), j.GetLocalRot1Attr())):
            targets = rel.GetTargets()
            W = np.eye(4) if not targets else _matrix(cache.GetLocalToWorldTransform(stage.GetPrimAtPath(targets[0])))
            poses.append(W @ _local(Gf, pos.Get(), rot.Get()))
        e = float(np.linalg.norm(poses[0][:3, 3] - poses[1][:3, 3]))
        if prim.IsA(UsdPhysics.RevoluteJoint):
            k = axis_of[str(UsdPhysics.RevoluteJoint(prim).GetAxisAttr().Get())]
            a, b = poses[0][:3, k], poses[1][:3, k]
            e += math.atan2(float(np.linalg.norm(np.cross(a, b))), float(a @ b)) * AXIS_LEVER
        if e > worst:
            worst, where = e, str(prim.GetPath())
    return worst, where


def _contact_pairs(stage, bodies, joints, UsdPhysics) -> list[tuple[str, str]]:
    """Pairs of rigid bodies PhysX would let collide: neither joined by a joint (PhysX filters
    jointed bodies unless physics:collisionEnabled) nor named in a FilteredPairsAPI."""
    skip = set()
    for p in joints:
        j = UsdPhysics.Joint(p)
        t = [str(x) for x in (*j.GetBody0Rel().GetTargets(), *j.GetBody1Rel().GetTargets())]
        if len(t) == 2 and not j.GetCollisionEnabledAttr().Get():
            skip.add(frozenset(t))
    for b in bodies:
        if b.HasAPI(UsdPhysics.FilteredPairsAPI):
            for t in UsdPhysics.FilteredPairsAPI(b).GetFilteredPairsRel().GetTargets():
                skip.add(frozenset((str(b.GetPath()), str(t))))
    paths = [str(b.GetPath()) for b in bodies]
    return [(a.rsplit("/", 1)[-1], c.rsplit("/", 1)[-1]) for i, a in enumerate(paths) for c in paths[i + 1:]
            if frozenset((a, c)) not in skip]


def check_stage(path: Path, variant: str, legs, motors: int, loops_per_leg: int) -> list:
    Gf, Usd, UsdGeom, UsdPhysics, _ = _pxr()
    stage = Usd.Stage.Open(str(path))
    rows = []
    errs = validation_errors(stage)
    rows.append(row(SIM, variant, "robot", "validation_errors", len(errs), 0, "", "==",
                    note=(errs[0][:160] if errs else "pxr.UsdValidation, all validators")))
    meta = (UsdGeom.GetStageUpAxis(stage) == UsdGeom.Tokens.z and UsdGeom.GetStageMetersPerUnit(stage) == 1.0
            and stage.GetDefaultPrim().IsValid())
    rows.append(row(SIM, variant, "robot", "stage_metadata", "ok" if meta else "missing", "ok", "", "==",
                    note="upAxis Z, metersPerUnit 1, defaultPrim"))
    prims = list(stage.Traverse())
    bodies = [p for p in prims if p.HasAPI(UsdPhysics.RigidBodyAPI)]
    roots = [p for p in prims if p.HasAPI(UsdPhysics.ArticulationRootAPI)]
    rows.append(row(SIM, variant, "robot", "articulation_roots", len(roots), 1, "", "==",
                    note=", ".join(str(p.GetPath()) for p in roots)[:120]))
    rows.append(row(SIM, variant, "robot", "root_is_rigid_body",
                    "yes" if roots and all(p.HasAPI(UsdPhysics.RigidBodyAPI) for p in roots) else "no", "yes", "", "=="))
    massless = []
    for b in bodies:
        m = UsdPhysics.MassAPI(b)
        mass = m.GetMassAttr().Get() if b.HasAPI(UsdPhysics.MassAPI) else None
        inertia = m.GetDiagonalInertiaAttr().Get() if b.HasAPI(UsdPhysics.MassAPI) else None
        if not mass or mass <= 0 or inertia is None or min(inertia) <= 0:
            massless.append(b.GetName())
    rows.append(row(SIM, variant, "robot", "massless_bodies", len(massless), 0, "", "==",
                    note=f"{len(bodies)} rigid bodies" + (f"; e.g. {massless[0]}" if massless else "")))
    colliders = sum(p.HasAPI(UsdPhysics.CollisionAPI) for p in prims)
    rows.append(row(SIM, variant, "robot", "colliders", "yes" if colliders else "none", "yes", "", "==",
                    note=f"{colliders} CollisionAPI prims"))
    joints = [p for p in prims if p.IsA(UsdPhysics.Joint)]
    driven = {p.GetName() for p in joints if p.HasAPI(UsdPhysics.DriveAPI, "angular")}
    excluded = [p for p in joints if UsdPhysics.Joint(p).GetExcludeFromArticulationAttr().Get()]
    rows.append(row(SIM, variant, "robot", "drives", len(driven), motors, "", "==", note="angular DriveAPI joints"))
    for leg in legs:
        ex = [p.GetName() for p in excluded if p.GetName().startswith(f"{leg}_")]
        bad = [n for n in ex if n in driven]
        rows.append(row(SIM, variant, leg, "excluded_joints", len(ex), loops_per_leg, "", "==",
                        note=", ".join(ex) + (f"; driven: {', '.join(bad)}" if bad else "")))
        if bad:
            rows.append(row(SIM, variant, leg, "driven_excluded_joints", len(bad), 0, "", "=="))
    pairs = _contact_pairs(stage, bodies, joints, UsdPhysics)
    for leg in legs:
        open_pairs = [f"{a}-{b}" for a, b in pairs if a.startswith(f"{leg}_") and b.startswith(f"{leg}_")]
        rows.append(row(SIM, variant, leg, "unfiltered_leg_pairs", len(open_pairs), 0, "", "==",
                        note=", ".join(open_pairs[:3]) or "the leg's bodies never collide with each other"))
    err, where = joint_frame_error(stage)
    rows.append(row(SIM, variant, "robot", "joint_frame_error", err, FRAME_BOUND, "m",
                    note=f"{len(joints)} joints, worst {where.rsplit('/', 1)[-1]}"))
    return rows


def check_build(build_dir: Path) -> list:
    build_dir = Path(build_dir)
    design = load_design(build_dir)
    motors = len(LEGS) * (4 if design.limb.wheel else 3)
    rows = []
    for sub, variant, loops in (("usd", "closed", 1), ("open_chain/usd", "open-chain", 0)):
        for path in sorted((build_dir / sub).glob("*.usda")):
            rows += check_stage(path, variant, LEGS, motors, loops)
    return rows


@register_checker("usd", "USD: pxr.UsdValidation and the UsdPhysics articulation, loops, drives and masses")
def usd_checker(build_dir: Path) -> list:
    return check_build(build_dir)
