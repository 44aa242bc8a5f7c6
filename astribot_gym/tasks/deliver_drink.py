"""DeliverDrink: take a can of drink from a side table, open a latched door by its lever handle, drive
through into the next room and stand the drink on a desk there (the paper's "deliver a drink").

Task Description:
    A 350 g can stands on a 70 cm side table to the robot's front right; ahead, a wall with a 1 m doorway
    and a door hinged on its right edge that opens away from the robot; beyond it, a 75 cm desk. The door
    is held shut by a latch that only its lever handle releases (`deliver_drink.xml`: the handle's tongue
    rests in front of a keeper on the jamb until the lever is pressed down). The robot must pick the
    drink up, press the lever down and push the door open, drive through and set the drink down upright.

Randomizations (uniform; `RANGES`, world frame, the base starts at the origin):
    - side table x in [0.45, 0.55] m, y in [-0.55, -0.45] m; the can on it within 4 cm of the table's
      centre in x and y;
    - the wall's near face x in [1.9, 2.1] m, the doorway's middle y in [-0.15, 0.15] m;
    - the desk 1.35-1.55 m beyond the wall's near face (always outside the door's sweep), its centre
      0.1-0.4 m left of the doorway's middle;
    - robot base x, y in [-0.03, 0.03] m, yaw in [-0.05, 0.05] rad; posture: the `ready` keyframe.

Environment state (`environment_state=True`; 29 values): the drink's, the wall's (the doorway's) and
the desk's poses in the base frame (position, 6-D rotation), the door hinge angle and the handle angle.

Success Conditions (`info["conditions"]` reports each flag):
    1. open_door (60 s budget, mobile): the door came unlatched while its lever was pressed down by
       0.42 rad or more (`opened_by_handle`, judged at every physics step) and is open beyond 1.0 rad
       (`door_open`). Fails if the door came open with the lever up (`forced_open`: pushed past its
       latch), or the drink is spilled (`spilled`: tilted beyond 45 degrees) or falls to the floor
       (`drink_on_floor`).
    2. enter_and_place (45 s budget, mobile): the whole base is in the far room (`in_room`) and the drink
       stands on the desk (`on_desk`), upright within 0.15 rad (`upright`), released (`released`) and at
       rest (`resting`), for 0.5 s. Fails if the drink is spilled or falls to the floor.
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

DRINK, WALL, DOOR, HANDLE, DESK, TABLE = "drink", "wall", "door", "handle", "desk", "table"
ROOM, DESK_TOP = "far_room", "desk_top"
#: The can's half height (m); the side table's and the desk's tops (m).
DRINK_HALF_HEIGHT, TABLE_TOP, DESK_HEIGHT = 0.06, 0.7, 0.75
#: Door geometry (the wall's frame: the middle of the doorway on the wall's near face, at floor level):
#: the hinge, the leaf's width and its near face's offset from the hinge line (m); the handle's spindle
#: from the hinge, its height and the lever's offset from the leaf's near face (m).
HINGE, LEAF_WIDTH, LEAF_NEAR = np.array([0.07, -0.5, 0.0]), 0.96, -0.04
SPINDLE, HANDLE_HEIGHT, LEVER_OUT = 0.86, 1.0, -0.05
#: Shut (rad: the latched door rests at 0.002), open (rad), the lever pressed (rad: the tongue clears the
#: keeper at about 0.45), a spilled drink's tilt and an upright one's (rad).
SHUT, OPEN, PRESSED = 0.02, 1.0, 0.42
SPILLED, UPRIGHT = np.pi / 4, 0.15


#: The initial-state distribution: uniform ranges (m, rad), world frame, drawn in this order.
RANGES = {
    "base_x": (-0.03, 0.03), "base_y": (-0.03, 0.03), "base_yaw": (-0.05, 0.05),
    "table_x": (0.45, 0.55), "table_y": (-0.55, -0.45), "drink_x": (-0.04, 0.04), "drink_y": (-0.04, 0.04),
    "wall_x": (1.9, 2.1), "wall_y": (-0.15, 0.15), "desk_x": (1.35, 1.55), "desk_y": (0.1, 0.4),
}


def initialize(ctx: TaskContext, rng: np.random.Generator) -> None:
    d, m = ctx.data, ctx.model
    draw = {name: rng.uniform(*bounds) for name, bounds in RANGES.items()}
    d.qpos[ctx.robot.qpos_adr[:3]] = [draw["base_x"], draw["base_y"], draw["base_yaw"]]
    # the furniture and the wall are fixed bodies: place them through the model (the same for the episode)
    m.body_pos[m.body(TABLE).id] = [draw["table_x"], draw["table_y"], 0.0]
    m.body_pos[m.body(WALL).id] = [draw["wall_x"], draw["wall_y"], 0.0]
    m.body_pos[m.body(DESK).id] = [draw["wall_x"] + draw["desk_x"], draw["wall_y"] + draw["desk_y"], 0.0]
    adr = m.jnt_qposadr[m.joint(DRINK).id]
    d.qpos[adr : adr + 7] = [draw["table_x"] + draw["drink_x"], draw["table_y"] + draw["drink_y"],
                             TABLE_TOP + DRINK_HALF_HEIGHT, 1.0, 0.0, 0.0, 0.0]


def _open_progress(ctx: TaskContext) -> float:
    lever = ctx.position(HANDLE)
    reach = float(np.linalg.norm(ctx.ee_position("left") - lever))
    return 0.5 * (1.0 - np.tanh(2.0 * reach)) + 0.5 * min(ctx.joint(DOOR) / OPEN, 1.0)


def _place_progress(ctx: TaskContext) -> float:
    desk = ctx.data.site_xpos[ctx.model.site(DESK_TOP).id]
    return 1.0 - float(np.tanh(np.linalg.norm(ctx.position(DRINK) - desk)))


latch = P.LatchOpening(DOOR, shut=SHUT, release=HANDLE, released=PRESSED)
spilled = P.Not(P.AxisAligned(DRINK, 2, None, 2, SPILLED))
on_floor = P.OnFloor(DRINK)
opening = {
    "opened_by_handle": P.OpenedByRelease(latch),
    "door_open": P.JointAbove(DOOR, OPEN),
    "forced_open": P.ForcedOpen(latch),
    "spilled": spilled,
    "drink_on_floor": on_floor,
}
placing = {
    "in_room": P.InsideRegion("base", ROOM),
    "on_desk": P.InsideRegion(DRINK, DESK_TOP),
    "upright": P.AxisAligned(DRINK, 2, None, 2, UPRIGHT),
    "released": P.Released(DRINK),
    "resting": P.Resting(DRINK),
    "spilled": spilled,
    "drink_on_floor": on_floor,
}

SUBTASKS = (
    Subtask(
        name="open_door",
        description="open the door",
        success=P.All(opening["opened_by_handle"], opening["door_open"]),
        failure=P.Any(opening["forced_open"], spilled, on_floor),
        time_budget=60.0,
        progress=_open_progress,
        conditions=opening,
    ),
    Subtask(
        name="enter_and_place",
        description="enter the room and place the drink on the table",
        success=P.Sustained(P.All(*(placing[k] for k in ("in_room", "on_desk", "upright", "released",
                                                        "resting"))), 0.5),
        failure=P.Any(spilled, on_floor),
        time_budget=45.0,
        progress=_place_progress,
        conditions=placing,
    ),
)


class DeliverDrinkExpert(Expert):
    """Right hand: pinch the can from behind, lift it and carry it upright at the right shoulder. Drive up
    to the door; left hand: grasp the lever, press it down along its arc, push the door ajar by it, let
    go; then, the left fist ahead, drive through the doorway's left part, pushing the door wide; drive up
    to the desk and set the can down on it.

    Diversity (times the noise level): the grasp height within 1 cm, where on the lever it is grasped
    within 1 cm, the path through the doorway within 3 cm, where on the desk the can goes within 5 cm."""

    #: Where on the lever (m from the spindle) the left hand grasps it; how far it presses it (rad).
    GRASP, PRESS = 0.09, 0.65
    #: The carry pose of the can (base frame, m).
    CARRY = np.array([0.2, -0.25, 1.0])

    def plan(self, s: Skills) -> Iterator[np.ndarray]:
        yield from self.pick_drink(s)
        yield from self.drive_to_door(s)
        yield from self.unlatch(s)
        yield from self.drive_through(s)
        yield from self.place_drink(s)

    @staticmethod
    def stand(s: Skills, point: list[float]) -> Iterator[np.ndarray]:
        """Drive the base to the point (x, y) of the wall's frame, heading along the wall frame's x."""
        yield from s.approach_frame(WALL, point, max_speed=0.35, steps=400, settle=0.3, accel=0.5)

    # ---------------------------------------------------------------------------------------- stages
    def pick_drink(self, s: Skills) -> Iterator[np.ndarray]:
        can = s.ctx.pose_in_base(DRINK)[0]
        s.look_at(can)
        forward, jaw = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
        grasp = can + np.array([0.0, 0.0, s.jitter(0.01)])
        s.grippers[1] = 0.0
        yield from s.move({"right": gripper_pose(grasp - 0.12 * forward, forward, jaw)}, speed=0.4,
                          timeout=6.0, settle=(0.01, 0.05))
        yield from s.move({"right": gripper_pose(grasp, forward, jaw)}, speed=0.15, timeout=4.0,
                          settle=(0.005, 0.05))
        yield from s.grip({"right": 1.0}, seconds=0.5)
        lifted = s.target("right") + np.r_[0.0, 0.0, 0.08, np.zeros(6)]
        yield from s.move({"right": lifted}, speed=0.15, timeout=3.0, settle=None)
        yield from s.move({"right": gripper_pose(self.CARRY, forward, jaw)}, speed=0.25, timeout=5.0,
                          settle=None)

    def drive_to_door(self, s: Skills) -> Iterator[np.ndarray]:
        lever = [HINGE[0] + LEAF_NEAR + LEVER_OUT, HINGE[1] + SPINDLE - self.GRASP, HANDLE_HEIGHT]
        s.look_at(s.ctx.point_in_base(WALL, lever))
        yield from self.stand(s, [lever[0] - 0.55, lever[1] - 0.2])

    def unlatch(self, s: Skills) -> Iterator[np.ndarray]:
        """Grasp the lever (jaws across it), press it down along its arc about the spindle, push the door
        ajar by it along the door's arc, let go and back off."""
        axes = s.ctx.pose_in_base(WALL)[1]
        spindle = np.array([HINGE[0] + LEAF_NEAR + LEVER_OUT, HINGE[1] + SPINDLE, HANDLE_HEIGHT])
        radius = self.GRASP + s.jitter(0.01)

        def on_lever(press: float, door: float, back: float = 0.0) -> np.ndarray:
            """The grasp pose with the lever pressed by `press` and the door open by `door` (rad), `back`
            (m) out from the door."""
            c, si = np.cos(press), np.sin(press)
            point = spindle + np.array([-back, -radius * c, -radius * si]) - HINGE
            jaw = np.array([0.0, -si, c])
            turn = np.array([[np.cos(door), np.sin(door), 0.0], [-np.sin(door), np.cos(door), 0.0],
                             [0.0, 0.0, 1.0]])  # the door's rotation: -door about z
            point = turn @ point + HINGE
            return gripper_pose(s.ctx.point_in_base(WALL, point), axes @ (turn @ [1.0, 0.0, 0.0]),
                                axes @ (turn @ jaw))

        s.grippers[0] = 0.0
        yield from s.move({"left": on_lever(0.0, 0.0, 0.12)}, speed=0.4, timeout=6.0, settle=(0.01, 0.05))
        yield from s.move({"left": on_lever(0.0, 0.0)}, speed=0.15, timeout=4.0, settle=(0.005, 0.05))
        yield from s.grip({"left": 1.0}, seconds=0.4)
        press = 0.0
        while press < self.PRESS:
            press = min(press + 0.5 * cv.CONTROL_DT, self.PRESS)
            yield s.action({"left": on_lever(press, 0.0)})
        yield from s.wait(0.3)
        door = 0.0
        for _ in range(round(4.0 / cv.CONTROL_DT)):  # the target leads the door by at most 0.05 rad
            if s.ctx.joint(DOOR) > 0.2:
                break
            door = min(door + 0.2 * cv.CONTROL_DT, s.ctx.joint(DOOR) + 0.05)
            yield s.action({"left": on_lever(self.PRESS, door)})
        yield from s.grip({"left": 0.0}, seconds=0.4)
        yield from s.move({"left": on_lever(self.PRESS, s.ctx.joint(DOOR), 0.1)}, speed=0.3, timeout=3.0,
                          settle=None)

    def drive_through(self, s: Skills) -> Iterator[np.ndarray]:
        """The left fist ahead of the body pushes the door wide as the base drives through the doorway's
        left part."""
        s.grippers[0] = 1.0
        s.look_at(np.array([1.5, 0.0, 0.8]))
        yield from s.move({"left": gripper_pose([0.45, -0.05, 1.05], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])},
                          speed=0.3, timeout=4.0, settle=(0.02, 0.1))
        yield from self.stand(s, [0.5, 0.12 + s.jitter(0.03)])

    def place_drink(self, s: Skills) -> Iterator[np.ndarray]:
        desk = s.ctx.pose_in_base(DESK)[0]
        s.look_at(desk + np.array([0.0, 0.0, DESK_HEIGHT]))
        yield from s.move({"left": gripper_pose([0.2, 0.25, 0.9], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0])},
                          speed=0.3, timeout=4.0, settle=None)
        axes = s.ctx.pose_in_base(WALL)[1]  # the desk in the wall's frame
        desk_wall = np.linalg.inv(axes) @ (desk - s.ctx.point_in_base(WALL, [0.0, 0.0, 0.0]))
        yield from self.stand(s, [desk_wall[0] - 0.55, desk_wall[1] + 0.1])
        desk = s.ctx.pose_in_base(DESK)[0]
        forward, jaw = np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
        spot = desk + np.array([-0.1 + s.jitter(0.05), -0.1 + s.jitter(0.05),
                                DESK_HEIGHT + DRINK_HALF_HEIGHT])
        yield from s.move({"right": gripper_pose(spot + [0.0, 0.0, 0.05], forward, jaw)}, speed=0.25,
                          timeout=6.0, settle=(0.01, 0.05))
        yield from s.move({"right": gripper_pose(spot + [0.0, 0.0, 0.004], forward, jaw)}, speed=0.05,
                          timeout=3.0, settle=(0.005, 0.05))
        yield from s.grip({"right": 0.0}, seconds=0.6)
        yield from s.move({"right": gripper_pose(spot - 0.12 * forward, forward, jaw)}, speed=0.2,
                          timeout=3.0, settle=None)
        yield from s.move({"right": gripper_pose([0.25, -0.3, 0.9], forward, jaw)}, speed=0.3, timeout=4.0,
                          settle=None)
        yield from s.wait(1.0)


TASK = TaskSpec(
    name="DeliverDrink",
    instruction="take the drink, open the door, go into the next room and put the drink on the desk",
    scene=Path(__file__).resolve().parent / "assets" / "deliver_drink.xml",
    subtasks=SUBTASKS,
    initialize=initialize,
    expert=DeliverDrinkExpert,
    protocol=PAPER_RESULTS["DeliverDrink"].protocol,
    episode_seconds=100.0,
    environment_state=(BodyPose(DRINK), BodyPose(WALL), BodyPose(DESK), JointPosition(DOOR),
                       JointPosition(HANDLE)),
    render_camera="overview",
)
