"""What is evaluated (`AgentSpec`: the scripted experts or a policy checkpoint and how it runs) and
one trial of it, as a picklable job for worker processes and Ray tasks."""

from __future__ import annotations

import hashlib
import importlib.metadata
import json
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Protocol

from astribot_gym.bench.outcome import EpisodeOutcome

#: How a policy's chunks are executed (`lerobot_policy_duocore.execution`): RTG or a baseline.
EXECUTIONS = {"rtg": "rtg", "sync": "synchronous", "naive": "naive", "ensemble": "ensemble",
              "aggregate": "aggregate"}


class EpisodeRunner(Protocol):
    def run(self, task: str, seed: int, video: Path | None = None) -> EpisodeOutcome: ...


@dataclass(frozen=True)
class AgentSpec:
    """The scripted experts (no `policy_path`) or a LeRobot checkpoint run by the DuoCore plugin's
    deployment loop with `execution` and an injected `latency` (None: the measured one)."""

    policy_path: str | None = None
    execution: str = "rtg"
    latency: float | None = None
    device: str = "cpu"

    def __post_init__(self):
        if self.execution not in EXECUTIONS:
            raise ValueError(f"unknown execution {self.execution!r}; expected one of {sorted(EXECUTIONS)}")
        if self.latency is not None and not self.latency >= 0:
            raise ValueError(f"latency must be >= 0 seconds, got {self.latency}")

    @property
    def name(self) -> str:
        if self.policy_path is None:
            return "experts"
        path = Path(self.policy_path)
        label = path.parent.name if path.name == "pretrained_model" else path.name
        return f"{label}-{self.execution}"

    def key(self) -> str:
        """Identifies the agent in the resumable record (trials recorded under another key are rerun):
        the checkpoint (path and weights' modification time), execution, latency, device, and the
        installed astribot-gym version (a new release reruns the experts)."""
        fields = asdict(self)
        if self.policy_path is None:
            fields = {"policy_path": None}  # execution and latency do not apply to the experts
        else:
            fields["policy_path"] = str(Path(self.policy_path).resolve())
            weights = Path(self.policy_path) / "model.safetensors"
            fields["weights_mtime"] = weights.stat().st_mtime_ns if weights.is_file() else None
        fields["astribot_gym"] = importlib.metadata.version("astribot-gym")
        return hashlib.sha256(json.dumps(fields, sort_keys=True).encode()).hexdigest()[:16]

    def make_runner(self) -> EpisodeRunner:
        if self.policy_path is None:
            from astribot_gym.bench.expert_runner import ExpertRunner

            return ExpertRunner()
        try:
            from lerobot_policy_duocore.sim.bench_runner import PolicyRunner
        except ImportError as error:
            raise RuntimeError(
                "--policy.path needs the DuoCore LeRobot plugin (pip install ./lerobot_duocore, Python >= 3.12): "
                f"{error}") from error
        return PolicyRunner(self.policy_path, EXECUTIONS[self.execution], self.latency, self.device)


_RUNNERS: dict[AgentSpec, EpisodeRunner] = {}


def runner_for(agent: AgentSpec) -> EpisodeRunner:
    """This process's runner of `agent` (a policy is loaded once per worker)."""
    if agent not in _RUNNERS:
        _RUNNERS[agent] = agent.make_runner()
    return _RUNNERS[agent]


def run_trial(agent: AgentSpec, task: str, seed: int, video: str | None = None) -> dict[str, Any]:
    """One trial; the outcome as JSON (what crosses process and Ray boundaries)."""
    return runner_for(agent).run(task, seed, Path(video) if video else None).to_json()
