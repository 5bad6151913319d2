#!/usr/bin/env python3
"""Control (environment) steps an evolution run took, counted by replaying it, and its best at step marks.

    python research/env_steps.py studies/paper-planar/m2-s0 --marks 5M 20M --json m2-s0-steps.json

log.csv records evaluations, not steps (a robot that reaches the lamp stops early), so the run
is replayed from its config.yaml (same seed and config, same numbers: ARCHITECTURE.md) with
every Outcomes' steps summed; each replayed generation's best_fitness must equal the logged one,
or the replay stops with an error. At each mark, the best controller of the first generation
whose cumulative steps reach it is scored with the paper's test (100 starts x 10 trials). The
run folder is only read.
"""

import csv
import json
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from khepmj.cli.common import Parser, json_output, make_parent, refuse_existing, run  # noqa: E402
from khepmj.errors import KhepmjError  # noqa: E402
from khepmj.world.motion import ROBOT_MODEL_NAMES  # noqa: E402


def main(argv=None):
    p = Parser(description=__doc__)
    p.add_argument("run", type=Path, help="a run (or study cell) folder with config.yaml and log.csv")
    p.add_argument("--marks", nargs="*", default=["5M", "20M"], help="environment-step marks to score the best at")
    p.add_argument("--trials", type=int, default=10)
    p.add_argument("--threads", type=int)
    p.add_argument("--model", choices=ROBOT_MODEL_NAMES, help="robot model (default: the config's world.model)")
    p.add_argument("--generations", type=int, help="replay this many (default: the config's, or until the marks)")
    json_output(p)
    args = p.parse_args(argv)
    refuse_existing([("--json", args.json)], args.force)  # before the work, not after

    from khepmj import config
    from khepmj.backends.local import LocalBackend
    from khepmj.cli.rl import env_steps
    from khepmj.evolution.coevolution import Evolution, initial_state
    from khepmj.sim.from_config import settings_for
    from khepmj.sim.protocol import success_rate
    from khepmj.world.world import World

    marks = sorted(env_steps(m) for m in args.marks)
    cfg_path, log_path = args.run / "config.yaml", args.run / "log.csv"
    if not cfg_path.is_file():
        raise KhepmjError(f"{cfg_path}: not found (give a run folder)")
    cfg, _ = config.load(config_file=cfg_path)
    # generations the log holds are checked; a run still going (or a bare config) replays on unchecked
    logged = list(csv.DictReader(log_path.open())) if log_path.is_file() else []
    generations = args.generations or cfg.generations
    world = World(cfg.arena, model=args.model or cfg.world.model)
    cfg.world.model = world.robot_model
    settings = settings_for(cfg, world.arena_path)
    backend = LocalBackend(settings, args.threads, world)
    counted = {"steps": 0}

    def counting(genomes, jobs):
        out = backend.evaluate(genomes, jobs)
        counted["steps"] += int(out.steps.sum())
        return out

    evo, state = Evolution(cfg, world, counting), initial_state(cfg, world)
    per_generation, at_marks, t0 = [], [], time.perf_counter()
    for g in range(generations):
        if not marks and g >= len(logged):
            break
        state, gen = evo.step(state)
        row = logged[g] if g < len(logged) else {"generation": g, "best_fitness": gen.row["best_fitness"]}
        if repr(float(gen.row["best_fitness"])) != repr(float(row["best_fitness"])):
            raise KhepmjError(f"{log_path}: generation {row['generation']} replays to best_fitness "
                              f"{gen.row['best_fitness']!r}, the log says {row['best_fitness']}: not this code's run")
        per_generation.append(counted["steps"])
        while marks and counted["steps"] >= marks[0]:
            score = success_rate(state.best, world, args.trials, 0, evaluate=backend.evaluate)
            at_marks.append({"mark": marks.pop(0), "generation": int(row["generation"]),
                             "env_steps": counted["steps"], "success_rate": score["success_rate"]})
            print(f"{at_marks[-1]}", flush=True)
    backend.close()
    res = {"run": str(args.run), "method": cfg.method, "seed": cfg.seed, "model": world.robot_model,
           "generations": len(per_generation), "generations_checked_against_log": min(len(logged), len(per_generation)),
           "env_steps_total": counted["steps"], "at_marks": at_marks,
           "marks_not_reached": marks, "env_steps_per_generation_cumulative": per_generation,
           "replay_seconds": round(time.perf_counter() - t0, 1), "date": time.strftime("%Y-%m-%d")}
    print(f"{args.run}: {len(per_generation)} generations, {counted['steps']:,} control steps; "
          f"marks not reached: {marks}")
    if args.json:
        make_parent(args.json).write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    run(main)
