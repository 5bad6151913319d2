"""CMA-ES robots (robots.optimizer: cma, methods 11 and 12): pycma's ask/tell in the paper's loop, rebuilt
from plain arrays on resume, learning on a small budget, its bad settings refused in one line."""

import io
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from cli import one_line_error
from test_coevolution import _evolution  # the same small Evolution on the local backend

from khepmj import config
from khepmj.backends.local import LocalBackend, SimulatorSettings
from khepmj.errors import KhepmjError
from khepmj.evolution.cmaes import CmaRobots, told_values
from khepmj.evolution.coevolution import Evolution, State, initial_state

ROOT = Path(__file__).resolve().parent.parent
SMALL = ["robots.population=12", "patterns.population=5", "evaluation.max_steps=60"]


def _through_npz(state: State) -> State:
    """The state as a checkpoint stores it: plain arrays, read back without pickle."""
    buf = io.BytesIO()
    np.savez(buf, **state.arrays())
    buf.seek(0)
    with np.load(buf, allow_pickle=False) as a:
        return State.from_arrays({k: a[k] for k in a.files})


def test_methods_11_and_12_are_methods_8_and_2_with_cma_es_robots():
    for cma_method, ga_method in ((11, 8), (12, 2)):
        cma, ga = (config.flatten(config.load(m)[0].to_dict()) for m in (cma_method, ga_method))
        assert {k for k in cma if cma[k] != ga[k]} == {"method", "robots.optimizer"}
        assert cma["robots.optimizer"] == "cma" and ga["robots.optimizer"] == "ga"


def test_the_replayed_state_is_the_uninterrupted_runs(corner_world):
    """Mean, step size and covariance rebuilt from the seed and the told values alone equal the live ones,
    and a loop resumed from the checkpoint's arrays goes on exactly as the one that never stopped."""
    cfg, live = _evolution(corner_world, 11, SMALL)
    state = initial_state(cfg, corner_world)
    for _ in range(4):
        state, _ = live.step(state)
    es = live.robot_optimizer.position.es
    saved = _through_npz(state)
    assert set(saved.optimizer) == {"cma_seed", "cma_told", "cma_mean", "cma_sigma", "cma_version"}
    assert saved.optimizer["cma_told"].shape == (4, 12)
    rebuilt = CmaRobots(cfg).replay(saved.robots, saved.optimizer).es
    assert rebuilt is not es
    np.testing.assert_array_equal(rebuilt.mean, es.mean)
    assert rebuilt.sigma == es.sigma and es.sigma != cfg.robots.cma.sigma0, "the step size has moved and is rebuilt"
    np.testing.assert_array_equal(rebuilt.sm.C, es.sm.C)
    _, resumed = _evolution(corner_world, 11, SMALL)
    a, b = state, saved
    for _ in range(2):
        (a, ga), (b, gb) = live.step(a), resumed.step(b)
        assert {k: v for k, v in ga.row.items() if k != "wall_seconds"} == \
            {k: v for k, v in gb.row.items() if k != "wall_seconds"}
        np.testing.assert_array_equal(a.robots, b.robots)


def test_survivors_keep_their_record_with_inter_generation_fitness(corner_world):
    """Method 11: the best 3 re-enter the next generation (up to pycma's rounding) with their window; method 12
    (no inter-generation fitness): every robot is a fresh sample."""
    cfg, evo = _evolution(corner_world, 11, SMALL)
    state = initial_state(cfg, corner_world)
    for _ in range(3):
        before = state
        state, _ = evo.step(state)
    kept = np.nonzero(~np.isnan(state.history[:, -1]))[0]  # a record of the generation just run: survivors only
    assert len(kept) == cfg.robots.cma.survivors == 3
    for i in kept:
        j = int(np.argmin(np.abs(before.robots - state.robots[i]).max(axis=1)))
        np.testing.assert_allclose(state.robots[i], before.robots[j], rtol=0, atol=1e-12)
        np.testing.assert_array_equal(state.history[i, :-1], before.history[j, 1:])
    # and they were the best by the score CMA-ES was told
    told = state.optimizer["cma_told"][-1]
    assert sorted(np.argsort(told, kind="stable")[:3].tolist()) == sorted(
        int(np.argmin(np.abs(before.robots - state.robots[i]).max(axis=1))) for i in kept)
    cfg, evo = _evolution(corner_world, 12, SMALL)
    state = initial_state(cfg, corner_world)
    for _ in range(2):
        state, _ = evo.step(state)
    assert np.isnan(state.history).all() and np.isneginf(state.robot_score).all()


def test_cma_es_is_told_the_negated_fitness():
    np.testing.assert_array_equal(told_values(np.array([3.0, -1.0, 10.0])), [-3.0, 1.0, -10.0])
    # a robot never scored stably (-inf) is told one more than the worst, finite
    np.testing.assert_array_equal(told_values(np.array([3.0, -np.inf, 10.0])), [-3.0, -2.0, -10.0])
    np.testing.assert_array_equal(told_values(np.array([-np.inf, -np.inf])), [0.0, 0.0])


def test_the_seed_decides_the_samples(corner_world):
    a = initial_state(config.load(12, overrides=SMALL)[0], corner_world)
    b = initial_state(config.load(12, overrides=SMALL)[0], corner_world)
    c = initial_state(config.load(12, overrides=SMALL + ["seed=1"])[0], corner_world)
    np.testing.assert_array_equal(a.robots, b.robots)
    assert not np.array_equal(a.robots, c.robots)
    # numpy's global stream is neither CMA-ES's nor moved by it
    np.random.seed(0)
    d = initial_state(config.load(12, overrides=SMALL)[0], corner_world)
    np.testing.assert_array_equal(a.robots, d.robots)
    assert np.random.random() == np.random.RandomState(0).random()
    # the patterns that follow are those of the GA run with this seed (a paired comparison of methods 2 and 12)
    np.testing.assert_array_equal(a.patterns, initial_state(config.load(2, overrides=SMALL)[0], corner_world).patterns)


def test_the_blas_thread_count_changes_nothing():
    """OpenBLAS rounds the covariance's eigendecomposition differently on one thread than on two: CMA-ES runs its
    linear algebra on one, so 40 generations of 100 robots (synthetic scores, nothing simulated) end the same."""
    from threadpoolctl import threadpool_limits

    cfg, _ = config.load(12)
    ends = []
    for threads in (1, 2):
        with threadpool_limits(limits=threads, user_api="blas"):
            opt, scores = CmaRobots(cfg), np.random.default_rng(5)
            bred = opt.first(np.random.default_rng(0))
            for _ in range(40):
                bred = opt.next(bred.robots, scores.random(len(bred.robots)), bred.saved, None)
            ends.append((bred.robots, bred.saved["cma_mean"], bred.saved["cma_sigma"]))
    for a, b in zip(*ends):
        np.testing.assert_array_equal(a, b)


def test_a_checkpoint_whose_record_was_changed_is_refused(corner_world):
    cfg, evo = _evolution(corner_world, 11, SMALL)
    state = initial_state(cfg, corner_world)
    state, _ = evo.step(state)
    state, _ = evo.step(state)
    bad = _through_npz(state)
    # another ranking of generation 0 (CMA-ES reads only the ranks: a change that keeps them changes nothing)
    bad.optimizer["cma_told"] = bad.optimizer["cma_told"].copy()
    bad.optimizer["cma_told"][0] = bad.optimizer["cma_told"][0][::-1]
    _, fresh = _evolution(corner_world, 11, SMALL)
    with pytest.raises(KhepmjError, match="did not rebuild the checkpoint's robots") as info:
        fresh.step(bad)
    assert "\n" not in str(info.value)
    ga_state = _through_npz(initial_state(config.load(8, overrides=SMALL)[0], corner_world))
    with pytest.raises(KhepmjError, match="no 'cma_seed': it was not written by a run of CMA-ES"):
        fresh.step(ga_state)


def test_cma_es_learns_from_a_fixed_start(empty_world):
    """A training test on the quick preset (30 robots, 400 steps): method 1's fixed start in the empty arena
    with CMA-ES robots. Its samples stay spread, so the learning shows in how often a generation's best robot
    reaches the lamp (fitness 84 and above) and in the mean fitness: both higher in the last 10 of 40 generations
    than in the first 10, in at least 2 of 3 seeds (one seed of so small a run may stall)."""
    learned = 0
    for seed in (0, 1, 2):
        if learned == 2:
            break  # two of three already: the third cannot change the verdict
        cfg, _ = config.load(1, overrides=["robots.optimizer=cma", f"seed={seed}", "generations=40"], preset="quick")
        ev = cfg.evaluation
        backend = LocalBackend(SimulatorSettings(str(empty_world.arena_path), ev.max_steps, ev.goal_radius_mm,
                                                 ev.noise, ev.occlusion), threads=2, world=empty_world)
        evo, state = Evolution(cfg, empty_world, backend.evaluate), initial_state(cfg, empty_world)
        rows = []
        for _ in range(cfg.generations):
            state, gen = evo.step(state)
            rows.append(gen.row)
        backend.close()
        best = np.array([r["best_fitness"] for r in rows])
        mean = np.array([r["mean_fitness"] for r in rows])
        learned += (best[-10:] >= 84).sum() > (best[:10] >= 84).sum() + 2 and mean[-10:].mean() > mean[:10].mean() + 5
    assert learned >= 2


def _coevolve(args):
    return subprocess.run([sys.executable, str(ROOT / "scripts" / "coevolve.py"), *args], capture_output=True,
                          text=True, cwd=ROOT)


@pytest.mark.parametrize("args,expected", [
    (["--method", "11", "--set", "robots.optimizer=adam"], "'robots.optimizer' = 'adam' is not one of ga, cma"),
    (["--method", "11", "--set", "robots.cma.sigma=0.5"], "unknown key 'robots.cma.sigma'; did you mean "
                                                          "'robots.cma.sigma0'?"),
    (["--method", "11", "--set", "robots.cma.covariance=half"], "'robots.cma.covariance' = 'half' is not one of "
                                                                "full, diagonal"),
    (["--method", "11", "--set", "robots.cma.sigma0=0"], "'robots.cma.sigma0' = 0.0 is out of range (must be > 0)"),
    (["--method", "11", "--set", "robots.cma.survivors=0"], "'coevolution.inter_generation: true' with CMA-ES "
                                                            "needs 'robots.cma.survivors' >= 1"),
    (["--method", "11", "--set", "robots.cma.population=8", "--set", "robots.cma.survivors=6"],
     "'robots.cma.survivors' = 6 leaves CMA-ES no robot to sample in a generation of 8 (pycma fills 2 with its "
     "own mean-shift samples): at most 5"),
    (["--method", "12", "--set", "robots.population=2"], "CMA-ES needs at least 3 robots a generation"),
    (["--method", "8", "--set", "robots.cma.sigma0=0.3"], "'robots.cma.sigma0' = 0.3 is for CMA-ES, and "
                                                          "'robots.optimizer' is ga"),
    (["--method", "11", "--set", "robots.mutation_rate=0.01"], "'robots.mutation_rate' = 0.01 is for the GA, and "
                                                               "'robots.optimizer' is cma"),
])
def test_bad_settings_are_one_line_and_exit_2(args, expected, tmp_path):
    assert expected in one_line_error(_coevolve(args + ["--out", str(tmp_path / "x")]))
    assert not (tmp_path / "x").exists(), "refused before any folder is made"
