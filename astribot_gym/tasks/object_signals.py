"""Physics-rate signals of a task's objects: sensors added to the scene, read from the physics log.

For every free body that is not part of the robot (the task's objects) the scene gets, as MuJoCo
sensors evaluated in C at every physics step: whether it touches the robot and the floor (number of
contacts), its position and its linear velocity; for every hinge or slide joint outside the robot (the
scene's mechanisms: doors, lids, buttons, handles) its position ("qpos"); plus the robot base's
position. Stateful event predicates (`predicates.Landing`, `Dropped`, `PlacedGently`, `LatchOpening`)
read them per physics step through `TaskContext.samples`, so first contacts, releases, landing points
and a button's press are found at the 2 ms step they happened, not at the end of a 50 ms env step.
"""

from __future__ import annotations

import mujoco

#: The signals of an object body, by kind: (sensor element, attributes given the body's name).
KINDS = ("touches_robot", "touches_floor", "pos", "vel")
#: The signal of a mechanism joint.
JOINT_KINDS = ("qpos",)
BASE_POSITION = "base_pos"


def sensor_name(name: str, kind: str) -> str:
    """The sensor of signal `kind` of object body (or mechanism joint) `name`."""
    if kind not in KINDS + JOINT_KINDS:
        raise ValueError(f"unknown signal {kind!r}; signals are {KINDS + JOINT_KINDS}")
    return f"{name}_{kind}"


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


def mechanism_joints(model: mujoco.MjModel) -> list[str]:
    """Names of the hinge and slide joints outside the robot."""
    base = model.body("base").id
    kinds = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    return [model.joint(j).name for j in range(model.njnt)
            if int(model.jnt_type[j]) in kinds and model.body_rootid[model.jnt_bodyid[j]] != base]


def object_sensors(bodies: list[str], joints: list[str] = ()) -> list[tuple[str, dict[str, str]]]:
    """The sensor elements (for `robot.load_model`) of `bodies`, of the mechanism `joints` and the base
    position."""
    sensors: list[tuple[str, dict[str, str]]] = [
        ("jointpos", {"name": sensor_name(joint, "qpos"), "joint": joint}) for joint in joints
    ]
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
