"""The predicate library: conditions on the simulation state that subtasks are judged by.

Every predicate is a callable `(TaskContext) -> bool`. Stateful ones keep their memory in
`ctx.memory` (cleared at reset), so one instance can serve many environments.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from astribot_gym.tasks.context import TaskContext
from astribot_gym.tasks.spec import Predicate


@dataclass(frozen=True)
class Grasped:
    """`body` is held between both finger pads of every arm in `arms`."""

    body: str
    arms: tuple[str, ...] = ("left",)

    def __call__(self, ctx: TaskContext) -> bool:
        return all(ctx.pads_touching(self.body, arm) == 2 for arm in self.arms)


@dataclass(frozen=True)
class HandsOn:
    """Every arm in `arms` touches `body` with at least one finger pad."""

    body: str
    arms: tuple[str, ...] = ("left",)

    def __call__(self, ctx: TaskContext) -> bool:
        return all(ctx.pads_touching(self.body, arm) >= 1 for arm in self.arms)


@dataclass(frozen=True)
class Lifted:
    """The frame of `body` is more than `height` (m) above the floor."""

    body: str
    height: float

    def __call__(self, ctx: TaskContext) -> bool:
        return bool(ctx.position(self.body)[2] > self.height)


@dataclass(frozen=True)
class Released:
    """No robot geom touches `body`."""

    body: str

    def __call__(self, ctx: TaskContext) -> bool:
        return not ctx.robot_touching(self.body)


@dataclass(frozen=True)
class Resting:
    """`body` (a free body) moves slower than `speed` (m/s)."""

    body: str
    speed: float = 0.05

    def __call__(self, ctx: TaskContext) -> bool:
        return ctx.linear_speed(self.body) < self.speed


@dataclass(frozen=True)
class OnFloor:
    """`body` touches the floor."""

    body: str

    def __call__(self, ctx: TaskContext) -> bool:
        return ctx.touches_floor(self.body)


@dataclass(frozen=True)
class InsideRegion:
    """Every box corner (and every other geom's centre) of `body` lies inside the box site `region`."""

    body: str
    region: str

    def __call__(self, ctx: TaskContext) -> bool:
        m, d = ctx.model, ctx.data
        bid = ctx.body_id(self.body)
        for g in np.flatnonzero(m.geom_bodyid == bid):
            points = [d.geom_xpos[g]]
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
                signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
                points = d.geom_xpos[g] + (signs * m.geom_size[g]) @ d.geom_xmat[g].reshape(3, 3).T
            if not in_box_site(ctx, self.region, points):
                return False
        return True


def in_box_site(ctx: TaskContext, site: str, points) -> bool:
    """Every point ((3,) or (k, 3), world) lies inside the box site `site`."""
    sid = ctx.model.site(site).id
    local = (np.atleast_2d(points) - ctx.data.site_xpos[sid]) @ ctx.data.site_xmat[sid].reshape(3, 3)
    return bool(np.all(np.abs(local) <= ctx.model.site_size[sid]))


@dataclass(frozen=True)
class AxisAligned:
    """Axis `axis` (0 x, 1 y, 2 z) of `body`'s frame is within `tolerance` (rad) of axis `reference_axis`
    of `reference`'s frame (a body; None: the world's); with `either_way`, of that axis or its opposite.
    E.g. upright: `AxisAligned(shoe, 2, None, 2, tol)`."""

    body: str
    axis: int
    reference: str | None
    reference_axis: int
    tolerance: float
    either_way: bool = False

    def __call__(self, ctx: TaskContext) -> bool:
        direction = ctx.rotation(self.body)[:, self.axis]
        reference = np.eye(3) if self.reference is None else ctx.rotation(self.reference)
        cosine = float(direction @ reference[:, self.reference_axis])
        return (abs(cosine) if self.either_way else cosine) >= np.cos(self.tolerance)


@dataclass(frozen=True)
class JointBelow:
    """Joint `joint` is below `value` (rad or m)."""

    joint: str
    value: float

    def __call__(self, ctx: TaskContext) -> bool:
        return ctx.joint(self.joint) < self.value


@dataclass(frozen=True)
class JointAbove:
    """Joint `joint` is above `value` (rad or m)."""

    joint: str
    value: float

    def __call__(self, ctx: TaskContext) -> bool:
        return ctx.joint(self.joint) > self.value


@dataclass(frozen=True)
class DistanceFromBase:
    """The horizontal distance of `body` from the robot's base is within [minimum, maximum] (m)."""

    body: str
    minimum: float = 0.0
    maximum: float = np.inf

    def __call__(self, ctx: TaskContext) -> bool:
        distance = float(np.linalg.norm((ctx.position(self.body) - ctx.position("base"))[:2]))
        return self.minimum <= distance <= self.maximum


@dataclass(frozen=True)
class BaseInRegion:
    """The robot's base position (x, y) is inside the axis-aligned world rectangle [low, high]."""

    low: tuple[float, float]
    high: tuple[float, float]

    def __call__(self, ctx: TaskContext) -> bool:
        xy = ctx.position("base")[:2]
        return bool(np.all(xy >= self.low) and np.all(xy <= self.high))


@dataclass(frozen=True)
class Dropped:
    """`body` was held above `height` (m) and has since touched the floor (stateful; judged at every
    physics step)."""

    body: str
    height: float = 0.15

    def __call__(self, ctx: TaskContext) -> bool:
        key = (self, "lifted_at")
        t = ctx.sample_times()
        if key not in ctx.memory:
            held = ctx.samples(self.body, "touches_robot")[:, 0] > 0
            lifted = np.flatnonzero(held & (ctx.samples(self.body, "pos")[:, 2] > self.height))
            if len(lifted) == 0:
                return False
            ctx.memory[key] = t[lifted[0]]
        floor = ctx.samples(self.body, "touches_floor")[:, 0] > 0
        if np.any(floor & (t >= ctx.memory[key])):
            ctx.memory[(self, "dropped")] = True
        return bool(ctx.memory.get((self, "dropped")))


@dataclass(frozen=True)
class Landing:
    """Where `body` first touches the floor after leaving the robot's hand (stateful).

    Judged at every physics step (`TaskContext.samples`): the throw is armed once the body is held
    above `armed_height`, released at the first step after that without robot contact, and lands at
    the first floor contact from then on. `landing_distance(ctx)` is None until then, afterwards the
    horizontal distance (m) between the body and the robot's base at that physics step.
    """

    body: str
    armed_height: float = 0.15

    def landing_distance(self, ctx: TaskContext) -> float | None:
        state = ctx.memory.setdefault(self, {"armed": None, "released": None, "distance": None})
        if state["distance"] is not None:
            return state["distance"]
        t = ctx.sample_times()
        held = ctx.samples(self.body, "touches_robot")[:, 0] > 0
        position = ctx.samples(self.body, "pos")
        if state["armed"] is None:
            armed = np.flatnonzero(held & (position[:, 2] > self.armed_height))
            if len(armed) == 0:
                return None
            state["armed"] = t[armed[0]]
        if state["released"] is None:
            released = np.flatnonzero(~held & (t >= state["armed"]))
            if len(released) == 0:
                return None
            state["released"] = t[released[0]]
        floor = ctx.samples(self.body, "touches_floor")[:, 0] > 0
        landed = np.flatnonzero(floor & (t >= state["released"]))
        if len(landed) == 0:
            return None
        i = landed[0]
        state["distance"] = float(np.linalg.norm((position[i] - ctx.samples("base", "pos")[i])[:2]))
        return state["distance"]

    def release_time(self, ctx: TaskContext) -> float | None:
        """When the body left the hand after the throw was armed (None until then)."""
        self.landing_distance(ctx)
        return ctx.memory[self]["released"]

    def judged_distance(self, ctx: TaskContext) -> float | None:
        """The landing distance as the predicates built on this landing have judged it so far, without
        judging anything (a throw is only judged while its subtask is active): a task measure."""
        return ctx.memory.get(self, {}).get("distance")


@dataclass(frozen=True)
class ReleasedInFlight:
    """`landing`'s body has left the hand after the throw was armed (stateful)."""

    landing: Landing

    def __call__(self, ctx: TaskContext) -> bool:
        return self.landing.release_time(ctx) is not None


def _unseen(ctx: TaskContext, state: dict) -> tuple[np.ndarray, np.ndarray]:
    """The recorded physics-step times and the mask of those a stateful predicate has not judged yet
    (`state["at"]`: the last judged time), which it marks judged: each physics step is judged once,
    however often the predicate is called."""
    t = ctx.sample_times()
    new = t > state["at"]
    if new.any():
        state["at"] = float(t[new][-1])
    return t, new


@dataclass(frozen=True)
class Placement:
    """How `body` was last let go of (stateful; judged at every physics step).

    `verdict(ctx)`: None while the robot holds it, before any release, and while it still moves after
    one; True once, after the last release, it has come to rest (below `rest_speed`) without ever
    moving faster than `speed` (m/s): set down, not dropped or tossed; False as soon as it moved
    faster than `speed` after a release. A new grasp starts a new placement.
    """

    body: str
    speed: float = 0.5
    rest_speed: float = 0.05

    def verdict(self, ctx: TaskContext) -> bool | None:
        state = ctx.memory.setdefault(self, {"at": -np.inf, "fast": False, "verdict": None, "held": False})
        t, new = _unseen(ctx, state)
        held = ctx.samples(self.body, "touches_robot")[new, 0] > 0
        speed = np.linalg.norm(ctx.samples(self.body, "vel")[new], axis=1)
        for is_held, v in zip(held.tolist(), speed.tolist()):
            if is_held:
                state.update(held=True, fast=False, verdict=None)
            elif state["held"] and state["verdict"] is None:
                state["fast"] = state["fast"] or v > self.speed
                if state["fast"]:
                    state["verdict"] = False
                elif v < self.rest_speed:
                    state["verdict"] = True
        return state["verdict"]


@dataclass(frozen=True)
class LetGoInto:
    """Where and how `body` was last let go of (stateful; judged at every physics step).

    `verdict(ctx)`: None before the robot has carried it (touched it for `carry_seconds` on end, its
    frame above `height`, m) and while it does; at the first physics step after that without robot
    contact, True if the body's frame was then inside the box site `region` moving slower than
    `speed` (m/s): let go over a bin, not thrown into it; False otherwise. Carrying it again starts a
    new verdict (the fingers brushing it as it falls away do not).
    """

    body: str
    region: str
    speed: float = 0.5
    height: float = 0.1
    carry_seconds: float = 0.05

    def verdict(self, ctx: TaskContext) -> bool | None:
        state = ctx.memory.setdefault(self, {"at": -np.inf, "held": False, "verdict": None, "since": None})
        t, new = _unseen(ctx, state)
        held = ctx.samples(self.body, "touches_robot")[new, 0] > 0
        positions, velocities = ctx.samples(self.body, "pos")[new], ctx.samples(self.body, "vel")[new]
        for time, is_held, position, velocity in zip(t[new].tolist(), held.tolist(), positions, velocities):
            if not is_held:
                state["since"] = None
            elif state["since"] is None:
                state["since"] = time
            if is_held and (state["held"] or (position[2] > self.height
                                              and time - state["since"] >= self.carry_seconds - 1e-9)):
                state.update(held=True, verdict=None)
            elif not is_held and state["held"]:
                slow = float(np.linalg.norm(velocity)) < self.speed
                state.update(held=False, verdict=slow and in_box_site(ctx, self.region, position))
        return state["verdict"]


@dataclass(frozen=True)
class LetGoOver:
    """`letgo`'s body was last let go of inside its region, slowly (`LetGoInto`)."""

    letgo: LetGoInto

    def __call__(self, ctx: TaskContext) -> bool:
        return self.letgo.verdict(ctx) is True


@dataclass(frozen=True)
class ThrownOrLetGoElsewhere:
    """`letgo`'s body was last let go of outside its region, or thrown (`LetGoInto`)."""

    letgo: LetGoInto

    def __call__(self, ctx: TaskContext) -> bool:
        return self.letgo.verdict(ctx) is False


@dataclass(frozen=True)
class LatchOpening:
    """How the latched mechanism joint `joint` (a lid, a door) last came open (stateful; judged at every
    physics step from the joints' "qpos" signals).

    `verdict(ctx)`: None while `joint` is shut (at or below `shut`, rad or m) and until it first is; at
    the first physics step past `shut` after that, True if the release joint `release` (a button, a
    handle) was then beyond `released`: opened the way the mechanism opens; False otherwise: forced
    (pushed, knocked or pried open past its latch). Shutting it again starts a new verdict.
    """

    joint: str
    shut: float
    release: str
    released: float

    def verdict(self, ctx: TaskContext) -> bool | None:
        state = ctx.memory.setdefault(self, {"at": -np.inf, "shut": False, "verdict": None})
        t, new = _unseen(ctx, state)
        positions = ctx.samples(self.joint, "qpos")[new, 0]
        releases = ctx.samples(self.release, "qpos")[new, 0]
        for position, release in zip(positions.tolist(), releases.tolist()):
            if position <= self.shut:
                state.update(shut=True, verdict=None)
            elif state["shut"]:
                state.update(shut=False, verdict=release > self.released)
        return state["verdict"]


@dataclass(frozen=True)
class OpenedByRelease:
    """`latch`'s joint came open with its release joint operated (`LatchOpening`)."""

    latch: LatchOpening

    def __call__(self, ctx: TaskContext) -> bool:
        return self.latch.verdict(ctx) is True


@dataclass(frozen=True)
class ForcedOpen:
    """`latch`'s joint came open without its release joint operated (`LatchOpening`)."""

    latch: LatchOpening

    def __call__(self, ctx: TaskContext) -> bool:
        return self.latch.verdict(ctx) is False


@dataclass(frozen=True)
class PlacedGently:
    """`placement`'s body was set down: at rest after its release, never fast (`Placement`)."""

    placement: Placement

    def __call__(self, ctx: TaskContext) -> bool:
        return self.placement.verdict(ctx) is True


@dataclass(frozen=True)
class DroppedOrTossed:
    """`placement`'s body moved faster than the placement speed after a release (`Placement`)."""

    placement: Placement

    def __call__(self, ctx: TaskContext) -> bool:
        return self.placement.verdict(ctx) is False


@dataclass(frozen=True)
class LiftedWhile:
    """`body`'s frame has been above `height` (m) while `holding` held (stateful: stays true)."""

    body: str
    height: float
    holding: Predicate

    def __call__(self, ctx: TaskContext) -> bool:
        if not ctx.memory.get(self) and ctx.position(self.body)[2] > self.height and self.holding(ctx):
            ctx.memory[self] = True
        return bool(ctx.memory.get(self))


@dataclass(frozen=True)
class CarriedWithout:
    """`body` has been carried (above `height` (m), touching nothing but the robot) while `holding` did
    not hold (stateful: stays true): e.g. a two-handed object lifted with one hand."""

    body: str
    height: float
    holding: Predicate

    def __call__(self, ctx: TaskContext) -> bool:
        if not ctx.memory.get(self) and ctx.position(self.body)[2] > self.height:
            touching = ctx.geoms_touching(self.body)
            carried = bool(touching) and all(ctx.is_robot_geom(g) for g in touching)
            if carried and not self.holding(ctx):
                ctx.memory[self] = True
        return bool(ctx.memory.get(self))


@dataclass(frozen=True)
class LandedBeyond:
    """`body`, released from the hand, first touched the floor more than `distance` from the base."""

    landing: Landing
    distance: float

    def __call__(self, ctx: TaskContext) -> bool:
        landed = self.landing.landing_distance(ctx)
        return landed is not None and landed > self.distance


@dataclass(frozen=True)
class LandedWithin:
    """`body`, released from the hand, first touched the floor at most `distance` from the base."""

    landing: Landing
    distance: float

    def __call__(self, ctx: TaskContext) -> bool:
        landed = self.landing.landing_distance(ctx)
        return landed is not None and landed <= self.distance


@dataclass(frozen=True)
class Sustained:
    """`predicate` has held continuously for at least `seconds` (stateful)."""

    predicate: Predicate
    seconds: float

    def __call__(self, ctx: TaskContext) -> bool:
        if not self.predicate(ctx):
            ctx.memory.pop(self, None)
            return False
        since = ctx.memory.setdefault(self, ctx.time)
        return ctx.time - since >= self.seconds - 1e-9


class InOrder:
    """Each predicate has held, in the given order (stateful: the next one counts only from the
    evaluation after the previous one first held; then stays true). E.g. a hand-over: held by the
    giver alone, then by both hands, then by the taker alone."""

    def __init__(self, *predicates: Predicate):
        self.predicates = predicates

    def __call__(self, ctx: TaskContext) -> bool:
        done = ctx.memory.get(self, 0)
        if done < len(self.predicates) and self.predicates[done](ctx):
            done += 1
            ctx.memory[self] = done
        return done == len(self.predicates)


class All:
    """All predicates hold (evaluated in order, stopping at the first false one)."""

    def __init__(self, *predicates: Predicate):
        self.predicates = predicates

    def __call__(self, ctx: TaskContext) -> bool:
        return all(p(ctx) for p in self.predicates)


class Any:
    """At least one predicate holds."""

    def __init__(self, *predicates: Predicate):
        self.predicates = predicates

    def __call__(self, ctx: TaskContext) -> bool:
        return any(p(ctx) for p in self.predicates)


class Not:
    """The predicate does not hold."""

    def __init__(self, predicate: Predicate):
        self.predicate = predicate

    def __call__(self, ctx: TaskContext) -> bool:
        return not self.predicate(ctx)
