"""PickUpToys: pick toys up off the floor with either hand, hand one from the left hand to the right, and
put them all into a storage bin (the paper's "pick up toys").

Task Description:
    Three toys lie on the floor in front of the robot: a plush teddy (a capsule body, head, ears and
    limbs; 0.15 kg) to its right, a toy drum (a cylinder 6.4 cm across; 0.12 kg) to its left, and a toy
    bone (a 20 cm bar with round knobs; 0.1 kg) between them, lying across. An open bin (inner
    28 x 44 x 16 cm) stands beyond them. The robot must put the teddy into the bin with its right hand,
    the drum with its left hand, and pick the bone up with its left hand, hand it to its right hand
    and put it into the bin with that.

Randomizations (uniform; `RANGES`, world frame, the base starts at the origin):
    - teddy x in [0.50, 0.58] m, y in [-0.34, -0.24] m, yaw in [-0.5, 0.5] rad;
    - drum x in [0.46, 0.54] m, y in [0.20, 0.28] m;
    - bone x in [0.48, 0.56] m, y in [-0.04, 0.04] m, yaw in [-0.3, 0.3] rad (its bar along y);
    - bin centre x in [0.85, 0.89] m, y in [-0.04, 0.04] m, yaw in [-0.1, 0.1] rad;
    - robot base x, y in [-0.02, 0.02] m, yaw in [-0.05, 0.05] rad; posture: the `ready` keyframe.

Environment state (`environment_state=True`; 36 values): the three toys' and the bin's poses in the
base frame (position, 6-D rotation).

Success Conditions (`info["conditions"]` reports each flag; <toy> is teddy, drum or bone). For each
subtask, the toy put into the bin: let go of with its frame inside the space over the bin's opening
(up to 25 cm above the rim) or inside the bin, moving slower than 0.5 m/s at that physics step
(`<toy>_let_go_over_bin`), then inside the bin (`<toy>_in_bin`: every corner of its box geoms and
the centre of every other geom), untouched by the robot (`<toy>_released`) and at rest
(`<toy>_resting`), for 0.3 s. Each fails if the toy, once lifted in a hand, touches the floor
(`<toy>_dropped`), or is let go of anywhere else or thrown (`<toy>_thrown_or_let_go_elsewhere`).
    1. right_pick (20 s budget): the teddy, lifted more than 0.1 m by the right hand with the left
       hand not touching it (`teddy_picked_with_right`); fails if it is lifted while the left hand
       touches it (`teddy_in_left_hand`).
    2. left_pick (20 s budget): the drum, the same with the hands swapped (`drum_picked_with_left`;
       fails: `drum_in_right_hand`).
    3. hand_over (30 s budget): the bone, handed over (`bone_handed_over`): lifted more than 0.1 m,
       held between both pads of the left gripper alone, then of both grippers at once, then of the
       right gripper alone (the left no longer touching it), each judged while it is lifted. Fails
       if it lands in the bin without the hand-over (`bone_binned_without_hand_over`).
    Each fails if the robot tips (`tipped`) or the budget runs out (`timed_out`).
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

TEDDY, DRUM, BONE = "teddy", "drum", "bone"
TOYS = (TEDDY, DRUM, BONE)
BIN, INTERIOR, OPENING = "bin", "bin_interior", "bin_opening"
#: Each toy's resting height (its frame above the floor, m).
REST_HEIGHT = {TEDDY: 0.03, DRUM: 0.035, BONE: 0.018}
#: How high a toy counts as lifted (its frame, m) and the fastest it may move when let go of (m/s).
LIFT_HEIGHT, LET_GO_SPEED = 0.1, 0.5


#: The initial-state distribution: uniform ranges (m, rad), world frame, drawn in this order.
RANGES = {
    "base_x": (-0.02, 0.02), "base_y": (-0.02, 0.02), "base_yaw": (-0.05, 0.05),
    "teddy_x": (0.5, 0.58), "teddy_y": (-0.34, -0.24), "teddy_yaw": (-0.5, 0.5),
    "drum_x": (0.46, 0.54), "drum_y": (0.2, 0.28),
    "bone_x": (0.48, 0.56), "bone_y": (-0.04, 0.04), "bone_yaw": (-0.3, 0.3),
    "bin_x": (0.85, 0.89), "bin_y": (-0.04, 0.04), "bin_yaw": (-0.1, 0.1),
}


def initialize(ctx: TaskContext, rng: np.random.Generator) -> None:
    d, m = ctx.data, ctx.model
    draw = {name: rng.uniform(*bounds) for name, bounds in RANGES.items()}
    d.qpos[ctx.robot.qpos_adr[:3]] = [draw["base_x"], draw["base_y"], draw["base_yaw"]]
    for toy in TOYS:
        yaw = draw.get(f"{toy}_yaw", 0.0)
        adr = m.jnt_qposadr[m.joint(toy).id]
        d.qpos[adr : adr + 7] = [draw[f"{toy}_x"], draw[f"{toy}_y"], REST_HEIGHT[toy],
                                 np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)]
    # the bin is a fixed body: place it through the model (the same for every step of the episode)
    b = m.body(BIN).id
    m.body_pos[b] = [draw["bin_x"], draw["bin_y"], 0.0]
    m.body_quat[b] = [np.cos(draw["bin_yaw"] / 2), 0.0, 0.0, np.sin(draw["bin_yaw"] / 2)]


def _progress(toy: str, arm: str):
    def progress(ctx: TaskContext) -> float:
        reach = np.linalg.norm(ctx.ee_position(arm) - ctx.position(toy))
        to_bin = np.linalg.norm((ctx.position(toy) - ctx.position(BIN))[:2])
        return 0.4 * (1.0 - np.tanh(4.0 * reach)) + 0.6 * (1.0 - np.tanh(3.0 * to_bin))
    return progress


def _only(toy: str, arm: str) -> P.All:
    """`toy` lifted, between both pads of `arm`'s gripper, the other hand not touching it."""
    other = "left" if arm == "right" else "right"
    return P.All(P.Lifted(toy, LIFT_HEIGHT), P.Grasped(toy, (arm,)), P.Not(P.HandsOn(toy, (other,))))


def _into_bin(toy: str) -> tuple[dict[str, P.Predicate], dict[str, P.Predicate]]:
    """The flags of putting `toy` into the bin: (what success needs, what fails)."""
    letgo = P.LetGoInto(toy, OPENING, speed=LET_GO_SPEED, height=LIFT_HEIGHT)
    return ({f"{toy}_let_go_over_bin": P.LetGoOver(letgo), f"{toy}_in_bin": P.InsideRegion(toy, INTERIOR),
             f"{toy}_released": P.Released(toy), f"{toy}_resting": P.Resting(toy)},
            {f"{toy}_dropped": P.Dropped(toy, LIFT_HEIGHT),
             f"{toy}_thrown_or_let_go_elsewhere": P.ThrownOrLetGoElsewhere(letgo)})


def _subtask(name: str, description: str, toy: str, arm: str, budget: float,
             success: dict[str, P.Predicate], failure: dict[str, P.Predicate]) -> Subtask:
    """All of `success` for 0.3 s; any of `failure` fails."""
    into, out = _into_bin(toy)
    success, failure = {**success, **into}, {**failure, **out}
    return Subtask(name=name, description=description, success=P.Sustained(P.All(*success.values()), 0.3),
                   failure=P.Any(*failure.values()), time_budget=budget, progress=_progress(toy, arm),
                   conditions={**success, **failure})


def _picked(toy: str, arm: str) -> tuple[dict[str, P.Predicate], dict[str, P.Predicate]]:
    """Lifted by `arm` alone (success) / lifted while the other hand touches it (failure)."""
    other = "left" if arm == "right" else "right"
    return ({f"{toy}_picked_with_{arm}": P.LiftedWhile(toy, LIFT_HEIGHT, _only(toy, arm))},
            {f"{toy}_in_{other}_hand": P.LiftedWhile(toy, LIFT_HEIGHT, P.HandsOn(toy, (other,)))})


handed_over = P.InOrder(_only(BONE, "left"), P.All(P.Lifted(BONE, LIFT_HEIGHT), P.Grasped(BONE, cv.ARMS)),
                        _only(BONE, "right"))
SUBTASKS = (
    _subtask("right_pick", "pick up the toy with right hand", TEDDY, "right", 20.0, *_picked(TEDDY, "right")),
    _subtask("left_pick", "pick up the toy with left hand", DRUM, "left", 20.0, *_picked(DRUM, "left")),
    _subtask("hand_over", "deliver the toy from the left to the right hand", BONE, "right", 30.0,
             {"bone_handed_over": handed_over},
             {"bone_binned_without_hand_over": P.All(P.InsideRegion(BONE, INTERIOR), P.Not(handed_over))}),
)


class PickUpToysExpert(Expert):
    """Right hand: pinch the teddy's body from above, lift it over the bin and let go; left hand: the
    drum the same way; then the left hand picks the bone up by one end, holds it across in front of
    the chest, the right hand takes its other end from above, the left lets go and the right lets it
    go over the bin.

    Diversity (times the noise level): the pinch points within 1 cm, where each toy is let go of over
    the bin within 2 cm (along the bin) and 3 cm (across)."""

    #: the hand-over point (base frame, m): where the bone's middle is held
    HAND_OVER = np.array([0.42, 0.0, 0.85])
    #: the bone's pinch points along its bar, left and right hand (m)
    BONE_GRIP = 0.055

    def plan(self, s: Skills) -> Iterator[np.ndarray]:
        yield from self.pick(s, "right", TEDDY, [-0.01, 0.0, 0.003], jaw_axis=1)
        # teddy and drum in the far half (the teddy turned to lie across), the bone across the near half
        yield from self.let_go_over_bin(s, "right", (0.06, -0.1), height=-0.05, jaw=(1.0, 0.0, 0.0))
        yield from self.pick(s, "left", DRUM, [0.0, 0.0, 0.005], jaw_axis=0)
        yield from self.let_go_over_bin(s, "left", (0.06, 0.12), height=-0.05)
        yield from self.pick(s, "left", BONE, [0.0, self.BONE_GRIP, 0.01], jaw_axis=0)
        yield from self.hand_over(s)
        yield from self.let_go_over_bin(s, "right", (-0.06, 0.0), height=0.0)
        yield from s.wait(1.0)

    def pick(self, s: Skills, arm: str, toy: str, point, jaw_axis: int) -> Iterator[np.ndarray]:
        """Top-down pinch of `toy` at `point` (its frame), the jaws closing along its axis `jaw_axis`;
        lift 25 cm. Retries once if a pad missed."""
        shift = np.array([s.jitter(0.01), s.jitter(0.01), 0.0])
        s.look_at(s.ctx.pose_in_base(toy)[0])
        for _ in range(2):
            p, r = s.ctx.pose_in_base(toy)
            jaw = s.facing(arm, r[:, jaw_axis])
            jaw[2] = 0.0
            grasp = p + r @ (np.asarray(point) + shift)
            down = [0.0, 0.0, -1.0]
            yield from s.move({arm: gripper_pose(grasp + [0, 0, 0.14], down, jaw)}, speed=0.5, timeout=6.0,
                              settle=(0.01, 0.05))
            yield from s.move({arm: gripper_pose(grasp, down, jaw)}, speed=0.2, timeout=4.0, settle=(0.005, 0.05))
            yield from s.grip({arm: 1.0}, seconds=0.4)
            if s.ctx.pads_touching(toy, arm) == 2:
                break
            yield from s.grip({arm: 0.0}, seconds=0.3)
        yield from s.move({arm: s.target(arm) + np.r_[0.0, 0.0, 0.25, np.zeros(6)]}, speed=0.4, timeout=3.0,
                          settle=(0.02, 0.1))

    def let_go_over_bin(self, s: Skills, arm: str, spot: tuple[float, float], height: float,
                        jaw: tuple[float, float, float] | None = None) -> Iterator[np.ndarray]:
        """Carry the held toy over `spot` (x, y in the bin's frame, m), its frame `height` (m) above
        the rim, the gripper pointing down with its jaws along the axis `jaw` (the bin's frame; None:
        as they are, or along the approach if they are vertical); let go, and take the hand back up and in.
        Where the toy sits in the hand is measured first, so the toy, not the hand, ends up there."""
        p_bin, r_bin = s.ctx.pose_in_base(BIN)
        rim = s.env.model.geom("bin_near").pos[2] + s.env.model.geom("bin_near").size[2]
        spot_now = p_bin + r_bin @ [spot[0] + s.jitter(0.02), spot[1] + s.jitter(0.03), rim + height]
        hand = pm.to_se3(s.hand_pose(arm))
        toy_in_hand = s.in_hand(arm, self.held(s, arm))
        if jaw is None:
            jaw_now, approach = hand.rotation[:, 0], hand.rotation[:, 2]
            direction = jaw_now if abs(jaw_now[2]) < 0.5 else approach
        else:  # that axis, whichever way is the nearer turn of the wrist
            direction = r_bin @ np.asarray(jaw, float)
            direction = direction if direction @ hand.rotation[:, 0] >= 0 else -direction
        _, rotation = pm.vector_to_pose(gripper_pose(np.zeros(3), [0.0, 0.0, -1.0], direction))
        goal = gripper_pose(spot_now - rotation @ toy_in_hand.translation, [0.0, 0.0, -1.0], direction)
        lifted = s.target(arm)
        lifted[2] = max(lifted[2], goal[2] + 0.12)
        yield from s.move({arm: lifted}, speed=0.4, timeout=3.0, settle=None)
        above = goal.copy()
        above[2] = lifted[2]
        yield from s.move({arm: above}, speed=0.4, timeout=5.0, settle=(0.02, 0.1))
        yield from s.move({arm: goal}, speed=0.25, timeout=4.0, settle=(0.01, 0.05))
        yield from s.grip({arm: 0.0}, seconds=0.6)
        back = goal.copy()
        back[2] += 0.1
        yield from s.move({arm: back}, speed=0.3, timeout=2.0, settle=None)
        back[:3] = [0.3, 0.3 if arm == "left" else -0.3, 0.75]
        yield from s.move({arm: back}, speed=0.5, timeout=4.0, settle=None)

    @staticmethod
    def held(s: Skills, arm: str) -> str:
        """The toy between `arm`'s pads (the nearest toy if none)."""
        for toy in TOYS:
            if s.ctx.pads_touching(toy, arm) == 2:
                return toy
        return min(TOYS, key=lambda t: np.linalg.norm(s.ctx.position(t) - s.ctx.ee_position(arm)))

    def hand_over(self, s: Skills) -> Iterator[np.ndarray]:
        """Bone across in front of the chest (its bar along the base's y axis), the right hand takes its
        right end from above, beside the left (the grippers 11 cm apart); the left lets go and lifts
        away."""
        bone_in_hand = s.in_hand("left", BONE)
        # the bone's bar along +y, level: the left end (+y) is in the left hand
        _, r_bone = s.ctx.pose_in_base(BONE)
        heading = np.arctan2(r_bone[1, 1], r_bone[0, 1]) - np.pi / 2
        c, si = np.cos(-heading), np.sin(-heading)
        level = np.array([[c, -si, 0.0], [si, c, 0.0], [0.0, 0.0, 1.0]]) @ r_bone
        bone_goal = pm.to_se3(pm.pose_to_vector(self.HAND_OVER, level))
        s.look_at(self.HAND_OVER)
        yield from s.move({"left": pm.from_se3(bone_goal * bone_in_hand.inverse())}, speed=0.3, timeout=6.0,
                          settle=(0.01, 0.05))
        p_bone, r_bone = s.ctx.pose_in_base(BONE)
        end = p_bone + r_bone @ [0.0, -self.BONE_GRIP, 0.0]
        down, jaw = np.array([0.0, 0.0, -1.0]), s.facing("right", r_bone[:, 0])
        up = s.target("right")[:3]
        up[2] = end[2] + 0.12  # up beside the bone first, then over its end: never through it
        for waypoint in (up, end + [0.0, 0.0, 0.12]):
            yield from s.move({"right": gripper_pose(waypoint, down, jaw)}, speed=0.4, timeout=6.0,
                              settle=(0.01, 0.05))
        yield from s.move({"right": gripper_pose(end, down, jaw)}, speed=0.15, timeout=4.0, settle=(0.005, 0.05))
        yield from s.grip({"right": 1.0}, seconds=0.4)
        yield from s.grip({"left": 0.0}, seconds=0.5)
        yield from s.move({"left": s.target("left") + np.r_[0.0, 0.05, 0.12, np.zeros(6)]}, speed=0.3, timeout=3.0,
                          settle=None)


TASK = TaskSpec(
    name="PickUpToys",
    instruction="put the teddy into the bin with the right hand and the drum with the left hand, then hand "
                "the bone from the left hand to the right hand and put it into the bin",
    scene=Path(__file__).resolve().parent / "assets" / "pick_up_toys.xml",
    subtasks=SUBTASKS,
    initialize=initialize,
    expert=PickUpToysExpert,
    protocol=PAPER_RESULTS["PickUpToys"].protocol,
    episode_seconds=80.0,
    environment_state=tuple(BodyPose(b) for b in (*TOYS, BIN)),
)
