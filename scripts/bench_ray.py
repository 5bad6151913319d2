#!/usr/bin/env python3
"""What Ray costs: one generation's jobs on the in-process backend and on local Ray actors.

    python scripts/bench_ray.py --json ray.json                 # 660 jobs, 1000 steps, 5 repeats
    python scripts/bench_ray.py --jobs 6000 --steps 2000 --repeats 3

Both backends get the same genomes and jobs, repeats interleaved, and must return the same
Outcomes bit for bit. Throughput is control steps actually run per second of wall time.
"""

import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

from khepmj.cli import common as cli


def workload(world, n_jobs: int, n_genomes: int, seed: int):
    """A generation's worth of jobs of random controllers from random free starts."""
    import numpy as np

    from khepmj.sim.controller import GENOME_LENGTH
    from khepmj.sim.simulator import Jobs

    rng = np.random.default_rng(seed)
    pts = world.sample_free(rng, n_jobs)
    genomes = rng.normal(0, 1, (n_genomes, GENOME_LENGTH))
    jobs = Jobs.make(np.arange(n_jobs) % n_genomes, pts[:, 0], pts[:, 1], rng.uniform(-np.pi, np.pi, n_jobs),
                     rng.integers(0, 2**62, n_jobs))
    return genomes, jobs


def timed(backend, genomes, jobs):
    t = time.perf_counter()
    out = backend.evaluate(genomes, jobs)
    return time.perf_counter() - t, out


def same(a, b) -> bool:
    import numpy as np

    return bool(np.array_equal(a.final_distance_mm, b.final_distance_mm) and np.array_equal(a.steps, b.steps)
                and np.array_equal(a.reached, b.reached))


def small_batch_rate(world, genomes, jobs, batch: int, steps: int) -> float:
    """One thread's control steps per second on a batch of `batch` jobs (a chunk on a big cluster)."""
    from khepmj.sim.simulator import BatchSimulator

    with BatchSimulator(world, threads=1, max_steps=steps) as sim:
        part = jobs.take(slice(0, batch))
        t = time.perf_counter()
        out = sim.evaluate(genomes, part)
        return float(out.steps.sum() / (time.perf_counter() - t))


def main() -> int:
    p = cli.Parser(description=__doc__)
    p.add_argument("--arena", default="paper")
    p.add_argument("--jobs", type=int, default=660, help="jobs per generation (660: methods 6-8)")
    p.add_argument("--genomes", type=int, default=100)
    p.add_argument("--steps", type=int, default=1000, help="max control steps per job")
    p.add_argument("--repeats", type=int, default=5)
    p.add_argument("--threads", type=int, default=os.cpu_count(), help="in-process backend threads")
    p.add_argument("--actors", type=int, help="Ray actors (default: CPUs / threads per actor)")
    p.add_argument("--threads-per-actor", type=int, default=1)
    p.add_argument("--chunks-per-actor", type=int, help="default: khepmj.backends.ray.CHUNKS_PER_ACTOR")
    p.add_argument("--chunk-sizes", type=int, nargs="*", default=[16, 47],
                   help="also time one thread on batches this small (6000 jobs on 128 actors: 47, 16)")
    p.add_argument("--seed", type=int, default=0)
    cli.json_output(p, "write the figures here")
    args = p.parse_args()
    cli.refuse_existing([("--json", args.json)], args.force)  # before Ray starts, not after the timing

    import mujoco
    import numpy as np
    import ray

    from khepmj.backends.local import LocalBackend, SimulatorSettings
    from khepmj.backends.ray import CHUNKS_PER_ACTOR, RayBackend
    from khepmj.world.world import World

    world = World(args.arena)
    settings = SimulatorSettings(args.arena, max_steps=args.steps)
    genomes, jobs = workload(world, args.jobs, args.genomes, args.seed)
    chunks = args.chunks_per_actor or CHUNKS_PER_ACTOR
    local = LocalBackend(settings, threads=args.threads, world=world)
    t = time.perf_counter()
    remote = RayBackend(settings, threads_per_actor=args.threads_per_actor, num_actors=args.actors,
                        chunks_per_actor=chunks)
    ray_start_s = time.perf_counter() - t
    try:
        first = {"local": timed(local, genomes, jobs)[0], "ray": timed(remote, genomes, jobs)[0]}  # warm-up
        times = {"local": [], "ray": []}
        for i in range(args.repeats):
            order = ("local", "ray") if i % 2 == 0 else ("ray", "local")  # machine noise hits both alike
            outs = {}
            for name in order:
                dt, outs[name] = timed(local if name == "local" else remote, genomes, jobs)
                times[name].append(dt)
            if not same(outs["local"], outs["ray"]):
                print("error: Ray and in-process backends gave different outcomes", file=sys.stderr)
                return 1
            print(f"repeat {i + 1}/{args.repeats}: in-process {times['local'][-1]:.2f} s, "
                  f"ray {times['ray'][-1]:.2f} s", flush=True)
        n_actors = remote.num_actors
    finally:
        remote.close()
        local.close()
    control_steps = int(outs["local"].steps.sum())
    med = {k: statistics.median(v) for k, v in times.items()}
    rate = {k: control_steps / v for k, v in med.items()}
    chunk = max(1, round(args.jobs / (n_actors * chunks)))
    res = {
        "date": time.strftime("%Y-%m-%d"),
        "command": " ".join([Path(sys.argv[0]).name, *sys.argv[1:]]),
        "jobs": args.jobs, "genomes": args.genomes, "max_steps": args.steps, "arena": args.arena,
        "control_steps_per_generation": control_steps,
        "mean_steps_per_job": control_steps / args.jobs,
        "repeats": args.repeats,
        "in_process_threads": args.threads,
        "ray_actors": n_actors, "ray_threads_per_actor": args.threads_per_actor,
        "ray_chunks_per_actor": chunks,
        "ray_start_s": ray_start_s,
        "first_call_s": first,
        "median_s": med,
        "all_s": times,
        "control_steps_per_s": rate,
        "ray_over_in_process_throughput": rate["ray"] / rate["local"],
        "per_core_control_steps_per_s": rate["ray"] / (n_actors * args.threads_per_actor),
        "one_thread_control_steps_per_s_by_batch": {
            str(b): small_batch_rate(world, genomes, jobs, b, args.steps)
            for b in sorted({chunk, *args.chunk_sizes}) if b <= args.jobs},
        "bit_identical": True,
        "cpus": os.cpu_count(), "python": platform.python_version(), "mujoco": mujoco.__version__,
        "ray": ray.__version__, "numpy": np.__version__, "machine": platform.machine(),
    }
    print(f"{control_steps:,} control steps per generation ({args.jobs} jobs, max {args.steps} steps)")
    print(f"local backend, {args.threads} cores: median {med['local']:.2f} s = {rate['local']:,.0f} steps/s")
    print(f"ray, {n_actors} actors x {args.threads_per_actor} thread(s), {chunks} chunks/actor: "
          f"median {med['ray']:.2f} s = {rate['ray']:,.0f} steps/s")
    print(f"ray / in-process throughput: {res['ray_over_in_process_throughput']:.3f} "
          f"(ray start {ray_start_s:.1f} s, outcomes bit-identical)")
    for b, r in res["one_thread_control_steps_per_s_by_batch"].items():
        print(f"one thread, batch of {b} jobs: {r:,.0f} steps/s")
    if args.json:
        cli.make_parent(args.json).write_text(json.dumps(res, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    cli.run(main)
