"""Distil a run's evolved MLP into a readable decision tree over the 16 sensor readings.

  khepmj explain studies/paper/m2-s2                # smallest depth within 5 points of the MLP
  khepmj explain runs/NAME/best.npz --depth 4 --out explain/m2-d4

SOURCE is a run folder (best.npz, and config.yaml for the arena, robot model and evaluation)
or a controller .npz (key 'genome'). Without --depth the depths 1, 2, ... --max-depth are
tried in turn and the first whose tree's success rate (the paper's test, --trials x 100
starts) lies within 5 points of the MLP's is kept. Writes into --out: rules.txt, tree.npz,
fidelity.json and rules.png (needs the extra: pip install -e ".[explain]").
"""


import json
import time
from pathlib import Path

from khepmj.cli.common import non_negative_int, positive_int, refuse_under_file
from khepmj.cli.common import parser as cli_parser
from khepmj.world.motion import ROBOT_MODEL_NAMES


def parse_args(argv=None):
    p = cli_parser("explain", __doc__)
    p.add_argument("source", type=Path, help="a run folder holding best.npz, or a controller .npz")
    p.add_argument("--depth", type=int, help="the tree's depth (default: the smallest that matches the MLP)")
    p.add_argument("--max-depth", type=int, default=10, help="the deepest tree the search tries")
    p.add_argument("--out", type=Path, help="output folder (default explain/<source name>); must be new or empty")
    p.add_argument("--rounds", type=int, default=6, help="DAgger rounds after the MLP's own episodes")
    p.add_argument("--random-starts", type=int, default=100, help="random free starts per round (beside the 100 "
                   "test starts)")
    p.add_argument("--trials", type=int, default=10, help="trials per test start for the success rates (paper: 10)")
    p.add_argument("--seed", type=non_negative_int, default=0,
                   help="noise seed of the test; the training episodes' seeds "
                   "derive from it")
    p.add_argument("--arena", help="arena file or name (default: the run's)")
    p.add_argument("--model", choices=ROBOT_MODEL_NAMES, help="robot model (default: the run's world.model)")
    p.add_argument("--threads", type=positive_int, default=1, help="cores for the MLP's test (the tree runs on one)")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = parse_args(argv)
    from khepmj.errors import KhepmjError

    for name in ("depth", "max_depth", "trials"):
        value = getattr(args, name)
        if value is not None and value < 1:
            raise KhepmjError(f"--{name.replace('_', '-')} {value}: give 1 or more")
    if args.rounds < 1 or args.random_starts < 0:
        raise KhepmjError(f"--rounds {args.rounds}, --random-starts {args.random_starts}: give rounds >= 1 and "
                          "random starts >= 0")
    from khepmj.evolution.loader import load_controller, test_config

    loaded = load_controller(args.source)
    if loaded.is_tree:
        raise KhepmjError(f"{args.source} is a tree already: give the run folder or controller .npz it came from")
    out = args.out or Path("explain") / (args.source.stem if args.source.is_file() else args.source.resolve().name)
    if out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise KhepmjError(f"--out {out} already exists and is not empty: choose another folder")
    refuse_under_file("--out", out)  # else minutes of distilling, then no folder to write

    from khepmj import explain
    from khepmj.sim.from_config import evaluator_for
    from khepmj.sim.protocol import success_rate
    from khepmj.viz.pictures import save_png
    from khepmj.world.world import World

    explain._tree_library()  # a missing scikit-learn fails before any work
    genome = loaded.controller
    cfg = test_config(loaded, [args.arena] if args.arena else None, args.model)
    model, arena = cfg.world.model, cfg.arena
    world = World(arena, model=model)
    sim = evaluator_for(cfg, world, threads=args.threads)
    started = time.time()
    mlp = success_rate(genome, world, args.trials, args.seed, simulator=sim)
    print(f"MLP: success rate {100 * mlp['success_rate']:.1f} % ({args.trials} trials x 100 starts, "
          f"{world.arena_path.name}, {model})", flush=True)
    depths = [args.depth] if args.depth else range(1, args.max_depth + 1)
    search, chosen = [], None
    for depth in depths:
        distilled = explain.distil(genome, sim, depth, args.rounds, args.random_starts, args.seed)
        report, visits = explain.fidelity(genome, distilled.tree, sim, args.trials, args.seed, mlp)
        report["dagger_rounds"] = distilled.rounds
        search.append({k: report[k] for k in ("depth", "leaves", "agreement", "tree_success_rate", "within_5_points")}
                      | {"max_depth": depth})
        print(f"max depth {depth}: {report['leaves']} rules (depth {report['depth']}), success "
              f"{100 * report['tree_success_rate']:.1f} %, agreement {100 * report['agreement']:.1f} % "
              f"[{time.time() - started:.0f} s]", flush=True)
        if chosen is None or report["within_5_points"] or report["tree_success_rate"] > chosen[0][
                "tree_success_rate"]:
            chosen = (report, visits, distilled.tree, depth)
        if report["within_5_points"]:
            break
    report, visits, tree, depth = chosen
    tree = explain.TreeController(tree.feature, tree.threshold, tree.children, tree.action,
                                  str(arena or ""), model)
    report.update(source=str(args.source), arena=str(arena or world.arena_path), model=model, max_depth=depth,
                  rounds=args.rounds, random_starts=args.random_starts, search=search,
                  wall_seconds=round(time.time() - started, 1))
    out.mkdir(parents=True, exist_ok=True)
    tree.save(out / "tree.npz")
    (out / "rules.txt").write_text(explain.rules_text(report, str(args.source)))
    (out / "fidelity.json").write_text(json.dumps(report, indent=1) + "\n")
    save_png(explain.rules_figure(world, report, visits), out / "rules.png")
    verdict = "within" if report["within_5_points"] else "NOT within"
    print(f"kept max depth {depth}: {verdict} 5 points of the MLP; wrote {out}/rules.txt, tree.npz, fidelity.json, "
          "rules.png")
    print((out / "rules.txt").read_text(), end="")
    return 0

