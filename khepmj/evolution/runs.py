"""A run folder: config.yaml, log.csv, patterns.csv, best.npz, checkpoint.npz, figures.

Everything is written atomically (a temporary file, fsync, rename), so a kill at any
moment leaves the last complete generation readable. Checkpoints are plain numpy
arrays (npz without pickle): loading one never executes code.
"""

import csv
import io
import os
from datetime import datetime
from pathlib import Path

import numpy as np
import yaml

from khepmj.errors import KhepmjError
from khepmj.evolution.coevolution import LOG_COLUMNS, Generation, State, initial_state

CONFIG = "config.yaml"
LOG = "log.csv"
PATTERNS = "patterns.csv"
CHECKPOINT = "checkpoint.npz"
BEST = "best.npz"
PATTERN_COLUMNS = ("generation", "pattern", "x_mm", "y_mm", "heading", "difficulty_sum")


def pattern_columns(config: dict) -> tuple[str, ...]:
    """patterns.csv's columns for a run's config: the paper's, and a pattern's lamp and arena
    when it carries them (khepmj.evolution.patterns), before difficulty_sum."""
    extra = (("lamp_x_mm", "lamp_y_mm") if (config.get("patterns") or {}).get("any_goal") else ()) + \
        (("arena",) if len(config.get("arenas") or []) > 1 else ())
    return PATTERN_COLUMNS[:5] + extra + PATTERN_COLUMNS[5:]


def default_dir(method: int) -> Path:
    return Path("runs") / f"method{method}-{datetime.now().strftime('%Y%m%d-%H%M%S')}"


def atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(f".{path.name}.tmp")
    with open(tmp, "wb") as f:
        f.write(data)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def _npz_bytes(arrays: dict) -> bytes:
    buf = io.BytesIO()
    np.savez(buf, **arrays)
    return buf.getvalue()


def _fmt(v) -> str:
    return repr(float(v)) if isinstance(v, float | np.floating) else str(v)


class RunDir:
    """One run's folder."""

    def __init__(self, path):
        self.path = Path(path)

    @classmethod
    def create(cls, path, config: dict) -> "RunDir":
        """A new run folder; refuses one that already holds anything."""
        path = Path(path)
        if path.exists() and (not path.is_dir() or any(path.iterdir())):
            raise KhepmjError(f"--out {path} already exists and is not empty: choose another folder, "
                              f"or continue it with --resume {path}")
        path.mkdir(parents=True, exist_ok=True)
        run = cls(path)
        atomic_write(path / CONFIG, yaml.safe_dump(config, sort_keys=False).encode())
        atomic_write(path / LOG, (",".join(LOG_COLUMNS) + "\n").encode())
        atomic_write(path / PATTERNS, (",".join(pattern_columns(config)) + "\n").encode())
        return run

    @classmethod
    def open(cls, path) -> "RunDir":
        path = Path(path)
        if not (path / CONFIG).is_file() or not (path / LOG).is_file():
            raise KhepmjError(f"--resume {path}: not a run folder (no {CONFIG} and {LOG})")
        return cls(path)

    def config(self) -> dict:
        try:
            return yaml.safe_load((self.path / CONFIG).read_text())
        except yaml.YAMLError:
            raise KhepmjError(f"{self.path / CONFIG}: malformed YAML") from None

    def save(self, state: State, gen: Generation) -> None:
        """After a generation: log row, patterns, best controller, then the checkpoint."""
        self._append(LOG, [[_fmt(gen.row[c]) for c in LOG_COLUMNS]])
        genes = self._pattern_header()[2:-1]
        rows = [[gen.row["generation"], i] + [str(int(v)) if c == "arena" else _fmt(v) for c, v in zip(genes, p)]
                + [_fmt(d)] for i, (p, d) in enumerate(zip(gen.patterns, gen.difficulty_sum))]
        self._append(PATTERNS, rows)
        atomic_write(self.path / BEST, _npz_bytes({"genome": state.best, "fitness": state.best_fitness,
                                                   "generation": state.generation - 1}))
        atomic_write(self.path / CHECKPOINT, _npz_bytes(state.arrays()))

    def _pattern_header(self) -> list[str]:
        with open(self.path / PATTERNS) as f:
            return f.readline().strip().split(",")

    def _append(self, name, rows):
        # rewrite whole: the file stays valid at every instant
        path = self.path / name
        text = path.read_text()
        buf = io.StringIO()
        csv.writer(buf, lineterminator="\n").writerows(rows)
        atomic_write(path, (text + buf.getvalue()).encode())

    def load_checkpoint(self) -> State | None:
        path = self.path / CHECKPOINT
        if not path.exists():
            return None
        try:
            with np.load(path, allow_pickle=False) as a:
                return State.from_arrays({k: a[k] for k in a.files})
        except (OSError, ValueError, KeyError) as exc:
            raise KhepmjError(f"{path}: unreadable checkpoint ({exc})") from None

    def truncate(self, generations: int) -> None:
        """Drop log and pattern rows past the checkpoint (a kill between the two writes).

        Refuses a log that lacks rows before the checkpoint (log.csv replaced by an older copy, for
        example by a checkout, while checkpoint.npz went on): resuming would leave a log with a
        hole, and every figure read off it wrong."""
        for name in (LOG, PATTERNS):
            path = self.path / name
            lines = path.read_text().splitlines(keepends=True)
            kept = [lines[0]] + [ln for ln in lines[1:] if int(ln.split(",", 1)[0]) < generations]
            if name == LOG and [int(ln.split(",", 1)[0]) for ln in kept[1:]] != list(range(generations)):
                raise KhepmjError(f"{path}: holds {len(kept) - 1} of the {generations} generations before "
                                  f"{CHECKPOINT} (the log was replaced or cut): the run cannot resume "
                                  f"with a complete log; start it again in a new folder")
            if len(kept) != len(lines):
                atomic_write(path, "".join(kept).encode())

    def log(self) -> list[dict]:
        with open(self.path / LOG) as f:
            return list(csv.DictReader(f))

    def patterns(self) -> list[dict]:
        with open(self.path / PATTERNS) as f:
            return list(csv.DictReader(f))

    def best_genome(self) -> np.ndarray:
        path = self.path / BEST
        if not path.exists():
            raise KhepmjError(f"{self.path}: no {BEST} yet (the run has not finished a generation)")
        with np.load(path, allow_pickle=False) as a:
            return a["genome"]


def open_state(rundir: RunDir, cfg, world) -> State:
    """Where a run stands: its last checkpoint (log rows past it dropped), or generation 0."""
    state = rundir.load_checkpoint() or initial_state(cfg, world)
    rundir.truncate(state.generation)
    return state

