"""YAML configs -> validated dataclasses: unknown keys, wrong types and bad ranges refused.

A config file may name `base: other.yaml` (relative to itself); its keys override
the base's. `--set a.b=value` overrides parse `value` as YAML.
"""

import dataclasses
import difflib
import math
import types
import typing
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from khepmj import files
from khepmj.errors import KhepmjError
from khepmj.resources import CONFIG_DIR
from khepmj.world import motion

METHODS = tuple(range(1, 13))  # the paper's eight, and 9-12 beyond it (docs/MODEL.md)


def _rng(lo=None, hi=None, lo_open=False):
    return {"lo": lo, "hi": hi, "lo_open": lo_open}


@dataclass
class World:
    # the robot model (khepmj.world.world.ROBOT_MODELS): the wheeled Khepera, the same held upright (it
    # cannot tip), or a planar base with the same chassis and sensors (docs/MODEL.md; about 2.5x
    # cheaper to simulate)
    model: str = field(default="wheeled", metadata={"choices": motion.ROBOT_MODEL_NAMES})


@dataclass
class Evaluation:
    max_steps: int = field(default=2000, metadata=_rng(1, 2**31 - 1))  # the C loop counts in an int
    goal_radius_mm: float = field(default=50.0, metadata=_rng(0, lo_open=True))
    noise: bool = True
    occlusion: bool = False


@dataclass
class Cma:
    # CMA-ES's robots (robots.optimizer: cma; docs/MODEL.md "The robots' optimiser"): its mean starts at 0 and
    # its step size at 1, the GA's init_sigma, so both start from one distribution of weights
    sigma0: float = field(default=1.0, metadata=_rng(0, lo_open=True))
    population: int | None = field(default=None, metadata=_rng(3))  # None: robots.population
    covariance: str = field(default="full", metadata={"choices": ("full", "diagonal")})
    # with coevolution.inter_generation: the best this many of a generation re-enter the next unchanged
    # (pycma's inject) and keep their record, so that a robot outlives a generation as the GA's elites do
    survivors: int = field(default=3, metadata=_rng(0))


@dataclass
class Robots:
    # ga: the paper's (the keys below); cma: CMA-ES through pycma's ask/tell (robots.cma)
    optimizer: str = field(default="ga", metadata={"choices": ("ga", "cma")})
    population: int = field(default=100, metadata=_rng(2))
    selection_rate: float = field(default=0.2, metadata=_rng(0, 1, lo_open=True))
    crossover_rate: float = field(default=0.8, metadata=_rng(0, 1))
    mutation_rate: float = field(default=0.002, metadata=_rng(0, 1))
    # what a mutation does to a weight (the paper is silent): add N(0, sigma)
    mutation_sigma: float = field(default=1.0, metadata=_rng(0))
    # how initial weights are drawn (silent too): N(0, init_sigma)
    init_sigma: float = field(default=1.0, metadata=_rng(0, lo_open=True))
    # whether the selected parents survive unchanged (silent too)
    elitism: bool = True
    cma: Cma = field(default_factory=Cma)

    def size(self) -> int:
        """Robots in a generation: CMA-ES's own population when it has one, else `population`."""
        return self.cma.population if self.optimizer == "cma" and self.cma.population else self.population


@dataclass
class Patterns:
    population: int = field(default=20, metadata=_rng(1))
    selection_rate: float = field(default=0.2, metadata=_rng(0, 1, lo_open=True))
    crossover_rate: float = field(default=0.8, metadata=_rng(0, 1))
    # a pattern has 3 genes; 0.002 per gene would almost never mutate one
    mutation_rate: float = field(default=0.5, metadata=_rng(0, 1))
    mutation_sigma_mm: float = field(default=150.0, metadata=_rng(0))
    mutation_sigma_heading: float = field(default=0.5, metadata=_rng(0))
    elitism: bool = True
    # not in the paper (issue 16): a pattern also carries the goal lamp (lamp x mm, lamp y mm), drawn
    # over free space and evolved with the start, so that robots learn to find a lamp anywhere
    any_goal: bool = False


@dataclass
class Coevolution:
    # ga_fixed (method 1), ga_random (2), standard (3-5), modified (6-8)
    scheme: str = field(default="standard", metadata={"choices": ("ga_fixed", "ga_random", "standard",
                                                                    "modified")})
    top_k: int = field(default=3, metadata=_rng(1))
    robot_repeats: int = field(default=2, metadata=_rng(1))
    fixed_start: list = field(default_factory=lambda: [500.0, 500.0, 0.0])
    sharing: bool = False
    sharing_radius_mm: float = field(default=250.0, metadata=_rng(0, lo_open=True))
    inter_generation: bool = False
    inter_generation_window: int = field(default=5, metadata=_rng(1))
    inter_generation_mode: str = field(default="mean", metadata={"choices": ("mean", "sum")})
    # methods 9-10 (docs/MODEL.md "Methods 9 and 10"): what `sharing: true` shares among patterns
    pattern_sharing: str = field(default="distance", metadata={"choices": ("distance", "competitive")})
    # the hall of fame: past patterns that defeated the best robot, faced again by every robot
    archive_size: int = field(default=0, metadata=_rng(0))  # 0: none (methods 1-8)
    archive_sample: int = field(default=3, metadata=_rng(1))
    archive_entries: int = field(default=1, metadata=_rng(1))
    archive_min_distance_mm: float = field(default=100.0, metadata=_rng(0))
    archive_leaves: str = field(default="oldest", metadata={"choices": ("oldest", "solved")})


@dataclass
class Run:
    threads: int | None = field(default=None, metadata=_rng(1))
    backend: str = field(default="local", metadata={"choices": ("local", "ray")})
    ray_address: str | None = None
    ray_actors: int | None = field(default=None, metadata=_rng(1))  # None: one per free CPU of the cluster
    grid_png: bool = True
    grid_trials: int = field(default=2, metadata=_rng(1))
    video: bool = False  # best.mp4 at the end of a run (also --video)
    video_starts: int = field(default=4, metadata=_rng(1, 100))  # that many spread test starts, one after another
    video_every: int = field(default=4, metadata=_rng(1))  # a frame every that many control steps
    video_size: int = field(default=480, metadata=_rng(16, 4096))  # square frames of that many pixels


@dataclass
class Config:
    method: int = field(default=5, metadata={"choices": METHODS})
    seed: int = field(default=0, metadata=_rng(0))
    generations: int = field(default=100, metadata=_rng(1))
    arena: str = "paper"
    # several layouts in one run (issue 16): every pattern picks one of them; [] for `arena` alone
    arenas: list = field(default_factory=list, metadata={"items": str})
    world: World = field(default_factory=World)
    evaluation: Evaluation = field(default_factory=Evaluation)
    robots: Robots = field(default_factory=Robots)
    patterns: Patterns = field(default_factory=Patterns)
    coevolution: Coevolution = field(default_factory=Coevolution)
    run: Run = field(default_factory=Run)

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


PRESETS = {
    # a smoke test of any method in well under a minute on 2 cores (too short to learn much)
    "quick": {"generations": 8, "robots.population": 30, "patterns.population": 8,
              "evaluation.max_steps": 400, "run.grid_trials": 1},
    # `make demo` (method 2): the paper's sizes on the planar model, the best controller filmed
    "demo": {"world.model": "planar", "run.video": True, "run.video_starts": 3, "run.video_every": 8,
             "run.video_size": 320},
}
# what a preset is for, said on the first line a run with it prints ({method}: the run's)
PRESET_NOTES = {
    "demo": ("demo: method {method} at the paper's sizes (100 robots, 100 generations, 2000 steps) on the planar "
             "robot, the best controller filmed from 3 test starts. `make demo` runs method 2 (the GA, a new random "
             "start each generation): of the paper's methods the one that learns the default layout in under "
             "3 minutes on 2 cores; method 5 takes about an hour there (docs/PERFORMANCE.md)"),
}


def flatten(d: dict, prefix: str = "") -> dict:
    """{'robots': {'population': 8}} -> {'robots.population': 8}."""
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(flatten(v, f"{prefix}{k}."))
        else:
            out[prefix + k] = v
    return out


def load_file(path: Path, chain: tuple = ()) -> tuple[dict, list]:
    """The merged raw mapping of a file and its `base:` chain, and the files read."""
    path = Path(path)
    data = files.read_yaml(path, "config file")
    base = data.pop("base", None)
    if base is None:
        return data, [path]
    if not isinstance(base, str) or not base.strip():
        raise KhepmjError(f"config file {path}: 'base' must be a file name (a config file relative to this one), "
                          f"got {base!r}")
    chain = chain + (path.resolve(),)
    parent_path = (path.parent / base).resolve()
    if parent_path in chain:
        cycle = " -> ".join(str(p) for p in chain[chain.index(parent_path):] + (parent_path,))
        raise KhepmjError(f"config file {path}: 'base: {base}' makes a cycle ({cycle}); a base chain must end in "
                          "a file without 'base'")
    parent, parent_files = load_file(parent_path, chain)
    return merge(parent, data), parent_files + [path]


def merge(base: dict, over: dict) -> dict:
    out = dict(base)
    for k, v in over.items():
        out[k] = merge(out[k], v) if isinstance(v, dict) and isinstance(out.get(k), dict) else v
    return out


def method_file(method: int) -> Path:
    if method not in METHODS or isinstance(method, bool):
        raise KhepmjError(f"unknown method {method} (accepted: 1 to {max(METHODS)}: the paper's section 5, and "
                          f"9-{max(METHODS)} beyond it, docs/MODEL.md)")
    return CONFIG_DIR / f"method{method}.yaml"


def apply_override(data: dict, assignment: str, where: str = "--set") -> dict:
    """data with `a.b=value` applied (value parsed as YAML)."""
    if "=" not in assignment:
        raise KhepmjError(f"{where} {assignment!r}: expected KEY=VALUE, e.g. robots.population=50")
    key, text = assignment.split("=", 1)
    try:
        value = yaml.safe_load(text)
    except yaml.YAMLError:
        value = text
    return set_key(data, key.strip(), value)


def set_key(data: dict, dotted: str, value) -> dict:
    parts = dotted.split(".")
    nested = value
    for part in reversed(parts):
        nested = {part: nested}
    return merge(data, nested)


def build(data: dict, source: str) -> Config:
    """A validated Config from a raw mapping; `source` names where it came from."""
    check_finite(data, source)
    cfg = _build(Config, data, source, "")
    check_combinations(cfg, source)
    return cfg


def check_finite(value, source: str, name: str = "") -> None:
    """Refuse .nan and .inf anywhere (nested lists too): every range check passes NaN, and an infinite
    rate or sigma fails deep inside a generation, after the run folder is made."""
    if isinstance(value, dict):
        for k, v in value.items():
            check_finite(v, source, f"{name}.{k}" if name else str(k))
    elif isinstance(value, list):
        for i, v in enumerate(value):
            check_finite(v, source, f"{name}[{i}]")
    elif isinstance(value, float) and not math.isfinite(value):
        raise KhepmjError(f"{source}: '{name}' = {value!r} is not a finite number (.nan and .inf are refused)")


def check_value(flag: str, key: str, value) -> None:
    """A command-line flag's value checked as config key `key` would be, and refused naming the flag
    (`--threads 0: ...`) rather than the config file it is applied to."""
    _build(Config, set_key({}, key, value), f"{flag} {value}", "")


def check_combinations(cfg: Config, source: str) -> None:
    """Refuse settings that would quietly turn one method into another, or fail at a run's end."""
    if cfg.run.video_size % 2:
        raise KhepmjError(f"{source}: 'run.video_size' = {cfg.run.video_size} must be even (an H.264 MP4's frames are)")
    check_optimizer(cfg, source)
    if cfg.coevolution.inter_generation and cfg.robots.optimizer == "ga" and not cfg.robots.elitism:
        raise KhepmjError(f"{source}: 'coevolution.inter_generation: true' needs 'robots.elitism: true' (without "
                          "it no robot outlives a generation and the record is the current generation's alone)")
    co = cfg.coevolution
    # the modified scheme's top k of each population judge the other: k past a population's size would
    # be clamped to all of it, quietly the standard scheme's step
    robots = "robots.cma.population" if cfg.robots.size() != cfg.robots.population else "robots.population"
    sizes = {robots: cfg.robots.size(), "patterns.population": cfg.patterns.population}
    for key, n in sizes.items():
        if co.scheme == "modified" and co.top_k > n:
            raise KhepmjError(f"{source}: 'coevolution.top_k' = {co.top_k} is larger than the {n} of {key} "
                              f"it selects from (accepted: 1 to {min(sizes.values())})")
    if co.pattern_sharing == "competitive" and not co.sharing:
        raise KhepmjError(f"{source}: 'coevolution.pattern_sharing: competitive' needs 'coevolution.sharing: true' "
                          "(without sharing there is nothing to share)")
    if co.archive_size > 0 and co.scheme in ("ga_fixed", "ga_random"):
        raise KhepmjError(f"{source}: 'coevolution.archive_size' = {co.archive_size} needs a co-evolution scheme "
                          f"(standard or modified; '{co.scheme}' has no patterns to archive); use 0")
    if co.archive_size > 0 and co.archive_sample > co.archive_size:
        raise KhepmjError(f"{source}: 'coevolution.archive_sample' = {co.archive_sample} is larger than "
                          f"'coevolution.archive_size' = {co.archive_size} (accepted: 1 to {co.archive_size})")


GA_KEYS = ("selection_rate", "crossover_rate", "mutation_rate", "mutation_sigma", "init_sigma", "elitism")


def check_optimizer(cfg: Config, source: str) -> None:
    """Refuse one optimiser's keys given to the other (they would be ignored), and CMA-ES settings that
    leave no robot to sample or no robot to keep a record."""
    r, ga, cma = cfg.robots, Robots(), Cma()
    if r.optimizer == "ga":
        given = [k for k in dataclasses.asdict(cma) if getattr(r.cma, k) != getattr(cma, k)]
        if given:
            raise KhepmjError(f"{source}: 'robots.cma.{given[0]}' = {getattr(r.cma, given[0])!r} is for CMA-ES, and "
                              "'robots.optimizer' is ga (the GA ignores it); set 'robots.optimizer: cma' or drop it")
        return
    given = [k for k in GA_KEYS if getattr(r, k) != getattr(ga, k)]
    if given:
        raise KhepmjError(f"{source}: 'robots.{given[0]}' = {getattr(r, given[0])!r} is for the GA, and "
                          "'robots.optimizer' is cma (CMA-ES ignores it; its keys are robots.cma.*); drop it")
    n = r.size()
    if n < 3:
        raise KhepmjError(f"{source}: CMA-ES needs at least 3 robots a generation (pycma fills 2 with its own "
                          f"mean-shift samples), got {n}")
    if cfg.coevolution.inter_generation and r.cma.survivors == 0:
        raise KhepmjError(f"{source}: 'coevolution.inter_generation: true' with CMA-ES needs 'robots.cma.survivors' "
                          ">= 1 (without survivors no robot outlives a generation and the record is the current "
                          "generation's alone); set it, or 'coevolution.inter_generation: false'")
    if cfg.coevolution.inter_generation and r.cma.survivors > n - 3:
        raise KhepmjError(f"{source}: 'robots.cma.survivors' = {r.cma.survivors} leaves CMA-ES no robot to sample "
                          f"in a generation of {n} (pycma fills 2 with its own mean-shift samples): at most {n - 3}, "
                          "or more robots")


def _build(cls, data, source, prefix):
    if not isinstance(data, dict):
        raise KhepmjError(f"{source}: '{prefix.rstrip('.')}' must be a mapping")
    fields = {f.name: f for f in dataclasses.fields(cls)}
    kwargs = {}
    for key, value in data.items():
        if key not in fields:
            near = difflib.get_close_matches(str(key), fields, n=1)
            hint = f"; did you mean '{prefix}{near[0]}'?" if near else f" (accepted: {', '.join(fields)})"
            raise KhepmjError(f"{source}: unknown key '{prefix}{key}'{hint}")
        f = fields[key]
        kwargs[key] = _value(f, value, source, prefix + key)
    return cls(**kwargs)


def _value(f, value, source, name):
    kind = f.type if not isinstance(f.type, str) else eval(f.type)  # noqa: S307 (our own annotations)
    if dataclasses.is_dataclass(kind):
        return _build(kind, value, source, name + ".")
    allowed = typing.get_args(kind) if isinstance(kind, types.UnionType) else (kind,)
    if value is None and type(None) in allowed:
        return None
    base = [t for t in allowed if t is not type(None)][0]
    ok = _is(value, base)
    if not ok:
        what = "a list of arena files (names or paths)" if "items" in f.metadata else _describe(base)
        raise KhepmjError(f"{source}: '{name}' must be {what}, got {value!r}")
    if base is float:
        value = float(value)
    if base is list:
        value = _names(value, source, name) if "items" in f.metadata else _start(value, source, name)
    meta = f.metadata
    if "choices" in meta and value not in meta["choices"]:
        raise KhepmjError(f"{source}: '{name}' = {value!r} is not one of {', '.join(map(str, meta['choices']))}")
    lo, hi = meta.get("lo"), meta.get("hi")
    if lo is not None and (value < lo or (meta.get("lo_open") and value == lo)):
        bound = f"> {lo}" if meta.get("lo_open") else f">= {lo}"
        raise KhepmjError(f"{source}: '{name}' = {value!r} is out of range (must be {bound}"
                          + (f" and <= {hi})" if hi is not None else ")"))
    if hi is not None and value > hi:
        raise KhepmjError(f"{source}: '{name}' = {value!r} is out of range (must be <= {hi})")
    return value


def _is(value, base) -> bool:
    if base is bool:
        return isinstance(value, bool)
    if base is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if base is float:
        return isinstance(value, int | float) and not isinstance(value, bool)
    return isinstance(value, base)


def _describe(base) -> str:
    return {bool: "true or false", int: "an integer", float: "a number", str: "a string",
            list: "a list [x mm, y mm, heading rad]"}[base]


def _names(value, source, name):
    if not all(isinstance(v, str) and v for v in value):
        raise KhepmjError(f"{source}: '{name}' must be a list of arena files (names or paths), got {value!r}")
    return list(value)


def _start(value, source, name):
    if len(value) != 3 or not all(_is(v, float) for v in value):
        raise KhepmjError(f"{source}: '{name}' must be [x mm, y mm, heading rad], got {value!r}")
    return [float(v) for v in value]


def load(method: int | None = None, config_file: Path | None = None, overrides=(),
         preset: str | None = None) -> tuple[Config, dict]:
    """The Config for a method (configs/methodN.yaml) or a file, with a preset and overrides."""
    path = Path(config_file) if config_file is not None else method_file(5 if method is None else method)
    data, _ = load_file(path)
    source = str(path)
    if method is not None:
        method_file(method)  # an unknown method named as such, not as the file's 'method' key
        if config_file is not None and data.get("method") not in (None, method):
            raise KhepmjError(f"--method {method} and --config {config_file} (method: {data['method']}) "
                              "disagree; give one of them, or a config file without a 'method' key")
        data = set_key(data, "method", method)
    if preset is not None or overrides:
        build(data, source)  # the file as written: a bad value there is named even where a flag replaces it
    if preset is not None:
        if preset not in PRESETS:
            raise KhepmjError(f"unknown preset '{preset}' (accepted: {', '.join(PRESETS)})")
        for key, value in PRESETS[preset].items():
            data = set_key(data, key, value)
    for assignment in overrides:
        data = apply_override(data, assignment)
        source = f"{path} with --set"
    return build(data, source), data
