"""The check that two evaluations of the same jobs (the C loop and the numpy one) agree bit for bit."""

import numpy as np


def assert_same_outcomes(a, b):
    """Steps, final distances, reached flags and every trajectory equal between outcomes `a` and `b`."""
    np.testing.assert_array_equal(a.steps, b.steps)
    np.testing.assert_array_equal(a.final_distance_mm, b.final_distance_mm)
    np.testing.assert_array_equal(a.reached, b.reached)
    assert len(a.trajectories) == len(b.trajectories)
    for ta, tb in zip(a.trajectories, b.trajectories):
        np.testing.assert_array_equal(ta, tb)
