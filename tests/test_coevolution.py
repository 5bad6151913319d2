"""The methods' switches do what the paper says, on small budgets."""

import numpy as np
import pytest

from khepmj import config
from khepmj.backends.local import LocalBackend, SimulatorSettings
from khepmj.evolution.coevolution import (
    Evolution,
    initial_state,
    inter_generation_fitness,
    record,
    sharing_counts,
    spread_mm,
)


def _evolution(world, method, overrides=()):
    cfg, _ = config.load(method, overrides=list(overrides))
    ev = cfg.evaluation
    backend = LocalBackend(SimulatorSettings(str(world.arena_path), ev.max_steps, ev.goal_radius_mm,
                                             ev.noise, ev.occlusion), threads=2, world=world)
    return cfg, Evolution(cfg, world, backend.evaluate)


SMALL = ["robots.population=10", "patterns.population=5", "evaluation.max_steps=30"]


@pytest.mark.parametrize("method,expected", [(1, 10), (2, 10), (3, 10 * 5 * 3), (5, 10 * 5 * 3),
                                             (6, 3 * 5 + 10 * 3 * 2), (8, 3 * 5 + 10 * 3 * 2)])
def test_evaluations_per_generation(corner_world, method, expected):
    cfg, evo = _evolution(corner_world, method, SMALL)
    _, gen = evo.step(initial_state(cfg, corner_world))
    assert gen.row["evaluations"] == expected


def test_paper_sizes_count_6000_and_660():
    # 100 x 20 + 100 x 20 x 2 and 100 x 2 x 3 + 20 x 3, as the paper's section 4.3
    std, _ = config.load(5)
    mod, _ = config.load(8)
    n, m = std.robots.population, std.patterns.population
    assert n * m + n * m * std.coevolution.robot_repeats == 6000
    k = mod.coevolution.top_k
    assert n * mod.coevolution.robot_repeats * k + m * k == 660


def test_sharing_counts_neighbours_within_R():
    pts = np.array([[0, 0, 0], [100, 0, 0], [600, 0, 0]], dtype=float)
    np.testing.assert_array_equal(sharing_counts(pts, 250), [2, 2, 1])


def test_inter_generation_fitness_is_the_mean_of_a_survivors_values(corner_world):
    cfg, evo = _evolution(corner_world, 8, SMALL)
    state = initial_state(cfg, corner_world)
    seen = []
    for _ in range(3):
        before = state
        state, gen = evo.step(state)
        seen.append(before)
    # the best robot of the last generation survived as an elite (row 0) with its record:
    # its window is the one it had, shifted by one generation, with the new value last
    prev = seen[-1]
    j = int(np.nonzero((prev.robots == state.robots[0]).all(axis=1))[0][0])
    np.testing.assert_array_equal(state.history[0][:-1], prev.history[j][1:])
    assert not np.isnan(state.history[0][-1])
    hist = state.history[0]
    valid = hist[~np.isnan(hist)]
    assert len(valid) >= 1
    assert state.robot_score[0] == pytest.approx(valid.mean())
    assert inter_generation_fitness(state.history[:1], "mean")[0] == pytest.approx(valid.mean())
    assert inter_generation_fitness(state.history[:1], "sum")[0] == pytest.approx(valid.sum())


def test_record_window_drops_the_oldest():
    h = np.full((1, 3), np.nan)
    for v in (1.0, 2.0, 3.0, 4.0):
        h = record(h, np.array([v]))
    np.testing.assert_array_equal(h, [[2.0, 3.0, 4.0]])
    assert inter_generation_fitness(h, "mean")[0] == 3.0


def test_sharing_spreads_the_patterns(corner_world):
    spreads = {}
    for method in (3, 4):
        vals = []
        for seed in (0, 1, 2):
            cfg, evo = _evolution(corner_world, method, SMALL + [f"seed={seed}", "patterns.population=10",
                                                                "robots.population=6"])
            state = initial_state(cfg, corner_world)
            for _ in range(6):
                state, gen = evo.step(state)
            vals.append(spread_mm(state.patterns))
        spreads[method] = np.mean(vals)
    assert spreads[4] > 1.5 * spreads[3], spreads


def test_patterns_never_start_in_obstacles(corner_world):
    cfg, evo = _evolution(corner_world, 3, SMALL + ["patterns.mutation_rate=1.0",
                                                   "patterns.mutation_sigma_mm=400"])
    state = initial_state(cfg, corner_world)
    for _ in range(3):
        state, gen = evo.step(state)
        assert corner_world.is_free(gen.patterns[:, 0], gen.patterns[:, 1]).all()


def test_method1_learns_to_reach_the_lamp(empty_world):
    """A training test: the GA from the centre of the empty arena gets to the lamp (in 2 of 3 seeds:
    one seed of so small a GA may stall)."""
    learned = 0
    for seed in (0, 1, 2):
        cfg, evo = _evolution(empty_world, 1, ["robots.population=40", "evaluation.max_steps=250", f"seed={seed}"])
        state = initial_state(cfg, empty_world)
        rows = []
        for _ in range(8):
            state, gen = evo.step(state)
            rows.append(gen.row)
        learned += rows[-1]["best_fitness"] > 84 and rows[-1]["mean_fitness"] > rows[0]["mean_fitness"] + 10
    assert learned >= 2, "the best robot reaches the lamp (fitness above 84) in at least 2 of 3 seeds"
