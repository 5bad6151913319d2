"""Run one of the paper's eight methods (or 9-12 beyond it): khepmj evolve --method 5 (in a checkout, also
python scripts/coevolve.py --method 5)"""


import json
import sys
import time
from pathlib import Path

from khepmj.cli.common import parser as cli_parser

GRID_LAMPS = 5  # lamp positions of an any-goal run's grid.png (khepmj evaluate --lamps for more)


def parse(argv=None):
    p = cli_parser("evolve", __doc__)
    p.add_argument("--method", type=int, help="1-8, as in the paper's section 5, or 9-12 beyond it "
                   "(9-10: competitive sharing + hall of fame; 11-12: methods 8 and 2 with CMA-ES robots; "
                   "docs/MODEL.md; default 5)")
    p.add_argument("--config", type=Path, help="a config file instead of configs/methodN.yaml")
    p.add_argument("--arena", action="append", help="arena file (default: the config's, arena/paper.xml); "
                   "repeat it to evolve on several layouts (each pattern then picks one)")
    p.add_argument("--generations", type=int, help="default: the config's (100 in configs/base.yaml)")
    p.add_argument("--seed", type=int, help="default: the config's (0 in configs/base.yaml)")
    p.add_argument("--out", type=Path, help="run folder (default runs/method<N>-<timestamp>)")
    p.add_argument("--threads", type=int, help="cores to use (default all)")
    p.add_argument("--resume", type=Path, metavar="DIR", help="continue a run from its last generation")
    p.add_argument("--preset", help="quick: 8 generations, 30 robots, 8 patterns, 400 steps; "
                                    "demo: the paper's sizes (the config's method, 5 unless --method; "
                                    "`make demo` gives --method 2) on the planar robot, with a video")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override any config key, e.g. --set robots.population=50 (repeatable)")
    p.add_argument("--backend", choices=["local", "ray"], help="default: the config's run.backend, local")
    p.add_argument("--ray-address", help="auto or HOST:PORT of a running Ray cluster")
    p.add_argument("--video", action="store_true", help="also write best.mp4 into the run folder")
    p.add_argument("--no-progress", action="store_true", help="no progress bar or lines on stderr")
    return p.parse_args(argv)


def resolve(args):
    from khepmj import config
    from khepmj.errors import KhepmjError
    from khepmj.evolution.api import record_arenas

    if args.method is not None:  # `is None`: --method 0 is given, and refused, not the default
        try:
            config.method_file(args.method)
        except KhepmjError as exc:
            raise KhepmjError(f"--method {args.method}: {exc}") from None
    sets = list(args.set)
    if args.arena:  # one --arena: that layout alone; several: the list (json is YAML's flow form)
        sets += [f"arena={args.arena[0]}", "arenas=[]"] if len(args.arena) == 1 else [
            "arenas=" + json.dumps(args.arena)]
    for flag, key, value in (("--generations", "generations", args.generations), ("--seed", "seed", args.seed),
                             ("--threads", "run.threads", args.threads), ("--backend", "run.backend", args.backend),
                             ("--ray-address", "run.ray_address", args.ray_address)):
        if value is not None:
            config.check_value(flag, key, value)  # a bad one named as the flag, not as the config's --set
            sets.append(f"{key}={value}")
    if args.resume is None:
        cfg, _ = config.load(args.method, args.config, sets, args.preset)
        record_arenas(cfg)
        return cfg, None
    from khepmj.evolution.runs import RunDir

    if args.out is not None:
        raise KhepmjError(f"--out {args.out}: --resume continues the run in its own folder ({args.resume}); "
                          "--out cannot be given with it")
    rundir = RunDir.open(args.resume)
    stored = rundir.config(whole=True)
    cfg = config.build(stored, str(rundir.path / "config.yaml"))
    if args.method is not None or args.config is not None or args.preset is not None or sets:
        if args.method is None and args.config is None and args.preset is None:
            # only flags such as --generations or --threads: the run's own config with them applied
            data = stored
            for assignment in sets:
                data = config.apply_override(data, assignment)
            given = config.build(data, f"{rundir.path / 'config.yaml'} with the flags given")
        else:
            # a --config alone is compared with the run as written (its own method), not as the run's method
            method = args.method if args.method is not None or args.config is not None else cfg.method
            given, _ = config.load(method, args.config, sets, args.preset)
        if args.arena:
            record_arenas(given)
        else:
            given.arena, given.arenas = cfg.arena, cfg.arenas
        a, b = config.flatten(cfg.to_dict()), config.flatten(given.to_dict())
        differ = [k for k in a if a[k] != b.get(k) and not k.startswith("run.") and k != "generations"]
        if differ:
            k = differ[0]
            raise KhepmjError(f"--resume {rundir.path}: the config differs from the run's at '{k}' "
                              f"(run: {a[k]!r}, given: {b[k]!r}); resume with the run's own config")
        cfg.generations, cfg.run = given.generations, given.run
    return cfg, rundir


def main(argv=None):
    args = parse(argv)
    cfg, rundir = resolve(args)

    from khepmj.evolution.api import worlds_for
    from khepmj.evolution.coevolution import initial_state
    from khepmj.evolution.runs import default_dir, new_run, open_state

    worlds = worlds_for(cfg)
    if rundir is not None:
        return evolve(args, cfg, worlds, rundir, open_state(rundir, cfg, worlds))
    # the first genomes and start points drawn before the folder is made: a bad value leaves nothing behind
    state = initial_state(cfg, worlds)
    with new_run(default_dir(cfg.method) if args.out is None else args.out, cfg.to_dict()) as rundir:
        return evolve(args, cfg, worlds, rundir, state)


def evolve(args, cfg, worlds, rundir, state) -> int:
    """The generations from `state` into `rundir`, then the figures and what to look at."""
    from khepmj import config
    from khepmj.evolution.api import backend_for, run_generations
    from khepmj.progress import Progress
    from khepmj.viz import plots

    backend = backend_for(cfg, worlds)
    if args.preset in config.PRESET_NOTES:
        print(config.PRESET_NOTES[args.preset].format(method=cfg.method), file=sys.stderr)
    robots = "robots" if cfg.robots.optimizer == "ga" else "CMA-ES robots"
    print(f"method {cfg.method} ({cfg.coevolution.scheme}), {cfg.robots.size()} {robots}, "
          f"{cfg.patterns.population} patterns, {cfg.generations} generations -> {rundir.path}",
          file=sys.stderr, flush=True)
    # after the header, which would break a bar drawn before it
    progress = Progress(cfg.generations, state.generation, enabled=not args.no_progress)
    t0 = time.perf_counter()
    try:
        state = run_generations(cfg, worlds, state, backend.evaluate, rundir, progress.update)
    finally:
        progress.close()
        backend.close()
    video = finish(cfg, worlds, rundir, state, args.video or cfg.run.video, plots, not args.no_progress)
    # the bar's measure: the score the saved best controller was chosen by (State.best_fitness is it)
    print(f"done: best_selection {state.best_fitness:.2f} (best.npz's score, log.csv's best_selection) after "
          f"{state.generation} generations ({time.perf_counter() - t0:.1f} s); results in {rundir.path}",
          file=sys.stderr)
    look = [("evolution.png", "best and mean fitness over the generations (the paper's Fig. 6/7)"),
            ("grid.png" if cfg.run.grid_png else None, "the 100 test starts, coloured by success"),
            ("best.mp4" if video else None, "the best controller driving from a few test starts")]
    for name, what in look:
        if name is not None and (rundir.path / name).exists():
            print(f"  {rundir.path / name}: {what}", file=sys.stderr)
    if args.preset == "demo":  # already the paper's sizes: what differs from the studies is the robot
        print(f"  on the wheeled robot the studies use: khepmj evolve --method {cfg.method}", file=sys.stderr)
    elif args.preset is not None:
        print(f"  the paper's full-size run: khepmj evolve --method {cfg.method}", file=sys.stderr)
    return 0


def grid_names(worlds) -> list[str]:
    """grid.png for the first arena; grid-N-NAME.png for arena N (from 2) of a run with several."""
    return ["grid.png"] + [f"grid-{i + 1}-{Path(w.arena_path).stem}.png" for i, w in enumerate(worlds) if i > 0]


def finish(cfg, worlds, rundir, state, video, plots, progress: bool = False):
    import numpy as np

    world = worlds[0]
    log = rundir.log()
    title = f"method {cfg.method}"
    plots.evolution_curve(log, rundir.path / "evolution.png", title, cfg.evaluation.max_steps)
    last = [r for r in rundir.patterns() if int(r["generation"]) == int(log[-1]["generation"])]
    pats = np.array([[float(r["x_mm"]), float(r["y_mm"]), float(r["heading"])] for r in last])
    plots.patterns_figure(world, pats, rundir.path / "patterns.png", f"{title}: final evaluation patterns")
    if cfg.run.grid_png or video:
        try:
            from khepmj.viz import render
        except ImportError:
            return False
        from khepmj.sim.from_config import evaluator_for

        ev = cfg.evaluation
        sims = [evaluator_for(cfg, w) for w in worlds[:len(worlds) if cfg.run.grid_png else 1]]  # a video: the first
        sim = sims[0]
        if cfg.run.grid_png:
            # an any-goal run is tested on GRID_LAMPS lamps spread over each arena
            lamps = GRID_LAMPS if cfg.patterns.any_goal else None
            for w, s, name in zip(worlds, sims, grid_names(worlds)):
                res = render.write_grid_png(state.best, w, rundir.path / name, trials=cfg.run.grid_trials,
                                            seed=cfg.seed, simulator=s, lamps=lamps, progress=progress)
                on = f" on {Path(w.arena_path).stem}" if len(worlds) > 1 else ""
                print(f"success rate of the best controller{on}: {res['success_rate']:.2f} "
                      f"({cfg.run.grid_trials} trials{f' x {lamps} lamps' if lamps else ''}; "
                      "khepmj evaluate for the paper's 10)", file=sys.stderr)
        if video:
            r = cfg.run
            render.write_video(state.best, world, rundir.path / "best.mp4", starts=r.video_starts,
                               max_steps=ev.max_steps, size=(r.video_size, r.video_size), every=r.video_every,
                               seed=cfg.seed, simulator=sim, progress=progress)
    return video

