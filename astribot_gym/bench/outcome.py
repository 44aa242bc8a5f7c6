"""One evaluated episode as the benchmark records it, built from a finished `TaskEnv`."""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

from astribot_gym.tasks.subtask_tracker import FAILED, PENDING


@dataclass
class EpisodeOutcome:
    """What one trial did.

    Attributes:
        task, seed: which trial.
        success: every subtask succeeded.
        subtasks: name -> "success" / "failed" / "pending" (never reached, or cut by the time limit).
        subtask_seconds: name -> how long the subtask was active, for each one that ended.
        failed_subtask: the subtask the episode ended at (None on success or at the time limit).
        failure_reason: why, from that subtask's conditions (None on success).
        conditions: every reached subtask's named flags, as they were when it ended.
        sim_seconds, wall_seconds: the episode's simulated and wall-clock duration.
        tipped: whether the robot tipped (`TipMonitor`); max_wheel_lift: the largest wheel lift (m).
        extra: runner statistics (a policy's chunk count and latency).
        measures: the task's named quantities at the episode's end (`TaskSpec.measures`; None where
            undefined, e.g. a throw that never landed).
    """

    task: str
    seed: int
    success: bool
    subtasks: dict[str, str]
    subtask_seconds: dict[str, float]
    failed_subtask: str | None
    failure_reason: str | None
    conditions: dict[str, dict[str, bool]]
    sim_seconds: float
    wall_seconds: float
    tipped: bool
    max_wheel_lift: float
    extra: dict[str, Any] = field(default_factory=dict)
    measures: dict[str, float | None] = field(default_factory=dict)

    def to_json(self) -> dict[str, Any]:
        return asdict(self)

    @classmethod
    def from_json(cls, payload: dict[str, Any]) -> EpisodeOutcome:
        """Also reads records written before a field was added (that field then takes its default)."""
        return cls(**{k: payload[k] for k in cls.__dataclass_fields__ if k in payload})


def failure_reason(status: dict[str, str], conditions: dict[str, dict[str, bool]]) -> tuple[str | None, str | None]:
    """(the subtask the episode ended at, why) from `info["subtasks"]` and `info["conditions"]`.

    A tip or a timeout is named as such (a timeout with the conditions still unmet); any other
    failure by the flags that held when it failed. An episode cut by the task's time limit ends at
    its active subtask, "episode time limit".
    """
    failed = next((name for name, s in status.items() if s == FAILED), None)
    if failed is None:
        active = next((name for name, s in status.items() if s == PENDING), None)
        return (None, None) if active is None else (None, f"episode time limit during {active}")
    flags = conditions.get(failed, {})
    if flags.get("tipped"):
        return failed, "tipped"
    if flags.get("timed_out"):
        unmet = [name for name, value in flags.items() if not value and name != "timed_out"]
        return failed, "timed out" + (f" (not met: {', '.join(unmet)})" if unmet else "")
    held = [name for name, value in flags.items() if value]
    return failed, ", ".join(held) if held else "failure condition"


def outcome_from_info(task: str, seed: int, info: dict[str, Any], sim_seconds: float, wall_seconds: float,
                      max_wheel_lift: float, extra: dict[str, Any] | None = None) -> EpisodeOutcome:
    """The outcome of an episode that ended with `info` (a `TaskEnv`'s)."""
    status = dict(info["subtasks"])
    failed, reason = failure_reason(status, info["conditions"])
    return EpisodeOutcome(
        task=task, seed=seed, success=bool(info["is_success"]), subtasks=status,
        subtask_seconds={k: round(float(v), 3) for k, v in info["subtask_seconds"].items()},
        failed_subtask=failed, failure_reason=reason,
        conditions={k: {n: bool(v) for n, v in flags.items()} for k, flags in info["conditions"].items()},
        sim_seconds=round(float(sim_seconds), 3), wall_seconds=round(float(wall_seconds), 2),
        tipped=bool(info["tipped"]), max_wheel_lift=round(float(max_wheel_lift), 4), extra=dict(extra or {}),
        measures={k: None if v is None else round(float(v), 4) for k, v in info.get("measures", {}).items()},
    )
