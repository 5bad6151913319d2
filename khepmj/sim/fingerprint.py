"""What simulated a run, as behaviour: a hash of the outcomes of a fixed set of probe jobs.

Two checkouts, machines or builds that give the same fingerprint give the same outcomes
for these jobs, and almost surely for every job; a change of the model, the arena, the
sensors, the controller or the evaluation settings changes it. The probe jobs are fixed
(genomes, starts and noise seeds from fixed seeds), so the answer depends neither on the
thread count nor on which of the evaluator's two loops runs (they are bit-identical).
"""

import hashlib

import numpy as np

from khepmj.sim.controller import GENOME_LENGTH
from khepmj.sim.simulator import BatchSimulator, Jobs
from khepmj.world.world import World

PROBE_SEED = 20261213
PROBE_GENOMES = 6
PROBE_STARTS = 24       # from the world's free space
PROBE_NEAR_GOAL = 8     # free starts within 200 mm of the lamp, so that some probes reach it
PROBE_MAX_STEPS = 300   # at most: a few hundred steps tell the simulation apart
NEAR_GOAL_MM = 200.0


def of_run(world: World, cfg) -> str:
    """The fingerprint of `world` under a run's config (khepmj.config.Config): its evaluation settings and threads."""
    e = cfg.evaluation
    return fingerprint(world, e.max_steps, e.goal_radius_mm, e.noise, e.occlusion, threads=cfg.run.threads)


def probe_jobs(world: World) -> tuple[np.ndarray, Jobs]:
    """The fixed genomes and jobs (every genome from every start) the fingerprint evaluates."""
    rng = np.random.default_rng(np.random.SeedSequence([PROBE_SEED, 1]))
    genomes = rng.normal(0.0, 1.0, (PROBE_GENOMES, GENOME_LENGTH))
    starts = world.sample_free(rng, PROBE_STARTS)
    cells = world.free_cells()
    near = cells[np.hypot(*(cells - world.goal_mm).T) < NEAR_GOAL_MM]
    if len(near):
        starts = np.concatenate([starts, near[rng.integers(0, len(near), PROBE_NEAR_GOAL)]])
    heading = rng.uniform(-np.pi, np.pi, len(starts))
    g, s = np.divmod(np.arange(PROBE_GENOMES * len(starts)), len(starts))
    seeds = np.arange(len(g), dtype=np.uint64) * np.uint64(0x9E3779B97F4A7C15) + np.uint64(PROBE_SEED)
    return genomes, Jobs.make(g, starts[s, 0], starts[s, 1], heading[s], seeds)


def fingerprint(world: World, max_steps: int = 2000, goal_radius_mm: float = 50.0, noise: bool = True,
                occlusion: bool = False, threads: int | None = None, native: bool | None = None) -> str:
    """sha256 (first 16 hex digits) of the evaluation settings and the probe jobs' outcomes
    (final distance bits, steps, reached), simulated with those settings for min(max_steps, 300) steps."""
    genomes, jobs = probe_jobs(world)
    sim = BatchSimulator(world, threads=threads, max_steps=min(int(max_steps), PROBE_MAX_STEPS),
                         goal_radius_mm=goal_radius_mm, noise=noise, occlusion=occlusion, native=native)
    try:
        out = sim.evaluate(genomes, jobs)
    finally:
        sim.close()
    h = hashlib.sha256()
    h.update(f"max_steps={int(max_steps)} goal_radius_mm={float(goal_radius_mm)!r} noise={bool(noise)} "
             f"occlusion={bool(occlusion)}\n".encode())
    h.update(np.ascontiguousarray(out.final_distance_mm, dtype="<f8").tobytes())
    h.update(np.ascontiguousarray(out.steps, dtype="<i8").tobytes())
    h.update(np.ascontiguousarray(out.reached, dtype="u1").tobytes())
    return h.hexdigest()[:16]
