"""ThrowToy: pick a toy up off the ground and throw it far away (the paper's "throw a toy").

Task Description:
    A 10 x 4 x 4 cm, 100 g toy block lies on the floor in front of the robot, to its right. The robot
    must bend down, pick it up, and throw it so that it lands more than 2 m from its base.

Randomizations (uniform; `RANGES`):
    - toy position x in [0.50, 0.65] m, y in [-0.25, -0.05] m (world; the base starts at the origin),
      yaw in [-45, 45] deg;
    - robot base x, y in [-0.03, 0.03] m, yaw in [-0.1, 0.1] rad; posture: the `ready` keyframe with
      the head turned down to the floor ahead (`HEAD_AT_RESET`), so that the head camera sees the toy
      from the first frame (with the keyframe's head, pitched 0.6 rad, the view starts about 0.9 m
      ahead, beyond the toy).

Environment state (`environment_state=True`; 9 values): the toy's pose in the base frame.

Success Conditions (`info["conditions"]` reports each flag):
    1. pick_up (15 s budget): the toy is held between both pads of a gripper (`held`) more than
       0.25 m above the floor (`lifted`) for 0.2 s; fails if it is pushed more than 1.2 m from the
       base (`out_of_reach`).
    2. throw (10 s budget): after leaving the hand (`released`), the toy first touches the floor more
       than 2 m from the base (`landed_beyond`); fails if that first contact is within 2 m
       (`landed_within`). Release and first contact are judged at every physics step, and the
       distance is taken at the step of the contact, not after the toy has slid or bounced on.
    Either fails if the robot tips (`tipped`) or the budget runs out (`timed_out`).

Measures (`info["measures"]`): `landing_distance`, the throw's distance as judged (m; None until it
lands).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np

from astribot_gym import conventions as cv
from astribot_gym.tasks import predicates as P
from astribot_gym.tasks.context import TaskContext
from astribot_gym.tasks.expert import Expert
from astribot_gym.tasks.skills import Skills, gripper_pose
from astribot_gym.tasks.environment_state import BodyPose
from astribot_gym.tasks.paper_table import PAPER_RESULTS
from astribot_gym.tasks.spec import Subtask, TaskSpec

TOY = "toy"
THROW_DISTANCE = 2.0
_landing = P.Landing(TOY)


#: The head's yaw and pitch at reset (rad; pitch at its limit): the toy lies 0.45-0.7 m ahead, 1.6 m below
#: the head camera, in the lower part of its view between the two grippers.
HEAD_AT_RESET = (-0.1, 1.0)

#: The initial-state distribution: uniform ranges (m, rad), world frame, drawn in this order.
RANGES = {
    "base_x": (-0.03, 0.03), "base_y": (-0.03, 0.03), "base_yaw": (-0.1, 0.1),
    "toy_yaw": (-np.pi / 4, np.pi / 4), "toy_x": (0.5, 0.65), "toy_y": (-0.25, -0.05),
}


def initialize(ctx: TaskContext, rng: np.random.Generator) -> None:
    d, m = ctx.data, ctx.model
    draw = {name: rng.uniform(*bounds) for name, bounds in RANGES.items()}
    d.qpos[ctx.robot.qpos_adr[:3]] = [draw["base_x"], draw["base_y"], draw["base_yaw"]]
    d.qpos[ctx.robot.qpos_adr[cv.DOF_SLICES["head"]]] = HEAD_AT_RESET
    adr = m.jnt_qposadr[m.joint(TOY).id]
    yaw = draw["toy_yaw"]
    d.qpos[adr : adr + 7] = [draw["toy_x"], draw["toy_y"], 0.02, np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]


def _pick_progress(ctx: TaskContext) -> float:
    reach = min(np.linalg.norm(ctx.ee_position(arm) - ctx.position(TOY)) for arm in ("left", "right"))
    return 0.5 * (1.0 - np.tanh(4.0 * reach)) + 0.5 * min(ctx.position(TOY)[2] / 0.25, 1.0)


def _throw_progress(ctx: TaskContext) -> float:
    return min(float(np.linalg.norm((ctx.position(TOY) - ctx.position("base"))[:2])) / THROW_DISTANCE, 1.0)


held = P.Any(P.Grasped(TOY, ("left",)), P.Grasped(TOY, ("right",)))
pick_up = {"held": held, "lifted": P.Lifted(TOY, 0.25), "out_of_reach": P.DistanceFromBase(TOY, minimum=1.2)}
throw = {
    "released": P.ReleasedInFlight(_landing),
    "landed_beyond": P.LandedBeyond(_landing, THROW_DISTANCE),
    "landed_within": P.LandedWithin(_landing, THROW_DISTANCE),
}

SUBTASKS = (
    Subtask(
        name="pick_up",
        description="pick up the toy off the ground",
        success=P.Sustained(P.All(held, pick_up["lifted"]), 0.2),
        failure=pick_up["out_of_reach"],
        time_budget=15.0,
        progress=_pick_progress,
        conditions=pick_up,
    ),
    Subtask(
        name="throw",
        description="throw the toy far away (>2m)",
        success=throw["landed_beyond"],
        failure=throw["landed_within"],
        time_budget=10.0,
        progress=_throw_progress,
        conditions=throw,
    ),
)


class ThrowToyExpert(Expert):
    """Right hand: top-down grasp of the toy from a bent-over posture, lift, then a spin throw.

    Diversity (times the noise level): grasp point within 1 cm, wind-up angle within 0.05 rad, release
    angle within 0.05 rad.

    A grasp is checked 15 cm up: a hand that closed on nothing opens and grasps again where the toy now
    lies (up to `ATTEMPTS` grasps). With `fumble` (`astribot-collect --fumble`), that fraction of
    episodes goes down beside the toy first, off one of its four sides (`MISS` m along its long axis,
    beyond its end, or across it, beyond the open jaws' reach), so that no finger lands on it (one
    that did pressed the toy into the floor and tipped the robot), the frames labelled with the grasp
    meant (`label_offsets`): demonstrations of that retry."""

    FUMBLES = True
    #: The toy is 10 x 4 x 4 cm; the open fingers are 1.3 cm half-wide and reach 6.75 cm out from the grasp
    #: point along the jaw axis, so 8.5 cm off the toy's end or 11 cm across it they clear it by 2.2 cm,
    #: less the grasp point's 1 cm jitter.
    ATTEMPTS, MISS = 3, {"along": 0.085, "across": 0.11}

    #: The throw's last `FINAL_SPAN` rad of waist turn before the release angle: the hands rise by `LIFT`
    #: (m) and swing `WHIP` rad ahead of the waist (the arms adding their own speed to the base's and the
    #: waist's, which turn at their limits), and the gripper opens `RELEASE_LEAD` rad early, so that the
    #: jaws have let go at the peak speed rather than after it. After the release the hands come down
    #: again over the next `FINAL_SPAN` rad (held up while the base still spins, a demonstration's own
    #: chunks executed through RTG tipped the robot). Measured on seeds 0-29 (`--fumble 0.5`): all 30
    #: succeed, the toy lands 2.23-2.96 m away (2.77 on average), the wheels lift at most 0.47 cm. With
    #: no whip and no lead (the expert until 2026-12-25) it landed 2.07-2.44 m away, 7 cm from the 2 m
    #: goal; with a whip of 0.4 rad 2.50-3.2 m, but the wheels lifted 0.67 cm in the median episode and
    #: 3 of 77 episodes tipped (over 1 cm).
    LIFT, FINAL_SPAN, WHIP, RELEASE_LEAD = 0.3, 0.5, 0.2, 0.12

    def plan(self, s: Skills) -> Iterator[np.ndarray]:
        fumble = self.fumble > 0 and s.rng.uniform() < self.fumble
        down = np.array([0.0, 0.0, -1.0])
        floor = -s.env.model.body("base").pos[2]
        for attempt in range(self.ATTEMPTS):
            p_toy, r_toy = s.ctx.pose_in_base(TOY)
            s.look_at(p_toy)
            jaw = s.facing("right", np.cross([0.0, 0.0, 1.0], r_toy[:, 0]))
            grasp = p_toy + np.array([s.jitter(0.01), s.jitter(0.01), 0.0])
            grasp[2] = floor + 0.035
            if fumble and attempt == 0:
                along = np.array([r_toy[0, 0], r_toy[1, 0], 0.0]) / np.linalg.norm(r_toy[:2, 0])
                side = ("along", "across")[s.rng.integers(2)]
                axis = along if side == "along" else np.cross([0.0, 0.0, 1.0], along)
                miss = s.rng.choice([-1.0, 1.0]) * self.MISS[side] * axis
                s.label_offsets = {"right": miss}
                grasp = grasp + miss
            yield from s.move({"right": gripper_pose(grasp + [0, 0, 0.15], down, jaw)}, speed=0.6, timeout=5.0)
            yield from s.move({"right": gripper_pose(grasp, down, jaw)}, speed=0.25, settle=(0.005, 0.05))
            yield from s.grip({"right": 1.0}, seconds=0.35)
            yield from s.move({"right": gripper_pose(grasp + [0, 0, 0.15], down, jaw)}, speed=0.5, settle=None,
                              timeout=1.0)
            s.label_offsets = {}
            if P.Grasped(TOY, ("right",))(s.ctx):
                break
            yield from s.grip({"right": 0.0}, seconds=0.35)
        yield from s.move({"right": gripper_pose(grasp + [0, 0, 0.45], down, jaw)}, speed=0.5, settle=None, timeout=2.0)
        yield from self.spin_throw(s)


    def spin_throw(self, s: Skills) -> Iterator[np.ndarray]:
        """Wind up turned right with the hand held out to the side, then spin left with the base (yaw)
        and the waist (torso_4) together, raising the hands, and release at the peak tangential speed. The
        left hand is held out the other way, so the two arms' sideways centrifugal pulls cancel
        (`TipMonitor`)."""
        def hand(theta: float, lift: float, side: float = 1.0) -> np.ndarray:
            c, si = np.cos(theta), np.sin(theta)
            rot = np.array([[c, -si, 0.0], [si, c, 0.0], [0.0, 0.0, 1.0]])
            mirror = np.array([1.0, side, 1.0])
            return gripper_pose(rot @ (mirror * HAND_OUT + [0.0, 0.0, lift]), rot @ [0.0, -side, 0.0],
                                rot @ [1.0, 0.0, 0.0])

        def hands(theta: float, lift: float) -> dict[str, np.ndarray]:
            return {"right": hand(theta, lift), "left": hand(theta, lift, side=-1.0)}

        wind_up = -1.2 + s.jitter(0.05)
        s.look_at([1.5, 0.0, 0.6])
        yield from s.move(hands(wind_up, 0.0), speed=0.3, torso=np.array([0.0, 0.0, 0.0, wind_up]),
                          torso_speed=0.4, timeout=8.0, settle=(0.02, 0.1), ramp=1.0)
        yield from s.wait(0.2)
        for k in range(1, 17):  # the base spins up to its limit (2 rad/s) over 0.8 s
            s.base_velocity = np.array([0.0, 0.0, cv.BASE_MAX_YAW_RATE * k / 16])
            yield s.action()
        # the waist and the hand target turn together on a time-optimal profile
        theta, rate, dt = wind_up, 0.0, cv.CONTROL_DT
        accel, top = 4.0, 2.9  # torso_4's limit: 3 rad/s
        release = 0.0 + s.jitter(0.05)
        while theta < 1.3:
            rate = min(top, rate + accel * dt) if theta < release else max(0.5, rate - accel * dt)
            step = min(rate * dt, 1.3 - theta)
            theta += step
            if theta >= release - self.RELEASE_LEAD:
                s.grippers[1] = 0.0
            final = np.clip((theta - (release - self.FINAL_SPAN)) / self.FINAL_SPAN, 0.0, 1.0)
            rise = final if theta < release else max(0.0, 1.0 - (theta - release) / self.FINAL_SPAN)
            yield s.action(hands(theta + self.WHIP * final, self.LIFT * rise), np.array([0.0, 0.0, 0.0, step]))
        # bring the hand in, then let the base spin down gently (a hard stop with the arm out tips the robot)
        yield from s.move({"right": gripper_pose([0.35, -0.35, 0.9], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])},
                          speed=0.6, settle=None, timeout=1.0)
        while s.base_velocity[2] > 0.0:
            s.base_velocity = np.array([0.0, 0.0, max(0.0, s.base_velocity[2] - 1.0 * cv.CONTROL_DT)])
            yield s.action()
        yield from s.wait(1.0)


#: The throwing hand's position relative to the waist's heading: out to the right, slightly forward.
HAND_OUT = np.array([0.3, -0.72, 0.95])


TASK = TaskSpec(
    name="ThrowToy",
    instruction="pick up the toy off the ground and throw it far away",
    scene=Path(__file__).resolve().parent / "assets" / "throw_toy.xml",
    subtasks=SUBTASKS,
    initialize=initialize,
    expert=ThrowToyExpert,
    protocol=PAPER_RESULTS["ThrowToy"].protocol,
    episode_seconds=30.0,
    environment_state=(BodyPose(TOY),),
    measures={"landing_distance": _landing.judged_distance},
)
