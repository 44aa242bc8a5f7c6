"""Seeds for demonstrations and for evaluation: disjoint ranges, so no evaluation was tuned on.

Demonstrations (`astribot-collect`, `benchmarks/expert_success.py`) use seeds in
[0, EVALUATION_SEED_START). `astribot-bench` evaluates trial i of every task on seed
EVALUATION_SEED_START + offset + i; `--seed-offset` draws a fresh set nobody has seen.
"""

from __future__ import annotations

#: The first evaluation seed; every collection seed is below it.
EVALUATION_SEED_START = 1_000_000


def evaluation_seeds(trials: int, offset: int = 0) -> list[int]:
    """The seeds of `trials` evaluation episodes, `offset` into the evaluation range."""
    if trials < 1:
        raise ValueError(f"trials must be at least 1, got {trials}")
    if offset < 0:
        raise ValueError(f"the seed offset must be >= 0, got {offset}")
    return [EVALUATION_SEED_START + offset + i for i in range(trials)]


def check_collection_seeds(first: int, count: int) -> None:
    """Raise if seeds first .. first + count - 1 leave the collection range [0, EVALUATION_SEED_START)."""
    if first < 0 or first + count > EVALUATION_SEED_START:
        raise ValueError(
            f"demonstration seeds must lie in [0, {EVALUATION_SEED_START}) (the evaluation seeds start there); "
            f"got {first}..{first + count - 1}")
