"""A run's progress: a bar on a terminal, one line per generation anywhere else (logs, CI, `| tee`)."""

import shutil
import sys

from tqdm import tqdm


class Progress:
    """On a terminal, a bar: generation, evaluations per second, best fitness, time left. Elsewhere
    one line per generation: generation, best, mean, reached fraction, seconds. Nothing when off."""

    def __init__(self, total: int, done: int = 0, enabled: bool = True, stream=None):
        self.stream = stream or sys.stderr
        self.total = total
        self.lines = enabled and not self.stream.isatty()
        width = shutil.get_terminal_size((0, 0)).columns
        # a terminal that reports no size (some ptys) would get an empty bar: give it 100 x 20
        self.bar = tqdm(total=total, initial=done, unit="gen", dynamic_ncols=width > 0,
                        ncols=None if width > 0 else 100, nrows=None if width > 0 else 20,
                        disable=not enabled or self.lines, file=self.stream)
        self.best = float("-inf")

    def update(self, row: dict) -> None:
        self.best = max(self.best, row["best_fitness"])
        if self.lines:
            print(f"generation {row['generation'] + 1}/{self.total}: best {row['best_fitness']:.1f}, "
                  f"mean {row['mean_fitness']:.1f}, reached {row['reached_fraction']:.2f}, "
                  f"{row['wall_seconds']:.1f} s", file=self.stream, flush=True)
            return
        rate = row["evaluations"] / max(row["wall_seconds"], 1e-9)
        self.bar.set_postfix_str(f"gen {row['generation']} | {rate:,.0f} eval/s | best {self.best:.1f}")
        self.bar.update(1)

    def close(self) -> None:
        self.bar.close()
