"""A run folder: config.yaml, log.csv, patterns.csv, best.npz, checkpoint.npz, figures.

Everything is written atomically (a temporary file, fsync, rename), so a kill at any
moment leaves the last complete generation readable. Checkpoints are plain numpy
arrays (npz without pickle): loading one never executes code. Every file is read through
khepmj.files, so one damaged by other means (a disk filled, a copy cut) is refused in one line.
"""

import csv
import io
import os
from contextlib import contextmanager
from datetime import datetime
from pathlib import Path

import numpy as np
import yaml

from khepmj import files
from khepmj.errors import KhepmjError
from khepmj.evolution.coevolution import LOG_COLUMNS, Generation, State, initial_state

CONFIG = "config.yaml"
LOG = "log.csv"
PATTERNS = "patterns.csv"
CHECKPOINT = "checkpoint.npz"
BEST = "best.npz"
PATTERN_COLUMNS = ("generation", "pattern", "x_mm", "y_mm", "heading", "difficulty_sum")
# the sections every run's config.yaml has held (`arenas` came later): one without them was cut short
CONFIG_SECTIONS = ("method", "seed", "generations", "arena", "world", "evaluation", "robots", "patterns",
                   "coevolution", "run")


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
        if path.exists() and not path.is_dir():
            raise KhepmjError(f"--out {path}: is a file, not a run folder; choose a new or empty folder")
        if path.exists() and any(path.iterdir()):
            raise KhepmjError(f"--out {path} already exists and is not empty: choose another folder, "
                              f"or continue it with --resume {path}")
        try:
            path.mkdir(parents=True, exist_ok=True)
            atomic_write(path / CONFIG, yaml.safe_dump(config, sort_keys=False).encode())
            atomic_write(path / LOG, (",".join(LOG_COLUMNS) + "\n").encode())
            atomic_write(path / PATTERNS, (",".join(pattern_columns(config)) + "\n").encode())
        except OSError as exc:  # a parent that is a file, a read-only or virtual file system
            raise KhepmjError(f"--out {path}: cannot be made or written ({exc.strerror or exc}); choose a folder "
                              "that can be") from None
        return cls(path)

    @classmethod
    def open(cls, path) -> "RunDir":
        path = Path(path)
        if not (path / CONFIG).is_file() or not (path / LOG).is_file():
            raise KhepmjError(f"--resume {path}: not a run folder (no {CONFIG} and {LOG})")
        return cls(path)

    def config(self, whole: bool = False) -> dict:
        """config.yaml as a dict; whole: it must hold every section RunDir.create writes (to resume a run;
        a hand-made folder for evaluate or render may hold only some)."""
        data = files.read_yaml(self.path / CONFIG)
        missing = [k for k in CONFIG_SECTIONS if k not in data] if whole else []
        if missing:
            raise KhepmjError(f"{self.path / CONFIG}: has no {', '.join(missing)} (every run's config.yaml holds "
                              f"{', '.join(CONFIG_SECTIONS)}): {files.CUT}")
        return data

    def discard_unstarted(self, made: bool) -> None:
        """Remove the files create() wrote, and the folder if `made` (it did not exist before), when no
        generation was saved and nothing else is there; otherwise leave everything as it is."""
        mine = {CONFIG, LOG, PATTERNS}
        try:
            if {p.name for p in self.path.iterdir()} - mine or self.log():
                return
            for name in mine:
                (self.path / name).unlink(missing_ok=True)
            if made:
                self.path.rmdir()
        except (OSError, KhepmjError):
            pass  # left as it is: the error that brought us here is the one to report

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
        return files.read_csv(self.path / PATTERNS)[0]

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
        arrays = files.read_npz(path, "a checkpoint")
        try:
            return State.from_arrays(arrays)
        except KeyError as exc:
            raise KhepmjError(f"{path}: not a checkpoint: it has no {exc} array ({files.CUT})") from None

    def truncate(self, generations: int) -> None:
        """Drop log and pattern rows past the checkpoint (a kill between the two writes).

        Refuses a log or patterns that lack rows before the checkpoint (log.csv replaced by an older
        copy, for example by a checkout, while checkpoint.npz went on; or cut short): resuming would
        leave a log with a hole, and every figure read off it wrong. Both are read, and checked, before
        either is written."""
        kept = {}
        for name in (LOG, PATTERNS):
            path = self.path / name
            rows = self.log() if name == LOG else self.patterns()
            before = [int(float(r["generation"])) < generations for r in rows]
            done = [int(float(r["generation"])) for r, b in zip(rows, before) if b]
            if (done if name == LOG else sorted(set(done))) != list(range(generations)):
                what = "generations" if name == LOG else "generations' patterns"
                raise KhepmjError(f"{path}: holds {len(set(done))} of the {generations} {what} before {CHECKPOINT} "
                                  "(the file was replaced or cut): the run cannot resume with a complete log; "
                                  "start it again in a new folder")
            lines = files.read_text(path).splitlines(keepends=True)
            kept[name] = (len(lines), [lines[0]] + [ln for ln, b in zip(lines[1:], before) if b])
        for name, (n, lines) in kept.items():
            if len(lines) != n:
                atomic_write(self.path / name, "".join(lines).encode())

    def log(self) -> list[dict]:
        header, rows = files.read_csv(self.path / LOG)
        unknown = [c for c in header if c not in LOG_COLUMNS]
        if unknown:
            raise KhepmjError(f"{self.path / LOG}: unknown column {unknown[0]!r} (columns: {', '.join(LOG_COLUMNS)})")
        return rows

    def patterns(self) -> list[dict]:
        return files.read_csv(self.path / PATTERNS)[1]

    def best_genome(self) -> np.ndarray:
        path = self.path / BEST
        if not path.exists():
            raise KhepmjError(f"{self.path}: no {BEST} yet (the run has not finished a generation)")
        arrays = files.read_npz(path, "a controller .npz")
        if "genome" not in arrays:
            raise KhepmjError(f"{path}: has no 'genome' array (keys: {', '.join(arrays) or 'none'}; {files.CUT})")
        return arrays["genome"]


@contextmanager
def new_run(path, config: dict):
    """RunDir.create for a run about to start: if what runs inside fails before its first generation is
    saved, the folder is taken back (RunDir.discard_unstarted), so that the command, corrected, runs again
    rather than finding its --out taken; a folder that was there before is never removed."""
    path = Path(path)
    made = not path.exists()
    rundir = RunDir.create(path, config)
    try:
        yield rundir
    except BaseException:
        rundir.discard_unstarted(made)
        raise


def open_state(rundir: RunDir, cfg, world) -> State:
    """Where a run stands: its last checkpoint (log rows past it dropped), or generation 0.

    Without a checkpoint, a log may hold generation 0 only (a kill before its first checkpoint was
    written); a row of a later generation means the checkpoint was there and is gone (deleted, or
    a run folder copied without it, as the studies' committed cells are): refused, so that the log
    is not wiped and the run silently done again from generation 0."""
    state = rundir.load_checkpoint()
    if state is None:
        done = {int(float(r["generation"])) for r in rundir.log()}
        if done - {0}:
            raise KhepmjError(f"{rundir.path / CHECKPOINT}: missing, while {rundir.path / LOG} holds {len(done)} "
                              "generations: the run cannot go on from where it stopped; put checkpoint.npz back, or "
                              f"run it again in a new folder (--config {rundir.path / CONFIG})")
        state = initial_state(cfg, world)
    rundir.truncate(state.generation)
    return state

