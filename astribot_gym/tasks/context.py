"""Named, read-only access to a task's simulation state for predicates, rewards and experts."""

from __future__ import annotations

from typing import Any

import mujoco
import numpy as np

from astribot_gym import conventions as cv
from astribot_gym.physics_log import PhysicsLog
from astribot_gym.robot import S1
from astribot_gym.tasks.object_signals import BASE_POSITION, sensor_name


class TaskContext:
    """The state of one task episode: model, data, robot index maps, the physics log, per-episode memory.

    `memory` is cleared at every reset; stateful predicates (e.g. "first floor contact after release")
    keep what they observed there. `samples` gives an object's physics-rate signals since the last
    evaluation (see `object_signals`).
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, robot: S1, log: PhysicsLog | None = None):
        self.model = model
        self.data = data
        self.robot = robot
        self.log = log if log is not None else PhysicsLog(model, capacity=2)
        self.memory: dict[Any, Any] = {}
        self.floor = model.geom("floor").id
        robot_root = model.body("base").id
        self._robot_body = np.zeros(model.nbody, dtype=bool)
        for b in range(model.nbody):
            root = b
            while model.body_parentid[root] not in (0, root):
                root = model.body_parentid[root]
            self._robot_body[b] = root == robot_root
        self._pads = {arm: {model.geom(f"{arm}_pad_{f}").id for f in "lr"} for arm in cv.ARMS}
        self._contacts_at = -1.0
        self._pairs: list[tuple[int, int]] = []

    def reset(self) -> None:
        self.memory.clear()
        self.reset_contacts()

    def reset_contacts(self) -> None:
        """Forget the cached contact list (it is refreshed once per simulation time otherwise)."""
        self._contacts_at = -1.0

    # ----------------------------------------------------------------------------- physics-rate signals
    def samples(self, body: str, kind: str) -> np.ndarray:
        """(k, dim) signal `kind` of object `body` (of mechanism joint `body` for kind "qpos"; of the
        base, for body "base" and kind "pos") at every physics step since the last evaluation; the
        state now, as one sample, when none was recorded (a state set by hand and forwarded)."""
        name = BASE_POSITION if (body, kind) == ("base", "pos") else sensor_name(body, kind)
        if len(self.log):
            return self.log.sensor(name)
        return self.data.sensor(name).data[None].copy()

    def sample_times(self) -> np.ndarray:
        """(k,) simulation times of `samples`."""
        return self.log.times if len(self.log) else np.array([self.time])

    # ------------------------------------------------------------------------------------ kinematics
    @property
    def time(self) -> float:
        return float(self.data.time)

    def body_id(self, body: str) -> int:
        return self.model.body(body).id

    def position(self, body: str) -> np.ndarray:
        """World position of a body's frame."""
        return self.data.xpos[self.body_id(body)].copy()

    def rotation(self, body: str) -> np.ndarray:
        return self.data.xmat[self.body_id(body)].reshape(3, 3).copy()

    def in_base(self, point: np.ndarray) -> np.ndarray:
        """A world point in the robot's base frame."""
        p_base, r_base = self.robot.base_pose(self.data)
        return r_base.T @ (np.asarray(point) - p_base)

    def point_in_base(self, body: str, point: np.ndarray) -> np.ndarray:
        """A point given in `body`'s frame, in the robot's base frame."""
        return self.in_base(self.position(body) + self.rotation(body) @ np.asarray(point, dtype=np.float64))

    def pose_in_base(self, body: str) -> tuple[np.ndarray, np.ndarray]:
        p_base, r_base = self.robot.base_pose(self.data)
        return r_base.T @ (self.position(body) - p_base), r_base.T @ self.rotation(body)

    def linear_speed(self, body: str) -> float:
        """Speed of a free body (its free joint's linear velocity)."""
        joint = self.model.body_jntadr[self.body_id(body)]
        dof = self.model.jnt_dofadr[joint]
        return float(np.linalg.norm(self.data.qvel[dof : dof + 3]))

    def joint(self, name: str) -> float:
        return float(self.data.qpos[self.model.jnt_qposadr[self.model.joint(name).id]])

    def ee_position(self, arm: str) -> np.ndarray:
        return self.data.site_xpos[self.robot.ee_site_ids[arm]].copy()

    # -------------------------------------------------------------------------------------- contacts
    def _contact_pairs(self) -> list[tuple[int, int]]:
        if self._contacts_at != self.data.time:
            n = self.data.ncon
            self._pairs = list(zip(self.data.contact.geom1[:n].tolist(), self.data.contact.geom2[:n].tolist()))
            self._contacts_at = self.data.time
        return self._pairs

    def geoms_touching(self, body: str) -> set[int]:
        """Geoms of other bodies in contact with `body`."""
        bid = self.body_id(body)
        gb = self.model.geom_bodyid
        out = set()
        for g1, g2 in self._contact_pairs():
            if gb[g1] == bid and gb[g2] != bid:
                out.add(g2)
            elif gb[g2] == bid and gb[g1] != bid:
                out.add(g1)
        return out

    def touching(self, body: str, other: str) -> bool:
        oid = self.body_id(other)
        return any(self.model.geom_bodyid[g] == oid for g in self.geoms_touching(body))

    def touches_floor(self, body: str) -> bool:
        return self.floor in self.geoms_touching(body)

    def pads_touching(self, body: str, arm: str) -> int:
        """How many of `arm`'s two finger pads touch `body`."""
        return len(self._pads[arm] & self.geoms_touching(body))

    def is_robot_geom(self, geom: int) -> bool:
        return bool(self._robot_body[self.model.geom_bodyid[geom]])

    def robot_touching(self, body: str) -> bool:
        return any(self.is_robot_geom(g) for g in self.geoms_touching(body))
