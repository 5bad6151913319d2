import numpy as np

from khepmj.sim.controller import GENOME_LENGTH
from khepmj.sim.protocol import success_rate, test_jobs, test_points
from khepmj.sim.simulator import BatchSimulator


def test_grid_is_in_free_space_and_deterministic(corner_world):
    pts = test_points(corner_world)
    assert pts.shape == (100, 3)
    assert corner_world.is_free(pts[:, 0], pts[:, 1]).all()
    np.testing.assert_array_equal(pts, test_points(corner_world))
    moved = np.hypot(pts[:, 0] - np.tile(np.arange(50, 1000, 100), 10),
                     pts[:, 1] - np.repeat(np.arange(50, 1000, 100), 10))
    assert (moved > 0).sum() < 30, "only points near obstacles move"


def test_success_rate_counts(empty_world):
    sim = BatchSimulator(empty_world, threads=2, max_steps=60)
    res = success_rate(np.zeros(GENOME_LENGTH), simulator=sim, trials=2)
    assert 0.0 <= res["success_rate"] <= 1.0
    assert len(res["per_trial"]) == 2 and len(res["per_point"]) == 100
    assert res["success_rate"] == sum(res["per_point"]) / 200
    jobs = test_jobs(empty_world, 2)
    assert len(set(jobs.noise_seed.tolist())) == 200
