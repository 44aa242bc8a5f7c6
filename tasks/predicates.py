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
        site = m.site(self.region).id
        centre, rot, half = d.site_xpos[site], d.site_xmat[site].reshape(3, 3), m.site_size[site]
        bid = ctx.body_id(self.body)
        for g in np.flatnonzero(m.geom_bodyid == bid):
            points = [d.geom_xpos[g]]
            if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_BOX:
                signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
                points = d.geom_xpos[g] + (signs * m.geom_size[g]) @ d.geom_xmat[g].reshape(3, 3).T
            local = (np.atleast_2d(points) - centre) @ rot
            if np.any(np.abs(local) > half):
                return False
        return True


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
    """`body` was held above `height` (m) and has since touched the floor (stateful)."""

    body: str
    height: float = 0.15

    def __call__(self, ctx: TaskContext) -> bool:
        key = (self, "lifted")
        if ctx.robot_touching(self.body) and ctx.position(self.body)[2] > self.height:
            ctx.memory[key] = True
        return bool(ctx.memory.get(key)) and ctx.touches_floor(self.body)


@dataclass(frozen=True)
class Landing:
    """Where `body` first touches the floor after leaving the robot's hand (stateful).

    `landing_distance(ctx)` is None until then, afterwards the horizontal distance (m) between the first
    floor contact and the robot's base at that moment. The body must have been lifted above
    `armed_height` while held for the throw to count.
    """

    body: str
    armed_height: float = 0.15

    def landing_distance(self, ctx: TaskContext) -> float | None:
        state = ctx.memory.setdefault(self, {"armed": False, "released": False, "distance": None})
        if state["distance"] is not None:
            return state["distance"]
        held = ctx.robot_touching(self.body)
        if held and ctx.position(self.body)[2] > self.armed_height:
            state["armed"] = True
        if state["armed"] and not held:
            state["released"] = True
        if state["released"] and ctx.touches_floor(self.body):
            state["distance"] = float(np.linalg.norm((ctx.position(self.body) - ctx.position("base"))[:2]))
        return state["distance"]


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
