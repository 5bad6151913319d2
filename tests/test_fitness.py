import numpy as np
import pytest

from khepmj.fitness import fitness


def test_paper_check_1000_steps_is_100_and_2000_is_84():
    assert fitness(0.0, 1000, True) == pytest.approx(100.0)
    assert fitness(0.0, 2000, True) == pytest.approx(84.0)


def test_failure_is_linear_in_distance_and_below_any_success():
    f = fitness(np.array([0.0, 100.0, 700.0]), 2000, False)
    np.testing.assert_allclose(f, [70.0, 60.0, 0.0])
    assert fitness(0.0, 2000, True) > fitness(0.0, 2000, False)
