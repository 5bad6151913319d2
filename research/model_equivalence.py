#!/usr/bin/env python3
"""Do two robot models evolve and test the same? Evidence for world.model: planar.

For each method and seed, runs the same co-evolution config once on each robot model
(world.model wheeled and planar, or the two given by --models), then tests each run's best
controller on both models
(the paper's success rate: 100 test start points x trials), and prints a table:

    python research/model_equivalence.py --methods 2 8 --seeds 0 1 2 \\
        --set generations=20 --set robots.population=30 --set patterns.population=8 \\
        --set evaluation.max_steps=1000 --trials 2 --json equivalence.json

The issue's full check (best controllers of methods 2, 5, 8 within 5 points on both models;
10 seeds of method 2 on each model, means within each other's 95 % intervals) is

    python research/model_equivalence.py --methods 2 5 8 --seeds 0 1 2 3 4 5 6 7 8 9 --trials 10

(hours at the paper's sizes: docs/PERFORMANCE.md projects them). Or, from runs already made, the
finished cells of studies on either model (each best controller tested on both, with the study's
own test seed, so that its own model's rate is the one its success.json records):

    python research/model_equivalence.py --studies studies/paper studies/paper-planar --methods 1 2 \\
        --trials 10 --json docs/equivalence-paper.json
    python research/model_equivalence.py --models wheeled upright --studies studies/paper studies/paper-upright \\
        --methods 2 --trials 10
"""

import json
import math
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from khepmj.cli.common import Parser, json_output, make_parent, refuse_existing, run  # noqa: E402
from khepmj.errors import KhepmjError  # noqa: E402

MODELS = ("wheeled", "planar")  # the two compared unless --models names others
# two-sided 95 % Student t quantiles by degrees of freedom (1..30); beyond, the normal's
T95 = [12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.160, 2.145,
       2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048,
       2.045, 2.042]


def interval95(values: list[float]) -> tuple[float, float, float]:
    """(mean, low, high) of a 95 % t interval of the mean (low = high = mean for one value)."""
    mean = statistics.fmean(values)
    if len(values) < 2:
        return mean, mean, mean
    t = T95[len(values) - 2] if len(values) - 1 <= len(T95) else 1.96
    half = t * statistics.stdev(values) / math.sqrt(len(values))
    return mean, mean - half, mean + half


def evolve(method: int, seed: int, model: str, overrides: list[str], preset: str | None, threads: int | None):
    """The best controller of one run, and the run's wall time."""
    from khepmj import config
    from khepmj.backends.local import LocalBackend
    from khepmj.evolution.coevolution import Evolution, initial_state
    from khepmj.sim.from_config import settings_for
    from khepmj.world.world import World

    cfg, _ = config.load(method, overrides=[*overrides, f"seed={seed}", f"world.model={model}"], preset=preset)
    world = World(cfg.arena, model=model)
    settings = settings_for(cfg)
    backend = LocalBackend(settings, threads, world)
    t0 = time.perf_counter()
    try:
        evolution = Evolution(cfg, world, backend.evaluate)
        state = initial_state(cfg, world)
        while state.generation < cfg.generations:
            state, _ = evolution.step(state)
    finally:
        backend.close()
    return state.best, time.perf_counter() - t0, cfg


def study_cells(folders: list[Path], methods: list[int]):
    """(method, seed, trained model, best genome, config, test seed, recorded rate) of each finished cell."""
    from khepmj import config
    from khepmj.evolution.runs import RunDir
    from khepmj.study.folder import finished_cells, load_definition

    for folder in folders:
        d = load_definition(folder)
        for method, seed, path in finished_cells(folder):
            if method not in methods:
                continue
            run = RunDir.open(path)
            cfg = config.build(run.config(), str(path / "config.yaml"))
            recorded = json.loads((path / "success.json").read_text())["success_rate"]
            yield method, seed, cfg.world.model, run.best_genome(), cfg, d.test_seed, recorded


def test_on(genome, cfg, model: str, trials: int, threads: int | None, seed: int | None = None) -> float:
    from khepmj.sim.protocol import success_rate
    from khepmj.sim.simulator import BatchSimulator
    from khepmj.world.world import World

    ev = cfg.evaluation
    world = World(cfg.arena, model=model)
    with BatchSimulator(world, threads=threads, max_steps=ev.max_steps, goal_radius_mm=ev.goal_radius_mm,
                        noise=ev.noise, occlusion=ev.occlusion) as sim:
        return success_rate(genome, world, trials, seed=cfg.seed if seed is None else seed,
                            simulator=sim)["success_rate"]


def summarise(rows: list[dict], models: tuple[str, str] = MODELS) -> dict:
    """Per method and training model: each test model's mean rate and 95 % interval; and the checks."""
    out = {}
    for method in sorted({r["method"] for r in rows}):
        mine = [r for r in rows if r["method"] == method]
        cell = {}
        for trained in models:
            for tested in models:
                rates = [r[f"rate_on_{tested}"] for r in mine if r["trained_on"] == trained]
                if rates:
                    cell[f"trained_{trained}_tested_{tested}"] = dict(zip(("mean", "low", "high"), interval95(rates)))
        gaps = [abs(r[f"rate_on_{models[0]}"] - r[f"rate_on_{models[1]}"]) for r in mine]
        cell["max_gap_points"] = 100 * max(gaps)
        cell["all_within_5_points"] = bool(max(gaps) <= 0.05)
        own = [cell.get(f"trained_{m}_tested_{m}") for m in models]
        if all(own):
            a, b = own
            cell["means_within_each_others_95_interval"] = bool(b["low"] <= a["mean"] <= b["high"]
                                                                and a["low"] <= b["mean"] <= a["high"])
        out[str(method)] = cell
    return out


def model_pair(names: list[str]) -> tuple[str, str]:
    """--models: two different robot models (khepmj.world.world.ROBOT_MODELS)."""
    from khepmj.world.world import ROBOT_MODELS

    if len(names) != 2 or names[0] == names[1] or not set(names) <= set(ROBOT_MODELS):
        raise KhepmjError(f"--models {' '.join(names)}: give two different robot models of {', '.join(ROBOT_MODELS)}")
    return names[0], names[1]


def main(argv=None) -> int:
    p = Parser(description=__doc__)
    p.add_argument("--methods", type=int, nargs="+", default=[2, 8])
    p.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="config overrides for every run, e.g. generations=20")
    p.add_argument("--preset", help="a config preset (e.g. quick)")
    p.add_argument("--trials", type=int, default=2, help="trials per test start point (paper: 10)")
    p.add_argument("--threads", type=int)
    json_output(p)
    p.add_argument("--models", nargs="+", default=list(MODELS), metavar="MODEL",
                   help="the two robot models compared (default: wheeled planar)")
    p.add_argument("--studies", type=Path, nargs="+", metavar="DIR",
                   help="test the best controllers of these studies' finished cells instead of evolving")
    args = p.parse_args(argv)
    refuse_existing([("--json", args.json)], args.force)  # before the work, not after
    models = model_pair(args.models)
    rows = []
    print(f"{'method':>6} {'seed':>4} {'trained on':>10} {'train s':>8} "
          + " ".join(f"{'on ' + m:>10}" for m in models), flush=True)
    for method, seed, trained, genome, cfg, test_seed, recorded in study_cells(args.studies or [], args.methods):
        if trained not in models:
            raise KhepmjError(f"method {method} seed {seed} was evolved on the {trained} model, not one of "
                              f"--models {' '.join(models)}")
        row = {"method": method, "seed": seed, "trained_on": trained, "train_wall_s": None}
        for tested in models:
            row[f"rate_on_{tested}"] = test_on(genome, cfg, tested, args.trials, args.threads, test_seed)
        if args.trials == 10 and abs(row[f"rate_on_{trained}"] - recorded) > 1e-9:
            raise KhepmjError(f"method {method} seed {seed}: tested again on {trained}, {row[f'rate_on_{trained}']}"
                              f" against its recorded {recorded}: the simulator changed since the study")
        rows.append(row)
        print(f"{method:>6} {seed:>4} {trained:>10} {'':>8} "
              + " ".join(f"{row[f'rate_on_{m}']:>10.3f}" for m in models), flush=True)
    for method in [] if args.studies else args.methods:
        for seed in args.seeds:
            for trained in models:
                genome, wall, cfg = evolve(method, seed, trained, args.overrides, args.preset, args.threads)
                row = {"method": method, "seed": seed, "trained_on": trained, "train_wall_s": wall}
                for tested in models:
                    row[f"rate_on_{tested}"] = test_on(genome, cfg, tested, args.trials, args.threads)
                rows.append(row)
                print(f"{method:>6} {seed:>4} {trained:>10} {wall:>8.1f} "
                      + " ".join(f"{row[f'rate_on_{m}']:>10.3f}" for m in models), flush=True)
    summary = summarise(rows, models)
    for method, cell in summary.items():
        print(f"method {method}: largest gap between the two models' rates of one controller "
              f"{cell['max_gap_points']:.1f} points")
        for key, ci in cell.items():
            if isinstance(ci, dict):
                print(f"  {key:36s} mean {ci['mean']:.3f}  95 % [{ci['low']:.3f}, {ci['high']:.3f}]")
        if "means_within_each_others_95_interval" in cell:
            print(f"  each model's own mean within the other's 95 % interval: "
                  f"{cell['means_within_each_others_95_interval']}")
    if args.json:
        given = vars(args) | {"json": str(args.json), "studies": [str(p) for p in args.studies or []]}
        make_parent(args.json).write_text(json.dumps({"args": given, "rows": rows,
                                         "summary": summary, "date": time.strftime("%Y-%m-%d")}, indent=1))
    return 0


if __name__ == "__main__":
    run(main)
