"""ThrowTrash: take a used paper cup, drive to a push-button trash bin, press its button to open the lid,
throw the cup in and close the lid (the paper's "throw away trash").

Task Description:
    A 6 x 9 cm, 20 g paper cup stands on a 45 cm stool to the robot's front left; a 32 x 36 cm, 55 cm
    tall trash bin stands ahead, out of reach. Its spring-loaded lid is held shut by a latch that only
    its small, gripper-coloured push button on the front face releases (`throw_trash.xml`: the button
    is a sprung slide whose tooth holds the lid's lip; the lid clicks shut over a ramp). The robot
    must pick the cup up, drive to the bin, press the button, throw the cup in and push the lid shut.

Randomizations (uniform; `RANGES`, world frame, the base starts at the origin):
    - stool x in [0.45, 0.55] m, y in [0.52, 0.58] m; the cup on it, x in [-0.03, 0.03] m and y in
      [-0.13, -0.09] m from the stool's centre;
    - bin front face x in [1.4, 1.55] m, y in [-0.1, 0.1] m, yaw in [-0.1, 0.1] rad;
    - robot base x, y in [-0.03, 0.03] m, yaw in [-0.05, 0.05] rad; posture: the `ready` keyframe.

Environment state (`environment_state=True`; 20 values): the cup's and the bin's poses in the base frame
(position, 6-D rotation), the lid hinge angle and the button's travel.

Success Conditions (`info["conditions"]` reports each flag):
    1. press_open (40 s budget, mobile): the lid came unlatched while the button was pressed in by
       8 mm or more (`opened_by_button`, judged at every physics step) and is open beyond 0.9 rad
       (`lid_open`). Fails if the lid came open without the button pressed (`forced_open`: pushed,
       knocked or pried past the latch) or the cup falls to the floor (`cup_on_floor`).
    2. throw_cup (15 s budget): the cup lies inside the bin (`inside`), released (`released`) and at rest
       (`resting`) for 0.5 s. Fails if the cup reaches the floor (`cup_on_floor`: a miss, or a cup that
       bounced out).
    3. close_lid (20 s budget): the lid is shut (below 0.02 rad) with the button back out over its lip
       (`latched`), the robot's hands off it (`lid_released`) and the cup inside (`inside`), for 0.5 s.
       Fails if the cup leaves the bin.
    Every subtask fails if the robot tips (`tipped`) or its budget runs out (`timed_out`).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np

from astribot_gym import conventions as cv
from astribot_gym.tasks import predicates as P
from astribot_gym.tasks.context import TaskContext
from astribot_gym.tasks.environment_state import BodyPose, JointPosition
from astribot_gym.tasks.expert import Expert
from astribot_gym.tasks.paper_table import PAPER_RESULTS
from astribot_gym.tasks.skills import Skills, gripper_pose
from astribot_gym.tasks.spec import Subtask, TaskSpec

CUP, BIN, STOOL, LID, BUTTON = "cup", "bin", "stool", "lid", "button"
INTERIOR = "bin_interior"
#: The cup's half height (m); the stool's top (m).
CUP_HALF_HEIGHT, STOOL_TOP = 0.045, 0.45
#: Bin geometry (its frame: the middle of the front face at floor level): the lid hinge, the lid's length
#: from it and its top face, the button cap's face (m).
HINGE, LID_LENGTH, LID_TOP = np.array([0.32, 0.0, 0.55]), 0.332, 0.012
BUTTON_FACE = np.array([-0.012, -0.08, 0.503])
#: Shut (rad: the latched lid rests at 0.005), open (rad), pressed (m of button travel: the tooth clears
#: the lip at 10 mm; a lid forced up against the tooth's flat underside leaves the button out), latched
#: (m: the button back out).
SHUT, OPEN, PRESSED, BUTTON_OUT = 0.02, 0.9, 0.008, 0.005
#: The lid angle (rad) below which its lip is under the tooth: the button springs back over it.
CLICKED = 0.004


#: The initial-state distribution: uniform ranges (m, rad), world frame, drawn in this order.
RANGES = {
    "base_x": (-0.03, 0.03), "base_y": (-0.03, 0.03), "base_yaw": (-0.05, 0.05),
    "stool_x": (0.45, 0.55), "stool_y": (0.52, 0.58), "cup_x": (-0.03, 0.03), "cup_y": (-0.13, -0.09),
    "bin_x": (1.4, 1.55), "bin_y": (-0.1, 0.1), "bin_yaw": (-0.1, 0.1),
}


def initialize(ctx: TaskContext, rng: np.random.Generator) -> None:
    d, m = ctx.data, ctx.model
    draw = {name: rng.uniform(*bounds) for name, bounds in RANGES.items()}
    d.qpos[ctx.robot.qpos_adr[:3]] = [draw["base_x"], draw["base_y"], draw["base_yaw"]]
    # the stool and the bin are fixed bodies: place them through the model (the same for the whole episode)
    m.body_pos[m.body(STOOL).id] = [draw["stool_x"], draw["stool_y"], 0.0]
    m.body_pos[m.body(BIN).id] = [draw["bin_x"], draw["bin_y"], 0.0]
    m.body_quat[m.body(BIN).id] = [np.cos(draw["bin_yaw"] / 2), 0.0, 0.0, np.sin(draw["bin_yaw"] / 2)]
    adr = m.jnt_qposadr[m.joint(CUP).id]
    d.qpos[adr : adr + 7] = [draw["stool_x"] + draw["cup_x"], draw["stool_y"] + draw["cup_y"],
                             STOOL_TOP + CUP_HALF_HEIGHT, 1.0, 0.0, 0.0, 0.0]


def _press_progress(ctx: TaskContext) -> float:
    button = ctx.position(BIN) + ctx.rotation(BIN) @ BUTTON_FACE
    reach = float(np.linalg.norm(ctx.ee_position("right") - button))
    return 0.6 * (1.0 - np.tanh(2.0 * reach)) + 0.4 * min(ctx.joint(LID) / OPEN, 1.0)


def _throw_progress(ctx: TaskContext) -> float:
    opening = ctx.data.site_xpos[ctx.model.site(INTERIOR).id]
    return 1.0 - float(np.tanh(2.0 * np.linalg.norm(ctx.position(CUP) - opening)))


def _close_progress(ctx: TaskContext) -> float:
    return 1.0 - min(ctx.joint(LID) / OPEN, 1.0)


latch = P.LatchOpening(LID, shut=SHUT, release=BUTTON, released=PRESSED)
on_floor = P.OnFloor(CUP)
inside = P.InsideRegion(CUP, INTERIOR)
press = {
    "opened_by_button": P.OpenedByRelease(latch),
    "lid_open": P.JointAbove(LID, OPEN),
    "forced_open": P.ForcedOpen(latch),
    "cup_on_floor": on_floor,
}
throw = {"inside": inside, "released": P.Released(CUP), "resting": P.Resting(CUP), "cup_on_floor": on_floor}
close = {
    "latched": P.All(P.JointBelow(LID, SHUT), P.JointBelow(BUTTON, BUTTON_OUT)),
    "lid_released": P.Released(LID),
    "inside": inside,
}

SUBTASKS = (
    Subtask(
        name="press_open",
        description="press open the trash bin lid",
        success=P.All(press["opened_by_button"], press["lid_open"]),
        failure=P.Any(press["forced_open"], on_floor),
        time_budget=40.0,
        progress=_press_progress,
        conditions=press,
    ),
    Subtask(
        name="throw_cup",
        description="throw the paper cup into the trash bin",
        success=P.Sustained(P.All(inside, throw["released"], throw["resting"]), 0.5),
        failure=on_floor,
        time_budget=15.0,
        progress=_throw_progress,
        conditions=throw,
    ),
    Subtask(
        name="close_lid",
        description="close the trash bin lid",
        success=P.Sustained(P.All(close["latched"], close["lid_released"], inside), 0.5),
        failure=P.Not(inside),
        time_budget=20.0,
        progress=_close_progress,
        conditions=close,
    ),
)


class ThrowTrashExpert(Expert):
    """Left hand: pinch the cup from behind, lift it, carry it in. Drive up to the bin, facing it, the
    button just right of ahead; press the button with the closed right gripper's fingertips;
    hold the cup over the open bin and let go; reach over the lid's front edge with the right hand and
    sweep the lid shut along its arc, pressing it down until it clicks.

    Diversity (times the noise level): the grasp height within 1 cm, where over the bin the cup is let
    go within 3 cm, where along the lid it is pushed within 3 cm."""

    #: At the bin, the base centre's distance from the bin's front face and its offset to the left of the
    #: bin's centre line (m): 5 cm to the right, so the base passes the stool 5 cm clear and the button is
    #: 3 cm right of the base's centre line.
    STANDOFF, LATERAL = 0.5, -0.05
    #: The fingertips' reach beyond the end-effector point (m), along the approach.
    FINGERTIP = 0.028

    def plan(self, s: Skills) -> Iterator[np.ndarray]:
        yield from self.pick_cup(s)
        yield from self.drive_to_bin(s)
        yield from self.press_button(s)
        yield from self.drop_cup(s)
        yield from self.close_lid(s)

    # ---------------------------------------------------------------------------------------- stages
    def pick_cup(self, s: Skills) -> Iterator[np.ndarray]:
        cup = s.ctx.pose_in_base(CUP)[0]
        s.look_at(cup)
        forward = np.array([1.0, 0.0, 0.0])
        grasp = cup + np.array([0.0, 0.0, 0.015 + s.jitter(0.01)])
        s.grippers[0] = 0.0
        yield from s.move({"left": gripper_pose(grasp - 0.12 * forward, forward, [0.0, 1.0, 0.0])}, speed=0.4,
                          timeout=6.0, settle=(0.01, 0.05))
        yield from s.move({"left": gripper_pose(grasp, forward, [0.0, 1.0, 0.0])}, speed=0.15, timeout=4.0,
                          settle=(0.005, 0.05))
        yield from s.grip({"left": 1.0}, seconds=0.4)
        lifted = s.target("left") + np.r_[0.0, 0.0, 0.1, np.zeros(6)]
        yield from s.move({"left": lifted}, speed=0.2, timeout=3.0, settle=None)
        carry = gripper_pose([0.35, 0.3, 0.65], forward, [0.0, 1.0, 0.0])
        yield from s.move({"left": carry}, speed=0.3, timeout=4.0, settle=None)

    def drive_to_bin(self, s: Skills) -> Iterator[np.ndarray]:
        """Base to STANDOFF in front of the bin's front face and LATERAL to the left of its centre line,
        facing it."""
        s.look_at(s.ctx.point_in_base(BIN, [0.0, 0.0, 0.5]))
        yield from s.approach_frame(BIN, [-self.STANDOFF, self.LATERAL], max_speed=0.4, steps=300, settle=0.5,
                                    accel=0.5)

    def press_button(self, s: Skills) -> Iterator[np.ndarray]:
        """Closed right gripper, jaws vertical, fingertips on the cap; push it in to its stop, hold until
        the lid has swung open, back off."""
        axes = s.ctx.pose_in_base(BIN)[1]
        push, up = axes[:, 0], axes[:, 2]
        face = s.ctx.point_in_base(BIN, BUTTON_FACE)
        s.look_at(face)
        s.grippers[1] = 1.0

        def at(depth: float) -> np.ndarray:  # fingertips `depth` in from the cap's face (m)
            return gripper_pose(face + (depth - self.FINGERTIP) * push, push, up)

        yield from s.move({"right": at(-0.08)}, speed=0.4, timeout=6.0, settle=(0.01, 0.05))
        yield from s.move({"right": at(-0.005)}, speed=0.1, timeout=3.0, settle=(0.004, 0.05))
        yield from s.move({"right": at(0.018)}, speed=0.05, timeout=2.0, settle=None)
        for _ in range(round(1.5 / cv.CONTROL_DT)):
            if s.ctx.joint(LID) > OPEN:
                break
            yield s.action()
        yield from s.move({"right": at(-0.1)}, speed=0.3, timeout=3.0, settle=None)

    def drop_cup(self, s: Skills) -> Iterator[np.ndarray]:
        """The cup over the front half of the opening, its bottom 8 cm above the rim; let go; the hand
        back."""
        forward = s.ctx.pose_in_base(BIN)[1][:, 0]
        over = s.ctx.point_in_base(BIN, [0.09 + s.jitter(0.03), 0.05 + s.jitter(0.03), 0.66])
        s.look_at(over - np.array([0.0, 0.0, 0.3]))
        yield from s.move({"left": gripper_pose(over, forward, [0.0, 1.0, 0.0])}, speed=0.3, timeout=6.0,
                          settle=(0.01, 0.05))
        yield from s.grip({"left": 0.0}, seconds=0.6)
        yield from s.move({"left": gripper_pose([0.3, 0.3, 0.75], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])},
                          speed=0.3, timeout=4.0, settle=None)
        yield from s.wait(0.5)

    def close_lid(self, s: Skills) -> Iterator[np.ndarray]:
        """Right gripper pointing down, over the lid's front edge to behind it, then along the lid's arc
        `radius` from the hinge, its fingers a little into the lid's top face, until the lip is under the
        tooth (CLICKED); then straight up off it (leaning on the shut lid would tip the robot)."""
        axes = s.ctx.pose_in_base(BIN)[1]
        side = -0.05 + s.jitter(0.03)
        radius = 0.26 + s.jitter(0.03)
        down = -axes[:, 2]

        def fingertips(angle: float, clearance: float) -> np.ndarray:
            """Bin frame: `clearance` (m) off the lid's top face, `radius` from the hinge, at lid `angle`."""
            c, si = np.cos(angle), np.sin(angle)
            return HINGE + np.array([-radius * c + LID_TOP * si, side, radius * si + LID_TOP * c]) \
                + clearance * np.array([si, 0.0, c])

        def pose(point: np.ndarray) -> np.ndarray:
            return gripper_pose(s.ctx.point_in_base(BIN, point) - self.FINGERTIP * down, down, axes[:, 0])

        angle = s.ctx.joint(LID)
        s.look_at(s.ctx.point_in_base(BIN, HINGE + [-0.15, 0.0, 0.2]))
        over = fingertips(angle, 0.06)
        over[0] = HINGE[0] - (LID_LENGTH + 0.03) * np.cos(angle)
        over[2] = HINGE[2] + LID_LENGTH * np.sin(angle) + 0.1
        yield from s.move({"right": pose(over)}, speed=0.4, timeout=6.0, settle=(0.02, 0.1))
        behind = fingertips(angle, 0.06)
        behind[2] = over[2]
        yield from s.move({"right": pose(behind)}, speed=0.3, timeout=4.0, settle=(0.02, 0.1))
        yield from s.move({"right": pose(fingertips(angle, 0.03))}, speed=0.2, timeout=4.0,
                          settle=(0.02, 0.1))
        target = angle
        for _ in range(round(8.0 / cv.CONTROL_DT)):  # the target leads the lid by at most 0.05 rad
            if s.ctx.joint(LID) < CLICKED:
                break
            target = max(min(target, s.ctx.joint(LID) + 0.05) - 0.5 * cv.CONTROL_DT, -0.015)
            yield s.action({"right": pose(fingertips(target, 0.0))})
        yield from s.move({"right": pose(fingertips(0.0, 0.08))}, speed=0.2, timeout=3.0, settle=None)
        yield from s.move({"right": gripper_pose([0.3, -0.3, 0.75], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])},
                          speed=0.3, timeout=4.0, settle=None)
        yield from s.wait(1.0)


TASK = TaskSpec(
    name="ThrowTrash",
    instruction="press the trash bin's button to open its lid, throw the paper cup in and close the lid",
    scene=Path(__file__).resolve().parent / "assets" / "throw_trash.xml",
    subtasks=SUBTASKS,
    initialize=initialize,
    expert=ThrowTrashExpert,
    protocol=PAPER_RESULTS["ThrowTrash"].protocol,
    episode_seconds=80.0,
    environment_state=(BodyPose(CUP), BodyPose(BIN), JointPosition(LID), JointPosition(BUTTON)),
)
