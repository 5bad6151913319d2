"""A study's progress on stderr: cells done and running, and the time left."""

import sys
from pathlib import Path

from khepmj.evolution.runs import RunDir
from khepmj.study.folder import CELL_NAME, SUCCESS, cell_name, evaluations_per_generation, finished_cells, read_json


class Progress:
    """One line per event on stderr (cell started, cell done); a live line on a terminal.

    Time left: a method's mean wall time over its finished cells; a method with none yet is
    estimated from the seconds per evaluation of everything measured, times its evaluations.
    """

    def __init__(self, root: Path, grid: list, configs: dict, enabled: bool = True):
        self.root, self.grid, self.enabled = root, grid, enabled
        self.tty = enabled and sys.stderr.isatty()
        self.work = {m: evaluations_per_generation(c) * c.generations for m, c in configs.items()}
        self.walls = {}            # method -> [wall seconds of finished cells]
        self.measured = [0.0, 0]   # seconds, evaluations (finished cells and generations seen)
        for m, _, path in finished_cells(root):
            log = RunDir(path).log()
            wall = sum(float(r["wall_seconds"]) for r in log) + read_json(path / SUCCESS).get("test_wall_seconds", 0)
            self.walls.setdefault(m, []).append(wall)
            self.measured[0] += sum(float(r["wall_seconds"]) for r in log)
            self.measured[1] += sum(int(r["evaluations"]) for r in log)
        self.current = None

    def done(self) -> int:
        return sum((self.root / cell_name(m, s) / SUCCESS).is_file() for m, s in self.grid)

    def _estimate(self, method: int) -> float | None:
        if method in self.walls:
            return sum(self.walls[method]) / len(self.walls[method])
        if self.measured[1] == 0:
            return None
        return self.measured[0] / self.measured[1] * self.work[method]

    def left(self) -> str:
        total = 0.0
        for m, s in self.grid:
            if (self.root / cell_name(m, s) / SUCCESS).is_file():
                continue
            t = self._estimate(m)
            if t is None:
                return "time left unknown"
            if self.current and self.current[0] == cell_name(m, s):
                t *= 1 - self.current[1] / max(self.current[2], 1)
            total += t
        return f"about {_duration(total)} left"

    def status(self) -> str:
        running = 1 if self.current else 0
        return f"{self.done()}/{len(self.grid)} done, {running} running, {self.left()}"

    def line(self, text: str) -> None:
        if self.enabled:
            print(("\r\033[K" if self.tty else "") + text, file=sys.stderr, flush=True)

    def start(self, name: str, generation: int, generations: int) -> None:
        self.current = [name, generation, generations]
        what = f"resumed at generation {generation}" if generation else "started"
        self.line(f"{name}: {what} | {self.status()}")

    def generation(self, row: dict) -> None:
        self.current[1] = row["generation"] + 1
        self.measured[0] += row["wall_seconds"]
        self.measured[1] += row["evaluations"]
        if self.tty:
            print(f"\r\033[K{self.current[0]}: generation {self.current[1]}/{self.current[2]} | {self.status()}",
                  end="", file=sys.stderr, flush=True)

    def finish(self, name: str, rate: float, wall: float) -> None:
        """wall: the cell's seconds, all its generations (also before a resume) and its test."""
        self.walls.setdefault(int(CELL_NAME.match(name).group(1)), []).append(wall)
        self.current = None
        self.line(f"{name}: done, success rate {rate:.3f}, {wall:.1f} s | {self.status()}")

    def close(self) -> None:
        if self.tty:
            print(file=sys.stderr)


def _duration(seconds: float) -> str:
    if seconds < 90:
        return f"{seconds:.0f} s"
    if seconds < 5400:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"
