"""The same evaluations on a Ray cluster: actors that each own one compiled world.

A call splits its jobs into contiguous chunks (a few per actor, so a fast actor takes
the next chunk while a slow one finishes), hands each free actor the next chunk with
the genomes (put once in the object store), and concatenates the results in chunk
order. A job's result depends only on the job and the world, so the answer is bit for
bit the local backend's. An actor that dies is replaced and its chunk run again.
"""

import logging
import os
import socket
from collections import deque

import numpy as np
import ray
from ray.exceptions import GetTimeoutError, RayActorError, RayTaskError

from khepmj.errors import KhepmjError
from khepmj.sim import layouts
from khepmj.sim.simulator import Jobs, Outcomes, SimulatorSettings
from khepmj.sim.tree import TreeController
from khepmj.world.world import resolve_arena

CHUNKS_PER_ACTOR = 1  # one big batch per actor amortises numpy's per-step cost (0.95 of local vs 0.89 at 3)
CONNECT_TIMEOUT_S = 5.0
ACTOR_START_TIMEOUT_S = 120.0  # a fresh node may still be importing mujoco


@ray.remote
class EvaluatorActor:
    """One BatchSimulator, compiled once, evaluating chunks of jobs one after another."""

    def __init__(self, settings: SimulatorSettings, threads: int):
        self.simulator = layouts.build(settings, threads)
        self._exit_in = None

    def ready(self) -> int:
        return os.getpid()

    def evaluate(self, genomes: np.ndarray, jobs: Jobs) -> Outcomes:
        if self._exit_in is not None:
            self._exit_in -= 1
            if self._exit_in <= 0:
                os._exit(1)  # test hook: die like a lost node, mid-generation
        return self.simulator.evaluate(genomes, jobs)

    def exit_on_chunk(self, n: int) -> None:
        """Test hook: the n-th chunk from now kills this actor's process instead of returning."""
        self._exit_in = int(n)


class RayBackend:
    """Evaluate job batches on Ray actors; `address` None starts a local Ray, else joins one."""

    name = "ray"

    def __init__(self, settings: SimulatorSettings, address: str | None = None,
                 threads_per_actor: int | None = None, num_actors: int | None = None,
                 chunks_per_actor: int = CHUNKS_PER_ACTOR):
        for arena in (settings.arena, *settings.arenas):
            resolve_arena(arena)  # a missing arena file is the user's one-line error, here
        self.settings = settings
        self.threads_per_actor = max(1, int(threads_per_actor or 1))
        self.chunks_per_actor = max(1, int(chunks_per_actor))
        self.restarts = 0  # actors replaced so far (they died)
        self._started_ray = _connect(address)
        self.actors: list = []
        try:
            self.num_actors = int(num_actors or _free_cpus() // self.threads_per_actor)
            if self.num_actors < 1:
                raise KhepmjError(f"the Ray cluster has {_free_cpus()} free CPUs, fewer than "
                                  f"{self.threads_per_actor} threads per actor")
            self.actors = [self._new_actor() for _ in range(self.num_actors)]
            _wait_ready(self.actors)
        except BaseException:
            self.close()
            raise

    def _new_actor(self):
        return EvaluatorActor.options(num_cpus=self.threads_per_actor).remote(
            self.settings, self.threads_per_actor)

    def _replace(self, slot: int) -> None:
        ray.kill(self.actors[slot], no_restart=True)
        self.actors[slot] = self._new_actor()
        self.restarts += 1

    def chunks(self, n_jobs: int) -> list[np.ndarray]:
        """Job indices, chunks_per_actor chunks per actor, none empty, dealt round-robin:
        jobs come robot-major, so contiguous chunks would put the fast robots together."""
        k = min(n_jobs, self.num_actors * self.chunks_per_actor)
        return [np.arange(c, n_jobs, k) for c in range(k)]

    def evaluate(self, genomes: np.ndarray, jobs: Jobs) -> Outcomes:
        genomes = genomes if isinstance(genomes, TreeController) else np.asarray(genomes)
        if len(jobs) == 0:
            return Outcomes(np.zeros(0), np.zeros(0, dtype=np.int64), np.zeros(0, dtype=bool),
                            self.settings.max_steps)
        genomes_ref = ray.put(genomes)
        chunks = self.chunks(len(jobs))
        parts: list[Outcomes | None] = [None] * len(chunks)
        queue = deque(range(len(chunks)))
        running = {}  # object ref -> (chunk index, actor slot, actor handle)
        free = deque(range(len(self.actors)))
        deaths, max_deaths = 0, 3 * len(self.actors) + len(chunks)
        while queue or running:
            while queue and free:
                c, slot = queue.popleft(), free.popleft()
                actor = self.actors[slot]
                running[actor.evaluate.remote(genomes_ref, jobs.take(chunks[c]))] = (c, slot, actor)
            done, _ = ray.wait(list(running), num_returns=1)
            c, slot, actor = running.pop(done[0])
            try:
                parts[c] = ray.get(done[0])
            except RayActorError as exc:
                deaths += 1
                if deaths > max_deaths:
                    raise KhepmjError(f"Ray actors died {deaths} times in one call; last: "
                                      f"{_first_line(exc)}") from None
                if self.actors[slot] is actor:  # first news of this death: replace the actor
                    self._replace(slot)
                queue.appendleft(c)
            except RayTaskError as exc:
                if isinstance(exc.cause, KhepmjError):
                    raise exc.cause from None
                raise
            free.append(slot)
        order = np.argsort(np.concatenate(chunks), kind="stable")
        return Outcomes.concatenate(parts).take(order)

    def close(self) -> None:
        for actor in self.actors:
            ray.kill(actor, no_restart=True)
        self.actors = []
        if self._started_ray and ray.is_initialized():
            ray.shutdown()
        self._started_ray = False

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def _connect(address: str | None) -> bool:
    """Join Ray at `address` (None: start a local instance); True when this call started it."""
    if address not in (None, "auto"):
        _check_reachable(address)
    if ray.is_initialized():
        return False  # this process already holds a Ray instance (a test, a notebook): use it
    if address is None:
        # the actors do this process's work: run them at its priority, not Ray's default nice 15
        niceness = {} if "RAY_worker_niceness" in os.environ else {"worker_niceness": 0}
        # ERROR: Ray's token-auth notice about this private, local instance is only noise
        ray.init(address="local", num_cpus=os.cpu_count() or 1, include_dashboard=False,
                 log_to_driver=False, logging_level=logging.ERROR, _system_config=niceness)
        return True
    try:
        ray.init(address=address, log_to_driver=False, logging_level=logging.WARNING)
    except (ConnectionError, TimeoutError, ValueError, RuntimeError) as exc:
        hint = "" if os.environ.get("RAY_AUTH_MODE") else (
            " (a cluster from `ray start` wants its token: set RAY_AUTH_MODE=token and copy the head's "
            "~/.ray/auth_token here)")
        raise KhepmjError(f"cannot join the Ray cluster at '{address}': {_first_line(exc)}{hint}") from None
    return False


def _check_reachable(address: str) -> None:
    """A plain TCP connect to HOST:PORT, bounded in time, before Ray's longer retries."""
    host, _, port = address.removeprefix("ray://").rpartition(":")
    if not host or not port.isdigit():
        raise KhepmjError(f"--ray-address '{address}': expected auto or HOST:PORT (e.g. 10.0.0.1:6379)")
    try:
        socket.create_connection((host, int(port)), timeout=CONNECT_TIMEOUT_S).close()
    except OSError as exc:
        reason = "timed out" if isinstance(exc, TimeoutError) else (exc.strerror or str(exc))
        raise KhepmjError(f"no Ray cluster reachable at {address} ({reason}); start one with "
                          f"`ray start --head --port={port}` or check the address") from None


def _free_cpus() -> int:
    return int(ray.available_resources().get("CPU", 0))


def _wait_ready(actors) -> None:
    """Every actor has compiled its world, or a one-line error saying why not."""
    try:
        ray.get([a.ready.remote() for a in actors], timeout=ACTOR_START_TIMEOUT_S)
    except GetTimeoutError:
        raise KhepmjError(f"Ray actors not started within {ACTOR_START_TIMEOUT_S:.0f} s "
                          "(does the cluster have free CPUs?)") from None
    except RayActorError as exc:
        raise KhepmjError(f"a Ray actor failed to build the simulator: {_first_line(exc)}") from None


def _first_line(exc: Exception) -> str:
    lines = [line.strip() for line in str(exc).splitlines() if line.strip()]
    return lines[0] if lines else type(exc).__name__
