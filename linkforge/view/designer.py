"""The design mode's model, free of any GUI: a design from the controls' values, and everything the
page draws for it (posed parts, the foot's workspace and path, the contact-sweep limits, mass and
print plates). `Snapshot.make` raises the same LinkforgeError the CLI would print."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from linkforge.design.params import RobotDesign
from linkforge.kinematics.limb import CoaxialLimb, limb_frames

LIMB_BODIES = ("hip", "link1", "link2", "link3", "link4")
WORKSPACE_SAMPLES = 3000
PATH_SAMPLES = 181


@dataclass(frozen=True)
class Controls:
    """The design controls' values, as the page holds them (lengths m, angles deg)."""

    type: str = "bennett"
    a: float = 0.134
    b: float = 0.134
    alpha: float = 45.0
    beta: float = 135.0
    branch: int = 0
    motor: str = "XM430-W210"
    wheel: bool = False

    @classmethod
    def of(cls, d: RobotDesign) -> "Controls":
        lp = d.loop
        return cls(lp.type, lp.a, lp.b, math.degrees(lp.alpha), math.degrees(lp.beta), lp.branch, d.limb.motor,
                   d.limb.wheel)

    def design(self) -> RobotDesign:
        """The robot design these values describe; a Bennett loop's b follows from a, alpha, beta
        (a / sin(alpha) = b / sin(beta)), a planar loop has no twists, a spherical one no lengths."""
        from linkforge.design import design

        t = self.type
        kw = {"a": None, "b": None, "alpha_deg": None, "beta_deg": None}
        if t == "bennett":
            kw.update(a=self.a, alpha_deg=self.alpha, beta_deg=self.beta)
        elif t == "planar":
            kw.update(a=self.a, b=self.b)
        else:
            kw.update(alpha_deg=self.alpha, beta_deg=self.beta)
        d = design(type=t, branch=self.branch, wheel=self.wheel, **kw)
        if self.motor != d.limb.motor:
            d = d.with_limb(motor=self.motor)
        return d


@dataclass
class Snapshot:
    """One meshed design and what the page draws of it, in the body frame (x forward, z up)."""

    design: RobotDesign
    limb: CoaxialLimb
    parts: object  # linkforge.mesh.Parts
    mount: np.ndarray  # (4, 4) the FL hip mount in the body frame
    meshes: dict  # body -> trimesh in its body frame (left limb) ; "body_front"/"body_rear" in the base frame
    theta1_range: tuple[float, float]  # rad, absolute, from the contact sweep
    stops: dict  # what ends the input angle's range at each end
    workspace: np.ndarray  # (n, 3) foot points in the body frame
    foot_path: np.ndarray  # (PATH_SAMPLES, 3) the foot over theta1_range at hip = motor A = 0
    mass: float  # kg, whole robot
    plates: int
    extras: dict = field(default_factory=dict)

    @classmethod
    def make(cls, d: RobotDesign, cache_dir=None) -> "Snapshot":
        from linkforge.mesh import build_parts
        from linkforge.mesh.plate import layout
        from linkforge.model.robot import hip_points

        limb = CoaxialLimb(d.limb)
        _ = limb.home  # refuses an unreachable standing height before meshing
        parts = build_parts(d, cache_dir=cache_dir)
        mount = np.eye(4)
        mount[:3, 3] = hip_points(d)["FL"]
        meshes = {k: parts.parts[f"FL_{'wheel_hub' if k == 'wheel' else k}"].mesh for k in _bodies(d)}
        meshes.update({k: parts.parts[k].mesh for k in ("body_front", "body_rear")})
        lim = parts.joint_limits
        lo, hi = (float(v) for v in lim["theta1"])
        rel = np.array([lim["hip"], lim["motor_a"], lim["motor_b"]], dtype=float)
        q = np.random.default_rng(0).uniform(rel[:, 0], rel[:, 1], size=(WORKSPACE_SAMPLES, 3))
        th1 = limb.theta1(q)
        q = q[(th1 > lo) & (th1 < hi)]  # within the loop's contact-free range too
        ws = _to_body(mount, limb.fk(q))
        t = np.linspace(lo, hi, PATH_SAMPLES)
        qp = np.zeros((t.size, 3))
        qp[:, 2] = t - limb.home[0]
        path = _to_body(mount, limb.fk(qp))
        st = parts.settings
        plates = len(layout({k: p.mesh for k, p in parts.parts.items()}, bed=st.bed, spacing=st.plate_spacing))
        return cls(d, limb, parts, mount, meshes, (lo, hi), parts.contact.get("theta1", {}), ws, path,
                   parts.total_mass(), plates)

    def q_of(self, theta1: float) -> np.ndarray:
        """Motor angles that put the loop at input angle theta1 (rad) with hip and motor A at home."""
        return np.array([0.0, 0.0, float(theta1) - self.limb.home[0]])

    def poses(self, theta1: float) -> dict[str, np.ndarray]:
        """Body-frame poses of the limb's bodies, joint frames and foot at input angle theta1."""
        fr = limb_frames(self.limb, self.q_of(theta1))
        out = {k: self.mount @ v for k, v in fr.items()}
        if self.design.limb.wheel:
            out["wheel"] = out["link2"] @ np.asarray(self.parts.frames["wheel"], dtype=float)
        return out

    def summary(self) -> dict:
        lo, hi = self.theta1_range
        return {
            "name": self.design.name,
            "mass_kg": self.mass,
            "plates": self.plates,
            "theta1_deg": (math.degrees(lo), math.degrees(hi)),
            "home_theta1_deg": math.degrees(self.limb.home[0]),
            "stops": {end: (s or {}).get("contact") or (s or {}).get("note") or "bound"
                      for end, s in self.stops.items()},
        }


def _bodies(d: RobotDesign) -> tuple[str, ...]:
    return LIMB_BODIES + (("wheel",) if d.limb.wheel else ())


def _to_body(mount: np.ndarray, p: np.ndarray) -> np.ndarray:
    return p @ mount[:3, :3].T + mount[:3, 3]
