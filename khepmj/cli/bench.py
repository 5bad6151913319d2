"""Throughput of the evaluator against MuJoCo's own limit, and whole generations at the paper's sizes.

    khepmj bench --json bench.json              # evaluator, both robot models: closed vs open loop
    khepmj bench --generations 5 8 --json g.json   # time generations of methods 5 and 8
    khepmj bench --vector 256 --json v.json        # the Gymnasium vector env against the numpy loop
"""


import json
import platform
import sys
import time

import numpy as np

from khepmj.cli.common import json_output, make_parent, positive_int, refuse_existing
from khepmj.cli.common import parser as cli_parser
from khepmj.world.motion import ROBOT_MODEL_NAMES


def _jobs(world, n, seed=0):
    from khepmj.sim.controller import GENOME_LENGTH
    from khepmj.sim.simulator import Jobs

    rng = np.random.default_rng(seed)
    pts = world.sample_free(rng, n)
    genomes = rng.normal(0, 1, (n, GENOME_LENGTH))
    return genomes, Jobs.make(np.arange(n), pts[:, 0], pts[:, 1], rng.uniform(-np.pi, np.pi, n), np.arange(n))


def record_controls(world, genomes, jobs, steps):
    """Each control step's actuator controls (B, nu) as the evaluator chooses them (the numpy loop, which
    chooses the same as the native one: tests/test_simulator.py)."""
    from khepmj.sim import simulator

    record, apply = [], simulator.LockstepBatch.apply

    def spy(batch, speeds):
        record.append(np.array(batch.world.motor_ctrl(speeds)))
        return apply(batch, speeds)

    simulator.LockstepBatch.apply = spy
    try:
        with simulator.BatchSimulator(world, threads=1, max_steps=steps, goal_radius_mm=1e-9, native=False) as sim:
            sim.evaluate(genomes, jobs)
    finally:
        simulator.LockstepBatch.apply = apply
    return record


def world_before(arena, model):
    """The world as it was before issue 11: MuJoCo's BVH midphase and island discovery on (the native
    loop then reads MuJoCo's rangefinders: native_rays='mujoco')."""
    from khepmj.world.world import SPEED_FLAGS, World

    world = World(arena, model=model)
    world.model.opt.disableflags &= ~SPEED_FLAGS
    return world


def closed_loop(sim, genomes, jobs, cpu=None):
    """The evaluator, timed (its worker processes already started); cpu: a list that gets the rate per
    CPU second of this process (what one core gives when others share the machine)."""
    t, c = time.perf_counter(), time.process_time()
    out = sim.evaluate(genomes, jobs)
    if cpu is not None:
        cpu.append(out.steps.sum() / (time.process_time() - c))
    return out.steps.sum() / (time.perf_counter() - t)


def open_loop(world, jobs, threads, controls, cpu=None):
    """mujoco.rollout of the same robots under the very wheel commands the closed loop chose,
    all steps in one call: the same physics with no Python between steps (MuJoCo's own limit)."""
    import mujoco
    from mujoco import rollout

    from khepmj.world import motion

    m = world.model
    states = world.initial_states(jobs.x_mm, jobs.y_mm, jobs.heading)
    ctrl = np.repeat(np.stack(controls, axis=1), motion.SUBSTEPS, axis=1)
    with rollout.Rollout(nthread=threads if threads > 1 else 0) as r:
        datas = [mujoco.MjData(m) for _ in range(max(threads, 1))]
        t, c = time.perf_counter(), time.process_time()
        r.rollout([m] * len(jobs), datas, states, ctrl)
        if cpu is not None:
            cpu.append(len(jobs) * len(controls) / (time.process_time() - c))
        return len(jobs) * len(controls) / (time.perf_counter() - t)


def physics_only(world, jobs, controls, cpu):
    """The open loop of the native loop's own model (MuJoCo's sensors off, its profiling timers
    quiet, no visual geoms), one thread: the physics alone, what the closed loop adds to it aside."""
    import mujoco

    from khepmj.sim import native

    lib = native.load()
    if lib is None:
        return float("nan")
    m = world.evaluator_model
    mujoco.set_mjcb_time(lib.khepmj_no_time)
    try:
        from mujoco import rollout

        states = world.initial_states(jobs.x_mm, jobs.y_mm, jobs.heading)
        with rollout.Rollout(nthread=0) as r:
            c = time.process_time()
            r.rollout([m] * len(jobs), [mujoco.MjData(m)], states, np.stack(controls, axis=1))
            cpu.append(len(jobs) * len(controls) / (time.process_time() - c))
    finally:
        mujoco.set_mjcb_time(None)
    return cpu[-1]


def naive(world, genomes, jobs, steps):
    """One robot at a time: read sensors, MLP, mj_step, in a Python loop (what one writes first)."""
    import mujoco
    import numpy as np

    from khepmj.sim import controller
    from khepmj.world import motion, noise, sensors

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


def model_bench(args, model, threads, genomes_jobs=None):
    """One robot model: the closed loop on all cores and on one, against its open loop (and, for the
    wheeled model, against the same loop as it was before issue 11, measured in the same run)."""
    import statistics

    from khepmj.sim.simulator import BatchSimulator
    from khepmj.world.world import World

    world = World(args.arena, model=model)
    genomes, jobs = genomes_jobs or _jobs(world, args.batch)
    # the goal radius is ~0 so every robot runs all its steps: the same work as the open loop
    controls = record_controls(world, genomes, jobs, args.steps)
    kw = dict(max_steps=args.steps, goal_radius_mm=1e-9)
    sims = {"closed": BatchSimulator(world, threads=threads, **kw), "closed1": BatchSimulator(world, threads=1, **kw)}
    if args.before:
        old = world_before(args.arena, model)
        sims["before"] = BatchSimulator(old, threads=threads, native_rays="mujoco", **kw)
        sims["before1"] = BatchSimulator(old, threads=1, native_rays="mujoco", **kw)
    reps = {k: [] for k in [*sims, "open", "open1", "closed1_cpu", "before1_cpu", "open1_cpu", "physics1_cpu"]}
    for _ in range(args.repeats):  # interleaved, so machine noise hits all alike
        for name, sim in sims.items():
            reps[name].append(closed_loop(sim, genomes, jobs, reps.get(f"{name}_cpu")))
            if name in ("closed", "closed1"):
                key = "open" if name == "closed" else "open1"
                reps[key].append(open_loop(world, jobs, threads if name == "closed" else 1, controls,
                                           reps.get(f"{key}_cpu")))
        physics_only(world, jobs, controls, reps["physics1_cpu"])
    med = {k: statistics.median(v) if v else float("nan") for k, v in reps.items()}
    res = {"closed_loop_control_steps_per_s": med["closed"], "open_loop_control_steps_per_s": med["open"],
           "ratio_to_open_loop": med["closed"] / med["open"],
           "closed_loop_1_thread_control_steps_per_s": med["closed1"],
           "open_loop_1_thread_control_steps_per_s": med["open1"],
           "ratio_to_open_loop_1_thread": med["closed1"] / med["open1"],
           "thread_scaling": med["closed"] / med["closed1"],
           "open_loop_thread_scaling": med["open"] / med["open1"], "loop": sims["closed"].loop,
           # per CPU second of this process: one core's rate, whatever else runs on the machine
           "closed_loop_1_thread_cpu_control_steps_per_s": med["closed1_cpu"],
           "open_loop_1_thread_cpu_control_steps_per_s": med["open1_cpu"],
           "ratio_to_open_loop_1_thread_cpu": med["closed1_cpu"] / med["open1_cpu"],
           # the physics alone: sensors off, timers quiet (the closed loop's own model)
           "physics_only_1_thread_cpu_control_steps_per_s": med["physics1_cpu"],
           "ratio_to_physics_only_1_thread_cpu": med["closed1_cpu"] / med["physics1_cpu"]}
    if args.before:
        res.update({"before_closed_loop_control_steps_per_s": med["before"],
                    "before_closed_loop_1_thread_control_steps_per_s": med["before1"],
                    "speedup_1_thread_vs_before": med["closed1"] / med["before1"],
                    "before_closed_loop_1_thread_cpu_control_steps_per_s": med["before1_cpu"],
                    "speedup_1_thread_cpu_vs_before": med["closed1_cpu"] / med["before1_cpu"],
                    "speedup_vs_before": med["closed"] / med["before"]})
    return res, world, genomes, jobs


def evaluator_bench(args):
    import os
    import statistics

    import mujoco

    from khepmj.sim.simulator import BatchSimulator

    threads = args.threads or os.cpu_count()
    models = {}
    for model in args.models:
        print(f"model {model} ...", file=sys.stderr, flush=True)
        models[model], world, genomes, jobs = model_bench(args, model, threads)
        if model == args.models[0]:
            default = (world, genomes, jobs)
    world, genomes, jobs = default
    res = dict(models[args.models[0]])
    # the numpy loop and the naive loop, for the first (default) model
    kw = dict(max_steps=args.steps, goal_radius_mm=1e-9)
    with BatchSimulator(world, threads=threads, native=False, **kw) as numpy_sim:
        numpy_sim.evaluate(genomes, jobs.take(slice(0, 200)))  # start its worker processes
        numpy_rate = statistics.median(closed_loop(numpy_sim, genomes, jobs) for _ in range(args.repeats))
    naive_rate = statistics.median(naive(world, genomes, jobs.take(slice(0, 4)), args.steps)
                                   for _ in range(args.repeats)) if world.robot_model == "wheeled" else float("nan")
    res.update({
        "naive_control_steps_per_s": naive_rate,
        "speedup_vs_naive": res["closed_loop_control_steps_per_s"] / naive_rate,
        "numpy_loop_control_steps_per_s": numpy_rate,
        "numpy_loop_ratio_to_open_loop": numpy_rate / res["open_loop_control_steps_per_s"],
        "model": world.robot_model, "models": models,
        "threads": threads, "batch": args.batch, "steps_per_job": args.steps, "repeats": args.repeats,
        "arena": world.arena_path.name, "mujoco_version": mujoco.__version__,
        "python": platform.python_version(), "load_average_after": os.getloadavg(),
    })
    for model, r in models.items():
        print(f"--- model {model}")
        for k, v in r.items():
            print(f"{k:48s} {v:16,.2f}" if isinstance(v, float) else f"{k:48s} {v:>16}")
    print(f"--- model {world.robot_model}: the numpy and naive loops")
    for k in ("numpy_loop_control_steps_per_s", "naive_control_steps_per_s", "speedup_vs_naive",
              "numpy_loop_ratio_to_open_loop"):
        print(f"{k:48s} {res[k]:16,.2f}")
    print(f"load average after the run: {os.getloadavg()}")
    return res


def generation_bench(args):
    """Whole generations of methods at the paper's sizes, projected to 100 generations."""
    import statistics

    from khepmj import config
    from khepmj.backends.local import LocalBackend
    from khepmj.evolution.coevolution import Evolution, initial_state
    from khepmj.sim.from_config import settings_for
    from khepmj.world.world import World

    res = {}
    model = args.models[0]  # the first of --models: the robot the generations run on
    for method in args.methods:
        cfg, _ = config.load(method)
        world = World(args.arena or cfg.arena, model)
        cfg.world.model = model  # the bench's robot, at the config's evaluation settings
        backend = LocalBackend(settings_for(cfg, world.arena_path), args.threads, world)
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
        res[f"method{method}"] = {"model": model, "arena": world.arena_path.name,
                                  "generations_timed": args.generations, "evaluations_per_generation": evals[0],
                                  "median_generation_s": med, "projected_100_generations_min": med * 100 / 60,
                                  "note": "early generations of random controllers: most evaluations run "
                                          "all 2000 steps, the slow end"}
        print(f"method {method}: median {med:.1f} s per generation -> 100 generations in "
              f"{med * 100 / 60:.1f} min")
    return res


def vector_bench(args):
    """khepmj.envs.vector's control steps/s at N robots (random actions, every robot running all its steps, as
    the evaluator's loops are timed here) against the numpy loop's, both on this process's one core."""
    import os
    import statistics

    from khepmj.envs.vector import KheperaVectorEnv
    from khepmj.sim.simulator import BatchSimulator
    from khepmj.world.world import World

    n, steps = args.vector, args.steps
    world = World(args.arena, model=args.models[0])
    genomes, jobs = _jobs(world, n)
    actions = np.random.default_rng(1).integers(0, 4, (steps, n))
    # max_steps past the timed steps: no robot restarts, as none leaves the numpy loop's batch
    vec = KheperaVectorEnv(n, world, max_steps=steps + 1, goal_radius_mm=1e-9)
    reps = {"vector": [], "numpy": [], "vector_cpu": [], "numpy_cpu": []}
    with BatchSimulator(world, threads=1, native=False, max_steps=steps, goal_radius_mm=1e-9) as sim:
        for _ in range(args.repeats):  # interleaved, so machine noise hits both alike
            vec.reset(seed=0)
            t, c = time.perf_counter(), time.process_time()
            for a in actions:
                vec.step(a)
            reps["vector"].append(n * steps / (time.perf_counter() - t))
            reps["vector_cpu"].append(n * steps / (time.process_time() - c))
            reps["numpy"].append(closed_loop(sim, genomes, jobs, reps["numpy_cpu"]))
    med = {k: statistics.median(v) for k, v in reps.items()}
    res = {"robots": n, "steps": steps, "model": world.robot_model, "arena": world.arena_path.name,
           "vector_env_control_steps_per_s": med["vector"], "numpy_loop_control_steps_per_s": med["numpy"],
           "ratio_to_numpy_loop": med["vector"] / med["numpy"],
           "vector_env_cpu_control_steps_per_s": med["vector_cpu"],
           "numpy_loop_cpu_control_steps_per_s": med["numpy_cpu"],
           "ratio_to_numpy_loop_cpu": med["vector_cpu"] / med["numpy_cpu"], "repeats": args.repeats,
           "load_average_after": os.getloadavg()}
    for k, v in res.items():
        print(f"{k:48s} {v:16,.2f}" if isinstance(v, float) else f"{k:48s} {v}")
    return res


def main(argv=None):
    p = cli_parser("bench", __doc__)
    json_output(p)
    p.add_argument("--arena", default=None)
    p.add_argument("--batch", type=positive_int, default=600, help="robots per batch")
    p.add_argument("--steps", type=positive_int, default=300, help="control steps per job")
    p.add_argument("--threads", type=positive_int, help="cores (default: all)")
    p.add_argument("--repeats", type=positive_int, default=3, help="timings of each loop (the median is kept)")
    p.add_argument("--models", nargs="+", default=["wheeled", "planar"], choices=ROBOT_MODEL_NAMES,
                   help="robot models to time (the first also gets the numpy and naive loops)")
    p.add_argument("--no-before", dest="before", action="store_false",
                   help="skip timing the loop as it was before issue 11 (MuJoCo's rangefinders, midphase, islands)")
    p.add_argument("--generations", type=positive_int, nargs="+", metavar=("G", "METHOD"),
                   help="time G generations of each METHOD at the paper's sizes")
    p.add_argument("--vector", type=positive_int, metavar="N", help="time the Gymnasium vector env of N robots instead")
    args = p.parse_args(argv)
    refuse_existing([("--json", args.json)], args.force)  # before minutes of timing, not after
    check_inputs(args)
    if args.vector:
        res = vector_bench(args)
    elif args.generations:
        args.methods = args.generations[1:] or [5, 8]
        args.generations = args.generations[0]
        res = generation_bench(args)
    else:
        res = evaluator_bench(args)
    res["date"] = time.strftime("%Y-%m-%d")
    if args.json:
        make_parent(args.json).write_text(json.dumps(res, indent=1))
    return 0


def check_inputs(args) -> None:
    """What argparse cannot check, before the first line of output: the methods of --generations and the
    arena (a bad one would fail after "model wheeled ..." was printed)."""
    from khepmj import config
    from khepmj.errors import KhepmjError
    from khepmj.world.world import World

    for method in (args.generations or [])[1:]:
        try:
            config.method_file(method)
        except KhepmjError as exc:
            raise KhepmjError(f"--generations {' '.join(map(str, args.generations))}: {exc}") from None
    if args.arena is not None:
        World(args.arena, model=args.models[0])

