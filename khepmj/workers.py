"""Worker processes for the evaluator's numpy loop: one single-threaded lockstep loop per core.

(The native loop needs none: its episodes run on MuJoCo's thread pool, khepmj.native.)
mujoco.rollout keeps the GIL while it steps, so with threads the numpy work between
control steps (sensors, MLP) leaves the other cores idle. A process per core runs its
own loop on its own shard: Python and physics then overlap across cores. A worker
builds its world once and keeps it; jobs come back in job order, and a job's answer
does not depend on which worker ran it.
"""

import multiprocessing
import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor

import numpy as np

_SIM = None  # the worker process's own simulator


def _init(world, kwargs: dict) -> None:
    global _SIM
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    threading.Thread(target=_exit_with_parent, args=(os.getppid(),), daemon=True).start()
    from khepmj.simulator import BatchSimulator

    _SIM = BatchSimulator(world, threads=1, **kwargs)  # the world was recompiled here from its files


def _exit_with_parent(parent: int) -> None:
    # a parent killed outright (SIGKILL) never tells its workers to stop: notice it is gone
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(0)


def _evaluate(genomes, jobs, trajectory):
    return _SIM._evaluate_here(genomes, jobs, trajectory)


class Workers:
    """A pool of `n` worker processes, started on first use."""

    def __init__(self, n: int, world, kwargs: dict):
        self.n, self.world, self.kwargs = n, world, kwargs
        self._pool = None

    def map(self, genomes: np.ndarray, shards: list, trajectory: bool) -> list:
        if self._pool is None:
            ctx = multiprocessing.get_context("spawn")  # fork would copy MuJoCo's and Ray's threads
            self._pool = ProcessPoolExecutor(self.n, mp_context=ctx, initializer=_init,
                                             initargs=(self.world, self.kwargs))
        futures = [self._pool.submit(_evaluate, genomes, shard, trajectory) for shard in shards]
        return [f.result() for f in futures]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None
