"""Where job batches run: in this process on all cores, or on a Ray cluster.

A backend takes (genomes, jobs) and returns Outcomes in job order; the answer for a
job never depends on which backend ran it (see khepmj.sim.simulator). The Ray backend
lives in khepmj.backends.ray so that `local` needs no Ray installed.
"""

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.sim import layouts
from khepmj.sim.simulator import Jobs, Outcomes, SimulatorSettings
from khepmj.world.world import World

__all__ = ["BACKENDS", "LocalBackend", "SimulatorSettings", "make_backend"]

BACKENDS = ("local", "ray")


class LocalBackend:
    """One BatchSimulator in this process, on `threads` cores (one per arena: khepmj.sim.layouts)."""

    name = "local"

    def __init__(self, settings: SimulatorSettings, threads: int | None = None, world=None):
        self.simulator = layouts.build(settings, threads, world)

    def evaluate(self, genomes: np.ndarray, jobs: Jobs) -> Outcomes:
        return self.simulator.evaluate(genomes, jobs)

    def close(self) -> None:
        self.simulator.close()


def make_backend(name: str, settings: SimulatorSettings, threads: int | None = None,
                 ray_address: str | None = None, world: World | list | None = None, ray_actors: int | None = None):
    """The backend called `name` ('local' or 'ray')."""
    if name == "local":
        return LocalBackend(settings, threads, world)
    if name == "ray":
        try:
            import ray  # noqa: F401
        except ImportError:
            raise KhepmjError("--backend ray needs Ray: pip install -e \".[ray]\"") from None
        from khepmj.backends.ray import RayBackend

        return RayBackend(settings, address=ray_address, threads_per_actor=threads, num_actors=ray_actors)
    raise KhepmjError(f"unknown backend '{name}' (accepted: {', '.join(BACKENDS)})")
