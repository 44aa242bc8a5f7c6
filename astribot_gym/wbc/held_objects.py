"""Objects the hands carry, as part of the arm for the whole-body IK's obstacle distances.

An arm that holds a 2 kg pouch is as long as the pouch: kept clear of a cabinet by its own geoms alone,
its hands may still press the pouch into the cabinet's floor or front edge (300-400 N through the pouch,
enough to lift the wheels: `state` policies on StoreCatFood). Like a motion planner's attached collision
objects, the IK model carries on each arm's link_7 a copy (type and size) of every collision geom of the
bodies a task names (`TaskSpec.ik_held`), named `held_<arm>_<geom>`. While a hand holds or pushes such a
body (`touching`: any part of the hand on it, as the pads lose it now and then while it is set down and
an opened hand still pushes it; the controller reports it to `WholeBodyIK.grasp` at every step), that
hand's copies sit where the body's geoms are relative to it (`place`), and the IK keeps them
`held_min_distance` from the obstacles; otherwise they are left out.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from astribot_gym import conventions as cv
from astribot_gym.wbc.obstacles import PRIMITIVES

PREFIX = "held_"


def _link(arm: str) -> str:
    return f"arm_{arm}_link_7"


class HeldObjects:
    """The scene's bodies `bodies` as objects the hands may carry.

    Raises ValueError naming a body that is missing or has a collision geom that is not a primitive.
    """

    def __init__(self, scene: mujoco.MjModel, bodies: Sequence[str]):
        self.bodies = tuple(bodies)
        #: body -> the scene ids of its collision geoms
        self.scene_geoms: dict[str, list[int]] = {}
        for name in self.bodies:
            body = mujoco.mj_name2id(scene, mujoco.mjtObj.mjOBJ_BODY, name)
            if body < 0:
                raise ValueError(f"IK held object {name!r} is not a body of the scene")
            geoms = [g for g in range(scene.ngeom) if scene.geom_bodyid[g] == body
                     and (scene.geom_contype[g] or scene.geom_conaffinity[g])]
            for g in geoms:
                if int(scene.geom_type[g]) not in PRIMITIVES:
                    raise ValueError(f"IK held object {name!r}: geom {scene.geom(g).name!r} must be a box, "
                                     "sphere, capsule, cylinder or ellipsoid")
            self.scene_geoms[name] = geoms
        self._scene = scene
        #: geom -> index of the arm whose hand (link_7 and every body below it) it belongs to, else -1;
        #: geom -> index in `bodies` of the held body it belongs to, else -1
        self._hand_of = np.full(scene.ngeom, -1)
        self._held_of = np.full(scene.ngeom, -1)
        body_of = scene.geom_bodyid
        for i, arm in enumerate(cv.ARMS):
            link = scene.body(_link(arm)).id
            inside = np.zeros(scene.nbody, dtype=bool)
            for b in range(link, scene.nbody):  # a parent's id is below its children's
                inside[b] = b == link or inside[scene.body_parentid[b]]
            self._hand_of[inside[body_of]] = i
        for j, name in enumerate(self.bodies):
            self._held_of[body_of == scene.body(name).id] = j

    def touching(self, scene_data: mujoco.MjData) -> dict[str, str | None]:
        """arm -> the first of `bodies` that some geom of that arm's hand touches in `scene_data`, or None."""
        n = scene_data.ncon
        g1, g2 = scene_data.contact.geom1[:n], scene_data.contact.geom2[:n]
        hand = np.concatenate([self._hand_of[g1], self._hand_of[g2]])
        held = np.concatenate([self._held_of[g2], self._held_of[g1]])
        touched = {}
        for i, arm in enumerate(cv.ARMS):
            hits = held[(hand == i) & (held >= 0)]
            touched[arm] = self.bodies[int(hits.min())] if len(hits) else None
        return touched

    def copy_names(self, arm: str, body: str) -> list[str]:
        """The copies of `body`'s geoms on `arm`'s link_7 in the IK model."""
        return [f"{PREFIX}{arm}_{self._scene.geom(g).name or g}" for g in self.scene_geoms[body]]

    def add_to(self, spec: mujoco.MjSpec) -> None:
        """Add the copies to each arm's link_7 in `spec`, colliding like the arm's own geoms (mink pairs
        only geoms whose contype and conaffinity let them collide)."""
        for arm in cv.ARMS:
            link = spec.body(_link(arm))
            for body, geoms in self.scene_geoms.items():
                for name, g in zip(self.copy_names(arm, body), geoms):
                    link.add_geom(name=name, type=mujoco.mjtGeom(int(self._scene.geom_type[g])),
                                  size=self._scene.geom_size[g].copy(), contype=1, conaffinity=1, group=4)

    def place(self, model: mujoco.MjModel, arm: str, body: str, scene_data: mujoco.MjData) -> None:
        """Put `arm`'s copies of `body` in IK model `model` where the body's geoms are relative to that
        arm's link_7 in `scene_data`: :math:`X_{link}^{-1} X_{geom}` (the copies then follow the IK's
        commanded hand)."""
        link = self._scene.body(_link(arm)).id
        r_link = scene_data.xmat[link].reshape(3, 3)
        quat = np.empty(4)
        for name, g in zip(self.copy_names(arm, body), self.scene_geoms[body]):
            copy = model.geom(name).id
            model.geom_sameframe[copy] = mujoco.mjtSameFrame.mjSAMEFRAME_NONE
            model.geom_pos[copy] = r_link.T @ (scene_data.geom_xpos[g] - scene_data.xpos[link])
            mujoco.mju_mat2Quat(quat, (r_link.T @ scene_data.geom_xmat[g].reshape(3, 3)).reshape(9))
            model.geom_quat[copy] = quat
