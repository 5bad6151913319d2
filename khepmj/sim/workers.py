"""Worker processes for the evaluator's numpy loop: one single-threaded lockstep loop per core.

(The native loop needs none: its episodes run on MuJoCo's thread pool, khepmj.sim.native.)
mujoco.rollout keeps the GIL while it steps, so with threads the numpy work between
control steps (sensors, MLP) leaves the other cores idle. A process per core runs its
own loop on its own shard: Python and physics then overlap across cores. A worker
builds its simulator once and keeps it; jobs come back in job order, and a job's answer
does not depend on which worker ran it. This module knows nothing of the simulator: the
simulator hands it a function that builds one.
"""

import multiprocessing
import os
import threading
import time
from concurrent.futures import ProcessPoolExecutor

_SERVED = None  # the worker process's own object (a simulator)


def _init(make, args: tuple) -> None:
    global _SERVED
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    threading.Thread(target=_exit_with_parent, args=(os.getppid(),), daemon=True).start()
    _SERVED = make(*args)


def _exit_with_parent(parent: int) -> None:
    # a parent killed outright (SIGKILL) never tells its workers to stop: notice it is gone
    while os.getppid() == parent:
        time.sleep(1.0)
    os._exit(0)


def _call(method: str, args: tuple):
    return getattr(_SERVED, method)(*args)


class Workers:
    """A pool of `n` worker processes, started on first use; each holds `make(*args)` (a module-level
    function, so that it travels to a spawned process by name) and serves calls of its methods."""

    def __init__(self, n: int, make, args: tuple):
        self.n, self.make, self.args = n, make, args
        self._pool = None

    def map(self, method: str, calls: list) -> list:
        """method(*args) for each args in calls, one call per worker at a time, results in order."""
        if self._pool is None:
            ctx = multiprocessing.get_context("spawn")  # fork would copy MuJoCo's and Ray's threads
            self._pool = ProcessPoolExecutor(self.n, mp_context=ctx, initializer=_init,
                                             initargs=(self.make, self.args))
        futures = [self._pool.submit(_call, method, args) for args in calls]
        return [f.result() for f in futures]

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None
