"""Physics-rate signals of a task's objects: sensors added to the scene, read from the physics log.

For every free body that is not part of the robot (the task's objects) the scene gets, as MuJoCo
sensors evaluated in C at every physics step: whether it touches the robot and the floor (number of
contacts), its position and its linear velocity; plus the robot base's position. Stateful event
predicates (`predicates.Landing`, `Dropped`, `PlacedGently`) read them per physics step through
`TaskContext.samples`, so first contacts, releases and landing points are found at the 2 ms step they
happened, not at the end of a 50 ms env step.
"""

from __future__ import annotations

import mujoco

#: The signals of an object body, by kind: (sensor element, attributes given the body's name).
KINDS = ("touches_robot", "touches_floor", "pos", "vel")
BASE_POSITION = "base_pos"


def sensor_name(body: str, kind: str) -> str:
    if kind not in KINDS:
        raise ValueError(f"unknown signal {kind!r}; signals are {KINDS}")
    return f"{body}_{kind}"


def object_bodies(model: mujoco.MjModel) -> list[str]:
    """Names of the free bodies outside the robot (whose root body is `base`)."""
    base = model.body("base").id
    free = int(mujoco.mjtJoint.mjJNT_FREE)
    return [
        model.body(b).name
        for b in range(1, model.nbody)
        if model.body_rootid[b] != base and any(
            int(model.jnt_type[j]) == free
            for j in range(model.body_jntadr[b], model.body_jntadr[b] + model.body_jntnum[b]))
    ]


def object_sensors(bodies: list[str]) -> list[tuple[str, dict[str, str]]]:
    """The sensor elements (for `robot.load_model`) of `bodies` and the base position."""
    sensors: list[tuple[str, dict[str, str]]] = []
    for body in bodies:
        sensors += [
            ("contact", {"name": sensor_name(body, "touches_robot"), "body1": body, "subtree2": "base",
                         "data": "found"}),
            ("contact", {"name": sensor_name(body, "touches_floor"), "body1": body, "geom2": "floor",
                         "data": "found"}),
            ("framepos", {"name": sensor_name(body, "pos"), "objtype": "body", "objname": body}),
            ("framelinvel", {"name": sensor_name(body, "vel"), "objtype": "body", "objname": body}),
        ]
    sensors.append(("framepos", {"name": BASE_POSITION, "objtype": "body", "objname": "base"}))
    return sensors
