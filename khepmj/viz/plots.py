"""Figures of a run: the evolution curve (the paper's Fig. 6, 7) and the patterns (Fig. 8, 9)."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from khepmj.fitness import MAX_STEPS, f_max  # noqa: E402
from khepmj.viz.pictures import draw_arena  # noqa: E402
from khepmj.world.world import World  # noqa: E402


def evolution_curve(log: list[dict], path: Path, title: str = "", max_steps: int = MAX_STEPS) -> None:
    evolution_figure(log, title, max_steps).savefig(path, dpi=110)


def evolution_figure(log: list[dict], title: str = "", max_steps: int = MAX_STEPS) -> Figure:
    """Best and mean fitness per generation (log.csv's best_fitness, mean_fitness), with a line at
    F_MAX and a caption saying what a generation there means."""
    gen = np.array([int(r["generation"]) for r in log])
    best = np.array([float(r["best_fitness"]) for r in log])
    mean = np.array([float(r["mean_fitness"]) for r in log])
    top = f_max(max_steps)
    fig = Figure(figsize=(6, 4.6))
    ax = fig.add_axes((0.11, 0.25, 0.85, 0.68))
    ax.plot(gen, best, label="best robot", color="C3")
    ax.plot(gen, mean, label="population average", color="C0")
    ax.axhline(top, color="0.35", ls=":", lw=1.2, label=f"F_MAX = {top:.0f}")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness (mean per evaluation)")
    ax.set_title(title or "evolution curve")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.text(0.02, 0.02, f"F_MAX = {top:.0f} (dotted): the most a robot can score, the lamp reached at step 0.\n"
             "A generation at F_MAX drew its start inside the goal: every robot scores F_MAX there\n"
             "without moving (methods 1 and 2 draw one start per generation).", fontsize=7.5, color="0.25")
    return fig


def patterns_figure(world: World, patterns: np.ndarray, path: Path, title: str = "") -> None:
    """Evaluation patterns as arrows (start point and heading) on the arena."""
    fig, ax = plt.subplots(figsize=(5.5, 5.5))
    draw_arena(ax, world)
    ax.quiver(patterns[:, 0], patterns[:, 1], np.cos(patterns[:, 2]), np.sin(patterns[:, 2]),
              color="C3", scale=25, width=0.006)
    ax.scatter(patterns[:, 0], patterns[:, 1], color="C3", s=18, zorder=3)
    ax.set_title(title or "evaluation patterns")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
