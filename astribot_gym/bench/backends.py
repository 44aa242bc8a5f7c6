"""Where trials run: local worker processes, or Ray tasks across a cluster. Both stream results
back in completion order."""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Any

Job = tuple[Any, ...]


def _limit_threads(threads: int) -> None:
    """A worker's share of the cores for the numeric libraries it may load (torch for a policy)."""
    for name in ("OMP_NUM_THREADS", "MKL_NUM_THREADS", "OPENBLAS_NUM_THREADS"):
        os.environ.setdefault(name, str(threads))


class ProcessBackend:
    """`workers` local processes (forkserver: safe whatever threads the main process runs)."""

    def __init__(self, workers: int):
        if workers < 1:
            raise ValueError(f"workers must be at least 1, got {workers}")
        self.workers = workers

    def describe(self) -> dict[str, Any]:
        return {"backend": "processes", "workers": self.workers}

    def run(self, fn: Callable[..., Any], jobs: Iterable[Job]) -> Iterator[tuple[Job, Any]]:
        jobs = list(jobs)
        threads = max(1, (os.cpu_count() or 1) // self.workers)
        context = multiprocessing.get_context("forkserver")
        with ProcessPoolExecutor(min(self.workers, max(1, len(jobs))), mp_context=context,
                                 initializer=_limit_threads, initargs=(threads,)) as pool:
            pending = {pool.submit(fn, *job): job for job in jobs}
            try:
                while pending:
                    done, _ = wait(pending, return_when=FIRST_COMPLETED)
                    for future in done:
                        yield pending.pop(future), future.result()
            finally:
                for future in pending:
                    future.cancel()


class RayBackend:
    """Ray tasks, one CPU each, on the cluster at `address` ("auto": the one this machine belongs
    to; "local": start one here). An already initialized Ray (e.g. `ray.init(num_cpus=2)`) is used as
    it is. Every node needs astribot-gym (and for a policy, the plugin and the checkpoint's path)."""

    def __init__(self, address: str):
        try:
            import ray
        except ImportError as error:
            raise RuntimeError("--ray needs Ray: pip install 'astribot-gym[ray]'") from error
        self._ray = ray
        if not ray.is_initialized():
            ray.init(address=None if address == "local" else address, log_to_driver=False)
        self.address = address

    def describe(self) -> dict[str, Any]:
        return {"backend": "ray", "address": self.address, "cpus": int(self._ray.cluster_resources().get("CPU", 0))}

    def run(self, fn: Callable[..., Any], jobs: Iterable[Job]) -> Iterator[tuple[Job, Any]]:
        ray = self._ray
        remote = ray.remote(num_cpus=1, max_retries=2)(fn)
        pending = {remote.remote(*job): job for job in jobs}
        try:
            while pending:
                done, _ = ray.wait(list(pending), num_returns=1)
                for ref in done:
                    yield pending.pop(ref), ray.get(ref)
        finally:
            for ref in pending:
                ray.cancel(ref)
