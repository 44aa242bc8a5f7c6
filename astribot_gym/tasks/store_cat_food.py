"""StoreCatFood: lift a 2 kg bag of cat food off the floor with both arms, put it into a low cabinet and
close the cabinet door (the paper's "store cat food").

Task Description:
    A 12 x 22 x 14 cm, 2 kg pouch of cat food stands on the floor in front of the robot; a low cabinet
    (interior 40 x 44 x 36 cm, its floor 27 cm above the ground on a plinth) stands behind it with its door open toward
    the robot. The robot must bend down, pinch the pouch's two top seams with both grippers, carry it
    into the cabinet, let go, and swing the door shut.

Randomizations (uniform; `RANGES`, world frame, the base starts at the origin):
    - pouch x in [0.52, 0.62] m, y in [-0.04, 0.04] m, yaw in [-0.15, 0.15] rad;
    - cabinet front face x in [1.20, 1.30] m, y in [-0.05, 0.05] m; door opening angle in [1.60, 1.85] rad;
    - robot base x, y in [-0.03, 0.03] m, yaw in [-0.05, 0.05] rad; posture: the `ready` keyframe.

Environment state (`environment_state=True`; 19 values): the pouch's and the cabinet's poses in the
base frame (position, 6-D rotation) and the door hinge angle.

Success Conditions (`info["conditions"]` reports each flag):
    1. store (40 s budget): the pouch was lifted above 0.15 m with both grippers holding it
       (`lifted_with_both_arms`), lies entirely inside the cabinet (`inside`), released (`released`)
       and at rest (`resting`), set down (`placed_gently`: after the release it never moved faster
       than 0.5 m/s, judged at every physics step), all for 0.5 s. Fails if it is carried above
       0.15 m, touching nothing but the robot, without both grippers on it (`carried_with_one_arm`), dropped on the floor after
       being lifted (`dropped`), or dropped or tossed anywhere (`dropped_or_tossed`: faster than
       0.5 m/s after a release).
    2. close_door (20 s budget): the door is within 0.1 rad of closed (`door_closed`) for 0.5 s with
       the pouch still inside (`inside`); fails if the pouch leaves the cabinet.
    Either fails if the robot tips (`tipped`) or the budget runs out (`timed_out`).
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from astribot_gym import conventions as cv
from astribot_gym.tasks import predicates as P
from astribot_gym.tasks.context import TaskContext
from astribot_gym.tasks.expert import Expert
from astribot_gym.tasks.skills import Skills, gripper_pose
from astribot_gym.tasks.environment_state import BodyPose, JointPosition
from astribot_gym.tasks.paper_table import PAPER_RESULTS
from astribot_gym.tasks.spec import Subtask, TaskSpec

BAG, CABINET, DOOR = "cat_food", "cabinet", "door"
INTERIOR = "cabinet_interior"
SEAM_Y, SEAM_Z = 0.095, 0.095  # the seams' centre planes, from the pouch's centre
BAG_HALF_HEIGHT = 0.07
CABINET_FLOOR = 0.27  # the cabinet's floor above the ground (m)
CARRY_POSITION = (0.35, 0.61)  # the pouch's centre while the expert drives it, base frame x, z (m)
CLOSED = 0.1


#: The initial-state distribution: uniform ranges (m, rad), world frame, drawn in this order.
RANGES = {
    "base_x": (-0.03, 0.03), "base_y": (-0.03, 0.03), "base_yaw": (-0.05, 0.05),
    "bag_yaw": (-0.15, 0.15), "bag_x": (0.52, 0.62), "bag_y": (-0.04, 0.04),
    "cabinet_x": (1.2, 1.3), "cabinet_y": (-0.05, 0.05), "door": (1.6, 1.85),
}


def initialize(ctx: TaskContext, rng: np.random.Generator) -> None:
    d, m = ctx.data, ctx.model
    draw = {name: rng.uniform(*bounds) for name, bounds in RANGES.items()}
    d.qpos[ctx.robot.qpos_adr[:3]] = [draw["base_x"], draw["base_y"], draw["base_yaw"]]
    adr = m.jnt_qposadr[m.joint(BAG).id]
    yaw = draw["bag_yaw"]
    d.qpos[adr : adr + 7] = [draw["bag_x"], draw["bag_y"], BAG_HALF_HEIGHT,
                             np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
    # the cabinet is a fixed body: place it through the model (the same for every step of the episode)
    m.body_pos[m.body(CABINET).id] = [draw["cabinet_x"], draw["cabinet_y"], 0.0]
    d.qpos[m.jnt_qposadr[m.joint(DOOR).id]] = draw["door"]


def _store_progress(ctx: TaskContext) -> float:
    reach = np.mean([np.linalg.norm(ctx.ee_position(a) - ctx.position(BAG)) for a in cv.ARMS])
    inside = np.linalg.norm(ctx.position(BAG)[:2] - ctx.data.site_xpos[ctx.model.site(INTERIOR).id][:2])
    return 0.3 * (1 - np.tanh(4 * reach)) + 0.7 * (1 - np.tanh(2 * inside))


def _door_progress(ctx: TaskContext) -> float:
    return 1.0 - min(ctx.joint(DOOR) / 1.6, 1.0)


#: Lift height (m, the pouch's frame; it stands at 0.07) and the fastest a set-down pouch may move (m/s).
LIFT_HEIGHT, PLACE_SPEED = 0.15, 0.5

inside = P.InsideRegion(BAG, INTERIOR)
both_arms = P.Grasped(BAG, cv.ARMS)
placement = P.Placement(BAG, speed=PLACE_SPEED)
store = {
    "both_arms": both_arms,
    "lifted_with_both_arms": P.LiftedWhile(BAG, LIFT_HEIGHT, both_arms),
    "carried_with_one_arm": P.CarriedWithout(BAG, LIFT_HEIGHT, P.HandsOn(BAG, cv.ARMS)),
    "inside": inside,
    "released": P.Released(BAG),
    "resting": P.Resting(BAG),
    "placed_gently": P.PlacedGently(placement),
    "dropped": P.Dropped(BAG, LIFT_HEIGHT),
    "dropped_or_tossed": P.DroppedOrTossed(placement),
}
door = {"door_closed": P.JointBelow(DOOR, CLOSED), "inside": inside}

SUBTASKS = (
    Subtask(
        name="store",
        description="pick up the cat food and place it into the cabinet",
        success=P.Sustained(P.All(*(store[k] for k in ("lifted_with_both_arms", "inside", "released", "resting",
                                                        "placed_gently"))), 0.5),
        failure=P.Any(*(store[k] for k in ("carried_with_one_arm", "dropped", "dropped_or_tossed"))),
        time_budget=40.0,
        progress=_store_progress,
        conditions=store,
    ),
    Subtask(
        name="close_door",
        description="close the cabinet door",
        success=P.Sustained(P.All(door["door_closed"], inside), 0.5),
        failure=P.Not(inside),
        time_budget=20.0,
        progress=_door_progress,
        conditions=door,
    ),
)


class StoreCatFoodExpert(Expert):
    """Bend down, pinch both top seams (grippers pitched down, jaws across the seams), lift, bring the pouch in
    to the chest while driving to the cabinet (`carry_to_cabinet`),
    lower the pouch inside, let go, back out, and sweep the door shut with the left hand.

    Diversity (times the noise level): where each hand hovers before it comes in to its seam, by up to 3 cm
    per axis (`HOVER_JITTER`), and the pinch point along the seams, by up to 1 cm. Where the base stops for
    the grasp follows from where the pouch lies (`approach_bag`).

    No DART by default (`astribot-collect --dart` perturbs the base wherever its command is a feedback law,
    `--dart-hands` both hands on their way to a goal). With one training recipe, 50 demonstrations with both
    perturbations (0.04 m/s base, 0.05 m/s hands) gave 1/20 (run `state_v33`), with the base's alone 2/20
    (`state_v35`), without 10/20 (`state_v34`)."""

    grasp_shift = 0.0
    #: Added to the pinch targets (m, base frame): how far off a grasp may be (`benchmarks/grasp_tolerance.py`).
    pinch_error = np.zeros(3)
    #: Added to the insertion's and the door sweep's targets (m, base frame): how far off they may be
    #: (`grasp_tolerance.py --target insert` / `--target door`).
    insert_error = np.zeros(3)
    door_error = np.zeros(3)
    #: The closing command (1 closed): how far short of 1 a policy's may fall (`grasp_tolerance.py --closure`).
    closure = 1.0

    PITCH = 0.6  # gripper approach below horizontal (rad)
    #: Where the jaws close on the 5 cm tall seams, above the pouch's centre (m): 1.5 cm above the seams' middle.
    #: Closed at the middle, the fingertips cleared the pouch's top by about 3 mm, and a pinch target 1 cm too
    #: low pressed them into it with the servos' full force and tipped the bent-over robot; here a pinch 2 cm
    #: off along any axis still stores the pouch (`benchmarks/grasp_tolerance.py`).
    PINCH_Z = SEAM_Z + 0.015
    GRIP_SECONDS = 0.4  # the jaws' closing time before the pinch is checked and the pouch lifted
    #: Where the pouch may lie for the grasp (`approach_bag`): its centre's x, y bounds in the base frame (m).
    GRASP_BAND = np.array([[0.54, -0.03], [0.62, 0.03]])
    #: Each hand's hover point, 12 cm back along the approach and 10 cm above its seam: +- x, y, z (m, base
    #: frame). Demonstrations whose hands always hover at one offset from the seams come in by that constant
    #: offset: a policy then continues the hand's motion wherever it hovers instead of reaching for the seam.
    HOVER_JITTER = np.array([0.03, 0.03, 0.03])
    DRIVE_ACCEL = 0.4  # how fast the base's speed may rise while the pouch comes in (m/s^2)
    #: Where the base stops to put the pouch in: from the cabinet's front face (m). One spot: drawn per
    #: episode within 5 cm of it, the demonstrations did no better (runs `state_v36`, `state_v41`: 7/20,
    #: 10/20).
    CABINET_STANDOFF = 0.62
    #: Where the drive to the cabinet hands over to keeping station (m from the spot), and the insertion
    #: begins. The base's DART (0.04 m/s) pushed the base 1-4 cm about the spot, so a 1 cm band was met
    #: after a random wait (1.7-7.8 s) with the pouch held still at carry height, a start no state shows;
    #: `state` policies trained on that averaged waiting and lowering (run `state_v26`). With a 3 cm band
    #: every lowering began with the base within 3 cm of the spot; a policy that lowered 7 cm short never
    #: closed the gap (its base drifted 4 cm further back, run `state_v27`): the demonstrations now lower
    #: while the base still closes the last 8 cm.
    HOLD_TOLERANCE = 0.08
    #: The insertion (`insert`, m): the pouch's bottom above the cabinet floor as it slides in and where
    #: the slope down ends; how far its centre is inside the front face where it starts down and where
    #: it is set down; how long the closed jaws hold it still, set down, before they open (s).
    SLIDE_CLEARANCE, SLOPE_CLEARANCE = 0.07, 0.02
    OVER_LIP, DEPTH = 0.02, 0.10
    SET_DOWN_SECONDS = 0.4
    #: The door sweep (`push_door`): how far from the door's outer face the hand comes down past its top edge
    #: (m), and how far ahead of the door the sweeping target runs (rad). Coming down 10 cm off the face, a
    #: hand 7 cm nearer landed on the top edge and tipped the robot; with a target following a fixed arc, a
    #: hand 3 cm short left the door open (`grasp_tolerance.py --target door`).
    DOOR_CLEARANCE, DOOR_LEAD = 0.2, 0.1

    def grasp_poses(self, s: Skills, offset: float = 0.0, lift: float = 0.0) -> dict[str, np.ndarray]:
        p, r = s.ctx.pose_in_base(BAG)
        forward, side = r[:, 0], r[:, 1]
        p = p + self.grasp_shift * forward
        approach = np.cos(self.PITCH) * forward - np.sin(self.PITCH) * np.array([0.0, 0.0, 1.0])
        poses = {}
        for arm, sign in (("left", 1.0), ("right", -1.0)):
            point = p + sign * SEAM_Y * side + self.PINCH_Z * r[:, 2] + np.array([0.0, 0.0, lift])
            poses[arm] = gripper_pose(point - offset * approach, approach, side)  # camera side up
        return poses

    def plan(self, s: Skills) -> Iterator[np.ndarray]:
        self.grasp_shift = float(s.jitter(0.01))  # where along the seams to pinch (m)
        s.look_at(s.ctx.pose_in_base(BAG)[0])
        yield from self.approach_bag(s)
        for _ in range(3):  # grasp, and retry if a seam was missed
            hover = self.grasp_poses(s, offset=0.12, lift=0.1)
            for pose in hover.values():
                pose[:3] += s.jitter(self.HOVER_JITTER, 3)
            yield from s.move(hover, speed=0.15, timeout=8.0, settle=(0.01, 0.05))
            pinch = self.grasp_poses(s)
            for pose in pinch.values():
                pose[:3] += self.pinch_error
            yield from s.move(pinch, speed=0.2, timeout=4.0, settle=(0.005, 0.05))
            yield from s.grip({"left": self.closure, "right": self.closure}, seconds=self.GRIP_SECONDS)
            if all(s.ctx.pads_touching(BAG, arm) == 2 for arm in cv.ARMS):
                break
            yield from s.grip({"left": 0.0, "right": 0.0}, seconds=0.3)
        held = {arm: s.target(arm) for arm in cv.ARMS}
        lifted = {arm: pose + np.r_[0.0, 0.0, 0.34, np.zeros(6)] for arm, pose in held.items()}
        yield from s.move(lifted, speed=0.25, timeout=4.0, settle=(0.02, 0.1))
        yield from self.carry_to_cabinet(s)
        yield from self.insert(s)
        yield from self.close_door(s)

    def approach_bag(self, s: Skills) -> Iterator[np.ndarray]:
        """Base only as far as it must to bring the pouch into GRASP_BAND (the nearest point of the band to
        where the pouch is seen; a pouch inside it is grasped where it stands), so the stop is a function of
        the state and differs with it. Demonstrations that always stop at the same spot teach a policy to
        reach where the pouch usually is, not where it is: a `state` policy trained on such demos (run
        `state_v9`) whose base stopped 4.4 cm short of that spot reached 6 cm past the seams, came down on
        them with 400 N and pressed the bent-over robot off its wheels. Stopping instead at a spot drawn per
        episode (0.58 m +- 4 cm ahead, +- 3 cm across), which no state shows, the expert backed up from near
        pouches by 0-13 cm at random, and the policies failed 13 of 15 trials on them (runs `state_v40` to
        `state_v42`; on seed 1000017 the expert backed up 5.8 cm, the policy 1.4 cm and pinched ahead)."""
        goal = np.clip(s.ctx.pose_in_base(BAG)[0][:2], *self.GRASP_BAND)
        yield from s.approach(lambda: s.ctx.pose_in_base(BAG)[0][:2] - goal, max_speed=0.3, steps=100,
                              settle=0.3)

    def carry_to_cabinet(self, s: Skills) -> Iterator[np.ndarray]:
        """Bring the lifted pouch in to CARRY_POSITION, so the torso stands upright for the drive, while
        the base sets off for the cabinet, its speed rising by at most DRIVE_ACCEL.

        Held out where it was lifted, with the torso bent over it, the robot's centre of mass is ~12 cm
        ahead of the base centre (the wheels are 21.6 cm ahead); braking then needs negative wheel loads,
        and a policy copying that carry tips. Carried in, the centre of mass is within 1 cm of the base
        centre; the drive brakes as the pouch arrives, and no wheel lifts (100 of 100 episodes). Demonstrations
        that first carry and then drive start the base at one moment no state shows (when the hands'
        targets arrive, the hands a little behind): the `state` policies trained on them (runs `state_v3`
        to `state_v16`) brought the pouch in and stood with it, the cabinet 1.3 m away. Setting off as
        the carry begins, the base's speed follows what a state shows: how far the cabinet is and how far
        the pouch has come in.

        At the spot 0.62 m in front of the cabinet the base keeps station (`Skills.approach(hold=True)`)
        while the pouch is lowered and slid in, so its command follows the cabinet's distance in every
        phase. Demonstrations whose base only ever came in from afar and then stood still, wherever it
        was, taught `state` policies a weak pull to the spot (0.2-0.5 /s against the expert's 1.5 /s,
        `benchmarks/policy_sensitivity.py`): they crept on past it and pushed the pouch against the
        cabinet's front (runs `state_v17` to `state_v21`; drives that overshot and came back labelled
        one state with both signs). Recorded with DART (`astribot-collect --dart`), the demonstrations
        leave the expert's path, each frame labelled with the expert's correction."""
        bag = s.ctx.pose_in_base(BAG)[0]
        shift = np.r_[CARRY_POSITION[0] - bag[0], 0.0, CARRY_POSITION[1] - bag[2], np.zeros(6)]
        carry = s.move({arm: s.target(arm) + shift for arm in cv.ARMS}, speed=0.2, timeout=6.0, settle=None)
        yield from self.drive_to_cabinet(s, self.CABINET_STANDOFF, accel=self.DRIVE_ACCEL, during=carry,
                                         hold=True, tolerance=self.HOLD_TOLERANCE)

    def drive_to_cabinet(
        self, s: Skills, standoff: float, lateral: float = 0.0, accel: float | None = None,
        during: Iterator[np.ndarray] | None = None, settle: float = 0.5, hold: bool = False,
        tolerance: float = 0.01,
    ) -> Iterator[np.ndarray]:
        """Base centre to `standoff` (m) in front of the cabinet's front face and `lateral` (m) to the
        right of its centre line (`accel`, `during`, `settle`, `hold`, `tolerance`: as `Skills.approach`)."""
        # the cabinet is seen `lateral` to the left
        yield from s.approach(lambda: s.ctx.in_base(s.ctx.position(CABINET))[:2] - [standoff, lateral],
                              max_speed=0.4, steps=200, settle=settle, accel=accel, during=during, hold=hold,
                              tolerance=tolerance)

    def insert(self, s: Skills) -> Iterator[np.ndarray]:
        """Lower the pouch to SLIDE_CLEARANCE above the cabinet floor outside, slide it in level until its
        centre is OVER_LIP inside the front face, then on down a slope to SLOPE_CLEARANCE, its centre
        DEPTH inside, set it down, let go and draw the hands back out.

        The hands rise toward the wrists (the forearms slope up at about 0.65 m per m), so the deeper the
        hands, the less room under the cabinet top: slid in level at 3.5 cm, the forearms met the top at
        full depth, and a `state` policy that came in 3.4 cm low (run `state_v23`) struck the floor's
        front edge, lifted the pouch into the top with 250 N and tipped. Level and high while the pouch
        crosses the front edge, low only once it is over the floor, the pouch crosses the edge at least
        4 cm above it and the hands stay 2 cm below the top (`tests/test_tasks.py`).

        The base keeps station meanwhile, correcting up to HOLD_TOLERANCE and the recorder's perturbation:
        the hands' goals are fixed to the cabinet, not to where the base stood as the insertion began (with
        those, a base handing over 3 cm off let go of two pouches in 100 badly). Across, the pouch keeps
        where it was grasped (within 3.8 cm of the centre line): put onto the centre line, the
        demonstrations did no better (run `state_v44`: 11/20, 3 carried with one arm).

        The pouch is then set down to where the IK's held-object limit keeps it
        (`WholeBodyIKConfig.held_min_distance`: 5 mm, 4.4 mm under the servos' sag) and held still
        SET_DOWN_SECONDS before the jaws open. Let go 1.4 cm up, as the expert once did, it fell at
        0.50 m/s, the very limit of a gentle placement, and a `state` policy that opened the jaws 1-4
        cm up, still moving down, dropped it (`dropped_or_tossed`) or let one side go first with it in
        the air (`carried_with_one_arm`; run `state_v39`)."""
        start = s.ctx.in_base(s.ctx.position(CABINET))
        cabinet_floor = -s.env.model.body("base").pos[2] + CABINET_FLOOR
        bag_p, _ = s.ctx.pose_in_base(BAG)
        targets = {arm: s.target(arm) for arm in cv.ARMS}

        def shifted(depth: float, clearance: float) -> Callable[[], dict[str, np.ndarray]]:
            """Every hand moved with the pouch to its centre `depth` inside, its bottom `clearance` up, and
            across with the cabinet as the base keeps station: the goals are fixed to the cabinet."""
            bottom = bag_p[2] - BAG_HALF_HEIGHT

            def goals() -> dict[str, np.ndarray]:
                cabinet = s.ctx.in_base(s.ctx.position(CABINET))
                shift = np.array([cabinet[0] + depth - bag_p[0], cabinet[1] - start[1],
                                  cabinet_floor + clearance - bottom]) + self.insert_error
                return {a: t + np.r_[shift, np.zeros(6)] for a, t in targets.items()}

            return goals

        outside = shifted(bag_p[0] - start[0], self.SLIDE_CLEARANCE)
        yield from s.move(outside, speed=0.12, timeout=6.0, settle=(0.02, 0.1))
        yield from s.move(shifted(self.OVER_LIP, self.SLIDE_CLEARANCE), speed=0.15, timeout=6.0,
                          settle=(0.02, 0.1))
        # from here on the base stands steady: perturbed, it dragged the pouch set down in the letting-go
        # jaws, and the door's sweep (its drive not converging) ran out of time
        s.steady = True
        inside = shifted(self.DEPTH, self.SLOPE_CLEARANCE)
        yield from s.move(inside, speed=0.1, timeout=3.0, settle=None)
        # down to where the IK's held-object limit holds it: a goal below that, left behind as the jaws
        # open and the limit goes, drew the opened hands down at once (a -470 N wheel load requirement)
        set_down = shifted(self.DEPTH, s.controller.ik.config.held_min_distance)
        yield from s.move(set_down, speed=0.05, timeout=2.0, settle=(0.01, 0.1))
        yield from s.wait(self.SET_DOWN_SECONDS)
        yield from s.grip({"left": 0.0, "right": 0.0}, seconds=0.5)
        back = shifted(bag_p[0] - start[0] - 0.05, self.SLOPE_CLEARANCE + 0.07)
        yield from s.move(back, speed=0.15, timeout=6.0, settle=(0.03, 0.2))

    def close_door(self, s: Skills) -> Iterator[np.ndarray]:
        """Tuck the arms, step right, reach over the door's top edge to its outer face and sweep it shut
        (it swings above the base)."""
        clear = gripper_pose([0.3, 0.3, 0.75], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
        tucked = gripper_pose([0.2, -0.4, 0.75], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0])
        # bend at the hip, not the ankle, and turn the waist left: the lower torso stays clear of the door
        yield from s.move({"left": clear, "right": tucked}, speed=0.3, timeout=6.0, settle=(0.03, 0.2),
                          torso=np.array([0.0, 0.0, 0.5, 0.3]), torso_speed=0.4)
        # stand right of the centre line
        yield from self.drive_to_cabinet(s, self.CABINET_STANDOFF, lateral=0.15)
        yield from self.push_door(s, radius=0.35, down_to=0.06)
        yield from s.move({"left": clear}, speed=0.5, timeout=3.0, settle=None)
        yield from s.wait(1.5)

    def push_door(self, s: Skills, radius: float, down_to: float) -> Iterator[np.ndarray]:
        """Sweep the left hand along the door's arc, `radius` from the hinge, on its outer face."""
        base_z = s.env.model.body("base").pos[2]
        hinge = s.ctx.in_base(s.ctx.position(DOOR))
        z_push, z_over = 0.55 - base_z, 0.9 - base_z

        def push_pose(angle: float, clearance: float, z: float) -> np.ndarray:
            along = np.array([-np.sin(angle), -np.cos(angle), 0.0])
            normal = np.array([-np.cos(angle), np.sin(angle), 0.0])
            point = hinge + radius * along + (0.01 + clearance) * normal
            point[2] = z
            point += self.door_error
            return gripper_pose(point, [0.0, 0.0, -1.0], normal)

        angle = s.ctx.joint(DOOR)
        s.look_at(hinge + np.array([-0.2, -0.2, 0.0]))
        s.grippers[0] = 1.0  # a closed gripper is a slimmer pusher
        lifted = s.target("left")
        lifted[2] = z_over
        yield from s.move({"left": lifted}, speed=0.5, timeout=4.0, settle=(0.03, 0.2))
        far = self.DOOR_CLEARANCE
        yield from s.move({"left": push_pose(angle, far, z_over)}, speed=0.5, timeout=4.0, settle=(0.02, 0.1))
        yield from s.move({"left": push_pose(angle, far, z_push)}, speed=0.3, timeout=4.0, settle=(0.02, 0.1))
        yield from s.move({"left": push_pose(angle, 0.03, z_push)}, speed=0.2, timeout=4.0,
                          settle=(0.02, 0.1))
        # the target swings at 0.3 rad/s to DOOR_LEAD ahead of the door and stays there, however far the
        # door has got, until it is nearly shut: it swings on to its stop by itself, and a hand still
        # sweeping then runs into the shut door (hundreds of newtons on a bent-over robot)
        for _ in range(round(8.0 / cv.CONTROL_DT)):
            door = s.ctx.joint(DOOR)
            if door <= down_to:
                break
            angle = max(angle - 0.3 * cv.CONTROL_DT, max(door, down_to) - self.DOOR_LEAD)
            yield s.action({"left": push_pose(angle, 0.03, z_push)})
        # back away from the door's face first, then up: never lean on the shut door
        yield from s.move({"left": push_pose(down_to, 0.12, z_push)}, speed=0.3, timeout=3.0, settle=None)
        yield from s.move({"left": push_pose(down_to, 0.12, z_over)}, speed=0.3, timeout=3.0, settle=None)


TASK = TaskSpec(
    name="StoreCatFood",
    instruction="pick up the cat food, place it into the cabinet and close the cabinet door",
    scene=Path(__file__).resolve().parent / "assets" / "store_cat_food.xml",
    subtasks=SUBTASKS,
    initialize=initialize,
    expert=StoreCatFoodExpert,
    protocol=PAPER_RESULTS["StoreCatFood"].protocol,
    episode_seconds=60.0,
    environment_state=(BodyPose(BAG), BodyPose(CABINET), JointPosition(DOOR)),
    # the cabinet's carcass (the door swings and is pushed shut): the expert's forearms passed 0.1-0.7 cm
    # under the top at full depth, and a policy's hands 3-5 cm deeper pressed them into it and tipped
    ik_obstacles=tuple(f"cabinet_{part}" for part in ("plinth", "bottom", "top", "left", "right", "back")),
    # hands 4-5 cm low pressed the held pouch into the cabinet's floor with 300-400 N and tipped the robot
    # (the expert's set-down displaced, and a `state` policy's: run `state_v38`, seed 1000014)
    ik_held=(BAG,),
)
