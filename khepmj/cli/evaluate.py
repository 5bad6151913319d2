"""Success rate of a run's best controller from the paper's 100 test start points.

--lamps N tests N lamp positions spread over each arena's free space (the arena's own first),
each from the 100 starts; --arena repeated tests several layouts (e.g. held out from evolution).
The JSON then gives the rate per lamp, per arena and overall; --png draws each arena's test.

SOURCE may also be a decision tree (tree.npz from khepmj explain): it runs in the
evaluator's numpy loop, in the arena and robot model it was distilled in unless told.
"""


import json
from pathlib import Path

from khepmj.cli.common import make_parent, non_negative_int, positive_int, refuse_existing
from khepmj.cli.common import parser as cli_parser
from khepmj.world.motion import ROBOT_MODEL_NAMES


def main(argv=None):
    p = cli_parser("evaluate", __doc__)
    p.add_argument("source", type=Path, help="a run folder (best.npz and config.yaml), a controller .npz (key "
                   "'genome'; tested with the defaults' arena and evaluation) or a tree.npz")
    p.add_argument("--trials", type=int, default=10, help="runs from every start point (paper: 10)")
    p.add_argument("--json", type=Path, help="also write the results here")
    p.add_argument("--arena", action="append", help="arena file (default: the run's first); repeat it to "
                   "test several layouts")
    p.add_argument("--lamps", type=int, help="test N lamp positions spread over free space (the arena's own first)")
    p.add_argument("--png", type=Path, help="also draw the test over the arena here (one file per arena when several: "
                   "NAME-ARENA.png)")
    p.add_argument("--model", choices=ROBOT_MODEL_NAMES, help="robot model (default: the run's world.model)")
    p.add_argument("--seed", type=non_negative_int, default=0, help="noise seed of the test")
    p.add_argument("--threads", type=positive_int, help="cores to evaluate on (default: all)")
    p.add_argument("--backend", choices=["local", "ray"], default="local")
    p.add_argument("--ray-address")
    p.add_argument("--no-progress", action="store_true", help="no progress bar or lines on stderr")
    p.add_argument("--force", action="store_true", help="replace an existing --json or --png")
    args = p.parse_args(argv)

    import numpy as np

    from khepmj.backends.local import make_backend
    from khepmj.errors import KhepmjError
    from khepmj.evolution.loader import load_controller, test_config
    from khepmj.sim.from_config import settings_for
    from khepmj.sim.layouts import load_worlds
    from khepmj.sim.protocol import success_rate

    if args.trials < 1:
        raise KhepmjError(f"--trials {args.trials}: must be at least 1")
    if args.lamps is not None and args.lamps < 1:
        raise KhepmjError(f"--lamps {args.lamps}: must be at least 1 (lamp positions per arena)")
    if args.png is not None and args.png.suffix.lower() != ".png":
        raise KhepmjError(f"--png {args.png}: give a name ending in .png")
    loaded = load_controller(args.source)
    genome = loaded.controller
    cfg = test_config(loaded, args.arena, args.model)
    ev = cfg.evaluation
    goal = ev.goal_radius_mm
    worlds = load_worlds(cfg.arenas or [cfg.arena], cfg.world.model)
    pictures = [_png_name(args.png, worlds, w) for w in worlds] if args.png else []
    refuse_existing([("--json", args.json)] + [("--png", png) for png in pictures], args.force)
    if args.lamps is not None or len(worlds) > 1:
        return _generalisation(args, loaded, worlds, cfg)
    world = worlds[0]
    settings = settings_for(cfg, world.arena_path)
    backend = make_backend(args.backend, settings,
                           args.threads, args.ray_address, world)
    try:
        res = success_rate(genome, world, args.trials, args.seed, evaluate=backend.evaluate, goal_radius_mm=goal,
                           progress=not args.no_progress)
        if args.png:
            _draw(args.png, world, res, goal)
        tested = _tested(args, loaded.is_tree, worlds, cfg.evaluation, backend) if args.json else None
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
        tested = {"arena": world.arena_path.name, **tested.pop("arenas")[0], "lamps": 1,
                  "lamp_mm": world.goal_mm.tolist(), **tested}
        make_parent(args.json).write_text(json.dumps({**res, **tested}, indent=1))
    return 0


def _generalisation(args, loaded, worlds, cfg) -> int:
    """Every arena x every lamp position x the 100 starts x trials, on one backend."""
    import numpy as np

    from khepmj.backends.local import make_backend
    from khepmj.sim.from_config import settings_for
    from khepmj.sim.protocol import lamp_success_rate

    genome = loaded.controller
    lamps = args.lamps or 1
    names = [str(w.arena_path) for w in worlds]
    cfg.arena, cfg.arenas = names[0], (names if len(worlds) > 1 else [])
    settings, goal = settings_for(cfg), cfg.evaluation.goal_radius_mm
    backend = make_backend(args.backend, settings, args.threads, args.ray_address, worlds)
    results = []
    try:
        for a, world in enumerate(worlds):
            def evaluate(genomes, jobs, a=a):
                if len(worlds) > 1:
                    jobs.arena = np.full(len(jobs), a, dtype=np.int64)
                return backend.evaluate(genomes, jobs)

            res = lamp_success_rate(genome, world, lamps, args.trials, args.seed, evaluate, goal,
                                    progress=not args.no_progress)
            results.append({"arena": world.arena_path.name, **res})
            if args.png:
                _draw(_png_name(args.png, worlds, world), world, res, goal)
        tested = _tested(args, loaded.is_tree, worlds, cfg.evaluation, backend) if args.json else None
    finally:
        backend.close()
    overall = float(np.mean([r["success_rate"] for r in results]))
    print(f"success_rate {overall:.3f} over {len(worlds)} arena(s) x {lamps} lamp(s) x 100 start points x "
          f"{args.trials} trials")
    for r in results:
        rates = " ".join(f"{100 * lamp['success_rate']:.0f}" for lamp in r["lamps"])
        print(f"  {r['arena']}: {r['success_rate']:.3f}  (per lamp, %: {rates})")
    if args.json:
        results = [{**r, **at} for r, at in zip(results, tested.pop("arenas"))]
        make_parent(args.json).write_text(json.dumps({"success_rate": overall, "trials": args.trials, "lamps": lamps,
                                         "arenas": results, **tested}, indent=1))
    return 0


def _tested(args, tree: bool, worlds, ev, backend) -> dict:
    """What the JSON's rates were measured with: the source and controller, the robot model, the noise
    seed, the evaluation settings, the versions and loop as a study cell records them (khepmj.study.grid.
    provenance), and per arena its file and the simulator's fingerprint there (khepmj.sim.fingerprint)."""
    from khepmj.sim.fingerprint import fingerprint
    from khepmj.study.grid import provenance

    max_steps, goal, noise, occl = ev.max_steps, ev.goal_radius_mm, ev.noise, ev.occlusion
    loop = getattr(getattr(backend, "simulator", None), "loop", backend.name)
    prints = [fingerprint(w, max_steps, goal, noise, occl, threads=args.threads) for w in worlds]
    prov = provenance(prints[0], loop)
    del prov["fingerprint"]  # one per arena
    return {"source": str(args.source), "controller": "tree" if tree else "mlp", "model": worlds[0].robot_model,
            "noise_seed": args.seed,
            "evaluation": {"max_steps": int(max_steps), "goal_radius_mm": float(goal), "noise": bool(noise),
                           "occlusion": bool(occl)},
            **prov, "arenas": [{"arena_file": str(w.arena_path), "fingerprint": fp} for w, fp in zip(worlds, prints)]}


def _png_name(png: Path, worlds, world) -> Path:
    """--png as given for one arena; NAME-ARENA.png for each of several."""
    return png if len(worlds) == 1 else png.with_name(f"{png.stem}-{world.arena_path.stem}.png")


def _draw(path, world, res, goal_radius_mm) -> None:
    """The test over the arena (khepmj.viz.pictures.grid_figure), without paths."""
    from khepmj.viz.pictures import grid_figure, save_png

    path.parent.mkdir(parents=True, exist_ok=True)
    save_png(grid_figure(world, res, [], goal_radius_mm), path)

