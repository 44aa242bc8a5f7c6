"""The benchmark's resumable record: one JSON line per finished trial, flushed to disk as it ends.

A rerun with the same agent skips the trials already recorded under its key (`AgentSpec.key`), so a
killed run loses only the trials in flight. A line cut short by a crash is ignored on reading.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from astribot_gym.bench.outcome import EpisodeOutcome


class TrialRecord:
    """`path` (JSON lines) holding the finished trials; `finished` those of `key`, by (task, seed)."""

    def __init__(self, path: str | Path, key: str):
        self.path = Path(path)
        self.key = key
        self.finished: dict[tuple[str, int], EpisodeOutcome] = {}
        self.path.parent.mkdir(parents=True, exist_ok=True)
        if self.path.exists():
            for line in self.path.read_text().splitlines():
                try:
                    entry = json.loads(line)
                except json.JSONDecodeError:
                    continue  # the line a crash interrupted
                if entry.get("key") == key:
                    outcome = EpisodeOutcome.from_json(entry["outcome"])
                    self.finished[(outcome.task, outcome.seed)] = outcome
            self._terminate_partial_line()

    def _terminate_partial_line(self) -> None:
        with open(self.path, "rb+") as f:
            f.seek(0, os.SEEK_END)
            if f.tell() and (f.seek(-1, os.SEEK_END), f.read(1))[1] != b"\n":
                f.write(b"\n")

    def add(self, outcome: EpisodeOutcome) -> None:
        """Append `outcome` and force it to disk."""
        line = json.dumps({"key": self.key, "outcome": outcome.to_json()}, sort_keys=True)
        with open(self.path, "a") as f:
            f.write(line + "\n")
            f.flush()
            os.fsync(f.fileno())
        self.finished[(outcome.task, outcome.seed)] = outcome
