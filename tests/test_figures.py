"""What the figures say about themselves: evolution.png's F_MAX line and caption, grid.png's legend."""

import numpy as np
from matplotlib.patches import Circle

from khepmj.fitness import f_max
from khepmj.sim.protocol import lamp_success_rate, test_points
from khepmj.viz.pictures import grid_figure
from khepmj.viz.plots import evolution_figure


def _log(best):
    return [{"generation": g, "best_fitness": b, "mean_fitness": b / 2} for g, b in enumerate(best)]


def test_the_evolution_curve_marks_f_max_and_says_what_it_means():
    fig = evolution_figure(_log([10.0, 148.0, 30.0]), "method 2", max_steps=2000)
    ax = fig.axes[0]
    line = [ln for ln in ax.lines if ln.get_label().startswith("F_MAX")]
    assert len(line) == 1 and np.allclose(line[0].get_ydata(), f_max(2000)) and f_max(2000) == 148.0
    assert "F_MAX = 148" in [t.get_text() for t in ax.get_legend().get_texts()]
    caption = " ".join(t.get_text() for t in fig.texts)
    assert "drew its start inside the goal" in caption and "every robot scores F_MAX" in caption
    shorter = evolution_figure(_log([10.0]), max_steps=1000).axes[0]
    assert any(np.allclose(ln.get_ydata(), f_max(1000)) for ln in shorter.lines)


def _legend(fig):
    return [t.get_text() for t in fig.axes[0].get_legend().get_texts()]


def test_the_grid_picture_has_a_legend_for_its_marks(corner_world):
    points = test_points(corner_world)
    result = {"success_rate": 0.1, "per_point": [1] * 10 + [0] * 90, "points": points.tolist(), "trials": 1}
    path = np.column_stack([np.linspace(150, 300, 20), np.full(20, 480.0), np.zeros(20)])
    fig = grid_figure(corner_world, result, [path], goal_radius_mm=50.0)
    words = _legend(fig)
    assert any("test start" in w and "goals reached" in w for w in words)
    assert any("path" in w for w in words) and "goal: within 50 mm of the lamp" in words
    assert any("light range (250 mm)" in w for w in words) and "the lamp: the goal" in words
    goals = [p for p in fig.axes[0].patches if isinstance(p, Circle) and np.isclose(p.get_radius(), 50.0)]
    assert len(goals) == 1 and np.allclose(goals[0].center, corner_world.goal_mm)
    assert not any("path" in w for w in _legend(grid_figure(corner_world, result, [])))


def test_the_grid_picture_of_several_lamps_names_them(empty_world):
    def evaluate(genomes, jobs):
        from khepmj.sim.jobs import Outcomes

        n = len(jobs)
        return Outcomes(np.full(n, 500.0), np.full(n, 10), np.arange(n) % 7 == 0, 10)

    result = lamp_success_rate(np.zeros(323), empty_world, 3, trials=1, evaluate=evaluate)
    fig = grid_figure(empty_world, result, [], goal_radius_mm=50.0)
    assert "lamps tested (number: success rate)" in _legend(fig)
    goals = [p for p in fig.axes[0].patches if isinstance(p, Circle) and np.isclose(p.get_radius(), 50.0)]
    assert len(goals) == 3
