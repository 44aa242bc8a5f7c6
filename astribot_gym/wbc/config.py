"""Settings of the whole-body IK (one config for the controller, the tests and the benchmark)."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class WholeBodyIKConfig:
    """Whole-body differential IK settings.

    Attributes:
        solver: qpsolvers backend ("daqp", "clarabel", "osqp", ... whatever is installed).
        rate_hz: IK solves per second inside the env (a divisor of the 500 Hz physics rate; 250 for
            RTG's 250 Hz servo ticks).
        position_cost / orientation_cost: end-effector frame task weights (per m / per rad).
        torso_posture_cost: weight pulling the torso to its commanded posture (per rad).
        head_posture_cost: weight pulling the head to its commanded angles (per rad); high, so the head
            follows its command unless a collision limit stops it.
        arm_posture_cost: weight pulling the arms to the nominal posture (per rad), for redundancy.
        damping: Levenberg-Marquardt damping of the QP.
        velocity_scale: fraction of the joint velocity limits the IK may use.
        torso_acceleration_time / waist_acceleration_time / arm_acceleration_time: time for a torso
            pitch joint (torso_1..3) / the waist yaw (torso_4) / an arm or head joint to reach its
            velocity limit from rest (s); sets the acceleration limits so the torso's effort limits are
            respected when it carries the upper body. Joint ranges are approached exponentially at a rate
            (1/s) the slowest of these decelerations can follow: 0.9 / torso_acceleration_time (range
            gain of `JointBoxLimit` = rate / rate_hz), so braking at a joint limit never needs more.
            The pitch joints get 1 s: pitching the upper body faster (0.5 s) lifted wheels in the
            scripted experts' bent-over moves (`TipMonitor`).
        collision_min_distance / collision_detection_distance: self-collision margins (m). A pair
            entering the detection distance may approach at collision_rate * (detection - min), so
            the band has to leave the arms room to brake from full speed.
        collision_guard_distance: the true self-collision distance no IK step may end below (m), kept by
            `CollisionStepGuard` where the linearized limit is not enough (boxes pressed together).
        floor_min_distance: distance kept between the arms (fingertips included) and the floor (m).
        obstacle_min_distance: distance kept between the arms (fingertips included) and the scene's
            static obstacles (a task's `ik_obstacles`, m). The IK runs on the commanded configuration:
            the margin covers the servos' tracking error, so a hand sent too deep under a cabinet top
            stops short instead of pressing a forearm into the top (200-280 N, enough to lift the
            wheels: `state` policies on StoreCatFood, runs up to `state_v38`).
        obstacle_guard_distance: the true arm-obstacle distance no IK step may end below (m), kept by
            `CollisionStepGuard` (a hand's box turning about its closest point under a shelf).
        held_min_distance / held_guard_distance: the same for an object a hand holds (a task's
            `ik_held`) against the obstacles (m): small, as a held object is set down on them (let go
            1.4 cm up, a body falls at 0.5 m/s, the tasks' limit for a gentle placement; from here, it
            hangs 4.4 mm up under 0.6 mm of servo sag), but not zero: at 0 mm StoreCatFood's expert
            sent 5 cm too low tipped the robot (presumably the touching pouch slips up in the jaws,
            its copy with it, and the hands follow it down).
        collision_rate: how fast (1/s) two geoms may close their remaining gap: approach speed <=
            collision_rate * (distance - collision_min_distance). mink bounds a solve's displacement by
            gain * gap / dt, so the gain passed to it is collision_rate / rate_hz**2 (a closing of
            collision_rate / rate_hz of the gap per solve).
        com_margin: distance kept between the COM projection and the support polygon's edges (m): room
            for the zero-moment point, which leads the COM by (h / g) times its deceleration when the
            limit brakes it (measured with `TipMonitor`: at 5 cm the scripted experts lifted wheels).
        braking_weight: cost of exceeding the acceleration limit (per rad of displacement, squared)
            when a safety limit needs more deceleration than it allows.
        com_rate: how fast (1/s) the COM may approach the shrunk polygon's edge, like collision_rate.
    """

    solver: str = "daqp"
    rate_hz: int = 100
    position_cost: float = 10
    orientation_cost: float = 5
    torso_posture_cost: float = 0.1
    head_posture_cost: float = 1.0
    arm_posture_cost: float = 0.001
    damping: float = 1e-4
    velocity_scale: float = 0.99
    torso_acceleration_time: float = 1.0
    waist_acceleration_time: float = 0.2
    arm_acceleration_time: float = 0.06
    collision_min_distance: float = 0.03
    floor_min_distance: float = 0.005
    obstacle_min_distance: float = 0.02
    obstacle_guard_distance: float = 0.015
    held_min_distance: float = 0.005
    held_guard_distance: float = 0.003
    collision_detection_distance: float = 0.2
    collision_guard_distance: float = 0.025
    collision_rate: float = 20.0
    braking_weight: float = 1e4
    com_margin: float = 0.08
    com_rate: float = 2.0

    def acceleration_time(self, dof: str) -> float:
        """The acceleration time (s) that applies to DoF `dof`."""
        if dof == "torso_4":
            return self.waist_acceleration_time
        return self.torso_acceleration_time if dof.startswith("torso") else self.arm_acceleration_time
