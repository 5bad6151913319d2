#!/usr/bin/env python3
"""Throughput of the evaluator against MuJoCo's own limit, and whole generations at the paper's sizes.

    python scripts/bench.py --json bench.json            # evaluator: closed vs open loop vs naive
    python scripts/bench.py --generations 5 8 --json g.json   # time generations of methods 5 and 8
"""

import argparse
import json
import platform
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402

from khepmj.cli import run  # noqa: E402


def _jobs(world, n, seed=0):
    from khepmj.controller import GENOME_LENGTH
    from khepmj.simulator import Jobs

    rng = np.random.default_rng(seed)
    pts = world.sample_free(rng, n)
    genomes = rng.normal(0, 1, (n, GENOME_LENGTH))
    return genomes, Jobs.make(np.arange(n), pts[:, 0], pts[:, 1], rng.uniform(-np.pi, np.pi, n), np.arange(n))


def record_controls(world, genomes, jobs, steps):
    """Each control step's wheel commands (B, 2) as the evaluator chooses them (the numpy loop, which
    chooses the same as the native one: tests/test_simulator.py)."""
    from khepmj import simulator

    record, apply = [], simulator.LockstepBatch.apply

    def spy(batch, speeds):
        record.append(np.array(speeds))
        return apply(batch, speeds)

    simulator.LockstepBatch.apply = spy
    try:
        with simulator.BatchSimulator(world, threads=1, max_steps=steps, goal_radius_mm=1e-9, native=False) as sim:
            sim.evaluate(genomes, jobs)
    finally:
        simulator.LockstepBatch.apply = apply
    return record


def closed_loop(sim, genomes, jobs):
    """The evaluator, timed (its worker processes already started)."""
    t = time.perf_counter()
    out = sim.evaluate(genomes, jobs)
    return out.steps.sum() / (time.perf_counter() - t)


def open_loop(world, jobs, threads, controls):
    """mujoco.rollout of the same robots under the very wheel commands the closed loop chose,
    all steps in one call: the same physics with no Python between steps (MuJoCo's own limit)."""
    import mujoco
    from mujoco import rollout

    from khepmj import motion

    m = world.model
    states = world.initial_states(jobs.x_mm, jobs.y_mm, jobs.heading)
    ctrl = np.repeat(np.stack(controls, axis=1), motion.SUBSTEPS, axis=1)
    with rollout.Rollout(nthread=threads if threads > 1 else 0) as r:
        datas = [mujoco.MjData(m) for _ in range(max(threads, 1))]
        t = time.perf_counter()
        r.rollout([m] * len(jobs), datas, states, ctrl)
        return len(jobs) * len(controls) / (time.perf_counter() - t)


def naive(world, genomes, jobs, steps):
    """One robot at a time: read sensors, MLP, mj_step, in a Python loop (what one writes first)."""
    import mujoco
    import numpy as np

    from khepmj import controller, motion, noise, sensors

    m = world.model
    d = mujoco.MjData(m)
    states = world.initial_states(jobs.x_mm, jobs.y_mm, jobs.heading)
    q = world.qpos_offset + world.base_qpos
    w_in, w_out = controller.split(genomes)
    total, t = 0, time.perf_counter()
    for i in range(len(jobs)):
        mujoco.mj_setState(m, d, states[i], world.state_spec)
        mujoco.mj_forward(m, d)
        key = noise.job_keys(jobs.noise_seed[i:i + 1])
        for s in range(steps):
            x, y = np.array([d.qpos[q - 1] * 1000]), np.array([d.qpos[q] * 1000])
            w, _, _, z = d.qpos[q + 2:q + 6]
            h = np.array([2 * np.arctan2(z, w)])
            ir, light, mu = sensors.read(d.sensordata[world.rangefinder_adr][None], x, y, h, world, key,
                                         np.array([s]))
            out = controller.outputs(w_in[i:i + 1], w_out[i:i + 1], controller.inputs(ir, light))
            d.ctrl[:] = controller.wheel_speeds(controller.actions(out), mu)[0]
            for _ in range(motion.SUBSTEPS):
                mujoco.mj_step(m, d)
            total += 1
    return total / (time.perf_counter() - t)


def evaluator_bench(args):
    import os
    import statistics

    import mujoco

    from khepmj.world import World

    world = World(args.arena)
    threads = args.threads or os.cpu_count()
    genomes, jobs = _jobs(world, args.batch)
    reps = {"closed": [], "closed1": [], "open": [], "open1": [], "numpy": []}
    from khepmj.simulator import BatchSimulator

    # the goal radius is ~0 so every robot runs all its steps: the same work as the open loop
    controls = record_controls(world, genomes, jobs, args.steps)
    kw = dict(max_steps=args.steps, goal_radius_mm=1e-9)
    sims = {"closed": BatchSimulator(world, threads=threads, **kw), "closed1": BatchSimulator(world, threads=1, **kw),
            "numpy": BatchSimulator(world, threads=threads, native=False, **kw)}
    sims["numpy"].evaluate(genomes, jobs.take(slice(0, 200)))  # start its worker processes
    for _ in range(args.repeats):  # interleaved, so machine noise hits all alike
        reps["closed"].append(closed_loop(sims["closed"], genomes, jobs))
        reps["open"].append(open_loop(world, jobs, threads, controls))
        reps["closed1"].append(closed_loop(sims["closed1"], genomes, jobs))
        reps["open1"].append(open_loop(world, jobs, 1, controls))
        reps["numpy"].append(closed_loop(sims["numpy"], genomes, jobs))
    loop = sims["closed"].loop
    for sim in sims.values():
        sim.close()
    small = jobs.take(slice(0, 4))
    naive_rate = statistics.median(naive(world, genomes, small, args.steps) for _ in range(args.repeats))
    med = {k: statistics.median(v) for k, v in reps.items()}
    res = {
        "closed_loop_control_steps_per_s": med["closed"],
        "open_loop_control_steps_per_s": med["open"],
        "ratio_to_open_loop": med["closed"] / med["open"],
        "naive_control_steps_per_s": naive_rate,
        "speedup_vs_naive": med["closed"] / naive_rate,
        "closed_loop_1_thread_control_steps_per_s": med["closed1"],
        "thread_scaling": med["closed"] / med["closed1"],
        # what the machine itself gives: MuJoCo's open loop on all threads over one
        "open_loop_thread_scaling": med["open"] / med["open1"],
        "loop": loop,
        "numpy_loop_control_steps_per_s": med["numpy"],
        "numpy_loop_ratio_to_open_loop": med["numpy"] / med["open"],
        "threads": threads, "batch": args.batch, "steps_per_job": args.steps, "repeats": args.repeats,
        "arena": world.arena_path.name, "mujoco_version": mujoco.__version__,
        "python": platform.python_version(),
    }
    print(f"{'what':44s} {'control steps/s':>16s}")
    for k in ("closed_loop_control_steps_per_s", "open_loop_control_steps_per_s",
              "closed_loop_1_thread_control_steps_per_s", "numpy_loop_control_steps_per_s",
              "naive_control_steps_per_s"):
        print(f"{k:44s} {res[k]:16,.0f}")
    print(f"{'loop':44s} {loop:>16s}")
    for k in ("ratio_to_open_loop", "speedup_vs_naive", "thread_scaling", "open_loop_thread_scaling",
              "numpy_loop_ratio_to_open_loop"):
        print(f"{k:44s} {res[k]:16.2f}")
    return res


def generation_bench(args):
    """Whole generations of methods at the paper's sizes, projected to 100 generations."""
    import statistics

    from khepmj import config
    from khepmj.backends import LocalBackend, SimulatorSettings
    from khepmj.coevolution import Evolution, initial_state
    from khepmj.world import World

    res = {}
    for method in args.methods:
        cfg, _ = config.load(method)
        world = World(args.arena or cfg.arena)
        ev = cfg.evaluation
        backend = LocalBackend(SimulatorSettings(str(world.arena_path), ev.max_steps), args.threads, world)
        evo = Evolution(cfg, world, backend.evaluate)
        state = initial_state(cfg, world)
        times, evals = [], []
        for _ in range(args.generations):
            state, gen = evo.step(state)
            times.append(gen.row["wall_seconds"])
            evals.append(gen.row["evaluations"])
            print(f"method {method} generation {gen.row['generation']}: {gen.row['evaluations']} evaluations, "
                  f"{gen.row['wall_seconds']:.1f} s, reached {gen.row['reached_fraction']:.2f}", flush=True)
        backend.close()
        med = statistics.median(times)
        res[f"method{method}"] = {"generations_timed": args.generations, "evaluations_per_generation": evals[0],
                                  "median_generation_s": med, "projected_100_generations_min": med * 100 / 60,
                                  "note": "early generations of random controllers: most evaluations run "
                                          "all 2000 steps, the slow end"}
        print(f"method {method}: median {med:.1f} s per generation -> 100 generations in "
              f"{med * 100 / 60:.1f} min")
    return res


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--json", type=Path)
    p.add_argument("--arena", default=None)
    p.add_argument("--batch", type=int, default=600)
    p.add_argument("--steps", type=int, default=300, help="control steps per job")
    p.add_argument("--threads", type=int)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--generations", type=int, nargs="+", metavar=("G", "METHOD"),
                   help="time G generations of each METHOD at the paper's sizes")
    args = p.parse_args()
    if args.generations:
        args.methods = args.generations[1:] or [5, 8]
        args.generations = args.generations[0]
        res = generation_bench(args)
    else:
        res = evaluator_bench(args)
    res["date"] = time.strftime("%Y-%m-%d")
    if args.json:
        args.json.write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    run(main)
