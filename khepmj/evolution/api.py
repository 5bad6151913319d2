"""Evolution from Python: `evolve` runs a method (in memory, or into a run folder as `khepmj evolve`
does), `load_run` reads a run folder back, `success_rate` gives the paper's 100-start test.

    >>> import khepmj
    >>> run = khepmj.evolve(8, preset="quick", generations=2)
    >>> len(run.log), run.log[-1]["generation"]
    (2, 1)
"""

from collections.abc import Callable, Sequence
from contextlib import nullcontext
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from khepmj import config as config_module
from khepmj.backends.local import make_backend
from khepmj.errors import KhepmjError
from khepmj.evolution.coevolution import LOG_COLUMNS, Evolution, State, initial_state
from khepmj.evolution.loader import Loaded, load_controller, test_config
from khepmj.evolution.runs import RunDir, new_run
from khepmj.sim.from_config import settings_for
from khepmj.sim.layouts import load_worlds
from khepmj.sim.protocol import lamp_success_rate
from khepmj.sim.protocol import success_rate as protocol_success_rate
from khepmj.world.world import World, arena_ref


@dataclass
class Run:
    """A run: its config, one log row per generation (log.csv's columns, as numbers), the best controller."""

    config: config_module.Config
    log: list[dict]
    best: np.ndarray  # the (323,) genome of the best robot of the last generation (best.npz)
    best_fitness: float  # the score it was chosen by: the last row's best_selection
    path: Path | None = None  # the run folder; None for a run kept in memory
    state: State | None = None  # where evolution stands (None for a run read back from a folder)


def record_arenas(cfg) -> None:
    """The arenas as a config records them (arena_ref: relative to the data root when shipped); a list
    of one is that arena alone."""
    if len(cfg.arenas) == 1:
        cfg.arena, cfg.arenas = cfg.arenas[0], []
    cfg.arenas = [arena_ref(a) for a in cfg.arenas]
    cfg.arena = cfg.arenas[0] if cfg.arenas else arena_ref(cfg.arena)


def worlds_for(cfg) -> list[World]:
    """The compiled worlds of a config, with method 1's fixed start checked against each."""
    worlds = load_worlds(cfg.arenas or [cfg.arena], cfg.world.model)
    if cfg.coevolution.scheme == "ga_fixed":
        for w in worlds:
            w.check_start(*cfg.coevolution.fixed_start[:2], "coevolution.fixed_start")
    return worlds


def backend_for(cfg, worlds):
    """The backend a config names (run.backend: local or ray), with its evaluator settings."""
    return make_backend(cfg.run.backend, settings_for(cfg), cfg.run.threads, cfg.run.ray_address, worlds,
                        cfg.run.ray_actors)


def run_generations(cfg, worlds, state: State, evaluate, rundir: RunDir | None = None,
                    on_generation: Callable[[dict], None] | None = None, log: list | None = None) -> State:
    """Generations up to cfg.generations, each saved (into `rundir` when given) before the next starts;
    on_generation(row) after each."""
    evolution = Evolution(cfg, worlds, evaluate)
    while state.generation < cfg.generations:
        state, gen = evolution.step(state)
        if rundir is not None:
            rundir.save(state, gen)
        if log is not None:
            log.append(dict(gen.row))
        if on_generation is not None:
            on_generation(gen.row)
    return state


def evolve(method: int, arena: str | Path = "paper", *, generations: int | None = None, seed: int = 0,
           preset: str | None = None, overrides: Sequence[str] = (), out: str | Path | None = None,
           on_generation: Callable[[dict], None] | None = None) -> Run:
    """Run method `method` (configs/methodN.yaml) on `arena` (a shipped name or a file).

    generations, seed: override the config's; preset: 'quick' or 'demo' (config.PRESETS);
    overrides: KEY=VALUE config overrides as for `khepmj evolve --set`; out: a new run folder to write
    (config.yaml, log.csv, ... exactly as the command writes them), None to keep the run in memory;
    on_generation(row): called with each generation's log row.

    >>> run = evolve(2, preset="quick", generations=2, seed=1)
    >>> sorted(run.log[0])[:3]
    ['archive_size', 'best_fitness', 'best_selection']
    """
    sets = list(overrides) + [f"arena={arena}", "arenas=[]", f"seed={int(seed)}"]
    if generations is not None:
        sets.append(f"generations={int(generations)}")
    cfg, _ = config_module.load(method, None, sets, preset)
    record_arenas(cfg)
    worlds = worlds_for(cfg)
    state = initial_state(cfg, worlds)  # before a folder is made: a bad start point or genome leaves none behind
    log: list[dict] = []
    with new_run(out, cfg.to_dict()) if out is not None else nullcontext() as rundir:
        backend = backend_for(cfg, worlds)
        try:
            state = run_generations(cfg, worlds, state, backend.evaluate, rundir, on_generation, log)
        finally:
            backend.close()
    return Run(cfg, log, state.best, float(state.best_fitness), rundir.path if rundir else None, state)


def load_run(path: str | Path) -> Run:
    """A run folder written by `khepmj evolve` or `evolve(out=...)`: its config, log rows and best controller."""
    rundir = RunDir.open(path)
    cfg = config_module.build(rundir.config(), str(rundir.path / "config.yaml"))
    log = [_numbers(row, rundir.path) for row in rundir.log()]
    best = load_controller(rundir.path)
    if best.is_tree:
        raise KhepmjError(f"{rundir.path / 'best.npz'}: a tree, not a run's MLP genome")
    fitness = float(log[-1]["best_selection"]) if log else float("nan")  # what best.npz was chosen by
    return Run(cfg, log, best.controller, fitness, rundir.path)


def _numbers(row: dict, folder: Path) -> dict:
    try:
        return {k: (int(v) if k in ("generation", "evaluations", "archive_size") else float(v))
                for k, v in row.items() if k in LOG_COLUMNS}
    except (TypeError, ValueError):
        raise KhepmjError(f"{folder / 'log.csv'}: row {row.get('generation')!r} is not numbers "
                          f"(damaged or cut short)") from None


def success_rate(controller, arena: str | Path | None = None, trials: int = 10, lamps: int | None = None,
                 seed: int = 0, model: str | None = None, threads: int | None = None) -> dict:
    """The paper's test (its Fig. 2): reached / (100 start points x trials), with the per-trial rates and
    the per-point counts; `lamps` tests that many lamp positions spread over the arena's free space.

    controller: a Run, a run folder, a controller .npz or tree.npz, or a genome array. The evaluation
    settings (max_steps, goal radius, noise, robot model) are the run's config's, else the defaults'.
    """
    if trials < 1:
        raise KhepmjError(f"trials {trials}: must be at least 1 (the paper: 10)")
    if isinstance(controller, Run):
        cfg, genome = controller.config, controller.best
    else:
        loaded = load_controller(controller) if isinstance(controller, str | Path) else Loaded(controller)
        cfg, genome = test_config(loaded), loaded.controller
    if model is not None:
        cfg.world.model = model
    world = World(arena if arena is not None else cfg.arena, cfg.world.model)
    sim = settings_for(cfg, world.arena_path).build(threads, world)
    goal = cfg.evaluation.goal_radius_mm
    if lamps is not None:
        return lamp_success_rate(genome, world, lamps, trials, seed, sim.evaluate, goal)
    return protocol_success_rate(genome, world, trials, seed, simulator=sim, goal_radius_mm=goal)

