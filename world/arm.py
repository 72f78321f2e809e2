"""Herbert's arm: a planar two-link parallelogram arm in the vertical plane ahead of the robot.

Frame (the "arm plane", figure 3-2): u = metres forward of the front edge of the robot's
body, z = metres above the floor.  The hand point H is the centre of the fingertips
(mid-depth of the fingers, at their lower ends).  The parallelogram linkages keep the
fingers at a constant orientation, so the hand hangs from the wrist at a fixed offset.

Control path (figure 3-3): a velocity command (one of the 10 canonical directions of
figure 3-10, or stop) is turned into joint velocities by the mutant's inverse kinematics,
integrated into a setpoint per joint, and an analog position servo pulls the joint
towards the setpoint.  Nothing closes a velocity loop, so the hand speed is only roughly
1.3"/s and varies across the workspace.  When the hand is blocked the setpoint runs ahead
of the actual position; that servo error is what presses the hand against surfaces
(and survives after DEPOSIT, §3.4 UNCRASH).  The error is bounded because the integrator
saturates (`max_servo_error`).

Singularity (§3.5 EDGE): just beyond the lower outer corner of the logical workspace the
arm is fully stretched (elbow straight).  Leaving that configuration the controller
sometimes inverts the elbow; elbow-down the shoulder runs into its joint limit long
before home, so the arm can no longer park.  We model the choice of branch on leaving
full extension as a coin toss from the arm's own `numpy.random.Generator`.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from .solids import INCH

# Figure 3-10 shows 10 relative directions but the text never lists them; these are
# the directions the behaviours of §3.4-3.5 ask for, as (du, dz) unit-ish vectors:
#   up: OVER, BOUNCE          down: DESCEND          out: EXTEND, ENGARDE (2nd leg)
#   in: HOIST (2nd leg)       up_out: ENGARDE (1st leg), HOME      up_in: UNCRASH, HOME
#   down_in: BACK, HOME       down_out: HOME
#   skim: SURFACE ("forward and slightly down")
#   diagonal: DIAGONAL ("slight bit of forward velocity" on a mainly downward motion,
#             matched to the workspace's inner-top to outer-bottom diagonal, 12.5 x 39)
# Index 0 is stop (EGYPT, STOP, EDGE).  Command codes are the indices (runtime/interface).
ARM_DIRECTIONS: tuple[str, ...] = (
    "stop", "up", "down", "out", "in", "up_out", "up_in", "down_out", "down_in", "skim", "diagonal",
)
_DIR_VEC: dict[str, tuple[float, float]] = {
    "stop": (0.0, 0.0),
    "up": (0.0, 1.0),
    "down": (0.0, -1.0),
    "out": (1.0, 0.0),
    "in": (-1.0, 0.0),
    "up_out": (1.0, 1.0),
    "up_in": (-1.0, 1.0),
    "down_out": (1.0, -1.0),
    "down_in": (-1.0, -1.0),
    "skim": (1.0, -0.25),
    "diagonal": (12.5, -39.0),
}


def direction_vector(cmd: int | str) -> np.ndarray:
    """Unit vector (du, dz) of a command code or name; zero for stop."""
    return _direction(cmd)[0].copy()


@functools.lru_cache(maxsize=None)
def _direction(cmd: int | str) -> tuple[np.ndarray, bool]:
    """direction_vector(cmd) (read-only) and whether it moves: computed once per command,
    as Arm.step asks at every physics step."""
    name = ARM_DIRECTIONS[cmd] if isinstance(cmd, int) else cmd
    v = np.array(_DIR_VEC[name], dtype=float)
    n = float(np.hypot(*v))
    v = v / n if n > 0 else v
    v.setflags(write=False)
    return v, bool(np.any(v))


@dataclass(frozen=True)
class ArmGeometry:
    """Dimensions (metres, radians).  Chosen so that figure 3-2's facts hold: the logical
    workspace (12.5" x 39", centred 20" beyond the body) is reachable elbow-up, the arm
    is fully stretched just beyond its lower outer corner, and home (folded, in front of
    the body) is reachable only elbow-up."""

    shoulder: tuple[float, float] = (-3.0 * INCH, 45.0 * INCH)
    l1: float = 25.0 * INCH
    wrist_to_hand: tuple[float, float] = (1.5 * INCH, -6.5 * INCH)  # H = wrist + this
    q1_limits: tuple[float, float] = (math.radians(-75.0), math.radians(95.0))
    q2_limits: tuple[float, float] = (math.radians(-170.0), math.radians(170.0))
    ws_center_u: float = 20.0 * INCH
    ws_width: float = 12.5 * INCH
    ws_bottom: float = 1.0 * INCH
    ws_height: float = 39.0 * INCH
    home: tuple[float, float] = (4.0 * INCH, 30.0 * INCH)
    reach_margin: float = 1.002  # full extension lies this factor beyond the lower outer corner

    @property
    def ws_u(self) -> tuple[float, float]:
        return (self.ws_center_u - self.ws_width / 2, self.ws_center_u + self.ws_width / 2)

    @property
    def ws_z(self) -> tuple[float, float]:
        return (self.ws_bottom, self.ws_bottom + self.ws_height)

    @functools.cached_property
    def l2(self) -> float:
        """Forearm length: fixed by the lower-outer-corner condition (§3.5); computed once
        (fk and the Jacobian read it at every step)."""
        w = self.hand_to_wrist((self.ws_u[1], self.ws_z[0]))
        d = math.hypot(w[0] - self.shoulder[0], w[1] - self.shoulder[1])
        return d * self.reach_margin - self.l1

    def hand_to_wrist(self, h: tuple[float, float]) -> tuple[float, float]:
        return (h[0] - self.wrist_to_hand[0], h[1] - self.wrist_to_hand[1])

    # -- kinematics ---------------------------------------------------------------
    def fk(self, q: np.ndarray) -> np.ndarray:
        """Joint angles (q1 shoulder from horizontal, q2 elbow relative) -> hand point."""
        q1, q2 = float(q[0]), float(q[1])
        su, sz = self.shoulder
        wu = su + self.l1 * math.cos(q1) + self.l2 * math.cos(q1 + q2)
        wz = sz + self.l1 * math.sin(q1) + self.l2 * math.sin(q1 + q2)
        return np.array([wu + self.wrist_to_hand[0], wz + self.wrist_to_hand[1]])

    def jacobian(self, q: np.ndarray) -> np.ndarray:
        q1, q2 = float(q[0]), float(q[1])
        a, b = self.l1, self.l2
        return np.array([
            [-a * math.sin(q1) - b * math.sin(q1 + q2), -b * math.sin(q1 + q2)],
            [a * math.cos(q1) + b * math.cos(q1 + q2), b * math.cos(q1 + q2)],
        ])

    def ik(self, h: tuple[float, float] | np.ndarray, elbow_up: bool = True) -> np.ndarray | None:
        """Hand point -> joint angles on the requested branch, or None if out of reach.
        Elbow-up is q2 <= 0 (the forearm bends clockwise from the upper arm)."""
        wu, wz = self.hand_to_wrist((float(h[0]), float(h[1])))
        du, dz = wu - self.shoulder[0], wz - self.shoulder[1]
        d2 = du * du + dz * dz
        c2 = (d2 - self.l1 ** 2 - self.l2 ** 2) / (2 * self.l1 * self.l2)
        if c2 > 1.0 + 1e-9 or c2 < -1.0:
            return None
        q2 = math.acos(min(1.0, c2)) * (-1.0 if elbow_up else 1.0)
        q1 = math.atan2(dz, du) - math.atan2(self.l2 * math.sin(q2), self.l1 + self.l2 * math.cos(q2))
        q1 = (q1 + math.pi) % (2 * math.pi) - math.pi
        return np.array([q1, q2])

    def within_limits(self, q: np.ndarray) -> bool:
        return (self.q1_limits[0] <= q[0] <= self.q1_limits[1]
                and self.q2_limits[0] <= q[1] <= self.q2_limits[1])

    def reachable(self, h: tuple[float, float], elbow_up: bool = True) -> bool:
        q = self.ik(h, elbow_up)
        return q is not None and self.within_limits(q)


@dataclass
class Arm:
    """Setpoint integrators + servos for the shoulder and elbow (figure 3-3).

    `step(dt, command)` integrates the commanded direction.  In free space the hand
    follows the setpoint with a first-order servo lag; inside `HandWorld` the workspace
    physics moves the hand and reports it back through `set_actual`, and the setpoint
    is kept within `max_servo_error` of it (integrator saturation).
    """

    geometry: ArmGeometry = field(default_factory=ArmGeometry)
    rng: np.random.Generator = field(default_factory=lambda: np.random.default_rng(0))
    speed: float = 1.3 * INCH           # nominal hand speed (§3.1), m/s
    speed_variation: float = 0.15       # +-15% across the workspace (§3.1 "varies somewhat")
    max_joint_rate: float = math.radians(6.0)  # servo slew limit, rad/s
    servo_tau: float = 0.12             # free-space servo lag, s
    max_servo_error: float = 0.5 * INCH  # integrator saturation, hand-space metres
    singular_q2: float = math.radians(0.6)  # |q2| below this counts as fully stretched
    invert_probability: float = 0.3     # "sometimes inverts the elbow" (§3.5)

    def __post_init__(self) -> None:
        q = self.geometry.ik(self.geometry.home, elbow_up=True)
        assert q is not None
        self.q_setpoint = q.copy()
        self.hand = self.geometry.fk(q)         # actual hand point (u, z)
        self.elbow_up = True
        self._at_singularity = False
        self._target: tuple[tuple[float, float], np.ndarray] | None = None

    # -- state --------------------------------------------------------------------
    @property
    def target(self) -> np.ndarray:
        """Where the servos are trying to put the hand (FK of the setpoints; remembered for
        the last setpoints, which every physics step reads two or three times)."""
        key = (float(self.q_setpoint[0]), float(self.q_setpoint[1]))
        hit = self._target
        if hit is None or hit[0] != key:
            hit = self._target = (key, self.geometry.fk(self.q_setpoint))
        return hit[1].copy()

    @property
    def q_actual(self) -> np.ndarray:
        q = self.geometry.ik(self.hand, self.elbow_up)
        return q if q is not None else self.q_setpoint.copy()

    @property
    def servo_error(self) -> np.ndarray:
        """Setpoint minus actual, hand space (m): the force the servos apply ~ this."""
        return self.target - self.hand

    def place(self, hand: tuple[float, float], elbow_up: bool = True) -> None:
        """Teleport (test set-up): servo at rest at `hand`."""
        q = self.geometry.ik(hand, elbow_up)
        if q is None:
            raise ValueError(f"hand point {hand} out of reach")
        self.q_setpoint = q
        self.hand = self.geometry.fk(q)
        self.elbow_up = elbow_up

    def speed_factor(self, q: np.ndarray) -> float:
        # The mutant's table-driven IK has position-dependent gain errors: smooth, fixed.
        return 1.0 + self.speed_variation * math.sin(2.3 * q[0] - 1.1 * q[1] + 0.4)

    # -- dynamics -------------------------------------------------------------------
    def step(self, dt: float, command: int | str) -> None:
        g = self.geometry
        v, moving = _direction(command)
        q = self.q_setpoint
        if moving:
            v = v * self.speed * self.speed_factor(q)
            stretched = abs(q[1]) < self.singular_q2
            if stretched:
                radial = self._radial(q)
                if float(v @ radial) < 0.0 and not self._at_singularity:
                    # Leaving full extension: both elbow branches are equally near.
                    self._at_singularity = True
                    invert = self.rng.random() < self.invert_probability
                    self.elbow_up = not invert if self.elbow_up else invert
                    q = q.copy()
                    q[1] = (-1.0 if self.elbow_up else 1.0) * self.singular_q2 * 1.5
            else:
                self._at_singularity = False
            J = g.jacobian(q)
            lam = 0.02 * (g.l1 + g.l2)  # damped least squares: finite rates at the singularity
            qdot = J.T @ np.linalg.solve(J @ J.T + lam * lam * np.eye(2), v)
            peak = float(np.max(np.abs(qdot)))
            if peak > self.max_joint_rate:
                qdot *= self.max_joint_rate / peak
            qn = q + qdot * dt
            # The elbow cannot pass through straight in one step: it stops stretched.
            if qn[1] * q[1] < 0.0 or abs(qn[1]) < 1e-9:
                qn[1] = math.copysign(1e-6, q[1] if q[1] != 0 else (-1.0 if self.elbow_up else 1.0))
            qn[0] = min(max(qn[0], g.q1_limits[0]), g.q1_limits[1])
            qn[1] = min(max(qn[1], g.q2_limits[0]), g.q2_limits[1])
            self.q_setpoint = qn
            self.elbow_up = qn[1] <= 0.0
        # Free-space servo: the hand lags the setpoint.
        a = 1.0 - math.exp(-dt / self.servo_tau)
        self.hand = self.hand + a * (self.target - self.hand)

    def set_actual(self, hand: np.ndarray) -> None:
        """Physics reports where the hand really is; saturate the integrators."""
        self.hand = np.asarray(hand, dtype=float).copy()
        err = self.target - self.hand
        n = float(np.hypot(*err))
        if n > self.max_servo_error:
            goal = self.hand + err * (self.max_servo_error / n)
            q = self.geometry.ik(goal, self.elbow_up)
            if q is not None and self.geometry.within_limits(q):
                self.q_setpoint = q

    def _radial(self, q: np.ndarray) -> np.ndarray:
        """Unit vector from shoulder to wrist (the direction of full extension)."""
        g = self.geometry
        w = np.array(g.hand_to_wrist(tuple(g.fk(q))))
        r = w - np.array(g.shoulder)
        return r / float(np.hypot(*r))
