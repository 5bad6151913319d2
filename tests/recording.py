"""A backend for tests that keeps what each call evaluated."""

import numpy as np

from khepmj.backends.local import LocalBackend, SimulatorSettings


class Recorder:
    """Evaluates on one core and keeps (genomes, jobs, outcomes) of every call in `calls`."""

    def __init__(self, world, max_steps):
        self.backend = LocalBackend(SimulatorSettings(str(world.arena_path), max_steps, 50.0, True, False),
                                    threads=1, world=world)
        self.calls = []

    def __call__(self, genomes, jobs):
        out = self.backend.evaluate(genomes, jobs)
        self.calls.append((np.array(genomes), jobs, out))
        return out
