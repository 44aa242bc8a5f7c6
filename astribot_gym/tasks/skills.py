"""The skill library the scripted experts are built from (end-effector space, privileged state).

Every skill is a generator of 29-D EE actions in the env's action representation. Targets are poses in
the robot's base frame (`pose_math` 9-vectors); a skill moves the controller's targets toward them at a
bounded speed and ends when they are reached (and, when asked, tracked).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Mapping

import numpy as np
import pinocchio as pin

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm


#: Time (s) a skill's motion takes to reach full speed and to stop from it.
RAMP_SECONDS = 0.5

#: A `move` lets the recorder perturb the hands (`Skills.hands_perturbable`) while its targets still need
#: more than this (s, at full speed) to arrive: the perturbation (fading over 0.2 s) then ends before they
#: do, and the move's own arrival check stays exact.
REACH_MARGIN = 0.5


def gripper_pose(position: np.ndarray, approach: np.ndarray, jaw: np.ndarray) -> np.ndarray:
    """Pose vector for an end effector at `position` approaching along `approach` with the jaws closing
    along `jaw` (made orthogonal to the approach)."""
    z = np.asarray(approach, dtype=np.float64)
    z = z / np.linalg.norm(z)
    x = np.asarray(jaw, dtype=np.float64) - np.dot(jaw, z) * z
    x = x / np.linalg.norm(x)
    return pm.pose_to_vector(position, np.column_stack([x, np.cross(z, x), z]))


class Skills:
    """Building blocks of expert plans for one episode of a `TaskEnv` in EE action mode.

    Holds the commands that persist between skills: gripper closures, head angles, base velocity.
    `rng` and `noise` drive the documented expert diversity (`jitter`).
    """

    def __init__(self, env, rng: np.random.Generator, noise: float = 1.0):
        if env.controller.__class__.__name__ != "EEController":
            raise ValueError("experts act through the end-effector action mode (action_mode='ee')")
        self.env = env
        self.ctx = env.ctx
        self.controller = env.controller
        self.rng = rng
        self.noise = noise
        targets = env.robot.servo_targets(env.data)
        self.grippers = targets[cv.DOF_SLICES["gripper"]].copy()
        self.head = targets[cv.DOF_SLICES["head"]].copy()
        self.base_velocity = np.zeros(3)
        #: While not None, the base keeps station: each action's base velocity is this law's (`approach`'s
        #: `hold`), until the next `approach` or `drive`.
        self._station: Callable[[], np.ndarray] | None = None
        self._driving = False
        #: Set by a plan through a phase that needs a steady base (letting go of an object in a tight
        #: place): the recorder's perturbation then fades out (`perturbable`).
        self.steady = False
        #: Whether the last action came from a `move` whose targets are still more than REACH_MARGIN away.
        self.reaching = False
        #: Set by a plan that errs on purpose: arm -> the offset (m, base frame) by which the goals it
        #: executes differ from those it means (`Expert.label_offsets`); empty: none.
        self.label_offsets: dict[str, np.ndarray] = {}

    @property
    def base_feedback(self) -> bool:
        """Whether the base command is a feedback law now (an `approach` under way, or keeping station): a
        perturbed base is then corrected by the next actions (the recorder's DART perturbation applies only
        then)."""
        return self._driving or self._station is not None

    @property
    def perturbable(self) -> bool:
        """Whether the recorder may perturb the base now: its command is a feedback law and the plan has
        not asked for a steady base."""
        return self.base_feedback and not self.steady

    @property
    def hands_perturbable(self) -> bool:
        """Whether the recorder may perturb the hands' targets now: a `move` heads for its goals from
        wherever the targets are (so it corrects a perturbation), is not about to arrive, and the plan has
        not asked for steadiness."""
        return self.reaching and not self.steady

    # ------------------------------------------------------------------------------------ primitives
    def jitter(self, scale: float | np.ndarray, size: int | None = None) -> np.ndarray | float:
        """Uniform noise in [-scale, scale] times the expert's noise level, drawn independently per
        element of an array `scale` (or `size` draws of a scalar one)."""
        if size is None:
            size = np.shape(scale) or None
        return self.noise * self.rng.uniform(-1.0, 1.0, size) * scale

    def action(
        self, targets: Mapping[str, np.ndarray] | None = None, torso_delta: np.ndarray | None = None
    ) -> np.ndarray:
        """The action moving the arm targets to `targets` (base frame) with the current persistent
        commands (grippers, head, base velocity)."""
        a = self.controller.hold_action(self.env.data)
        representation = self.controller.representation
        for arm, pose in (targets or {}).items():
            delta = pm.delta(self.controller.ee_targets[arm], pose, representation)
            a[cv.EE_ACTION_SLICES[f"ee_{arm}"]] = delta
        if self._station is not None:
            self.base_velocity = self._station()
        a[cv.EE_ACTION_SLICES["base"]] = self.base_velocity
        if torso_delta is not None:
            a[cv.EE_ACTION_SLICES["torso"]] = torso_delta
        a[cv.EE_ACTION_SLICES["head"]] = self.head
        a[cv.EE_ACTION_SLICES["gripper"]] = self.grippers
        return a

    def target(self, arm: str) -> np.ndarray:
        """The controller's current target pose of `arm` (base frame)."""
        return self.controller.ee_targets[arm].copy()

    def hand_pose(self, arm: str) -> np.ndarray:
        """The measured end-effector pose of `arm` (base frame, pose vector)."""
        start = cv.STATE_NAMES.index(f"ee_{arm}_x")
        return self.env.state_vector()[start : start + 9]

    def in_hand(self, arm: str, body: str) -> pin.SE3:
        """Where `body` sits in `arm`'s measured end-effector frame, now: T_hand^-1 T_body."""
        hand = pm.to_se3(self.hand_pose(arm))
        return hand.actInv(pm.to_se3(pm.pose_to_vector(*self.ctx.pose_in_base(body))))

    def facing(self, arm: str, jaw: np.ndarray) -> np.ndarray:
        """`jaw` or its opposite, whichever is nearer `arm`'s current target jaw axis (no wrist flip)."""
        jaw = np.asarray(jaw, dtype=np.float64)
        return jaw if jaw @ pm.vector_to_pose(self.target(arm))[1][:, 0] >= 0 else -jaw

    def tracking_error(self, arm: str) -> tuple[float, float]:
        """Measured end-effector pose vs its target (m, rad)."""
        return pm.pose_error(self.hand_pose(arm), self.controller.ee_targets[arm])

    # --------------------------------------------------------------------------------------- skills
    def move(
        self,
        goals: Mapping[str, np.ndarray] | Callable[[], Mapping[str, np.ndarray]],
        speed: float = 0.4,
        angular_speed: float = 1.5,
        torso: np.ndarray | None = None,
        torso_speed: float = 0.6,
        settle: tuple[float, float] | None = (0.01, 0.05),
        timeout: float = 6.0,
        ramp: float = RAMP_SECONDS,
    ) -> Iterator[np.ndarray]:
        """Move the arm targets to `goals` (base frame; a callable is asked for them anew every step, for
        goals fixed to something the base moves against) at up to `speed` (m/s) / `angular_speed` (rad/s),
        and the torso toward the posture `torso` along a straight line in joint space, its fastest joint
        at up to `torso_speed` (rad/s). Ends once the targets
        are there and, unless `settle` is None, the hands track them within (m, rad).

        Every component follows one trapezoidal profile: the fraction f of full speed rises and falls
        by at most dt / `ramp` per step, and f <= sqrt(2 T / ramp) with T the time the slowest
        component still needs at full speed, so motions start and stop within `ramp` seconds instead
        of at the joints' acceleration limits (whose reaction forces would tip the robot)."""
        dt = cv.CONTROL_DT
        fraction = 0.0
        goals_of = goals if callable(goals) else lambda fixed=goals: fixed
        for _ in range(round(timeout / dt)):
            now = goals_of()
            remaining = [max(pm.pose_error(self.target(arm), goal) / np.array([speed, angular_speed]))
                         for arm, goal in now.items()]
            if torso is not None:
                remaining.append(np.max(np.abs(np.asarray(torso) - self.controller.torso_target)) / torso_speed)
            to_go = max(remaining, default=0.0)
            if ramp > 0:  # (the floor of one ramp step per step keeps the last approach finite)
                fraction = max(min(1.0, fraction + dt / ramp, np.sqrt(2.0 * to_go / ramp)), dt / ramp)
            else:
                fraction = 1.0
            step = {arm: pm.limit_distance(goal, self.target(arm), fraction * speed * dt,
                                           fraction * angular_speed * dt)
                    for arm, goal in now.items()}
            delta = None
            if torso is not None:  # a straight line in joint space: every torso joint arrives together
                remaining = np.asarray(torso) - self.controller.torso_target
                reach = fraction * torso_speed * dt
                delta = remaining * min(1.0, reach / max(float(np.max(np.abs(remaining))), 1e-12))
            self.reaching = to_go > REACH_MARGIN
            yield self.action(step, delta)
            self.reaching = False
            there = all(pm.pose_error(self.target(arm), goal) < (1e-4, 1e-3) for arm, goal in now.items())
            torso_there = torso is None or np.allclose(self.controller.torso_target, torso, atol=1e-3)
            tracked = settle is None or all(
                np.all(np.array(self.tracking_error(arm)) < settle) for arm in now
            )
            if there and torso_there and tracked:
                return

    def grip(self, closures: Mapping[str, float], seconds: float = 0.3) -> Iterator[np.ndarray]:
        """Set gripper closures (0 open, 1 closed) and wait `seconds`."""
        for arm, closure in closures.items():
            self.grippers[cv.ARMS.index(arm)] = closure
        yield from self.wait(seconds)

    def wait(self, seconds: float) -> Iterator[np.ndarray]:
        for _ in range(max(1, round(seconds / cv.CONTROL_DT))):
            yield self.action()

    def look_at(self, point: np.ndarray) -> None:
        """Point the head camera at a base-frame point (sets the persistent head command)."""
        neck = np.array([0.0, 0.0, 1.4526 - 0.095])  # head pan/tilt centre above the base, torso upright
        d = np.asarray(point) - neck
        low, high = self.env.robot.servo_low[4:6], self.env.robot.servo_high[4:6]
        self.head = np.clip([np.arctan2(d[1], d[0]), np.arctan2(-d[2], np.hypot(d[0], d[1]))], low, high)

    def approach(
        self, error: Callable[[], np.ndarray], max_speed: float, steps: int, settle: float,
        accel: float | None = None, during: Iterator[np.ndarray] | None = None, hold: bool = False,
        tolerance: float = 0.01,
    ) -> Iterator[np.ndarray]:
        """Drive the base until `error()` (the planar offset (x, y) of where it should be, in the base
        frame, and optionally the heading it should turn by, rad) is within `tolerance` (m; and 0.01 rad):
        velocity 1.5 /s times the offset, clipped to `max_speed` per axis (m/s, rad/s), changing by at
        most `accel` (m/s^2, rad/s^2; None: at once) per second, at most `steps` control steps; then
        stop and wait `settle` seconds. `during`: an arm motion (a skill's generator) run alongside,
        each of its actions carrying the base velocity of that step; the drive waits for it to end.
        `hold`: instead of stopping, keep station there with the same law (no dead band) through the
        settle and the skills that follow, until the next `approach` or `drive`: the base command then
        depends on where the base is in every phase, not only while it drives."""
        def law(e: np.ndarray) -> np.ndarray:
            offset = np.zeros(3)
            offset[: len(e)] = e
            velocity = np.clip(1.5 * offset, -max_speed, max_speed)
            if accel is not None:
                change = accel * cv.CONTROL_DT
                velocity = np.clip(velocity, self.base_velocity - change, self.base_velocity + change)
            return velocity

        self._station, self._driving = None, True
        for _ in range(steps):
            e = np.asarray(error(), dtype=np.float64)
            if np.linalg.norm(e[:2]) < tolerance and (len(e) < 3 or abs(e[2]) < 0.01):
                break
            self.base_velocity = law(e)
            yield self._next(during)
        self._driving = False
        if hold:
            self._station = lambda: law(np.asarray(error(), dtype=np.float64))
        else:
            self.base_velocity = np.zeros(3)
        yield from during or ()
        yield from self.wait(settle)

    def _next(self, motion: Iterator[np.ndarray] | None) -> np.ndarray:
        """`motion`'s next action (with the current persistent commands), or holding once it has ended."""
        if motion is not None:
            for action in motion:
                return action
        return self.action()

    def approach_frame(
        self, body: str, point: np.ndarray, max_speed: float, steps: int, settle: float,
        accel: float | None = None,
    ) -> Iterator[np.ndarray]:
        """`approach` the point (x, y) of `body`'s frame, turning the base to head along that frame's x
        axis (e.g. to stand facing a bin or a wall)."""
        def error() -> np.ndarray:
            axes = self.ctx.pose_in_base(body)[1]
            goal = self.ctx.point_in_base(body, [point[0], point[1], 0.0])
            return np.array([goal[0], goal[1], np.arctan2(axes[1, 0], axes[0, 0])])

        yield from self.approach(error, max_speed, steps, settle, accel)

    def drive(self, velocity: np.ndarray, seconds: float) -> Iterator[np.ndarray]:
        """Drive the base at a base-frame velocity (vx, vy, wz) for `seconds`, then stop."""
        self._station = None
        self.base_velocity = np.asarray(velocity, dtype=np.float64)
        yield from self.wait(seconds)
        self.base_velocity = np.zeros(3)
