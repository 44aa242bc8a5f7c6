"""Static scene geoms the whole-body IK keeps the arms clear of: furniture the hands work next to.

The IK model holds the robot alone (`whole_body_ik.ik_model`). A task names the scene geoms that stand
still during an episode (on a body without joints, not mocap; the task may place them at reset), the IK
model gets a copy of each (type and size) on its world body, named `obstacle_<name>`, and `place` moves
the copies to where the scene's geoms are. The collision limit then keeps every arm geom
`obstacle_min_distance` from them, as it keeps the arms off the floor.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

PREFIX = "obstacle_"
#: Geom types with a size MuJoCo's distance query can use without the scene's assets.
PRIMITIVES = {int(t) for t in (mujoco.mjtGeom.mjGEOM_BOX, mujoco.mjtGeom.mjGEOM_SPHERE,
                                mujoco.mjtGeom.mjGEOM_CAPSULE, mujoco.mjtGeom.mjGEOM_CYLINDER,
                                mujoco.mjtGeom.mjGEOM_ELLIPSOID)}


class Obstacles:
    """The scene's geoms `names` as IK obstacles.

    Raises ValueError naming a geom that is missing, not a primitive (box, sphere, capsule, cylinder,
    ellipsoid) or on a body that can move (a joint or mocap up its chain).
    """

    def __init__(self, scene: mujoco.MjModel, names: Sequence[str]):
        self.names = tuple(names)
        self.scene_ids = []
        for name in self.names:
            geom = mujoco.mj_name2id(scene, mujoco.mjtObj.mjOBJ_GEOM, name)
            if geom < 0:
                raise ValueError(f"IK obstacle {name!r} is not a geom of the scene")
            if int(scene.geom_type[geom]) not in PRIMITIVES:
                raise ValueError(f"IK obstacle {name!r} must be a box, sphere, capsule, cylinder or "
                                 "ellipsoid")
            body = int(scene.geom_bodyid[geom])
            while body != 0:
                if scene.body_dofnum[body] > 0 or scene.body_mocapid[body] >= 0:
                    raise ValueError(f"IK obstacle {name!r} is on body {scene.body(body).name!r}, which "
                                     "moves; obstacles must stand still during an episode")
                body = int(scene.body_parentid[body])
            self.scene_ids.append(geom)
        self._types = [mujoco.mjtGeom(int(scene.geom_type[g])) for g in self.scene_ids]
        self._sizes = [scene.geom_size[g].copy() for g in self.scene_ids]

    @property
    def copy_names(self) -> list[str]:
        """The copies' geom names in the IK model."""
        return [PREFIX + name for name in self.names]

    def add_to(self, spec: mujoco.MjSpec) -> None:
        """Add the copies to `spec`'s world body, colliding like the IK model's floor."""
        for name, kind, size in zip(self.copy_names, self._types, self._sizes):
            spec.worldbody.add_geom(name=name, type=kind, size=size, contype=2, conaffinity=1, group=4)

    def place(self, model: mujoco.MjModel, scene_data: mujoco.MjData) -> None:
        """Move the copies in IK model `model` to the scene geoms' poses in `scene_data` (after
        `mj_forward`); the next kinematics pass of `model` puts them there. (Compiled at the origin, a
        copy is marked as sharing its body's frame, which kinematics would keep it at: it is unmarked.)"""
        quat = np.empty(4)
        for name, geom in zip(self.copy_names, self.scene_ids):
            copy = model.geom(name).id
            model.geom_sameframe[copy] = mujoco.mjtSameFrame.mjSAMEFRAME_NONE
            model.geom_pos[copy] = scene_data.geom_xpos[geom]
            mujoco.mju_mat2Quat(quat, scene_data.geom_xmat[geom])
            model.geom_quat[copy] = quat
