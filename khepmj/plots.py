"""Figures of a run: the evolution curve (the paper's Fig. 6, 7) and the patterns (Fig. 8, 9)."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import patches  # noqa: E402

from khepmj.world import World  # noqa: E402


def draw_arena(ax, world: World) -> None:
    """Obstacles, walls and lamps from above, in mm."""
    fp = world.footprints
    for c, h, yaw in zip(fp.box_centre, fp.box_half, fp.box_yaw):
        corner = c - np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]]) @ h
        ax.add_patch(patches.Rectangle(corner, 2 * h[0], 2 * h[1], angle=np.rad2deg(yaw),
                                       color="#8b6a4f"))
    for c, r in zip(fp.disc_centre, fp.disc_radius):
        ax.add_patch(patches.Circle(c, r, color="#8b6a4f"))
    for i, lamp in enumerate(world.lamps_mm):
        ax.add_patch(patches.Circle(lamp, 250, fill=False, ls="--", color="#d4a000", lw=0.8))
        ax.plot(*lamp, marker="*", ms=16 if i == 0 else 10, color="#f0c000", mec="k")
    ax.set_xlim(-25, 1025)
    ax.set_ylim(-25, 1025)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")


def evolution_curve(log: list[dict], path: Path, title: str = "") -> None:
    gen = np.array([int(r["generation"]) for r in log])
    best = np.array([float(r["best_fitness"]) for r in log])
    mean = np.array([float(r["mean_fitness"]) for r in log])
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(gen, best, label="best robot", color="C3")
    ax.plot(gen, mean, label="population average", color="C0")
    ax.set_xlabel("generation")
    ax.set_ylabel("fitness (mean per evaluation)")
    ax.set_title(title or "evolution curve")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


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
