"""The terminal progress bar: generation, evaluations per second, best fitness, time left."""

import shutil
import sys

from tqdm import tqdm


class Progress:
    """Quiet when stderr is not a terminal (logs, CI, pipes)."""

    def __init__(self, total: int, done: int = 0, enabled: bool = True):
        width = shutil.get_terminal_size((0, 0)).columns
        # a terminal that reports no size (some ptys) would get an empty bar: give it 100 x 20
        self.bar = tqdm(total=total, initial=done, unit="gen", dynamic_ncols=width > 0,
                        ncols=None if width > 0 else 100, nrows=None if width > 0 else 20,
                        disable=not (enabled and sys.stderr.isatty()))
        self.best = float("-inf")

    def update(self, row: dict) -> None:
        self.best = max(self.best, row["best_fitness"])
        rate = row["evaluations"] / max(row["wall_seconds"], 1e-9)
        self.bar.set_postfix_str(f"gen {row['generation']} | {rate:,.0f} eval/s | best {self.best:.1f}")
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()
