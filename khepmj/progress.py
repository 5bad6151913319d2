"""Progress on stderr: a bar on a terminal, lines anywhere else (logs, CI, `| tee`), nothing when off.

`Progress` is a run's bar, one tick per generation; `stage(name, total, unit)` is any other long
step (a video, the 100-start test): a bar with time left on a terminal, elsewhere a line when its
first unit is done, one every LOG_EVERY_S while it runs and one when it ends.
"""

import os
import shutil
import sys
import time

from tqdm import tqdm

LOG_EVERY_S = 30.0  # a stage's line in a log while it runs: often enough to see it move, rarely enough to read


def _bar(total: int, done: int, unit: str, enabled: bool, stream, desc: str | None = None) -> tqdm:
    try:
        width = os.get_terminal_size(stream.fileno()).columns
    except (AttributeError, OSError, ValueError):
        width = 0
    # a terminal that reports no size (some ptys) would get an empty bar: $COLUMNS wide, else 100 x 20
    return tqdm(total=total, initial=done, unit=unit, desc=desc, dynamic_ncols=width > 0,
                ncols=None if width > 0 else shutil.get_terminal_size((100, 20)).columns or 100,
                nrows=None if width > 0 else 20, disable=not enabled, file=stream)


class Progress:
    """On a terminal, a bar: generation, evaluations per second, the generation's best_selection (the
    score the saved best controller was chosen by, log.csv's column), time left. Elsewhere one line per
    generation: generation, best_selection, best and mean fitness, reached fraction, seconds."""

    def __init__(self, total: int, done: int = 0, enabled: bool = True, stream=None):
        self.stream = stream or sys.stderr
        self.total = total
        self.lines = enabled and not self.stream.isatty()
        self.bar = _bar(total, done, "gen", enabled and not self.lines, self.stream)

    def update(self, row: dict) -> None:
        if self.lines:
            print(f"generation {row['generation'] + 1}/{self.total}: best_selection {row['best_selection']:.2f} "
                  f"(best {row['best_fitness']:.1f}, mean {row['mean_fitness']:.1f}), "
                  f"reached {row['reached_fraction']:.2f}, {row['wall_seconds']:.1f} s", file=self.stream, flush=True)
            return
        rate = row["evaluations"] / max(row["wall_seconds"], 1e-9)
        self.bar.set_postfix_str(f"gen {row['generation']} | {rate:,.0f} eval/s | "
                                 f"best_selection {row['best_selection']:.2f}")
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()


class Stage:
    """One long step counted in units (frames, runs); see the module docstring. Use it as a context:
    a step that fails clears its bar and prints no line of its own, so its error stays one line."""

    def __init__(self, name: str, total: int, unit: str, enabled: bool = True, stream=None, clock=time.monotonic):
        self.name, self.total, self.unit, self.clock = name, int(total), unit, clock
        self.stream = stream or sys.stderr
        self.lines = enabled and not self.stream.isatty()
        self.bar = _bar(self.total, 0, unit, enabled and not self.lines, self.stream, desc=name)
        self.done, self.started, self.said = 0, clock(), None

    def update(self, n: int = 1) -> None:
        self.done += n
        if not self.lines:
            self.bar.update(n)
            return
        now = self.clock()
        if self.said is None or now - self.said >= LOG_EVERY_S:
            self._say(self._so_far(now) if self.said is not None else f"{self.total} {self.unit}, started")
            self.said = now

    def _so_far(self, now: float) -> str:
        spent = now - self.started
        left = spent * (self.total - self.done) / max(self.done, 1)
        return f"{self.done}/{self.total} {self.unit}, {spent:.0f} s, about {left:.0f} s left"

    def _say(self, text: str) -> None:
        print(f"{self.name}: {text}", file=self.stream, flush=True)

    def close(self, failed: bool = False) -> None:
        if failed:
            self.bar.leave = False  # the error line follows on a clean line
        self.bar.close()
        if self.lines and not failed:
            self._say(f"done, {self.done} {self.unit} in {self.clock() - self.started:.1f} s")

    def __enter__(self) -> "Stage":
        return self

    def __exit__(self, kind, value, tb) -> None:
        self.close(failed=kind is not None)


def stage(name: str, total: int, unit: str, enabled: bool = True, stream=None) -> Stage:
    """A Stage to use with `with`: `with stage("video a.mp4", 2064, "frames") as s: ... s.update()`."""
    return Stage(name, total, unit, enabled, stream)
