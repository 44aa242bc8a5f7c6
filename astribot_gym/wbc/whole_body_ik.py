"""Whole-body differential IK of the S1 on mink."""

from __future__ import annotations

import warnings
from collections.abc import Mapping

import daqp
import mink
import mujoco
import numba
import numpy as np
import qpsolvers
from scipy import sparse

from astribot_gym import conventions as cv
from astribot_gym.robot import ROBOT_XML
from astribot_gym.wbc.collision_limit import CollisionLimit
from astribot_gym.wbc.collision_step_guard import CollisionStepGuard
from astribot_gym.wbc.com_tipping_limit import ComTippingLimit
from astribot_gym.wbc.config import WholeBodyIKConfig
from astribot_gym.wbc.held_objects import HeldObjects
from astribot_gym.wbc.joint_box_limit import JointBoxLimit
from astribot_gym.wbc.obstacles import Obstacles
from astribot_gym.wbc.self_collision import floor_pairs, obstacle_pairs, self_collision_pairs

#: The DoF the IK moves: torso, head and both arms. Base and fingers are inputs.
IK_DOFS = cv.TORSO_DOFS + cv.HEAD_DOFS + cv.ARM_DOFS["left"] + cv.ARM_DOFS["right"]


#: Box (half sizes, centre in the link_7 frame) covering every position of a gripper's two fingers,
#: from fully open to closed: the IK keeps this envelope clear, so finger motion it does not control
#: cannot cause a collision.
GRIPPER_ENVELOPE = ((0.0675, 0.043, 0.0135), (0.0, -0.172, 0.0))


def ik_model(obstacles: Obstacles | None = None, held: HeldObjects | None = None) -> mujoco.MjModel:
    """The S1 for the IK: on the floor plane (z = 0, as in every scene), with a gripper envelope box on
    each link_7 (see GRIPPER_ENVELOPE), without the finger coupling equalities (kinematics need none),
    with copies of the scene's `obstacles` on its world body (placed by `WholeBodyIK.place_obstacles`)
    and of the `held` objects on each link_7 (placed by `WholeBodyIK.grasp`).
    """
    spec = mujoco.MjSpec.from_file(str(ROBOT_XML))
    for equality in list(spec.equalities):
        spec.delete(equality)
    size, pos = GRIPPER_ENVELOPE
    for arm in cv.ARMS:
        spec.body(f"arm_{arm}_link_7").add_geom(
            name=f"{arm}_gripper_envelope", type=mujoco.mjtGeom.mjGEOM_BOX, size=size, pos=pos,
            contype=1, conaffinity=1, group=4,
        )
    spec.worldbody.add_geom(
        name="floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05], contype=2, conaffinity=1
    )
    if obstacles is not None:
        obstacles.add_to(spec)
    if held is not None:
        held.add_to(spec)
    return spec.compile()


class WholeBodyIK:
    r"""One differential-IK step for the S1's torso, head and arms (20 DoF), on mink's tasks.

    Each call solves, over the joint displacement :math:`\Delta q` of the free DoF,

    .. math:: \min \sum_{a} \|e_a(q) + J_a \Delta q\|^2_{W_a} + \|q + \Delta q - q^\star\|^2_{W_p}
              + \lambda \|\Delta q\|^2

    with frame tasks :math:`e_a` for ``ee_left`` / ``ee_right`` (world-frame targets), a posture task
    pulling torso and head to their commanded posture and the arms to a nominal posture, and LM damping,
    subject to the joint range, velocity (fact-table) and acceleration limits (`JointBoxLimit`: the
    QP's variable bounds), collision avoidance between the arm, torso, head and base geoms, between
    the arms and the floor, between the arms and the scene's static `obstacles` and between the objects
    the hands hold (`held`) and the obstacles (`CollisionLimit`), and `ComTippingLimit`. Base pose
    and fingers are frozen at their given values, so the QP is assembled over the 20 free DoF (the
    objective `mink.build_ik` would build, restricted to them) before DAQP (called directly) or another
    qpsolvers backend solves it; general rows that no step within the bounds can violate are dropped.
    The limits' rows, that row filter and the step guard's bound are compiled loops (numba): at 100 to
    250 solves a second, NumPy's per-call overhead on these small arrays was most of a solve's time.
    Fallbacks, in order: if the acceleration bound makes the QP infeasible (a safety limit demands a
    harder stop), it is solved again with slack on the acceleration bound, so only the DoF the safety
    limit needs brake harder; if that fails too, the step returns zero velocity (hold) and counts a
    failure. Last, `CollisionStepGuard` shortens the step if the true (nonlinear) self-collision,
    obstacle or held-object distances would end below `collision_guard_distance`,
    `obstacle_guard_distance` or `held_guard_distance`.
    """

    def __init__(self, config: WholeBodyIKConfig = WholeBodyIKConfig(), model: mujoco.MjModel | None = None,
                 obstacles: Obstacles | None = None, held: HeldObjects | None = None):
        """`model`: an IK model (default `ik_model(obstacles, held)`); `obstacles`: scene geoms to keep the
        arms `config.obstacle_min_distance` from, placed at each episode's start by `place_obstacles`;
        `held`: bodies the hands may carry, kept `config.held_min_distance` from the obstacles while an
        arm grasps one (`grasp`)."""
        self.config = config
        self.obstacles = obstacles
        self.held = held
        self.model = model if model is not None else ik_model(obstacles, held)
        m = self.model
        if config.solver not in qpsolvers.available_solvers:
            raise ValueError(f"QP solver {config.solver!r} is not installed; have {qpsolvers.available_solvers}")
        self.configuration = mink.Configuration(m)
        self._sparse = config.solver in qpsolvers.sparse_solvers and config.solver not in qpsolvers.dense_solvers
        self.qpos_adr = {n: int(m.jnt_qposadr[m.joint(n).id]) for n in cv.DOF_NAMES[:23]}
        self.free_dofs = np.array([m.jnt_dofadr[m.joint(n).id] for n in IK_DOFS])
        self.free_qpos = np.array([self.qpos_adr[n] for n in IK_DOFS])
        self.frame_tasks = {
            arm: mink.FrameTask(
                f"ee_{arm}", "site", position_cost=config.position_cost,
                orientation_cost=config.orientation_cost,
            )
            for arm in cv.ARMS
        }
        #: Posture weights of the free DoF, squared (the posture task's Hessian is diagonal).
        self.posture_weight = np.array([
            {"torso": config.torso_posture_cost, "head": config.head_posture_cost,
             "arm": config.arm_posture_cost}[name.split("_")[0]] ** 2
            for name in IK_DOFS
        ])
        velocities = {n: config.velocity_scale * m.actuator(n).ctrlrange[1] for n in IK_DOFS}
        self.com_limit = ComTippingLimit(m, margin=config.com_margin, gain=config.com_rate / config.rate_hz)
        self.joint_limits = JointBoxLimit(
            m, IK_DOFS, velocities, {n: v / config.acceleration_time(n) for n, v in velocities.items()},
            range_gain=0.9 / (config.torso_acceleration_time * config.rate_hz),
        )
        self.self_collision = CollisionLimit(
            m,
            self_collision_pairs(m),
            gain=config.collision_rate / config.rate_hz**2,
            minimum_distance_from_collisions=config.collision_min_distance,
            collision_detection_distance=config.collision_detection_distance,
        )
        #: Limits with general rows (the joint limits are the QP's bounds).
        self.limits = [
            self.self_collision,
            CollisionLimit(
                m,
                floor_pairs(m),
                gain=config.collision_rate / config.rate_hz**2,
                minimum_distance_from_collisions=config.floor_min_distance,
                collision_detection_distance=config.collision_detection_distance,
            ),
            self.com_limit,
        ]
        #: The limits whose pairs `CollisionStepGuard` checks, and each one's guard distance.
        self._guarded = [(self.self_collision, config.collision_guard_distance)]
        if obstacles is not None and obstacles.names:
            obstacle_limit = CollisionLimit(
                m,
                obstacle_pairs(m, obstacles.copy_names),
                gain=config.collision_rate / config.rate_hz**2,
                minimum_distance_from_collisions=config.obstacle_min_distance,
                collision_detection_distance=config.collision_detection_distance,
            )
            self.limits.insert(2, obstacle_limit)
            self._guarded.append((obstacle_limit, config.obstacle_guard_distance))
        #: (arm, body) -> the limit between that arm's copies of the held body and the obstacles, used
        #: while the arm grasps the body, and the slice of its pairs in the step guard.
        self._held_limits: dict[tuple[str, str], tuple[CollisionLimit, slice]] = {}
        if held is not None and obstacles is not None and obstacles.names:
            start = sum(len(limit.pairs) for limit, _ in self._guarded)
            for arm in cv.ARMS:
                for body in held.bodies:
                    limit = CollisionLimit(
                        m,
                        [(held.copy_names(arm, body), obstacles.copy_names)],
                        gain=config.collision_rate / config.rate_hz**2,
                        minimum_distance_from_collisions=config.held_min_distance,
                        collision_detection_distance=config.collision_detection_distance,
                    )
                    self._held_limits[arm, body] = (limit, slice(start, start + len(limit.pairs)))
                    self._guarded.append((limit, -np.inf))  # no floor until grasped
                    start += len(limit.pairs)
        #: arm -> the held body it grasps (`grasp`)
        self.grasped: dict[str, str] = {}
        self.collision_guard = CollisionStepGuard(
            m, np.vstack([limit.pairs for limit, _ in self._guarded]),
            np.concatenate([np.full(len(limit.pairs), floor) for limit, floor in self._guarded]),
        )
        #: Counters: solves, solves that needed the braking fallback, and solves that held (no solution).
        self.solves = 0
        self.braking_fallbacks = 0
        self.failures = 0

    def reset(self) -> None:
        """Forget the previous velocity (the acceleration limit restarts from rest) and what is held."""
        self.joint_limits.reset()
        for arm in cv.ARMS:
            self.grasp(arm, None, None)

    def grasp(self, arm: str, body: str | None, scene_data: mujoco.MjData | None) -> None:
        """`arm` holds the held object `body` (None: nothing), where it is in `scene_data`: its copies on
        that hand move there and are kept `held_min_distance` from the obstacles until it lets go."""
        previous = self.grasped.pop(arm, None)
        if previous is not None and (arm, previous) in self._held_limits:
            self.collision_guard.floor[self._held_limits[arm, previous][1]] = -np.inf
        if body is None or self.held is None:
            return
        self.held.place(self.model, arm, body, scene_data)
        self.grasped[arm] = body
        if (arm, body) in self._held_limits:
            self.collision_guard.floor[self._held_limits[arm, body][1]] = self.config.held_guard_distance

    def place_obstacles(self, scene_data: mujoco.MjData) -> None:
        """Put the obstacles where they stand in the scene (`scene_data` after `mj_forward`, e.g. at reset,
        once the task has placed its furniture)."""
        if self.obstacles is not None:
            self.obstacles.place(self.model, scene_data)

    def solve(
        self,
        q: np.ndarray,
        ee_targets: Mapping[str, tuple[np.ndarray, np.ndarray]],
        posture: np.ndarray,
        dt: float,
    ) -> np.ndarray:
        """Velocities (20,) of IK_DOFS that move configuration `q` toward the targets within `dt`.

        Args:
            q: IK-model configuration (nq,): the commanded robot configuration.
            ee_targets: arm -> (position (3,), rotation (3, 3)) in the world frame.
            posture: posture target (nq,): commanded torso and head, nominal arms.
            dt: time step of the solve (s).
        """
        self.solves += 1
        configuration = self.configuration
        configuration.update(q)
        for arm, (position, rotation) in ee_targets.items():
            wxyz_xyz = np.empty(7)
            mujoco.mju_mat2Quat(wxyz_xyz[:4], rotation.reshape(9))
            wxyz_xyz[4:] = position
            self.frame_tasks[arm].set_target(mink.SE3(wxyz_xyz))
        P, c = self._objective(q, posture)
        held = [self._held_limits[key][0] for key in self.grasped.items() if key in self._held_limits]
        limits = self.limits + held
        inequalities = [limit.compute_qp_inequalities(configuration, dt) for limit in limits]
        G = np.vstack([r.G for r in inequalities])
        h = np.concatenate([r.h for r in inequalities])
        lb, ub = self.joint_limits.bounds(q, dt)
        acceleration = self.joint_limits.acceleration(dt)
        x = self._solve_reduced(P, c, G, h, lb, ub, acceleration)
        if x is None:  # the acceleration bound conflicts with a safety limit: brake harder where needed
            self.braking_fallbacks += 1
            x = self._solve_reduced(P, c, G, h, lb, ub, acceleration, soft_weight=self.config.braking_weight)
        if x is None:
            self.failures += 1
            x = np.zeros(len(self.free_dofs))
        step = np.zeros(self.model.nv)
        step[self.free_dofs] = x
        distances = np.concatenate([limit.distances for limit, _ in self._guarded])
        fraction = self.collision_guard.step_fraction(configuration.data, step, distances)
        velocity = x * fraction / dt
        self.joint_limits.record(velocity)
        return velocity

    def _objective(self, q: np.ndarray, posture: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r"""(P, c) of :math:`\frac{1}{2} x^T P x + c^T x` over the free DoF: what `mink.build_ik` assembles
        from the frame tasks (their weighted residuals :math:`W_a, w_a`, LM terms :math:`\mu_a`), a
        `mink.PostureTask` with these DoF's costs (Jacobian I, error :math:`q - q^\star`) and the damping,
        restricted to the free DoF:

        .. math:: P = W^T W + \mathrm{diag}(c_p^2) + (\lambda + \textstyle\sum_a \mu_a) I, \quad
                  c = -W^T w + c_p^2 \odot (q - q^\star)
        """
        residuals = [task.compute_qp_residual(self.configuration) for task in self.frame_tasks.values()]
        W = np.vstack([r[0] for r in residuals])[:, self.free_dofs]
        w = np.concatenate([r[1] for r in residuals])
        P = W.T @ W
        P.flat[:: len(P) + 1] += self.posture_weight + (self.config.damping + sum(r[2] for r in residuals))
        c = self.posture_weight * (q[self.free_qpos] - posture[self.free_qpos]) - w @ W
        return P, c

    def _solve_reduced(
        self,
        P: np.ndarray,
        c: np.ndarray,
        G: np.ndarray,
        h: np.ndarray,
        lb: np.ndarray,
        ub: np.ndarray,
        acceleration: tuple[np.ndarray, np.ndarray],
        soft_weight: float | None = None,
    ) -> np.ndarray | None:
        """Solve min 1/2 x^T P x + c^T x s.t. G x <= h over the free DoF (G has a column per DoF of the
        model; the free DoF's are used) within the bounds `lb`, `ub` and the `acceleration` bounds
        (lower, upper); None if there is no solution.

        With `soft_weight` W the acceleration bounds get slack variables s >= 0 costing (W / 2) ||s||^2
        (acc_lb - s <= x <= acc_ub + s): the acceleration limit then gives way only as much as the
        safety limits demand, per DoF.

        Rows that no x within the bounds can violate, max_{lb <= x <= ub} g^T x = sum_j max(g_j lb_j,
        g_j ub_j) <= h, are left out: the feasible set is the same, the QP smaller.
        """
        n = len(c)
        acc_lb, acc_ub = acceleration
        if soft_weight is None:
            lb, ub = np.maximum(lb, acc_lb), np.minimum(ub, acc_ub)
            if (lb > ub).any():
                return None
        G, h = _binding_rows(G, h, self.free_dofs, lb, ub)
        if soft_weight is not None:
            eye = np.eye(n)
            P = np.block([[P, np.zeros((n, n))], [np.zeros((n, n)), soft_weight * eye]])
            c = np.concatenate([c, np.zeros(n)])
            G = np.block([[G, np.zeros((len(G), n))], [eye, -eye], [-eye, -eye]])
            h = np.concatenate([h, acc_ub, -acc_lb])
            lb, ub = np.concatenate([lb, np.zeros(n)]), np.concatenate([ub, np.full(n, np.inf)])
        if self.config.solver == "daqp":
            x = _solve_daqp(P, c, G, h, lb, ub)
        else:
            if self._sparse:
                P, G = sparse.csc_matrix(P), sparse.csc_matrix(G)
            reduced = qpsolvers.Problem(P, c, G, h, lb=lb, ub=ub)
            with warnings.catch_warnings(action="ignore"):  # an infeasible attempt is expected and handled
                result = qpsolvers.solve_problem(reduced, solver=self.config.solver)
            x = result.x if result.found else None
        if x is None or not np.isfinite(x).all():
            return None
        return x[:n]


@numba.njit(cache=True)
def _binding_rows(G: np.ndarray, h: np.ndarray, columns: np.ndarray, lb: np.ndarray,
                  ub: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The rows of G x <= h, restricted to `columns` (x = the step of those DoF), that some x within
    lb <= x <= ub (finite) violates: max_x g^T x = sum_j max(g_j lb_j, g_j ub_j) > h."""
    keep = np.empty(len(h), np.int64)
    count = 0
    for i in range(len(h)):
        reach = 0.0
        for j in range(len(columns)):
            g = G[i, columns[j]]
            reach += max(g * lb[j], g * ub[j])
        if reach > h[i]:
            keep[count] = i
            count += 1
    out = np.empty((count, len(columns)))
    for r in range(count):
        for j in range(len(columns)):
            out[r, j] = G[keep[r], columns[j]]
    return out, h[keep[:count]]


#: DAQP's "no bound".
_DAQP_INF = 1e30


def _solve_daqp(P: np.ndarray, c: np.ndarray, G: np.ndarray, h: np.ndarray, lb: np.ndarray,
                ub: np.ndarray) -> np.ndarray | None:
    """min 1/2 x^T P x + c^T x  s.t.  G x <= h,  lb <= x <= ub, by DAQP called directly: the box as its
    simple bounds (its first len(x) bound rows), G as its general rows. The same solve qpsolvers makes,
    without its checks and copies (measured about 45 us of 120 us for this QP's size); None if DAQP
    reports no solution."""
    upper = np.concatenate([np.minimum(ub, _DAQP_INF), h])
    lower = np.concatenate([np.maximum(lb, -_DAQP_INF), np.full(len(h), -_DAQP_INF)])
    x, _, exitflag, _ = daqp.solve(np.ascontiguousarray(P), c, np.ascontiguousarray(G), upper, lower,
                                   np.zeros(len(upper), dtype=np.intc))
    return x if exitflag > 0 else None
