"""The paper's Fig. 2 with results on it: the arena from above, the 100 test start points
coloured by how often the controller reached the lamp from them, and a few of its paths.

Matplotlib's Agg canvas (no pyplot, no display); obstacles come from world.footprints.
"""

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Circle, Polygon

from khepmj.world.sensors import LIGHT_RANGE_MM
from khepmj.world.world import World

OBSTACLE_COLOUR = "#8c6648"


def plan_bounds_mm(world: World) -> tuple[np.ndarray, np.ndarray]:
    """Lower-left and upper-right corners (mm) of everything that stands in the arena."""
    fp = world.footprints
    c, s = np.abs(np.cos(fp.box_yaw)), np.abs(np.sin(fp.box_yaw))
    reach = np.stack([c * fp.box_half[:, 0] + s * fp.box_half[:, 1],
                      s * fp.box_half[:, 0] + c * fp.box_half[:, 1]], -1)
    lows = np.concatenate([fp.box_centre - reach, fp.disc_centre - fp.disc_radius[:, None]])
    highs = np.concatenate([fp.box_centre + reach, fp.disc_centre + fp.disc_radius[:, None]])
    return lows.min(axis=0), highs.max(axis=0)


def grid_figure(world: World, result: dict, paths: list, goal_radius_mm: float | None = None) -> Figure:
    """Start points coloured by success count (result from protocol.success_rate), paths on top, and
    a legend below saying what each mark is; goal_radius_mm: the goal circle around each lamp tested.

    A result of protocol.lamp_success_rate (several lamps) colours each start by its successes over
    all lamps (the starts of the first lamp's test drawn; the others differ only near their lamps)
    and draws the lamps tested, numbered, with each one's rate."""
    figure = Figure(figsize=(6.4, 6.0), dpi=100)
    ax = figure.add_axes((0.08, 0.2, 0.8, 0.74))  # room below for the legend
    lamps = result.get("lamps")
    draw_arena(ax, world, goal=lamps is None)
    goals = [world.goal_mm] if lamps is None else [lamp["lamp_mm"] for lamp in lamps]
    for goal in goals if goal_radius_mm else []:
        ax.add_patch(Circle(goal, goal_radius_mm, fill=False, color="darkgoldenrod", lw=1.2, zorder=4))
    if lamps is not None:
        points = np.asarray(lamps[0]["points"])
        counts = np.sum([lamp["per_point"] for lamp in lamps], axis=0)
        result = dict(result, trials=result["trials"] * len(lamps))
        for j, lamp in enumerate(lamps):
            ax.plot(*lamp["lamp_mm"], "*", color="gold", ms=15, mec="darkgoldenrod", zorder=5)
            ax.annotate(f"{j}: {100 * lamp['success_rate']:.0f} %", lamp["lamp_mm"], xytext=(6, 5),
                        textcoords="offset points", fontsize=7, zorder=6,
                        bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.8))
    else:
        points = np.asarray(result["points"])
        counts = np.asarray(result["per_point"])
    for p in paths:
        ax.plot(p[:, 0], p[:, 1], color="tab:blue", lw=1.2, alpha=0.8, zorder=2)
        ax.plot(*p[-1, :2], "o", color="tab:blue", ms=3, zorder=2)
    dots = ax.scatter(points[:, 0], points[:, 1], c=counts, cmap="RdYlGn", vmin=0, vmax=result["trials"],
                      s=46, edgecolors="black", linewidths=0.5, zorder=3)
    # a short tick from each point shows the heading it starts with
    ax.quiver(points[:, 0], points[:, 1], np.cos(points[:, 2]), np.sin(points[:, 2]), angles="xy",
              scale_units="xy", scale=1 / 35, width=0.003, color="black", zorder=4)
    ticks = np.arange(result["trials"] + 1) if result["trials"] <= 10 else None
    bar = figure.colorbar(dots, ax=ax, shrink=0.85, ticks=ticks)
    bar.set_label(f"goals reached out of {result['trials']} trials" + (" (all lamps)" if lamps else ""))
    tested = f"{len(lamps)} lamps x {result['trials'] // len(lamps)} trials" if lamps else f"{result['trials']} trials"
    ax.set_title(f"{world.arena_path.name}: success rate {100 * result['success_rate']:.1f} % "
                 f"({tested} x {len(points)} starts)", fontsize=10)
    _legend(ax, bool(len(paths)), goal_radius_mm, lamps is not None)
    return figure


def _legend(ax, paths: bool, goal_radius_mm: float | None, several: bool) -> None:
    """What the marks of grid_figure are, in a legend under the picture."""
    lamp = "lamps tested (number: success rate)" if several else "the lamp: the goal"
    marks = [(Line2D([], [], ls="", marker="o", mfc="yellowgreen", mec="black", ms=7),
              "test start: colour = goals reached (bar)"),
             (Line2D([], [], color="black", lw=1), "its heading at the start"),
             (Line2D([], [], ls="", marker="*", color="gold", mec="darkgoldenrod", ms=12), lamp)]
    if goal_radius_mm:
        marks.append((Line2D([], [], ls="", marker="o", mfc="none", mec="darkgoldenrod", ms=11),
                      f"goal: within {goal_radius_mm:g} mm of the lamp"))
    if not several:
        marks.append((Line2D([], [], ls="--", color="goldenrod", lw=1),
                      f"the lamp's light range ({LIGHT_RANGE_MM:g} mm)"))
    if paths:
        marks += [(Line2D([], [], color="tab:blue", lw=1.2, marker="o", ms=3, markevery=[-1]),
                   "a path (trial 0) and where it ended")]
    ax.legend(*zip(*marks), loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, fontsize=7, frameon=False)


def save_png(figure: Figure, path: Path) -> None:
    FigureCanvasAgg(figure).print_png(str(path))


def draw_arena(ax, world: World, goal: bool = True) -> None:
    """Obstacles, walls and lamps (with their 250 mm light range) from above, in mm; goal False
    leaves out the arena's goal lamp (a picture of other lamps draws its own)."""
    fp = world.footprints
    for centre, half, yaw in zip(fp.box_centre, fp.box_half, fp.box_yaw):
        corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * half
        rot = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
        ax.add_patch(Polygon(corners @ rot.T + centre, closed=True, color=OBSTACLE_COLOUR, zorder=1))
    for centre, radius in zip(fp.disc_centre, fp.disc_radius):
        ax.add_patch(Circle(centre, radius, color=OBSTACLE_COLOUR, zorder=1))
    for k, lamp in enumerate(world.lamps_mm):
        if k == 0 and not goal:
            continue
        ax.add_patch(Circle(lamp, LIGHT_RANGE_MM, fill=False, ls="--", color="goldenrod", lw=1, zorder=1))
        ax.plot(*lamp, "*", color="gold" if k == 0 else "khaki", ms=16, mec="darkgoldenrod", zorder=4)
    lo, hi = plan_bounds_mm(world)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal")
    ax.set_facecolor("#d2d2cf")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
