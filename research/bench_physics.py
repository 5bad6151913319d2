#!/usr/bin/env python3
"""What single changes to the model's options cost or save, and whether they are exact.

MuJoCo's open loop (one `mujoco.rollout` call on one thread) of the evaluator's robots
under the very controls the closed loop chose (khepmj/cli/bench.py's record_controls), once
per variant, interleaved over repeats; a variant is exact when every final state equals
the reference's bit for bit. The reference is the model as it was before issue 11
(midphase and island discovery on); `speed` is World's exact set (SPEED_FLAGS); `quiet`
MuJoCo's profiling timers on a clock that reads nothing; `novisual` the model without the
robot's massless visual geoms (with `nosensor`, what the native loop runs).

    python research/bench_physics.py                       # the wheeled model, every variant
    python research/bench_physics.py --model planar base speed speed+nosensor speed+nocontact
"""

import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from khepmj.cli.common import Parser, run  # noqa: E402

D = mujoco.mjtDisableBit
FLAGS = {"nosensor": D.mjDSBL_SENSOR, "nomidphase": D.mjDSBL_MIDPHASE, "noisland": D.mjDSBL_ISLAND,
         "nospring": D.mjDSBL_SPRING, "nodamper": D.mjDSBL_DAMPER, "noclamp": D.mjDSBL_CLAMPCTRL,
         "nocontact": D.mjDSBL_CONTACT, "noeq": D.mjDSBL_EQUALITY}
VARIANTS = ["base", "speed", "nosensor", "nomidphase", "noisland", "quiet", "novisual", "dense", "iter3", "euler",
            "filter", "nocaster", "elliptic", "cg", "tol", "nospring+nodamper", "noclamp", "speed+nosensor",
            "speed+nosensor+quiet", "speed+nosensor+quiet+novisual",
            "speed+nosensor+quiet+novisual+euler+filter+nocaster"]


def variant(world, name: str) -> mujoco.MjModel:
    from khepmj.world.world import SPEED_FLAGS, VISUAL_ONLY, _compose

    root = world.mjcf_root
    if "novisual" in name.split("+"):
        root = _compose(world.arena_path, world.robot_model, drop=VISUAL_ONLY[world.robot_model])
    m = mujoco.MjModel.from_xml_string(root.to_xml_string(), root.get_assets())
    m.opt.timestep, m.opt.integrator = world.model.opt.timestep, world.model.opt.integrator
    m.opt.disableflags = world.model.opt.disableflags & ~SPEED_FLAGS
    for part in name.split("+"):
        if part == "base":
            pass
        elif part == "speed":
            m.opt.disableflags |= SPEED_FLAGS
        elif part in FLAGS:
            m.opt.disableflags |= int(FLAGS[part])
        elif part == "dense":
            m.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
        elif part == "iter3":
            m.opt.iterations = 3
        elif part == "euler":
            m.opt.integrator = mujoco.mjtIntegrator.mjINT_EULER
        elif part == "elliptic":
            m.opt.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
        elif part == "cg":
            m.opt.solver = mujoco.mjtSolver.mjSOL_CG
        elif part == "tol":
            m.opt.tolerance = 1e-6
        elif part == "quiet":  # MuJoCo's profiling timers on a clock that reads nothing (set per rollout)
            pass
        elif part == "novisual":  # without the robot's massless visual geoms (World.evaluator_model's way)
            pass
        elif part == "nocaster":  # the casters collide with nothing
            for g in range(m.ngeom):
                if "caster" in m.geom(g).name:
                    m.geom_contype[g], m.geom_conaffinity[g] = 0, 0
        elif part == "filter":  # wheels and casters touch only the floor (bit 2), the chassis only walls
            for g in range(m.ngeom):
                n = m.geom(g).name
                if ("wheel" in n and "visual" not in n) or "caster" in n:
                    m.geom_contype[g], m.geom_conaffinity[g] = 2, 2
        else:
            raise SystemExit(f"unknown variant part {part!r} (accepted: base, speed, {', '.join(FLAGS)}, dense, "
                             "iter3, euler, elliptic, cg, tol, filter, nocaster, quiet, novisual)")
    return m


def main() -> int:
    from mujoco import rollout

    from khepmj.cli import bench
    from khepmj.world.world import World

    p = Parser(description=__doc__)
    p.add_argument("variants", nargs="*", default=VARIANTS, help="'+'-joined parts")
    p.add_argument("--model", default="wheeled", choices=["wheeled", "planar"])
    p.add_argument("--batch", type=int, default=200)
    p.add_argument("--steps", type=int, default=300)
    p.add_argument("--repeats", type=int, default=5)
    args = p.parse_args()
    world = World("paper", model=args.model)
    genomes, jobs = bench._jobs(world, args.batch)
    ctrl = np.stack(bench.record_controls(world, genomes, jobs, args.steps), axis=1)
    s0 = world.initial_states(jobs.x_mm, jobs.y_mm, jobs.heading)
    models = {n: variant(world, n) for n in dict.fromkeys(["base", *args.variants])}
    times, finals = {n: [] for n in models}, {}
    from khepmj.sim import native

    lib = native.load()
    with rollout.Rollout(nthread=0) as r:
        for _ in range(args.repeats):
            for n, m in models.items():
                quiet = "quiet" in n.split("+")
                if quiet and lib is None:
                    raise SystemExit("the 'quiet' variant needs the native library (a C compiler)")
                mujoco.set_mjcb_time(lib.khepmj_no_time if quiet else None)
                t = time.process_time()  # CPU time: others' load on the machine counts less
                states, _ = r.rollout([m] * len(s0), [mujoco.MjData(m)], s0, ctrl)
                times[n].append((time.process_time() - t) / ctrl.size * ctrl.shape[-1] * 1e6)
                finals[n] = states[:, -1]
                mujoco.set_mjcb_time(None)
    base = statistics.median(times["base"])
    print(f"{args.model} model, {args.batch} robots x {args.steps} steps, 1 thread, CPU time, median of {args.repeats}")
    for n in models:
        med = statistics.median(times[n])
        dev = np.abs(finals[n][:, 1:3] - finals["base"][:, 1:3]).max() * 1000
        print(f"{n:28s} {med:6.2f} us per robot-step  x{base / med:5.2f}  "
              f"exact {bool(np.array_equal(finals[n], finals['base']))!s:5s}  largest x, y change {dev:.3g} mm")
    return 0


if __name__ == "__main__":
    run(main)
