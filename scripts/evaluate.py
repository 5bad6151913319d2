#!/usr/bin/env python3
"""Success rate of a run's best controller from the paper's 100 test start points.

SOURCE may also be a decision tree (tree.npz from scripts/explain.py): it runs in the
evaluator's numpy loop, in the arena and robot model it was distilled in unless told.
"""

import argparse
import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from khepmj.cli import run  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("source", type=Path, help="a run folder, a controller .npz (key 'genome') or a tree.npz")
    p.add_argument("--trials", type=int, default=10, help="runs from every start point (paper: 10)")
    p.add_argument("--json", type=Path, help="also write the results here")
    p.add_argument("--arena", help="arena file (default: the run's)")
    p.add_argument("--model", choices=["wheeled", "planar"], help="robot model (default: the run's world.model)")
    p.add_argument("--seed", type=int, default=0, help="noise seed of the test")
    p.add_argument("--threads", type=int)
    p.add_argument("--backend", choices=["local", "ray"], default="local")
    p.add_argument("--ray-address")
    args = p.parse_args(argv)

    import numpy as np

    from khepmj.backends import SimulatorSettings, make_backend
    from khepmj.controller import check_genomes
    from khepmj.errors import KhepmjError
    from khepmj.protocol import success_rate
    from khepmj.runs import RunDir
    from khepmj.tree import is_tree_file
    from khepmj.tree import load as load_tree
    from khepmj.world import World

    if args.trials < 1:
        raise KhepmjError(f"--trials {args.trials}: must be at least 1")
    arena, max_steps, goal, noise, occl, model = args.arena, 2000, 50.0, True, False, args.model
    tree = False
    if args.source.is_dir():
        rundir = RunDir.open(args.source)
        cfg = rundir.config()
        ev = cfg.get("evaluation", {})
        arena = arena or cfg.get("arena")
        max_steps, goal = ev.get("max_steps", 2000), ev.get("goal_radius_mm", 50.0)
        noise, occl = ev.get("noise", True), ev.get("occlusion", False)
        model = model or (cfg.get("world") or {}).get("model", "wheeled")
        genome = rundir.best_genome()
    elif args.source.is_file():
        try:
            with np.load(args.source, allow_pickle=False) as a:
                tree = isinstance(a, np.lib.npyio.NpzFile) and is_tree_file(a.files)
                genome = None if tree else a["genome"]
        except (OSError, ValueError, KeyError):
            raise KhepmjError(f"{args.source}: not a controller .npz with a 'genome' array, nor a tree.npz") from None
        if tree:
            genome = load_tree(args.source)
            arena, model = arena or genome.arena or None, model or genome.model or None
    else:
        raise KhepmjError(f"{args.source}: no such run folder or controller file")
    genome = genome if tree else check_genomes(genome)[0]
    world = World(arena, model=model or "wheeled")
    settings = SimulatorSettings(str(world.arena_path), max_steps, goal, noise, occl, world.robot_model)
    backend = make_backend(args.backend, settings,
                           args.threads, args.ray_address, world)
    try:
        res = success_rate(genome, world, args.trials, args.seed, evaluate=backend.evaluate, goal_radius_mm=goal)
    finally:
        backend.close()
    print(f"success_rate {res['success_rate']:.3f} over {args.trials} trials x 100 start points "
          f"({world.arena_path.name})")
    print("per trial: " + " ".join(f"{r:.2f}" for r in res["per_trial"]))
    counts = np.array(res["per_point"]).reshape(10, 10)[::-1]
    print("successes per start point (top row = y 950 mm):")
    for row in counts:
        print("  " + " ".join(f"{c:2d}" for c in row))
    if args.json:
        args.json.write_text(json.dumps(res, indent=1))
    return 0


if __name__ == "__main__":
    run(main)
