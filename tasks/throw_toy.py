"""ThrowToy: pick a toy up off the ground and throw it far away (the paper's "throw a toy").

Task Description:
    A 10 x 4 x 4 cm, 100 g toy block lies on the floor in front of the robot, to its right. The robot
    must bend down, pick it up, and throw it so that it lands more than 2 m from its base.

Randomizations:
    - toy position x in [0.50, 0.65] m, y in [-0.25, -0.05] m (world; the base starts at the origin),
      yaw in [-45, 45] deg;
    - robot base x, y in [-0.03, 0.03] m, yaw in [-0.1, 0.1] rad; posture: the `ready` keyframe.

Success Conditions:
    1. pick_up: the toy is held between both pads of a gripper, more than 0.25 m above the floor, for
       0.2 s (15 s budget; fails if the toy is pushed more than 1.2 m from the base).
    2. throw: after leaving the hand, the toy first touches the floor more than 2 m from the base
       (10 s budget; fails if it lands within 2 m).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.tasks import predicates as P
from astribot_gym.tasks.context import TaskContext
from astribot_gym.tasks.expert import Expert
from astribot_gym.tasks.skills import Skills, gripper_pose
from astribot_gym.tasks.spec import Protocol, Subtask, TaskSpec

TOY = "toy"
THROW_DISTANCE = 2.0
_landing = P.Landing(TOY)


def initialize(ctx: TaskContext, rng: np.random.Generator) -> None:
    d, m = ctx.data, ctx.model
    base = ctx.robot.qpos_adr[:3]
    d.qpos[base] = [rng.uniform(-0.03, 0.03), rng.uniform(-0.03, 0.03), rng.uniform(-0.1, 0.1)]
    adr = m.jnt_qposadr[m.joint(TOY).id]
    yaw = rng.uniform(-np.pi / 4, np.pi / 4)
    d.qpos[adr : adr + 7] = [rng.uniform(0.5, 0.65), rng.uniform(-0.25, -0.05), 0.02,
                             np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]


def _pick_progress(ctx: TaskContext) -> float:
    reach = min(np.linalg.norm(ctx.ee_position(arm) - ctx.position(TOY)) for arm in ("left", "right"))
    return 0.5 * (1.0 - np.tanh(4.0 * reach)) + 0.5 * min(ctx.position(TOY)[2] / 0.25, 1.0)


def _throw_progress(ctx: TaskContext) -> float:
    return min(float(np.linalg.norm((ctx.position(TOY) - ctx.position("base"))[:2])) / THROW_DISTANCE, 1.0)


held = P.Any(P.Grasped(TOY, ("left",)), P.Grasped(TOY, ("right",)))

SUBTASKS = (
    Subtask(
        name="pick_up",
        description="pick up the toy off the ground",
        success=P.Sustained(P.All(held, P.Lifted(TOY, 0.25)), 0.2),
        failure=P.DistanceFromBase(TOY, minimum=1.2),
        time_budget=15.0,
        progress=_pick_progress,
    ),
    Subtask(
        name="throw",
        description="throw the toy far away (>2m)",
        success=P.LandedBeyond(_landing, THROW_DISTANCE),
        failure=P.LandedWithin(_landing, THROW_DISTANCE),
        time_budget=10.0,
        progress=_throw_progress,
    ),
)


class ThrowToyExpert(Expert):
    """Right hand: top-down grasp of the toy from a bent-over posture, lift, then a spin throw.

    Diversity (times the noise level): grasp point within 1 cm, wind-up angle within 0.05 rad, release
    angle within 0.05 rad."""

    def plan(self, s: Skills) -> Iterator[np.ndarray]:
        p_toy, r_toy = s.ctx.pose_in_base(TOY)
        s.look_at(p_toy)
        long_axis = r_toy[:, 0]
        jaw = np.cross([0.0, 0.0, 1.0], long_axis)
        if jaw @ pm.vector_to_pose(s.target("right"))[1][:, 0] < 0:
            jaw = -jaw
        down = np.array([0.0, 0.0, -1.0])
        floor = -s.env.model.body("base").pos[2]
        grasp = p_toy + np.array([s.jitter(0.01), s.jitter(0.01), 0.0])
        grasp[2] = floor + 0.035
        yield from s.move({"right": gripper_pose(grasp + [0, 0, 0.15], down, jaw)}, speed=0.6, timeout=5.0)
        yield from s.move({"right": gripper_pose(grasp, down, jaw)}, speed=0.25, settle=(0.005, 0.05))
        yield from s.grip({"right": 1.0}, seconds=0.35)
        yield from s.move({"right": gripper_pose(grasp + [0, 0, 0.45], down, jaw)}, speed=0.5, settle=None, timeout=2.0)
        yield from self.spin_throw(s)


    def spin_throw(self, s: Skills) -> Iterator[np.ndarray]:
        """Wind up turned right with the hand held out to the side, then spin left with the base (yaw)
        and the waist (torso_4) together, raising the hand, and release at the peak tangential speed."""
        def hand(theta: float, lift: float) -> np.ndarray:
            c, si = np.cos(theta), np.sin(theta)
            rot = np.array([[c, -si, 0.0], [si, c, 0.0], [0.0, 0.0, 1.0]])
            return gripper_pose(rot @ (HAND_OUT + [0.0, 0.0, lift]), rot @ [0.0, -1.0, 0.0], rot @ [1.0, 0.0, 0.0])

        wind_up = -1.2 + s.jitter(0.05)
        s.look_at([1.5, 0.0, 0.6])
        yield from s.move({"right": hand(wind_up, 0.0)}, speed=0.8, torso=np.array([0.0, 0.0, 0.0, wind_up]),
                          torso_speed=1.0, timeout=4.0, settle=(0.02, 0.1))
        yield from s.wait(0.2)
        s.base_velocity = np.array([0.0, 0.0, 2.0])  # the base ramps to 2 rad/s in 0.5 s
        yield from s.wait(0.3)
        # the waist and the hand target turn together on a time-optimal profile
        theta, rate, dt = wind_up, 0.0, cv.CONTROL_DT
        accel, top = 12.0, 2.9
        release = 0.0 + s.jitter(0.05)
        while theta < 1.3:
            rate = min(top, rate + accel * dt) if theta < release else max(0.5, rate - accel * dt)
            step = min(rate * dt, 1.3 - theta)
            theta += step
            if theta >= release:
                s.grippers[1] = 0.0
            lift = 0.5 * np.clip((theta - (release - 0.8)) / 0.8, 0.0, 1.0)
            yield s.action({"right": hand(theta, lift)}, np.array([0.0, 0.0, 0.0, step]))
        s.base_velocity = np.zeros(3)
        yield from s.wait(1.5)


#: The throwing hand's position relative to the waist's heading: out to the right, slightly forward.
HAND_OUT = np.array([0.3, -0.72, 0.85])


TASK = TaskSpec(
    name="ThrowToy",
    instruction="pick up the toy off the ground and throw it far away",
    scene=Path(__file__).resolve().parent / "assets" / "throw_toy.xml",
    subtasks=SUBTASKS,
    initialize=initialize,
    expert=ThrowToyExpert,
    protocol=Protocol(demos=74, trials=20),
    episode_seconds=30.0,
)
