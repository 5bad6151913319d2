"""Where job batches run: in this process on all cores, or on a Ray cluster.

A backend takes (genomes, jobs) and returns Outcomes in job order; the answer for a
job never depends on which backend ran it (see khepmj.simulator). The Ray backend
lives in khepmj.ray_backend so that `local` needs no Ray installed.
"""

from dataclasses import dataclass

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.simulator import BatchSimulator, Jobs, Outcomes
from khepmj.world import World

BACKENDS = ("local", "ray")


@dataclass(frozen=True)
class SimulatorSettings:
    """What a worker needs to build the same simulator anywhere."""

    arena: str
    max_steps: int = 2000
    goal_radius_mm: float = 50.0
    noise: bool = True
    occlusion: bool = False
    model: str = "wheeled"  # the robot model (config key world.model)

    def build(self, threads: int | None = None, world: World | None = None) -> BatchSimulator:
        return BatchSimulator(world or World(self.arena, self.model), threads=threads, max_steps=self.max_steps,
                              goal_radius_mm=self.goal_radius_mm, noise=self.noise,
                              occlusion=self.occlusion)


class LocalBackend:
    """One BatchSimulator in this process, on `threads` cores."""

    name = "local"

    def __init__(self, settings: SimulatorSettings, threads: int | None = None, world: World | None = None):
        self.simulator = settings.build(threads, world)

    def evaluate(self, genomes: np.ndarray, jobs: Jobs) -> Outcomes:
        return self.simulator.evaluate(genomes, jobs)

    def close(self) -> None:
        self.simulator.close()


def make_backend(name: str, settings: SimulatorSettings, threads: int | None = None,
                 ray_address: str | None = None, world: World | None = None, ray_actors: int | None = None):
    """The backend called `name` ('local' or 'ray')."""
    if name == "local":
        return LocalBackend(settings, threads, world)
    if name == "ray":
        try:
            import ray  # noqa: F401
        except ImportError:
            raise KhepmjError("--backend ray needs Ray: pip install -e \".[ray]\"") from None
        from khepmj.ray_backend import RayBackend

        return RayBackend(settings, address=ray_address, threads_per_actor=threads, num_actors=ray_actors)
    raise KhepmjError(f"unknown backend '{name}' (accepted: {', '.join(BACKENDS)})")
