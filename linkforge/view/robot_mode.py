"""The robot mode: a build directory's whole robot as MuJoCo loads it (mjcf/robot.xml and its
meshes), with a slider per motor. The loops stay closed: the passive joints of each limb follow
from the loop solver (linkforge.model.limb.loop_joint_angles) and the page shows the largest gap
between the two sides of any loop cut."""

from __future__ import annotations

import logging
import math
import threading
from pathlib import Path

import numpy as np

from linkforge.kinematics.limb import CoaxialLimb
from linkforge.view.mjscene import MjScene
from linkforge.view.source import ViewError

log = logging.getLogger(__name__)

LEGS = ("FL", "FR", "RL", "RR")
MOTORS = (("hip", "hip"), ("motor_a", "motor A"), ("motor_b", "motor B"))


class RobotView:
    def __init__(self, server, build_dir: Path, design):
        import mujoco

        self.server = server
        self.build_dir = Path(build_dir)
        self.design = design
        xml = self.build_dir / "mjcf" / "robot.xml"
        try:
            self.m = mujoco.MjModel.from_xml_path(str(xml))
        except ValueError as exc:
            raise ViewError(f"robot model = {str(xml)!r} does not load in MuJoCo: {str(exc).splitlines()[0]}") from None
        self.d = mujoco.MjData(self.m)
        self.limb = CoaxialLimb(design.limb)
        self.q = {leg: np.zeros(3) for leg in LEGS}
        self.theta1_range = _theta1_range(self.build_dir, self.limb)
        self._lock = threading.Lock()
        self.revision = 0
        self.gap = float("nan")
        self._adr = {}
        for leg in LEGS:
            for j in ("hip", "motor_a", "motor_b", "j2", "j4"):
                jid = mujoco.mj_name2id(self.m, mujoco.mjtObj.mjOBJ_JOINT, f"{leg}_{j}")
                if jid < 0:
                    raise ViewError(f"robot model = {str(xml)!r} has no joint {leg}_{j}: it is not a linkforge quadruped")
                self._adr[leg, j] = (int(self.m.jnt_qposadr[jid]), self.m.jnt_range[jid].copy())
        server.scene.set_up_direction("+z")
        cam = server.initial_camera
        cam.position, cam.look_at = (0.7, -0.7, 0.45), (0.0, 0.0, 0.15)
        server.scene.add_grid("/ground", width=2.0, height=2.0, cell_size=0.1)
        self.scene = MjScene(server, self.m, "/robot", layers=("visual",))
        self._make_gui()
        self.apply()

    def _make_gui(self) -> None:
        g = self.server.gui
        self.toggles = {}
        with g.add_folder("Show"):
            for layer, label, on in (("visual", "meshes", True), ("collision", "collision shapes", False),
                                     ("closures", "loop-closure frames", False), ("com", "centres of mass", False),
                                     ("axes", "joint axes", False)):
                cb = g.add_checkbox(label, initial_value=on)
                cb.on_update(lambda _e, layer=layer, cb=cb: self._toggle(layer, cb.value))
                self.toggles[layer] = cb
        self.sliders = {}
        for leg in LEGS:
            with g.add_folder(f"{leg} motors", expand_by_default=leg == "FL"):
                for j, label in MOTORS:
                    lo, hi = (math.degrees(v) for v in self._adr[leg, j][1])
                    s = g.add_slider(f"{leg} {label} (deg)", min=round(lo, 1), max=round(hi, 1), step=0.1,
                                     initial_value=0.0)
                    s.on_update(lambda e, leg=leg: e.client is not None and self._on_slider(leg))
                    self.sliders[leg, j] = s
        with g.add_folder("Robot"):
            self.info = g.add_markdown("")

    def _toggle(self, layer: str, on: bool) -> None:
        self.scene.show(layer, on)
        self.apply()

    def _on_slider(self, leg: str) -> None:
        q = np.radians([self.sliders[leg, j].value for j, _ in MOTORS])
        self.set_motors(leg, q)

    def set_motors(self, leg: str, q) -> np.ndarray:
        """Put one leg's motors at q (hip, motor A, motor B; rad, zero at home), keeping theta1 inside
        the contact-sweep range (motor B gives way); returns the q used."""
        q = np.array(q, dtype=float)
        lo, hi = self.theta1_range
        th = self.limb.theta1(q)
        if not lo <= th <= hi:
            q[2] += float(np.clip(th, lo, hi) - th)
        for (j, _), v in zip(MOTORS, q, strict=True):
            self.sliders[leg, j].value = round(math.degrees(v), 1)  # server-side set: no callback acts
        self.q[leg] = q
        self.apply()
        return q

    def apply(self) -> float:
        """Write every leg's motors and solver-closed passive joints into qpos, pose the scene;
        returns the largest loop-closure gap (m)."""
        import mujoco

        from linkforge.model.limb import loop_joint_angles

        with self._lock:
            qpos = self.d.qpos
            qpos[:] = self.m.qpos0
            for leg in LEGS:
                q = self.q[leg]
                j2, j4 = loop_joint_angles(self.limb, q)
                for j, v in zip(("hip", "motor_a", "motor_b", "j2", "j4"), (*q, j2, j4), strict=True):
                    qpos[self._adr[leg, j][0]] = float(v)
            mujoco.mj_kinematics(self.m, self.d)
            self.scene.update(self.d)
            self.gap = self.scene.closure_gap(self.d)
            self.revision += 1
        if hasattr(self, "info"):
            self._info()
        return self.gap

    def _info(self) -> None:
        mass = float(self.m.body_mass.sum())
        self.info.content = (f"**{self.design.name}** from `{self.build_dir}`  \nmass {mass:.3f} kg, "
                             f"{self.m.nbody - 1} bodies, {len(self.scene.closure_pairs)} closure constraints  \n"
                             f"largest loop-closure gap: {1000 * self.gap:.2e} mm")

    def close(self) -> None:
        pass


def _theta1_range(build_dir: Path, limb: CoaxialLimb) -> tuple[float, float]:
    """The loop input angle's contact-sweep range recorded in the build's design.json (absolute, rad);
    without one, (5, 175) deg on the home angle's half-turn."""
    import json

    try:
        lim = json.loads((build_dir / "design.json").read_text())["mass_properties"]["joint_limits"]["theta1"]
        return float(lim[0]), float(lim[1])
    except (KeyError, OSError, ValueError, TypeError):
        base = math.floor(limb.home[0] / math.pi) * math.pi
        return base + math.radians(5.0), base + math.pi - math.radians(5.0)



