"""OrganizeShoes: pick up a pair of shoes from a carpet, one in each hand, and place them neatly on a
shoe rack (the paper's "organize shoes").

Task Description:
    Two shoes (28 x 10 x 10.4 cm, 0.4 kg each: a sole, a closed toe box, side walls and a heel counter,
    open at the collar) lie on a carpet in front of the robot, out of its reach. A two-shelf shoe rack
    (shelf boards at 10 and 34 cm, 32 cm deep, 70 cm wide) stands to the front left. The robot must
    approach, bend down, pick up one shoe with each hand, drive to the rack and set both shoes on a
    shelf, upright and pointing into the rack.

Randomizations (uniform; `RANGES`, world frame, the base starts at the origin):
    - the pair's centre (between the soles' centres) x in [1.00, 1.12] m, y in [-0.08, 0.08] m; their
      spacing in [0.24, 0.30] m (the left shoe at +y); each shoe's yaw in [-0.3, 0.3] rad (toes away
      from the robot);
    - the rack's front edge x in [1.30, 1.45] m, y in [0.90, 1.10] m, yaw in [-0.15, 0.15] rad;
    - robot base x, y in [-0.03, 0.03] m, yaw in [-0.05, 0.05] rad; posture: the `ready` keyframe.

Environment state (`environment_state=True`; 27 values): the two shoes' and the rack's poses in the
base frame (position, 6-D rotation).

Success Conditions (`info["conditions"]` reports each flag):
    1. pick_up (25 s budget): each hand holds a different shoe between both its finger pads, and no
       shoe touches the other hand (`one_in_each_hand`), and both shoes' frames are more than 0.15 m
       above the floor (`left_shoe_lifted`, `right_shoe_lifted`), for 0.3 s. Fails if a shoe, once
       lifted in a hand, touches the floor again (`<shoe>_dropped`).
    2. place (30 s budget), for each shoe: every corner of it inside the space above a shelf board
       (`<shoe>_on_shelf`), upright (its sole's normal within 20 deg of vertical, `<shoe>_upright`),
       aligned (its heel-to-toe axis within 20 deg of the rack's depth axis, either way,
       `<shoe>_aligned`), let go of (`<shoe>_released`), at rest (`<shoe>_resting`) and set down
       (`<shoe>_placed_gently`: after its release it never moved faster than 0.5 m/s, judged at
       every physics step); all of them for 0.5 s. Fails if a shoe is dropped on the floor
       (`<shoe>_dropped`) or dropped or tossed anywhere (`<shoe>_dropped_or_tossed`: faster than
       0.5 m/s after a release, e.g. let fall onto the rack).
    Either fails if the robot tips (`tipped`) or the budget runs out (`timed_out`).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import numpy as np

from astribot_gym import conventions as cv
from astribot_gym import pose_math as pm
from astribot_gym.tasks import predicates as P
from astribot_gym.tasks.context import TaskContext
from astribot_gym.tasks.environment_state import BodyPose
from astribot_gym.tasks.expert import Expert
from astribot_gym.tasks.paper_table import PAPER_RESULTS
from astribot_gym.tasks.skills import Skills, gripper_pose
from astribot_gym.tasks.spec import Subtask, TaskSpec

SHOES = ("shoe_left", "shoe_right")
RACK = "rack"
SHELF_SPACES = ("shelf_low_space", "shelf_high_space")
#: The heel counter's centre in the shoe's frame (the expert pinches its top edge) and its top (m).
HEEL = np.array([-0.134, 0.0, 0.052])
HEEL_TOP = 0.092
SOLE_HALF_HEIGHT = 0.012
#: How high a shoe counts as lifted (its frame, m; it rests at 0.012), how far from vertical and from
#: the rack's depth axis a placed shoe may lean or turn (rad), the fastest a set-down shoe may move (m/s).
LIFT_HEIGHT, UPRIGHT_TOLERANCE, ALIGN_TOLERANCE, PLACE_SPEED = 0.15, np.radians(20), np.radians(20), 0.5


#: The initial-state distribution: uniform ranges (m, rad), world frame, drawn in this order.
RANGES = {
    "base_x": (-0.03, 0.03), "base_y": (-0.03, 0.03), "base_yaw": (-0.05, 0.05),
    "pair_x": (1.0, 1.12), "pair_y": (-0.08, 0.08), "spacing": (0.24, 0.30),
    "left_yaw": (-0.3, 0.3), "right_yaw": (-0.3, 0.3),
    "rack_x": (1.3, 1.45), "rack_y": (0.9, 1.1), "rack_yaw": (-0.15, 0.15),
}


def initialize(ctx: TaskContext, rng: np.random.Generator) -> None:
    d, m = ctx.data, ctx.model
    draw = {name: rng.uniform(*bounds) for name, bounds in RANGES.items()}
    d.qpos[ctx.robot.qpos_adr[:3]] = [draw["base_x"], draw["base_y"], draw["base_yaw"]]
    for shoe, side in zip(SHOES, (1.0, -1.0)):
        yaw = draw[f"{shoe.removeprefix('shoe_')}_yaw"]
        adr = m.jnt_qposadr[m.joint(shoe).id]
        d.qpos[adr : adr + 7] = [draw["pair_x"], draw["pair_y"] + side * draw["spacing"] / 2, SOLE_HALF_HEIGHT,
                                 np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
    # the rack is a fixed body: place it through the model (the same for every step of the episode)
    rack = m.body(RACK).id
    m.body_pos[rack] = [draw["rack_x"], draw["rack_y"], 0.0]
    m.body_quat[rack] = [np.cos(draw["rack_yaw"] / 2), 0.0, 0.0, np.sin(draw["rack_yaw"] / 2)]


def _pick_progress(ctx: TaskContext) -> float:
    reach = np.mean([np.linalg.norm(ctx.ee_position(arm) - ctx.position(shoe)) for arm, shoe in zip(cv.ARMS, SHOES)])
    height = np.mean([min(ctx.position(shoe)[2] / LIFT_HEIGHT, 1.0) for shoe in SHOES])
    return 0.5 * (1.0 - np.tanh(3.0 * reach)) + 0.5 * height


def _place_progress(ctx: TaskContext) -> float:
    rack = ctx.position(RACK) + ctx.rotation(RACK) @ [0.16, 0.0, 0.0]
    return float(np.mean([1.0 - np.tanh(2.0 * np.linalg.norm((ctx.position(shoe) - rack)[:2])) for shoe in SHOES]))


def _one_in_each_hand(first: str, second: str) -> P.All:
    """`first` held in the left hand and `second` in the right, neither touching the other hand."""
    return P.All(P.Grasped(first, ("left",)), P.Grasped(second, ("right",)),
                 P.Not(P.HandsOn(first, ("right",))), P.Not(P.HandsOn(second, ("left",))))


one_in_each_hand = P.Any(_one_in_each_hand(*SHOES), _one_in_each_hand(*SHOES[::-1]))
pick_up = {"one_in_each_hand": one_in_each_hand}
place = {}
for _shoe in SHOES:
    _placement = P.Placement(_shoe, speed=PLACE_SPEED)
    pick_up[f"{_shoe}_lifted"] = P.Lifted(_shoe, LIFT_HEIGHT)
    pick_up[f"{_shoe}_dropped"] = P.Dropped(_shoe, LIFT_HEIGHT)
    place.update({
        f"{_shoe}_on_shelf": P.Any(*(P.InsideRegion(_shoe, space) for space in SHELF_SPACES)),
        f"{_shoe}_upright": P.AxisAligned(_shoe, 2, None, 2, UPRIGHT_TOLERANCE),
        f"{_shoe}_aligned": P.AxisAligned(_shoe, 0, RACK, 0, ALIGN_TOLERANCE, either_way=True),
        f"{_shoe}_released": P.Released(_shoe),
        f"{_shoe}_resting": P.Resting(_shoe),
        f"{_shoe}_placed_gently": P.PlacedGently(_placement),
        f"{_shoe}_dropped": pick_up[f"{_shoe}_dropped"],
        f"{_shoe}_dropped_or_tossed": P.DroppedOrTossed(_placement),
    })
_FAILS = ("dropped", "dropped_or_tossed")

SUBTASKS = (
    Subtask(
        name="pick_up",
        description="pick up shoes with both hands",
        success=P.Sustained(P.All(one_in_each_hand, *(pick_up[f"{s}_lifted"] for s in SHOES)), 0.3),
        failure=P.Any(*(pick_up[f"{s}_dropped"] for s in SHOES)),
        time_budget=25.0,
        progress=_pick_progress,
        conditions=pick_up,
    ),
    Subtask(
        name="place",
        description="place the shoes on the shoe rack",
        success=P.Sustained(P.All(*(flag for name, flag in place.items() if not name.endswith(_FAILS))), 0.5),
        failure=P.Any(*(flag for name, flag in place.items() if name.endswith(_FAILS))),
        time_budget=30.0,
        progress=_place_progress,
        conditions=place,
    ),
)


class OrganizeShoesExpert(Expert):
    """Drive up to the shoes, bend down and pinch each shoe's heel counter from above (the left hand the
    left-most shoe; one jaw inside the collar, one outside), lift both, bring them in to the chest
    (`carry`), drive to the rack, turn them to point into it and set them down side by side on the top
    shelf, let go and back off.

    Placing uses where each shoe actually sits in its hand (measured after the lift), so a shoe that
    slipped a little in the grasp still lands square. Diversity (times the noise level): the pinch point
    along the heel counter within 1 cm, the shoes' places on the shelf within 2 cm."""

    #: where the heels' midpoint is brought to in the base frame before the grasp (x, m)
    REACH = 0.52
    #: the hands' position while driving (base frame x, z) and the top shelf's standoff (m)
    CARRY = (0.42, 0.75)
    SHELF_STANDOFF = 0.5

    def heel_point(self, s: Skills, shoe: str, shift: float = 0.0) -> np.ndarray:
        p, r = s.ctx.pose_in_base(shoe)
        return p + r @ (HEEL + [0.0, shift, HEEL_TOP - HEEL[2] - 0.03])

    def grasp_pose(self, s: Skills, arm: str, shoe: str, shift: float, above: float = 0.0) -> np.ndarray:
        """Gripper pointing down over the heel counter's top edge, the jaws closing across it (along the
        shoe's heel-to-toe axis), `above` (m) over the pinch point."""
        _, r = s.ctx.pose_in_base(shoe)
        jaw = s.facing(arm, r[:, 0])
        return gripper_pose(self.heel_point(s, shoe, shift) + [0.0, 0.0, above], [0.0, 0.0, -1.0], jaw)

    def plan(self, s: Skills) -> Iterator[np.ndarray]:
        left_first = s.ctx.pose_in_base(SHOES[0])[0][1] >= s.ctx.pose_in_base(SHOES[1])[0][1]
        hands = dict(zip(cv.ARMS, SHOES if left_first else SHOES[::-1]))
        shift = {arm: float(s.jitter(0.01)) for arm in cv.ARMS}
        heels = lambda: np.mean([self.heel_point(s, shoe) for shoe in SHOES], axis=0)  # noqa: E731
        s.look_at(heels())
        yield from s.approach(lambda: heels()[:2] - [self.REACH, 0.0], max_speed=0.3, steps=120, settle=0.3)
        s.look_at(heels())
        for _ in range(3):  # grasp, and retry if a heel was missed
            yield from s.move({a: self.grasp_pose(s, a, shoe, shift[a], above=0.12) for a, shoe in hands.items()},
                              speed=0.3, timeout=8.0, settle=(0.01, 0.05))
            yield from s.move({a: self.grasp_pose(s, a, shoe, shift[a]) for a, shoe in hands.items()},
                              speed=0.15, timeout=4.0, settle=(0.005, 0.05))
            yield from s.grip({a: 1.0 for a in cv.ARMS}, seconds=0.4)
            if all(s.ctx.pads_touching(shoe, arm) == 2 for arm, shoe in hands.items()):
                break
            yield from s.grip({a: 0.0 for a in cv.ARMS}, seconds=0.3)
        yield from s.move({a: s.target(a) + np.r_[0.0, 0.0, 0.25, np.zeros(6)] for a in cv.ARMS}, speed=0.25,
                          timeout=4.0, settle=(0.02, 0.1))
        in_hand = {a: s.in_hand(a, shoe) for a, shoe in hands.items()}
        yield from self.carry(s)
        yield from self.drive_to_rack(s)
        yield from self.place(s, hands, in_hand)

    def carry(self, s: Skills) -> Iterator[np.ndarray]:
        """Hands (and shoes) in to `CARRY`, so the torso stands upright for the drive."""
        x, z = self.CARRY
        goals = {}
        for arm in cv.ARMS:
            target = s.target(arm)
            target[0], target[2] = x, z
            goals[arm] = target
        yield from s.move(goals, speed=0.25, timeout=6.0, settle=(0.02, 0.1))

    def drive_to_rack(self, s: Skills) -> Iterator[np.ndarray]:
        """Base to `SHELF_STANDOFF` in front of the rack's front edge, centred on it."""
        s.look_at(s.ctx.in_base(s.ctx.position(RACK)) + [0.15, 0.0, 0.3])
        yield from s.approach(lambda: s.ctx.in_base(s.ctx.position(RACK))[:2] - [self.SHELF_STANDOFF, 0.0],
                              max_speed=0.35, steps=300, settle=0.5)

    def place(self, s: Skills, hands: dict[str, str], in_hand: dict) -> Iterator[np.ndarray]:
        """Each shoe to its spot on the top shelf (toe into the rack), first 6 cm above it, then down
        to 5 mm above the board; let go; hands up and back."""
        p_rack, r_rack = s.ctx.pose_in_base(RACK)
        board = s.env.model.geom("shelf_high")
        top = board.pos[2] + board.size[2]
        goals, over = {}, {}
        for arm, shoe in hands.items():
            side = 0.15 if arm == "left" else -0.15
            spot = p_rack + r_rack @ [0.16 + s.jitter(0.02), side + s.jitter(0.02), top + SOLE_HALF_HEIGHT + 0.005]
            shoe_goal = pm.to_se3(pm.pose_to_vector(spot, r_rack))
            goals[arm] = pm.from_se3(shoe_goal * in_hand[arm].inverse())
            over[arm] = goals[arm] + np.r_[0.0, 0.0, 0.06, np.zeros(6)]
        yield from s.move(over, speed=0.2, timeout=8.0, settle=(0.01, 0.05))
        yield from s.move(goals, speed=0.08, timeout=4.0, settle=(0.005, 0.05))
        yield from s.grip({a: 0.0 for a in cv.ARMS}, seconds=0.5)
        yield from s.move({a: t + np.r_[-0.05, 0.0, 0.15, np.zeros(6)] for a, t in goals.items()}, speed=0.2,
                          timeout=4.0, settle=None)
        yield from s.wait(1.0)


TASK = TaskSpec(
    name="OrganizeShoes",
    instruction="pick up the shoes with both hands and place them neatly on the shoe rack",
    scene=Path(__file__).resolve().parent / "assets" / "organize_shoes.xml",
    subtasks=SUBTASKS,
    initialize=initialize,
    expert=OrganizeShoesExpert,
    protocol=PAPER_RESULTS["OrganizeShoes"].protocol,
    episode_seconds=60.0,
    environment_state=(BodyPose(SHOES[0]), BodyPose(SHOES[1]), BodyPose(RACK)),
)
