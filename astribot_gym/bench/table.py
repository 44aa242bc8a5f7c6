"""The success-rate table in the paper's layout: per task the demonstrations, the end-to-end
successes, and per subtask k / n with n the trials that reached it (an episode ends at its first
subtask failure); the paper's own numbers beside ours."""

from __future__ import annotations

from collections import Counter
from typing import Any

import numpy as np

from astribot_gym.bench.outcome import EpisodeOutcome
from astribot_gym.tasks import get_task
from astribot_gym.tasks.paper_table import PAPER_RESULTS


def summarize(task: str, outcomes: list[EpisodeOutcome], demos: int | None,
              policy: bool = False) -> dict[str, Any]:
    """Counts for one task's trials (in seed order). `demos`: the episodes a `policy` was trained on (None:
    unknown, e.g. a checkpoint whose dataset is not here); the scripted expert has none."""
    outcomes = sorted(outcomes, key=lambda o: o.seed)
    paper = PAPER_RESULTS.get(task)
    rows = []
    for i, subtask in enumerate(get_task(task).subtasks):
        reached = [o for o in outcomes if o.subtasks[subtask.name] != "pending"]
        row = {"name": subtask.name, "description": subtask.description,
               "k": sum(o.subtasks[subtask.name] == "success" for o in reached), "n": len(reached)}
        if paper is not None and i < len(paper.subtasks):
            row["paper"] = {"k": paper.subtasks[i].k, "n": paper.subtasks[i].n}
        rows.append(row)
    reasons = Counter(f"{o.failed_subtask or 'time limit'}: {o.failure_reason}" for o in outcomes if not o.success)
    return {
        "task": task, "policy": policy, "demos": demos, "trials": len(outcomes),
        "overall": {"k": sum(o.success for o in outcomes), "n": len(outcomes)},
        "paper": None if paper is None else {"demos": paper.demos, "overall": {"k": paper.overall, "n": paper.trials}},
        "subtasks": rows,
        "failure_reasons": dict(reasons.most_common()),
        "failed_seeds": [o.seed for o in outcomes if not o.success],
        "measures": {name: _statistics([o.measures.get(name) for o in outcomes])
                     for name in get_task(task).measures},
    }


def _statistics(values: list[float | None]) -> dict[str, Any]:
    """n: the trials where the measure is defined, of `trials`; their min, median, mean and max."""
    defined = np.array([v for v in values if v is not None], dtype=float)
    stats = {"n": len(defined), "trials": len(values)}
    if len(defined):
        stats.update({k: round(float(f(defined)), 3) for k, f in
                      (("min", np.min), ("median", np.median), ("mean", np.mean), ("max", np.max))})
    return stats


def format_measures(summaries: list[dict[str, Any]]) -> list[str]:
    """One line per task measure: its statistics over the trials where it is defined."""
    lines = []
    for s in summaries:
        for name, st in s.get("measures", {}).items():
            spread = (f"min {st['min']}, median {st['median']}, mean {st['mean']}, max {st['max']}"
                      if st["n"] else "never defined")
            lines.append(f"{s['task']} {name}: {spread} ({st['n']} of {st['trials']} trials)")
    return lines


def _frac(counts: dict[str, int] | None) -> str:
    return "-" if counts is None else f"{counts['k']}/{counts['n']}"


def _demos(summary: dict[str, Any]) -> str:
    if not summary.get("policy"):
        return "expert"
    return "?" if summary["demos"] is None else str(summary["demos"])


def format_table(summaries: list[dict[str, Any]]) -> str:
    """Plain text, the paper's columns: task, #demos, overall, subtask, subtask success."""
    width = max([len("subtask")] + [len(row["description"]) for s in summaries for row in s["subtasks"]])
    header = f"{'task':<14} {'#demos':>6} {'overall':>8}  {'subtask':<{width}} {'success':>7}"
    lines = [header, "-" * len(header)]
    for s in summaries:
        for i, row in enumerate(s["subtasks"]):
            first = i == 0
            lines.append(f"{s['task'] if first else '':<14} {_demos(s) if first else '':>6} "
                         f"{_frac(s['overall']) if first else '':>8}  {row['description']:<{width}} {_frac(row):>7}")
    return "\n".join(lines)


def format_markdown(summaries: list[dict[str, Any]]) -> str:
    """Markdown with the paper's numbers beside ours (paper: DuoCore-WB on the real S1)."""
    lines = ["| task | #demos (paper) | overall (paper) | subtask | success (paper) |", "|---|---|---|---|---|"]
    for s in summaries:
        paper = s["paper"] or {}
        for i, row in enumerate(s["subtasks"]):
            cells = [s["task"], f"{_demos(s)} ({paper.get('demos', '-')})",
                     f"{_frac(s['overall'])} ({_frac(paper.get('overall'))})"] if i == 0 else ["", "", ""]
            cells += [row["description"], f"{_frac(row)} ({_frac(row.get('paper'))})"]
            lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)
