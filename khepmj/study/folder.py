"""A study's folder and its files (docs/STUDY.md): names, the definition in study.yaml, the cells.

The runner (khepmj.study.grid), its progress line and its report (khepmj.study.report) all read
a study through this module, which knows nothing of how cells are run.
"""

import json
import re
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import yaml

from khepmj import config, files
from khepmj.errors import KhepmjError
from khepmj.evolution.runs import atomic_write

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


def cell_name(method: int, seed: int) -> str:
    return f"m{method}-s{seed}"


def parse_numbers(value, flag: str, accepted: str, lo: int, hi: int | None = None) -> list:
    """'1-8', '2,5,8', '0-3,7' or a YAML list -> sorted distinct integers within [lo, hi]; flag: what to
    name in a refusal (`--methods`, or a study file's key)."""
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


def parse_methods(value, flag: str = "--methods") -> list:
    return parse_numbers(value, flag, f"methods 1 to {max(config.METHODS)} (the paper's 1-8, and "
                         f"9-{max(config.METHODS)} beyond it), e.g. 1-8, 2,5,8 or 8-12", 1, max(config.METHODS))


def parse_seeds(value, flag: str = "--seeds") -> list:
    return parse_numbers(value, flag, "non-negative integers, e.g. 0-9 or 0,3,5", 0)


def parse_sets(assignments, where: str = "--set") -> dict:
    """--set KEY=VALUE (a list of them, or a mapping from a study file) -> {key: parsed value}, sorted."""
    if isinstance(assignments, dict):
        assignments = [f"{k}={json.dumps(v)}" for k, v in assignments.items()]
    out = {}
    for a in assignments:
        data = config.apply_override({}, str(a), where)
        for key, value in config.flatten(data).items():
            if key in OWNED_KEYS:
                flag = {"arena": "--arena"}.get(key, f"--{key}s")
                raise KhepmjError(f"{where} {a}: a study sets '{key}' per cell; use {flag}")
            out[key] = value
    return dict(sorted(out.items()))


def read_study_file(path: Path) -> dict:
    data = files.read_yaml(path, "study file")
    for key in data:
        if key not in FILE_KEYS:
            raise KhepmjError(f"study file {path}: unknown key '{key}' (accepted: {', '.join(FILE_KEYS)})")
    check_file_values(data, f"study file {path}")
    return data


def check_file_values(data: dict, source: str) -> None:
    """A study file's own values, refused naming the file and key before any flag replaces them (as
    config.load checks a run config's file as written). None: the default (study.yaml records it so)."""
    def want(key, ok, what):
        if data.get(key) is not None and not ok(data[key]):
            raise KhepmjError(f"{source}: '{key}' must be {what}, got {data[key]!r}")

    def integer(lo):
        return lambda v: isinstance(v, int) and not isinstance(v, bool) and v >= lo

    for key, parse in (("methods", parse_methods), ("seeds", parse_seeds)):
        if key in data:
            want(key, lambda v: isinstance(v, str | int | list), "a list or range such as 0-9")
            parse(data[key], f"{source}: '{key}' =")
    want("arena", lambda v: isinstance(v, str) and v.strip(), "an arena file or name (a string)")
    want("preset", lambda v: v in config.PRESETS, f"one of {', '.join(config.PRESETS)}")
    want("generations", integer(1), "an integer of at least 1")
    want("test_trials", integer(1), "an integer of at least 1 (the paper: 10)")
    want("test_seed", integer(0), "a non-negative integer")
    want("threads", integer(1), "an integer of at least 1")
    want("backend", lambda v: v in ("local", "ray"), "local or ray")
    want("ray_address", lambda v: isinstance(v, str), "auto or HOST:PORT (a string)")
    want("set", lambda v: isinstance(v, dict), "a mapping of config keys to values (robots.population: 50)")
    if data.get("set"):
        parse_sets(data["set"], f"{source}: 'set'")
        config.check_finite(data["set"], source, "set")  # named here, not later as a run config's --set


def load_definition(root: Path) -> Definition:
    path = root / STUDY
    data = read_study_file(path)
    missing = [k for k in ("methods", "seeds", "arena") if k not in data]
    if missing:
        raise KhepmjError(f"{path}: no '{missing[0]}' (not a study definition)")
    return Definition(parse_methods(data["methods"]), parse_seeds(data["seeds"]), str(data["arena"]),
                      data.get("preset"), data.get("generations"), parse_sets(data.get("set") or {}),
                      int(data.get("test_trials", TEST_TRIALS)), int(data.get("test_seed", TEST_SEED)))


def on_calibrated_layout(d: Definition) -> bool:
    """Whether the study runs on the default layout, the one chosen for methods 1 and 2 to land near the
    paper's Table 1 (docs/REPRODUCTION.md): there their comparison with the paper is no test of it."""
    from khepmj.world.world import DEFAULT_ARENA, resolve_arena

    return resolve_arena(d.arena).resolve() == DEFAULT_ARENA.resolve()


def write_definition(root: Path, d: Definition) -> None:
    text = ("# a khepmj study (docs/STUDY.md): `python scripts/study.py --out <this folder>` resumes it,\n"
            "# --methods/--seeds grow it, --report <this folder> rewrites its report\n")
    atomic_write(root / STUDY, (text + yaml.safe_dump(d.to_dict(), sort_keys=False)).encode())


def evaluations_per_generation(cfg: config.Config) -> int:
    """Jobs one generation evaluates (the paper: 100 for the GA, 6,000 standard, 660 modified), with
    the hall of fame's share once the archive holds `archive_sample` patterns (methods 9: 960, 10: 6,000)."""
    n, m, co = cfg.robots.size(), cfg.patterns.population, cfg.coevolution
    if co.scheme in ("ga_fixed", "ga_random"):
        return n
    archive = n * co.archive_sample if co.archive_size > 0 else 0
    if co.scheme == "standard":
        return n * m + n * m * co.robot_repeats + archive
    k_r, k_p = min(co.top_k, n), min(co.top_k, m)
    return k_r * m + n * k_p * co.robot_repeats + archive


def finished_cells(root: Path) -> list:
    """(method, seed, path) of every cell with a success.json, sorted."""
    cells = []
    for p in root.iterdir() if root.is_dir() else []:
        m = CELL_NAME.match(p.name)
        if m and (p / SUCCESS).is_file():
            cells.append((int(m.group(1)), int(m.group(2)), p))
    return sorted(cells)


def cell_fingerprint(path: Path) -> str:
    """The fingerprint of the simulator that ran the cell `path` (its cell.json), refused when it cannot
    be told: without it, whether this checkout simulates the cell the same is unknown."""
    what = f"cell {path.name}: its {CELL} (what simulated it)"
    if not (path / CELL).is_file():
        raise KhepmjError(f"{what} is missing, so whether this checkout simulates it the same cannot be told; "
                          f"put {CELL} back, or move the cell away to run it again")
    data = read_json(path / CELL)
    if not isinstance(data, dict) or not isinstance(data.get("fingerprint"), str):
        raise KhepmjError(f"{what} holds no fingerprint (damaged, or not khepmj's); put the cell's own {CELL} back, or "
                          "move the cell away to run it again")
    return data["fingerprint"]


def read_json(path: Path) -> dict:
    try:
        return json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise KhepmjError(f"{path}: unreadable ({exc})") from None


def start_point_shares(cells: list, method: int) -> tuple[np.ndarray, np.ndarray] | None:
    """(points (P, 3), shares (runs, P)): each run's share of trials reaching the goal from each test start,
    for the runs of a method that share one set of start points (None if they do not)."""
    mine = [c for c in cells if c["method"] == method and c["test_trials"] > 0 and len(c["per_point"])]
    if not mine or any(not np.array_equal(c["points"], mine[0]["points"]) for c in mine):
        return None
    return mine[0]["points"], np.array([c["per_point"] / c["test_trials"] for c in mine])
