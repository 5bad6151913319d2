"""A study: a grid of methods x seeds on one arena at one config, every cell an ordinary run.

    studies/NAME/study.yaml       the definition (methods, seeds, arena, preset, generations, set,
                                  test_trials, test_seed): the same command resumes, growth is checked
    studies/NAME/m<M>-s<S>/       a run folder (khepmj.runs) with cell.json (what simulated it:
                                  version, git commit, fingerprint) and, once done, success.json
                                  (the paper's test of its best controller)
    studies/NAME/report.md ...    khepmj.study_report, rewritten after every finished cell

Cells run seed-major (seed 0 of every method, then seed 1, ...). A finished cell (success.json
present) is skipped; a stopped one continues from its checkpoint, so a kill loses at most
the generation (or the success test) in progress.
"""

import json
import os
import re
import shutil
import subprocess
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

import yaml

from khepmj import config
from khepmj.errors import KhepmjError
from khepmj.runs import LOG, RunDir, atomic_write, evolve, open_state
from khepmj.world import ROOT, World, arena_ref

STUDY = "study.yaml"
CELL = "cell.json"
SUCCESS = "success.json"
DEFAULT_METHODS = "1-8"
DEFAULT_SEEDS = "0-9"
TEST_TRIALS = 10
TEST_SEED = 0
# keys a --config study file may hold; the first eight define the study (recorded in study.yaml)
DEFINITION_KEYS = ("methods", "seeds", "arena", "preset", "generations", "set", "test_trials", "test_seed")
FILE_KEYS = DEFINITION_KEYS + ("threads", "backend", "ray_address")
OWNED_KEYS = ("method", "seed", "arena")  # the study sets these per cell
CELL_NAME = re.compile(r"^m(\d+)-s(\d+)$")


@dataclass
class Definition:
    methods: list
    seeds: list
    arena: str
    preset: str | None = None
    generations: int | None = None
    set: dict = field(default_factory=dict)
    test_trials: int = TEST_TRIALS
    test_seed: int = TEST_SEED

    def to_dict(self) -> dict:
        return asdict(self)

    def differs(self, other: "Definition") -> str | None:
        """The first key (but methods and seeds, which may grow) where two definitions differ."""
        a, b = self.to_dict(), other.to_dict()
        for key in DEFINITION_KEYS[2:]:
            if a[key] != b[key]:
                return key
        return None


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


def cell_name(method: int, seed: int) -> str:
    return f"m{method}-s{seed}"


def parse_numbers(value, flag: str, accepted: str, lo: int, hi: int | None = None) -> list:
    """'1-8', '2,5,8', '0-3,7' or a YAML list -> sorted distinct integers within [lo, hi]."""
    text = ",".join(map(str, value)) if isinstance(value, list) else str(value)
    out = set()
    for part in text.replace(" ", "").split(","):
        m = re.fullmatch(r"(\d+)(?:-(\d+))?", part)
        if not m or (m.group(2) is not None and int(m.group(2)) < int(m.group(1))):
            raise KhepmjError(f"{flag} {text}: '{part}' does not parse (accepted: {accepted})")
        out.update(range(int(m.group(1)), int(m.group(2) or m.group(1)) + 1))
    bad = [n for n in sorted(out) if n < lo or (hi is not None and n > hi)]
    if bad:
        raise KhepmjError(f"{flag} {text}: no such value {bad[0]} (accepted: {accepted})")
    return sorted(out)


def parse_methods(value) -> list:
    return parse_numbers(value, "--methods", "the paper's methods 1 to 8, e.g. 1-8 or 2,5,8", 1, 8)


def parse_seeds(value) -> list:
    return parse_numbers(value, "--seeds", "non-negative integers, e.g. 0-9 or 0,3,5", 0)


def parse_sets(assignments) -> dict:
    """--set KEY=VALUE (a list of them, or a mapping from a study file) -> {key: parsed value}, sorted."""
    if isinstance(assignments, dict):
        assignments = [f"{k}={json.dumps(v)}" for k, v in assignments.items()]
    out = {}
    for a in assignments:
        data = config.apply_override({}, str(a))
        for key, value in config.flatten(data).items():
            if key in OWNED_KEYS:
                flag = {"arena": "--arena"}.get(key, f"--{key}s")
                raise KhepmjError(f"--set {a}: a study sets '{key}' per cell; use {flag}")
            out[key] = value
    return dict(sorted(out.items()))


def read_study_file(path: Path) -> dict:
    data = config.read_yaml(path)
    for key in data:
        if key not in FILE_KEYS:
            raise KhepmjError(f"study file {path}: unknown key '{key}' (accepted: {', '.join(FILE_KEYS)})")
    return data


def load_definition(root: Path) -> Definition:
    path = root / STUDY
    data = read_study_file(path)
    missing = [k for k in ("methods", "seeds", "arena") if k not in data]
    if missing:
        raise KhepmjError(f"{path}: no '{missing[0]}' (not a study definition)")
    return Definition(parse_methods(data["methods"]), parse_seeds(data["seeds"]), str(data["arena"]),
                      data.get("preset"), data.get("generations"), parse_sets(data.get("set") or {}),
                      int(data.get("test_trials", TEST_TRIALS)), int(data.get("test_seed", TEST_SEED)))


def write_definition(root: Path, d: Definition) -> None:
    text = ("# a khepmj study (docs/STUDY.md): `python scripts/study.py --out <this folder>` resumes it,\n"
            "# --methods/--seeds grow it, --report <this folder> rewrites its report\n")
    atomic_write(root / STUDY, (text + yaml.safe_dump(d.to_dict(), sort_keys=False)).encode())


def resolve(opts: Options) -> tuple[Definition, Definition | None, list, list]:
    """(definition to record, the existing one or None, methods and seeds to run now); nothing written."""
    out = Path(opts.out)
    existing = None
    if (out / STUDY).is_file():
        existing = load_definition(out)
    elif out.exists() and (not out.is_dir() or any(out.iterdir())):
        raise KhepmjError(f"--out {out}: exists and is not a study (no {STUDY}); choose a new or empty folder")
    given = read_study_file(opts.config_file) if opts.config_file else {}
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


def evaluations_per_generation(cfg: config.Config) -> int:
    """Jobs one generation evaluates (the paper: 100 for the GA, 6,000 standard, 660 modified)."""
    n, m, co = cfg.robots.population, cfg.patterns.population, cfg.coevolution
    if co.scheme in ("ga_fixed", "ga_random"):
        return n
    if co.scheme == "standard":
        return n * m + n * m * co.robot_repeats
    k_r, k_p = min(co.top_k, n), min(co.top_k, m)
    return k_r * m + n * k_p * co.robot_repeats


def git_commit() -> str | None:
    try:
        r = subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True,
                           timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    return r.stdout.strip() if r.returncode == 0 and r.stdout.strip() else None


def provenance(fp: str, loop: str) -> dict:
    import mujoco

    from khepmj import __version__

    return {"khepmj": __version__, "git_commit": git_commit(), "mujoco": mujoco.__version__, "loop": loop,
            "fingerprint": fp}


def finished_cells(root: Path) -> list:
    """(method, seed, path) of every cell with a success.json, sorted."""
    cells = []
    for p in root.iterdir() if root.is_dir() else []:
        m = CELL_NAME.match(p.name)
        if m and (p / SUCCESS).is_file():
            cells.append((int(m.group(1)), int(m.group(2)), p))
    return sorted(cells)


def read_json(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise KhepmjError(f"{path}: unreadable ({exc})") from None


def run(opts: Options) -> int:
    """Run (or resume, or grow) the study opts.out; returns 0."""
    d, existing, methods, seeds = resolve(opts)
    configs = {m: cell_config(d, m, seeds[0], opts) for m in methods}
    ev = {m: config.flatten(asdict(c.evaluation)) for m, c in configs.items()}
    if any(e != ev[methods[0]] for e in ev.values()):
        raise KhepmjError("the methods' configs differ in 'evaluation': a study runs one evaluation for all")
    from khepmj.backends import SimulatorSettings, make_backend
    from khepmj.fingerprint import fingerprint
    from khepmj.study_progress import Progress
    from khepmj.study_report import write_report

    cfg0 = configs[methods[0]]
    world = World(d.arena)
    e = cfg0.evaluation
    fp = fingerprint(world, e.max_steps, e.goal_radius_mm, e.noise, e.occlusion, threads=cfg0.run.threads)
    root = Path(opts.out)
    for _, _, path in finished_cells(root):
        theirs = read_json(path / CELL).get("fingerprint") if (path / CELL).is_file() else None
        if theirs != fp:
            raise KhepmjError(f"cell {path.name} was simulated with fingerprint {theirs}, this checkout gives "
                              f"{fp}: the simulation changed; finish this study with the code that started it, "
                              "or start another --out")
    root.mkdir(parents=True, exist_ok=True)
    write_definition(root, d)
    if not (root / ".gitignore").exists():
        # a finished cell needs no checkpoint (250 kB at the paper's sizes); an unfinished one without it restarts
        atomic_write(root / ".gitignore", b"*/checkpoint.npz\n.*.tmp/\n")
    settings = SimulatorSettings(str(world.arena_path), e.max_steps, e.goal_radius_mm, e.noise, e.occlusion)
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
    from khepmj.protocol import success_rate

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
    state = evolve(cfg, world, rundir, state, backend.evaluate, progress.generation)
    t1 = time.perf_counter()
    res = success_rate(rundir.best_genome(), world, d.test_trials, d.test_seed, evaluate=backend.evaluate)
    res = {"success_rate": res["success_rate"], "trials": res["trials"], "test_seed": d.test_seed,
           "generations": state.generation, "test_wall_seconds": round(time.perf_counter() - t1, 3),
           "per_trial": res["per_trial"], "per_point": res["per_point"], "points": res["points"]}
    atomic_write(path / SUCCESS, json.dumps(res, indent=1).encode())
    wall = sum(float(r["wall_seconds"]) for r in rundir.log()) + res["test_wall_seconds"]
    progress.finish(name, res["success_rate"], wall)


def check_cell(rundir: RunDir, cfg: config.Config, fp: str) -> None:
    """A cell resumes only with the study's config and the simulator that started it."""
    stored = config.flatten(rundir.config() or {})
    want = config.flatten(cfg.to_dict())
    for key in want:
        if not key.startswith("run.") and stored.get(key) != want[key]:
            raise KhepmjError(f"cell {rundir.path}: its config.yaml has {key}={stored.get(key)!r}, the study "
                              f"gives {want[key]!r}; move the cell away to rerun it")
    theirs = read_json(rundir.path / CELL).get("fingerprint") if (rundir.path / CELL).is_file() else None
    if theirs != fp:
        raise KhepmjError(f"cell {rundir.path.name} was started with fingerprint {theirs}, this checkout gives "
                          f"{fp}; finish it with the code that started it, or move the cell away")
