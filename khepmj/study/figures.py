"""A study's figures (matplotlib Agg): success by method, fitness over generations, patterns of 3 beside 4,
and where each method's runs fail among the test's start points."""

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from khepmj.study.paper_results import PAPER
from khepmj.viz.pictures import draw_arena


def write_all(root: Path, d, cells: list, methods: list) -> list:
    """The figures that the cells allow; [(file name, caption)]."""
    out = [("success.png", success_figure(root / "success.png", cells, methods, PAPER)),
           ("fitness.png", fitness_figure(root / "fitness.png", cells))]
    have = {c["method"] for c in cells}
    if {3, 4} <= have:
        out.append(("patterns.png", patterns_figure(root / "patterns.png", d, cells)))
    caption = points_figure(root / "points.png", d, cells)
    if caption:
        out.append(("points.png", caption))
    return out


def _save(fig: Figure, path: Path) -> None:
    FigureCanvasAgg(fig).print_png(str(path))


def success_figure(path: Path, cells: list, methods: list, paper: dict) -> str:
    fig = Figure(figsize=(7, 4.2), dpi=110)
    ax = fig.add_subplot()
    rng = np.random.default_rng(0)  # the dots' sideways jitter only
    for r in methods:
        m = r["method"]
        rates = [100 * c["success_rate"] for c in cells if c["method"] == m]
        ax.scatter(m + rng.uniform(-0.15, 0.15, len(rates)), rates, s=14, color="C0", alpha=0.7, zorder=2)
        ax.errorbar(m + 0.3, 100 * r["mean"], yerr=[[100 * (r["mean"] - r["ci_low"])],
                                                      [100 * (r["ci_high"] - r["mean"])]],
                    fmt="o", color="black", capsize=4, zorder=3)
        if m in paper:
            ax.plot(m + 0.3, paper[m][0], "x", color="C3", ms=9, mew=2, zorder=4)
    ax.plot([], [], "o", color="C0", label="a run")
    ax.errorbar([], [], yerr=[], fmt="o", color="black", label="mean, 95 % CI")
    ax.plot([], [], "x", color="C3", mew=2, label="paper's mean (Tables 1-2)")
    last = max([8] + [r["method"] for r in methods])  # the paper's eight, and 9-12 when present
    ax.set_xticks(range(1, last + 1))
    ax.set_xlim(0.5, last + 0.8)
    ax.set_ylim(-3, 103)
    ax.set_xlabel("method")
    ax.set_ylabel("success rate (%)")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="lower center", bbox_to_anchor=(0.5, 1.0), ncol=3, frameon=False)
    fig.tight_layout()
    _save(fig, path)
    return "success rate by method"


def fitness_figure(path: Path, cells: list) -> str:
    present = sorted({c["method"] for c in cells})
    cols = min(4, len(present))
    rows = -(-len(present) // cols)
    fig = Figure(figsize=(3.2 * cols, 2.6 * rows), dpi=100)
    for i, m in enumerate(present):
        ax = fig.add_subplot(rows, cols, i + 1)
        mine = [c for c in cells if c["method"] == m]
        n = min(len(c["mean_fitness"]) for c in mine)
        for key, colour, label in (("best_series", "C3", "best robot"), ("mean_fitness", "C0", "population mean")):
            series = np.array([c[key][:n] for c in mine])
            mean, sd = series.mean(axis=0), series.std(axis=0)
            ax.plot(np.arange(n), mean, color=colour, label=label)
            ax.fill_between(np.arange(n), mean - sd, mean + sd, color=colour, alpha=0.2, lw=0)
        ax.set_title(f"method {m} ({len(mine)} runs)", fontsize=9)
        ax.set_xlabel("generation", fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(alpha=0.3)
        if i == 0:
            ax.set_ylabel("fitness", fontsize=8)
            ax.legend(fontsize=7)
    fig.suptitle("fitness over generations: mean over runs, band = one standard deviation", fontsize=9)
    fig.tight_layout()
    _save(fig, path)
    return "fitness over generations (the paper's Fig. 6 and 7)"


def patterns_figure(path: Path, d, cells: list) -> str:
    from khepmj.world.world import World

    world = World(d.arena)
    fig = Figure(figsize=(9, 4.6), dpi=100)
    for i, m in enumerate((3, 4)):
        cell = min((c for c in cells if c["method"] == m), key=lambda c: c["seed"])
        ax = fig.add_subplot(1, 2, i + 1)
        draw_arena(ax, world)
        p = cell["patterns"]
        ax.quiver(p[:, 0], p[:, 1], np.cos(p[:, 2]), np.sin(p[:, 2]), color="C3", scale=25, width=0.006)
        ax.scatter(p[:, 0], p[:, 1], color="C3", s=18, zorder=3)
        ax.set_title(f"method {m}, seed {cell['seed']}: last generation's patterns", fontsize=9)
    fig.tight_layout()
    _save(fig, path)
    return "patterns of the last generation, method 3 beside method 4 (the paper's Fig. 8 and 9)"


def points_figure(path: Path, d, cells: list) -> str | None:
    """A panel per method: the arena with each test start coloured by its share of the method's trials that
    reached the goal (all runs together), ticked with its heading."""
    from khepmj.study.folder import start_point_shares
    from khepmj.world.world import World

    found = {m: start_point_shares(cells, m) for m in sorted({c["method"] for c in cells})}
    found = {m: f for m, f in found.items() if f is not None}
    if not found:
        return None
    world = World(d.arena)
    cols = min(5, len(found))
    rows = -(-len(found) // cols)
    fig = Figure(figsize=(2.5 * cols + 1.0, 2.7 * rows), dpi=100)
    dots = None
    for i, (m, (points, shares)) in enumerate(found.items()):
        ax = fig.add_subplot(rows, cols, i + 1)
        draw_arena(ax, world)
        dots = ax.scatter(points[:, 0], points[:, 1], c=100 * shares.mean(axis=0), cmap="RdYlGn", vmin=0,
                          vmax=100, s=16, edgecolors="black", linewidths=0.3, zorder=3)
        ax.quiver(points[:, 0], points[:, 1], np.cos(points[:, 2]), np.sin(points[:, 2]), angles="xy",
                  scale_units="xy", scale=1 / 30, width=0.004, color="black", zorder=4)
        ax.set_title(f"method {m} ({len(shares)} run{'s' if len(shares) > 1 else ''}): {100 * shares.mean():.1f} %",
                     fontsize=8)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_xlabel("")
        ax.set_ylabel("")
    fig.subplots_adjust(left=0.01, right=0.86, bottom=0.02, top=0.92, wspace=0.06, hspace=0.16)
    bar = fig.colorbar(dots, cax=fig.add_axes([0.89, 0.12, 0.015, 0.76]))
    bar.set_label("goals reached from the start, % of the method's trials", fontsize=8)
    _save(fig, path)
    return "where each method fails: every test start's share of goals reached, over the method's runs"
