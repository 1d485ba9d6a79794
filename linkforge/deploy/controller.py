"""The control loop: a trained policy driving the servos at its training rate (50 Hz).

Each cycle: one sync read of every servo's Present Current, Velocity and Position, one IMU read, the
observation, the policy, the joint targets (home + action_scale x action, held to the build's motor
and loop limits), one sync write of Goal Position (or of Goal Current through the motor model:
torque = kp (target - q) - kd qd, current = torque / (stall torque / stall current)).

Safety:
- torque is enabled only after every servo answered its ping with the robot's model number and took
  its limits (Min/Max Position Limit: the servo itself refuses targets outside them), its gains and
  its bus watchdog (the servo holds if the controller goes silent);
- watchdog: a cycle whose read fails (a silent servo, a corrupt packet, the IMU) holds (no new
  targets: the servos keep their last goal; in current mode the current goes to 0), and a cycle that
  overruns its period counts as missed; `hold_cycles` failed or missed cycles in a row turn the
  torque off and end the run with a WatchdogError;
- every way out of the loop (the end, an error, Ctrl-C, SIGTERM) turns the torque off first and asks
  each servo to confirm it; a signal's time to torque-off is reported;
- dry run: reads and runs the policy, never writes (torque stays as it is).
"""

from __future__ import annotations

import logging
import signal
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from linkforge.deploy import control_table as ct
from linkforge.deploy.errors import BusError, DeployError, WatchdogError
from linkforge.rl.mdp.actions import TARGET_MARGIN

log = logging.getLogger(__name__)
ACTIONS = ("position", "current")
LATENCIES = ("trained", "none")


@dataclass(frozen=True)
class DeployRequest:
    policy: Path
    port: str
    imu_port: str
    calibration: Path
    baud: int = 1_000_000
    ids: tuple[int, ...] = tuple(range(1, 13))
    seconds: float = 0.0  # 0: until interrupted
    command: tuple[float, float, float] = (0.0, 0.0, 0.0)  # vx m/s, vy m/s, heading rad (or yaw rate)
    action: str = "position"
    dry_run: bool = False
    latency: str = "trained"  # "trained": targets act one period after their read when the policy trained so
    hold_cycles: int = 5  # failed or overrun cycles in a row before the torque goes off
    limit_margin: float = TARGET_MARGIN  # rad inside the build's limits (training's, with control.clip_targets)
    watchdog_ms: int = 100  # the servos' own bus watchdog
    build: Path | None = None  # the robot's build (default: the policy's robot, built and cached)

    def __post_init__(self):
        if self.latency not in LATENCIES:
            raise DeployError(f"latency = {self.latency!r} is unknown: choose one of {', '.join(LATENCIES)}")
        if self.action not in ACTIONS:
            raise DeployError(f"action = {self.action!r} is unknown: choose one of {', '.join(ACTIONS)}")
        if not self.seconds >= 0:
            raise DeployError(f"seconds = {self.seconds!r} is invalid: it must be >= 0 (0: until interrupted)")
        if not 1 <= self.hold_cycles <= 50:
            raise DeployError(f"hold_cycles = {self.hold_cycles!r} is invalid: it must be in [1, 50]")


@dataclass
class DeployReport:
    cycles: int = 0
    seconds: float = 0.0
    latency_ms: list = field(default_factory=list)  # read -> write, per cycle
    periods_ms: list = field(default_factory=list)  # start to start
    held: int = 0
    torque_off_ms: float | None = None  # from a signal to torque off
    unconfirmed: list = field(default_factory=list)

    @property
    def rate_hz(self) -> float:
        return self.cycles / self.seconds if self.seconds > 0 else 0.0

    @property
    def p99_ms(self) -> float:
        return float(np.percentile(self.latency_ms, 99)) if self.latency_ms else 0.0


@dataclass(frozen=True)
class Robot:
    """What deploy knows of the robot: its design, limits, motor and home pose."""

    design: object
    limits: object
    motor: str
    servo: ct.ServoModel
    stall: float
    robot_xml: Path


def robot_of(cfg: dict, build: Path | None = None) -> Robot:
    from linkforge.deploy.emulator import build_paths
    from linkforge.deploy.servos import joint_limits
    from linkforge.design.hardware import MOTORS
    from linkforge.rl.robot import design_of_env, read_design
    from linkforge.rl.scene import robot_xml_path

    if build is not None:
        xml, dfile = build_paths(build)
        design = read_design(dfile, "build")
    else:
        design = design_of_env(cfg["env"], "policy config")
        xml = robot_xml_path(design, "closed")
    if design.limb.wheel:
        raise DeployError("the wheel-leg robot is not supported by deploy yet: its 16 servos include wheels")
    motor = design.limb.motor
    return Robot(design, joint_limits(xml, design), motor, ct.servo_model(motor), MOTORS[motor].stall_torque,
                 Path(xml))


class _SignalClock:
    """Records when SIGINT or SIGTERM arrived, then lets the handler that was there act (raise)."""

    def __init__(self):
        self.at = None
        self.prev = {}

    def __enter__(self):
        for s in (signal.SIGINT, signal.SIGTERM):
            try:
                self.prev[s] = signal.signal(s, self._handle)
            except ValueError:  # not the main thread
                pass
        return self

    def _handle(self, signum, frame):
        self.at = time.monotonic()
        prev = self.prev.get(signum)
        if callable(prev):
            prev(signum, frame)
        raise KeyboardInterrupt

    def __exit__(self, *exc):
        for s, h in self.prev.items():
            signal.signal(s, h)


def _sleep_until(t: float) -> None:
    while True:
        dt = t - time.monotonic()
        if dt <= 0:
            return
        time.sleep(dt if dt > 0.002 else 0.0002)


class _ControlLoop:
    """One run on the bus: the policy, the robot, the servos and the IMU, and what a cycle hands the next."""

    def __init__(self, req: DeployRequest, echo):
        import torch

        from linkforge.deploy import calibration
        from linkforge.deploy.bus import ServoBus
        from linkforge.deploy.observations import Observer
        from linkforge.rl.policy import load_policy

        torch.set_num_threads(1)
        self.req, self.echo = req, echo
        self.policy, cfg = load_policy(req.policy)
        self.robot = robot_of(cfg, req.build)
        c = cfg["control"]
        self.observer = Observer(cfg, np.zeros(12), req.command)
        self.cal = calibration.load(req.calibration, self.robot.design.name, self.robot.motor, req.ids)
        self.period = float(cfg["sim"]["dt"]) * int(cfg["sim"]["decimation"])
        self.scale, self.clip = float(c["action_scale"]), float(c["clip_actions"])
        self.kp, self.kd = float(c["stiffness"]), float(c["damping"])
        self.kt = self.robot.servo.torque_per_amp(self.robot.stall)
        # the policy's training latency (control.action_latency): a cycle writes the targets of the
        # cycle before, so that each acts one period after the read it came from, as in training
        self.delay = int(c.get("action_latency", 0)) if req.latency == "trained" else 0
        self.report = DeployReport()
        self.bus = ServoBus(req.port, req.baud, req.ids, self.robot.servo)
        self.imu = None
        self.torque = False
        self.t0 = None
        self.last_action = np.zeros(12)
        self.pending = np.zeros(12)
        self.bad = 0  # failed or overrun cycles in a row

    def start(self) -> None:
        """Every servo answers, the IMU opens, the policy is warm; then (not in a dry run) the servos take their
        limits, gains and watchdog and the torque goes on."""
        import torch

        from linkforge.deploy.imu import BNO055

        req, bus, lim = self.req, self.bus, self.robot.limits
        bus.open()
        bus.ping_all()
        self.imu = BNO055(req.imu_port)
        warm = torch.zeros(1, len(self.observer(np.zeros(12), np.zeros(12), (1.0, 0.0, 0.0, 0.0), np.zeros(3),
                                                np.zeros(12))[0]))
        for _ in range(3):  # TorchScript optimizes on its first calls: not inside the first cycles
            self.policy(warm)
        self.observer.heading = None
        if not req.dry_run:
            lo = self.cal.counts(lim.motor[:, 0] + req.limit_margin * 0.5)
            hi = self.cal.counts(lim.motor[:, 1] - req.limit_margin * 0.5)
            bus.configure(req.action if req.action == "current" else "position", np.minimum(lo, hi),
                          np.maximum(lo, hi), ct.gains_from_pd(self.kp, self.kd, self.robot.stall),
                          max(1, min(127, req.watchdog_ms // 20)))
            self.torque = True
            bus.torque_on()
            self.echo(f"torque on: {len(req.ids)} servos, {req.action} control at {1 / self.period:.0f} Hz")
        if self.delay:
            self.echo(f"targets act one period ({self.period * 1e3:.0f} ms) after their read, as the policy trained")

    def cycles(self, stop) -> None:
        """One cycle every period until req.seconds pass or `stop()` returns true."""
        req, report, period = self.req, self.report, self.period
        self.t0 = time.monotonic()
        next_t = last_start = self.t0
        while True:
            start = time.monotonic()
            if (req.seconds and start - self.t0 >= req.seconds) or (stop is not None and stop()):
                break
            if report.cycles:
                report.periods_ms.append((start - last_start) * 1e3)
            last_start = start
            try:
                counts, vel, _cur = self.bus.read_state()
                quat, gyro = self.imu.read()
            except BusError as exc:
                self._hold(exc)
                next_t += period
                _sleep_until(next_t)
                continue
            self._act(start, counts, vel, quat, gyro)
            next_t += period
            if next_t < time.monotonic() - period:  # far behind: start the schedule again from now
                next_t = time.monotonic()
            _sleep_until(next_t)
        report.seconds = time.monotonic() - self.t0

    def _hold(self, exc: BusError) -> None:
        """A cycle without the robot's state: no new targets (in current mode the current goes to 0)."""
        self.bad += 1
        self.report.held += 1
        log.warning("hold (%d of %d): %s", self.bad, self.req.hold_cycles, exc)
        if self.bad >= self.req.hold_cycles:
            raise WatchdogError(f"{exc}; {self.bad} cycles in a row without the robot's state: torque off") from None
        if self.torque and self.req.action == "current":
            self.bus.release()
            self.bus.sync_write("goal_current", [0] * 12)

    def _act(self, start: float, counts, vel, quat, gyro) -> None:
        """The observation, the policy and the targets written (unless a dry run); an overrun counts as held."""
        import torch

        req, cal, report, period = self.req, self.cal, self.report, self.period
        q = cal.angles(counts)
        qd = cal.sign * vel * ct.VELOCITY_UNIT
        obs = self.observer(q, qd, quat, gyro, self.last_action)
        action = self.policy(torch.as_tensor(obs, dtype=torch.float32))[0].numpy().astype(float)
        action = np.clip(action, -self.clip, self.clip)
        target = self.robot.limits.clip(self.scale * action, req.limit_margin)
        if self.delay:
            target, self.pending = self.pending, target
        if not req.dry_run:
            if req.action == "position":
                self.bus.sync_write("goal_position", cal.counts(target))
            else:
                amps = (self.kp * (target - q) - self.kd * qd) / self.kt
                limit = self.robot.servo.current_limit
                self.bus.sync_write("goal_current", np.clip(np.rint(cal.sign * amps / ct.CURRENT_UNIT), -limit, limit))
        self.last_action = action
        done = time.monotonic()
        report.latency_ms.append((done - start) * 1e3)
        report.cycles += 1
        overrun = done - start > period
        self.bad = self.bad + 1 if overrun else 0
        if overrun:
            report.held += 1
            log.warning("cycle overran its %.0f ms period (%.1f ms)", period * 1e3, (done - start) * 1e3)
            if self.bad >= req.hold_cycles:
                raise WatchdogError(f"{self.bad} cycles in a row overran the {period * 1e3:.0f} ms period: torque off")

    def shutdown(self, clock: _SignalClock) -> None:
        """Every way out: the torque off (each servo asked to confirm), the IMU and the bus closed."""
        report, bus, n_ids = self.report, self.bus, len(self.req.ids)
        if report.cycles and not report.seconds:
            report.seconds = time.monotonic() - self.t0
        if self.torque:
            report.unconfirmed = bus.torque_off()
            if clock.at is not None:
                report.torque_off_ms = (bus.torque_off_sent - clock.at) * 1e3
            n = n_ids - len(report.unconfirmed)
            self.echo(f"torque off: {n} of {n_ids} servos confirmed"
                      + (f" ({report.torque_off_ms:.1f} ms after the signal)" if report.torque_off_ms is not None else "")
                      + (f"; not confirmed: {report.unconfirmed}" if report.unconfirmed else ""))
        if self.imu is not None:
            self.imu.close()
        bus.close()


def run(req: DeployRequest, echo=lambda msg: None, stop=None) -> DeployReport:
    """Run the policy on the bus until req.seconds pass, `stop()` returns true, or a signal."""
    loop = _ControlLoop(req, echo)
    with _SignalClock() as clock:
        try:
            loop.start()
            loop.cycles(stop)
        finally:
            loop.shutdown(clock)
    return loop.report
