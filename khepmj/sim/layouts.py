"""Several layouts in one run (issue 16): jobs grouped by their arena, each group on its own world.

A job's `arena` is an index into the run's list of arenas (SimulatorSettings.arenas). The groups
run one after another on each arena's BatchSimulator (all cores each), and the outcomes come
back in job order: a job's answer still depends on the job alone, never on which other arenas
share its batch. The grouping lives here, above the evaluator's loops: the C loop and the numpy
loop see one world at a time.
"""

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.sim.simulator import BatchSimulator, Jobs, Outcomes, SimulatorSettings
from khepmj.world.world import World


class LayoutSimulator:
    """One BatchSimulator per arena; `evaluate` takes jobs of any of them."""

    def __init__(self, simulators: list[BatchSimulator]):
        self.simulators = list(simulators)

    @property
    def worlds(self) -> list[World]:
        return [s.world for s in self.simulators]

    @property
    def world(self) -> World:
        return self.simulators[0].world

    @property
    def max_steps(self) -> int:
        return self.simulators[0].max_steps

    @property
    def goal_radius_mm(self) -> float:
        return self.simulators[0].goal_radius_mm

    @property
    def loop(self) -> str:
        return self.simulators[0].loop

    def evaluate(self, genomes, jobs: Jobs, trajectory: bool = False) -> Outcomes:
        arena = np.zeros(len(jobs), dtype=np.int64) if jobs.arena is None else jobs.arena
        if len(jobs) and (arena.min() < 0 or arena.max() >= len(self.simulators)):
            raise KhepmjError(f"job arena index out of range 0..{len(self.simulators) - 1}")
        parts, rows = [], []
        for a in np.unique(arena):
            idx = np.nonzero(arena == a)[0]
            group = jobs.take(idx)
            group.arena = None
            parts.append(self.simulators[int(a)].evaluate(genomes, group, trajectory))
            rows.append(idx)
        if not parts:
            return Outcomes.empty(0, self.max_steps, trajectory)
        return Outcomes.concatenate(parts).take(np.argsort(np.concatenate(rows), kind="stable"))

    def close(self) -> None:
        for s in self.simulators:
            s.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def build(settings: SimulatorSettings, threads: int | None = None, worlds=None, native: bool | None = None):
    """The simulator for these settings: a BatchSimulator for one arena, a LayoutSimulator for
    several (settings.arenas). worlds: the compiled World (or list of them, one per arena) to reuse."""
    arenas = tuple(settings.arenas) or (settings.arena,)
    if worlds is None:
        worlds = []
    elif isinstance(worlds, World):
        worlds = [worlds]
    if len(arenas) == 1:
        return settings.build(threads, worlds[0] if worlds else None, native)
    sims = [settings.build(threads, worlds[i] if i < len(worlds) else World(a, settings.model), native)
            for i, a in enumerate(arenas)]
    return LayoutSimulator(sims)


def load_worlds(arenas, model: str) -> list[World]:
    """The compiled worlds of a run's arenas; an arena that fails is named with its place in the list."""
    worlds = []
    for i, arena in enumerate(arenas):
        try:
            worlds.append(World(arena, model=model))
        except KhepmjError as exc:
            raise KhepmjError(f"arena {i + 1} of {len(arenas)}: {exc}") from None
    return worlds
