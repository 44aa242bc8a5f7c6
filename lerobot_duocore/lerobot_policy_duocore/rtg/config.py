"""RTG settings (one config for the policy, the `rtg` processor step, the runner and the benchmark)."""

from __future__ import annotations

from dataclasses import dataclass

import qpsolvers

#: `RTGConfig.solver` value of the fast path (per-dimension velocity-variable QPs).
FAST = "fast"


@dataclass
class RTGConfig:
    """Real-time trajectory generation (the paper's RTG) settings.

    Attributes:
        fps: rate of the action chunks' steps (the dataset's 20 Hz).
        output_hz: rate of the command stream (the servo rate, 250 Hz).
        smoothing: weight of S1, the squared second differences of the trajectory (per grid step),
            relative to the deviation terms S2 + S3 (whose weights W1 + W2 sum to 1).
        blend_decay: time constant (s) of W1(t) = exp(-(t - t_s) / blend_decay), the weight of the
            executing trajectory after the takeover time t_s.
        blend_horizon: t_f - t_s (s): beyond it the old trajectory no longer counts (W1 = 0).
        velocity_scale: fraction of each dimension's velocity limit the trajectory may use.
        solver: "fast" (per-dimension QPs in velocity variables, box constraints only) or any
            qpsolvers backend ("clarabel", "osqp", ...) for the generic sparse formulation.
        processing_time: initial estimate (s) of t2, RTG's own time per update; measured afterwards
            (or t2 itself on a simulated clock: `RealTimeTrajectoryGenerator.fixed_processing_time`).
    """

    fps: float = 20.0
    output_hz: float = 250.0
    smoothing: float = 2.0
    blend_decay: float = 0.15
    blend_horizon: float = 0.6
    velocity_scale: float = 1.0
    solver: str = FAST
    processing_time: float = 0.001

    def __post_init__(self) -> None:
        for name in ("fps", "output_hz", "blend_decay", "blend_horizon"):
            if not getattr(self, name) > 0:
                raise ValueError(f"RTGConfig.{name} must be positive, got {getattr(self, name)}")
        if self.smoothing < 0:
            raise ValueError(f"RTGConfig.smoothing must be >= 0, got {self.smoothing}")
        if not 0 < self.velocity_scale <= 1:
            raise ValueError(f"RTGConfig.velocity_scale must be in (0, 1], got {self.velocity_scale}")
        if self.solver != FAST and self.solver not in qpsolvers.available_solvers:
            raise ValueError(
                f"RTGConfig.solver must be {FAST!r} or an installed qpsolvers backend "
                f"{qpsolvers.available_solvers}, got {self.solver!r}"
            )
        if self.processing_time < 0:
            raise ValueError("RTGConfig.processing_time must be >= 0")
