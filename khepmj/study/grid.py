"""A study: a grid of methods x seeds on one arena at one config, every cell an ordinary run.

    studies/NAME/study.yaml       the definition (methods, seeds, arena, preset, generations, set,
                                  test_trials, test_seed): the same command resumes, growth is checked
    studies/NAME/m<M>-s<S>/       a run folder (khepmj.evolution.runs) with cell.json (what simulated it:
                                  version, git commit, fingerprint) and, once done, success.json
                                  (the paper's test of its best controller)
    studies/NAME/report.md ...    khepmj.study.report, rewritten after every finished cell

Cells run seed-major (seed 0 of every method, then seed 1, ...). A finished cell (success.json
present) is skipped; a stopped one continues from its checkpoint, so a kill loses at most
the generation (or the success test) in progress.
"""

import json
import os
import shutil
import subprocess
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from khepmj import config
from khepmj.errors import KhepmjError
from khepmj.evolution.api import run_generations
from khepmj.evolution.runs import LOG, RunDir, atomic_write, open_state
from khepmj.resources import checkout_root
from khepmj.study.folder import (  # noqa: F401 (the study's names, also for callers of khepmj.study.grid)
    CELL,
    CELL_NAME,
    DEFAULT_METHODS,
    DEFAULT_SEEDS,
    DEFINITION_KEYS,
    FILE_KEYS,
    OWNED_KEYS,
    STUDY,
    SUCCESS,
    TEST_SEED,
    TEST_TRIALS,
    Definition,
    cell_fingerprint,
    cell_name,
    evaluations_per_generation,
    finished_cells,
    load_definition,
    parse_methods,
    parse_numbers,
    parse_seeds,
    parse_sets,
    read_json,
    read_study_file,
    write_definition,
)
from khepmj.world.world import World, arena_ref


@dataclass
class Options:
    """What a study command asks for; None: the study file's, the existing study's, or the default."""

    out: Path
    methods: str | None = None
    seeds: str | None = None
    arena: str | None = None
    sets: list = field(default_factory=list)
    preset: str | None = None
    generations: int | None = None
    test_trials: int | None = None
    config_file: Path | None = None
    threads: int | None = None
    backend: str | None = None
    ray_address: str | None = None
    progress: bool = True


def resolve(opts: Options) -> tuple[Definition, Definition | None, list, list]:
    """(definition to record, the existing one or None, methods and seeds to run now); nothing written."""
    out = Path(opts.out)
    existing = None
    if (out / STUDY).is_file():
        existing = load_definition(out)
    elif out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise KhepmjError(f"--out {out}: exists and is not a study (no {STUDY}); choose a new or empty folder")
    # the file's own values checked first (read_study_file), so that one a flag replaces is still named
    given = read_study_file(opts.config_file) if opts.config_file is not None else {}
    if opts.threads is not None:
        config.check_value("--threads", "run.threads", opts.threads)
    for key in ("methods", "seeds", "arena", "preset", "generations", "test_trials", "threads", "backend",
                "ray_address"):
        value = getattr(opts, key)
        if value is not None:
            given[key] = value
    if opts.sets:
        given["set"] = parse_sets(given.get("set") or {}) | parse_sets(opts.sets)
    base = existing.to_dict() if existing else {}
    methods = parse_methods(given.get("methods", base.get("methods", DEFAULT_METHODS)))
    seeds = parse_seeds(given.get("seeds", base.get("seeds", DEFAULT_SEEDS)))
    arena = arena_ref(given["arena"]) if "arena" in given else base.get("arena") or arena_ref("paper")
    trials = given.get("test_trials", base.get("test_trials", TEST_TRIALS))
    if not isinstance(trials, int) or trials < 1:
        raise KhepmjError(f"--test-trials {trials}: must be an integer of at least 1 (the paper: 10)")
    if "generations" in given and (not isinstance(given["generations"], int) or given["generations"] < 1):
        raise KhepmjError(f"--generations {given['generations']}: must be an integer of at least 1")
    d = Definition(methods, seeds, arena, given.get("preset", base.get("preset")),
                   given.get("generations", base.get("generations")),
                   parse_sets(given.get("set", base.get("set") or {})), trials,
                   int(given.get("test_seed", base.get("test_seed", TEST_SEED))))
    if existing is not None:
        key = existing.differs(d)
        if key is not None:
            raise KhepmjError(f"--out {out}: the study's {key} is {existing.to_dict()[key]!r}, this command "
                              f"gives {d.to_dict()[key]!r}; a study grows only in --methods and --seeds "
                              "(choose another --out for another config)")
        recorded = Definition(sorted(set(existing.methods) | set(methods)), sorted(set(existing.seeds) | set(seeds)),
                              **{k: v for k, v in d.to_dict().items() if k not in ("methods", "seeds")})
    else:
        recorded = d
    for key, value in (("threads", given.get("threads")), ("backend", given.get("backend")),
                       ("ray_address", given.get("ray_address"))):
        setattr(opts, key, value)
    return recorded, existing, methods, seeds


def cell_config(d: Definition, method: int, seed: int, opts: Options) -> config.Config:
    sets = [f"{k}={json.dumps(v)}" for k, v in d.set.items()]
    if d.generations is not None:
        sets.append(f"generations={d.generations}")
    sets += [f"seed={seed}", f"arena={json.dumps(d.arena)}"]
    for key, value in (("run.threads", opts.threads), ("run.backend", opts.backend),
                       ("run.ray_address", opts.ray_address)):
        if value is not None:
            sets.append(f"{key}={json.dumps(value)}")
    cfg, _ = config.load(method, None, sets, d.preset)
    return cfg


def git_commit() -> str | None:
    root = checkout_root()
    if root is None:
        return None
    try:
        r = subprocess.run(["git", "-C", str(root), "rev-parse", "HEAD"], capture_output=True, text=True,
                           timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return r.stdout.strip() if r.returncode == 0 and r.stdout.strip() else None


def provenance(fp: str, loop: str) -> dict:
    import mujoco

    from khepmj import __version__

    return {"khepmj": __version__, "git_commit": git_commit(), "mujoco": mujoco.__version__, "loop": loop,
            "fingerprint": fp}


def run(opts: Options) -> int:
    """Run (or resume, or grow) the study opts.out; returns 0."""
    d, existing, methods, seeds = resolve(opts)
    configs = {m: cell_config(d, m, seeds[0], opts) for m in methods}
    ev = {m: config.flatten(asdict(c.evaluation)) for m, c in configs.items()}
    if any(e != ev[methods[0]] for e in ev.values()):
        raise KhepmjError("the methods' configs differ in 'evaluation': a study runs one evaluation for all")
    from khepmj.backends.local import make_backend
    from khepmj.sim.fingerprint import of_run
    from khepmj.sim.from_config import settings_for
    from khepmj.study.progress import Progress
    from khepmj.study.report import write_report

    models = {c.world.model for c in configs.values()}
    if len(models) > 1:
        raise KhepmjError("the methods' configs differ in 'world.model': a study runs one robot model for all")
    cfg0 = configs[methods[0]]
    world = World(d.arena, model=cfg0.world.model)  # the cells, their test and the fingerprint: the config's robot
    fp = of_run(world, cfg0)
    root = Path(opts.out)
    for _, _, path in finished_cells(root):
        theirs = cell_fingerprint(path)
        if theirs != fp:
            raise KhepmjError(f"cell {path.name} was simulated with fingerprint {theirs}, this checkout gives "
                              f"{fp}: the simulation changed; finish this study with the code that started it, "
                              "or start another --out")
    root.mkdir(parents=True, exist_ok=True)
    write_definition(root, d)
    if not (root / ".gitignore").exists():
        # a finished cell needs no checkpoint (250 kB at the paper's sizes); an unfinished one without it restarts
        atomic_write(root / ".gitignore", b"*/checkpoint.npz\n.*.tmp/\n")
    settings = settings_for(cfg0, world.arena_path)
    backend = make_backend(cfg0.run.backend, settings, cfg0.run.threads, cfg0.run.ray_address, world,
                           cfg0.run.ray_actors)
    loop = getattr(getattr(backend, "simulator", None), "loop", backend.name)
    grid = [(m, s) for s in seeds for m in methods]
    progress = Progress(root, grid, configs, enabled=opts.progress)
    progress.line(f"study {root.name}: {len(grid)} cells ({len(methods)} methods x {len(seeds)} seeds) on "
                  f"{d.arena}, fingerprint {fp}, {loop} loop")
    ran = False
    try:
        for method, seed in grid:
            if (root / cell_name(method, seed) / SUCCESS).is_file():
                continue
            cfg = configs[method] if seed == seeds[0] else cell_config(d, method, seed, opts)
            run_cell(root, cfg, d, world, backend, provenance(fp, loop), progress)
            write_report(root)
            ran = True
    finally:
        progress.close()
        backend.close()
    if not ran:  # nothing new: the report of what is there
        write_report(root)
    progress.line(f"study {root.name}: {progress.done()}/{len(grid)} cells done; report in {root / 'report.md'}")
    return 0


def run_cell(root: Path, cfg: config.Config, d: Definition, world: World, backend, prov: dict,
             progress) -> None:
    from khepmj.sim.protocol import success_rate

    name = cell_name(cfg.method, cfg.seed)
    path = root / name
    if not (path / LOG).is_file():
        tmp = root / f".{name}.tmp"  # a cell folder appears whole: config, log and cell.json together
        if tmp.exists():
            shutil.rmtree(tmp)
        RunDir.create(tmp, cfg.to_dict())
        atomic_write(tmp / CELL, json.dumps({"method": cfg.method, "seed": cfg.seed, **prov}, indent=1).encode())
        if path.exists():
            if any(path.iterdir()):
                raise KhepmjError(f"{path}: holds files but no {LOG}; not a cell this study made: move it away")
            path.rmdir()
        os.replace(tmp, path)
    rundir = RunDir.open(path)
    check_cell(rundir, cfg, prov["fingerprint"])
    state = open_state(rundir, cfg, world)
    progress.start(name, state.generation, cfg.generations)
    state = run_generations(cfg, world, state, backend.evaluate, rundir, progress.generation)
    t1 = time.perf_counter()
    res = success_rate(rundir.best_genome(), world, d.test_trials, d.test_seed, evaluate=backend.evaluate,
                       progress=progress.enabled)
    res = {"success_rate": res["success_rate"], "trials": res["trials"], "test_seed": d.test_seed,
           "generations": state.generation, "test_wall_seconds": round(time.perf_counter() - t1, 3),
           "per_trial": res["per_trial"], "per_point": res["per_point"], "points": res["points"]}
    atomic_write(path / SUCCESS, json.dumps(res, indent=1).encode())
    wall = sum(float(r["wall_seconds"]) for r in rundir.log()) + res["test_wall_seconds"]
    progress.finish(name, res["success_rate"], wall)


def check_cell(rundir: RunDir, cfg: config.Config, fp: str) -> None:
    """A cell resumes only with the study's config and the simulator that started it."""
    # through the config's own defaults: a cell started before a key existed resumes at its default
    stored = config.flatten(config.build(rundir.config(whole=True), str(rundir.path / "config.yaml")).to_dict())
    want = config.flatten(cfg.to_dict())
    for key in want:
        if not key.startswith("run.") and stored.get(key) != want[key]:
            raise KhepmjError(f"cell {rundir.path}: its config.yaml has {key}={stored.get(key)!r}, the study "
                              f"gives {want[key]!r}; move the cell away to rerun it")
    theirs = cell_fingerprint(rundir.path)
    if theirs != fp:
        raise KhepmjError(f"cell {rundir.path.name} was started with fingerprint {theirs}, this checkout gives "
                          f"{fp}; finish it with the code that started it, or move the cell away")
