"""What a task is: a scene, an initial-state distribution, ordered subtasks and the paper's protocol."""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from astribot_gym.tasks.context import TaskContext
    from astribot_gym.tasks.environment_state import StateEntry
    from astribot_gym.tasks.expert import Expert

#: A predicate decides a condition from the simulation state (see `predicates`).
Predicate = Callable[["TaskContext"], bool]


@dataclass(frozen=True)
class Subtask:
    """One stage of a task, judged the paper's way.

    Attributes:
        name: short identifier (used in `info["subtasks"]` and the results table).
        description: the paper's wording.
        success: becomes true when the subtask is done.
        failure: becomes true when the subtask can no longer succeed (the episode then ends).
        time_budget: seconds allowed from the moment the subtask becomes active.
        progress: optional shaping term in [0, 1] for the dense reward.
        conditions: the named flags behind the verdict (usually the predicates `success` and `failure`
            are built from), reported in `info["conditions"][name]` while the subtask is active and
            kept as they were when it ended, so a user can see why an episode failed.
    """

    name: str
    description: str
    success: Predicate
    failure: Predicate | None = None
    time_budget: float = 20.0
    progress: Callable[["TaskContext"], float] | None = None
    conditions: Mapping[str, Predicate] = field(default_factory=dict)


@dataclass(frozen=True)
class Protocol:
    """The paper's evaluation protocol for a task: demonstrations trained on, trials evaluated."""

    demos: int
    trials: int


@dataclass(frozen=True)
class TaskSpec:
    """A task of the suite.

    Attributes:
        name: CamelCase name; the env id is `Astribot/<name>-v0`.
        instruction: the language instruction (the dataset's task string).
        scene: MJCF file with the room and objects; it includes `astribot_s1/scene.xml` (the robot).
        subtasks: ordered stages; the episode ends at the first failure.
        initialize: draws the initial state (robot base pose, objects) into the context's data at reset;
            its module's docstring documents the ranges.
        expert: builds the task's scripted expert.
        protocol: the paper's number of demonstrations and evaluation trials.
        episode_seconds: time limit of an episode (truncation).
        init_keyframe: robot posture at reset.
        environment_state: what a state-based policy observes of the scene (`environment_state`:
            object poses in the base frame, mechanism joints), `observation.environment_state`.
        render_camera: the camera `render()` shows unless the env is made with another: the robot's
            `follow` view, or a scene camera where that view is blocked (e.g. by a wall).
        ik_obstacles: static scene geoms (furniture the hands work next to) the whole-body IK keeps
            the arms clear of (`wbc.obstacles`); an env made with `ik_obstacles=()` ignores them.
        ik_held: bodies the hands carry near the obstacles: while a hand grasps one, the IK keeps it
            clear of them too (`wbc.held_objects`; `ik_held=()` turns it off).
        measures: named quantities of an episode beyond its verdict (ThrowToy's landing distance, m),
            each read from the context without changing it, None until defined: `info["measures"]`,
            and per trial and summarized in `astribot-bench`'s results.
    """

    name: str
    instruction: str
    scene: Path
    subtasks: tuple[Subtask, ...]
    initialize: Callable[["TaskContext", np.random.Generator], None]
    expert: Callable[[], "Expert"]
    protocol: Protocol
    episode_seconds: float
    init_keyframe: str = "ready"
    environment_state: tuple["StateEntry", ...] = ()
    render_camera: str = "follow"
    ik_obstacles: tuple[str, ...] = ()
    ik_held: tuple[str, ...] = ()
    measures: Mapping[str, Callable[["TaskContext"], float | None]] = field(default_factory=dict)
