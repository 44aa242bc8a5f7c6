"""Per-subtask status through an episode, the paper's way: in order, ending at the first failure."""

from __future__ import annotations

from astribot_gym.tasks.context import TaskContext
from astribot_gym.tasks.spec import Subtask

PENDING, SUCCESS, FAILED = "pending", "success", "failed"


class SubtaskTracker:
    """Walks the ordered subtasks: the active one is the first pending one.

    Each `update` checks the active subtask: success moves on to the next (several may complete in one
    step); failure, or its time budget running out, fails it and ends the episode. `conditions` holds
    each reached subtask's named flags (`Subtask.conditions`, plus `timed_out` and, through
    `fail_active`, robot-level reasons such as `tipped`) as of its last evaluation; `seconds` the time
    each ended subtask was active (from the previous one's end to its own success or failure).
    """

    def __init__(self, subtasks: tuple[Subtask, ...]):
        self.subtasks = subtasks
        self.status: dict[str, str] = {}
        self.conditions: dict[str, dict[str, bool]] = {}
        self.seconds: dict[str, float] = {}
        self.active = 0
        self._started = 0.0
        self._now = 0.0

    def reset(self, ctx: TaskContext) -> None:
        self.status = {s.name: PENDING for s in self.subtasks}
        self.conditions = {}
        self.seconds = {}
        self.active = 0
        self._started = self._now = ctx.time
        if self.subtasks:
            self._evaluate_conditions(ctx)

    def _evaluate_conditions(self, ctx: TaskContext) -> dict[str, bool]:
        """The active subtask's flags now (stored in `conditions`)."""
        subtask = self.subtasks[self.active]
        flags = {name: bool(p(ctx)) for name, p in subtask.conditions.items()}
        flags["timed_out"] = ctx.time - self._started > subtask.time_budget + 1e-9
        self.conditions[subtask.name] = flags
        return flags

    def note_active(self, flag: str) -> None:
        """Set a robot-level flag (e.g. `tipped`) in the active subtask's conditions."""
        if self.active < len(self.subtasks):
            self.conditions.setdefault(self.subtasks[self.active].name, {})[flag] = True

    def fail_active(self, reason: str) -> None:
        """Fail the active subtask for a reason outside its own predicates (e.g. the robot tipped)."""
        if not self.failed and self.active < len(self.subtasks):
            self._end(FAILED)
            self.note_active(reason)

    @property
    def failed(self) -> bool:
        return FAILED in self.status.values()

    @property
    def succeeded(self) -> bool:
        return self.active == len(self.subtasks)

    def _end(self, status: str) -> None:
        name = self.subtasks[self.active].name
        self.status[name] = status
        self.seconds[name] = self._now - self._started

    def update(self, ctx: TaskContext) -> None:
        self._now = ctx.time
        while not self.failed and self.active < len(self.subtasks):
            subtask = self.subtasks[self.active]
            flags = self._evaluate_conditions(ctx)
            if subtask.success(ctx):
                self._end(SUCCESS)
                self.active += 1
                self._started = ctx.time
                continue
            if flags["timed_out"] or (subtask.failure is not None and subtask.failure(ctx)):
                self._end(FAILED)
            break

    def progress(self, ctx: TaskContext) -> float:
        """Staged progress in [0, 1]: completed subtasks plus the active one's shaping, over the count."""
        if self.succeeded:
            return 1.0
        subtask = self.subtasks[self.active]
        partial = min(max(subtask.progress(ctx), 0.0), 1.0) if subtask.progress is not None else 0.0
        return (self.active + partial) / len(self.subtasks)
