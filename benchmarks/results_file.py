"""The benchmarks' shared results files: one JSON object per file, one entry per checkpoint (or setting)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any


def merge_entry(path: Path, key: str, entry: Any) -> None:
    """Write `entry` under `key` into the JSON object at `path` (created with its folder if absent),
    keeping every other key's entry."""
    payload = json.loads(path.read_text()) if path.exists() else {}
    payload[key] = entry
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(payload, indent=2) + "\n")
