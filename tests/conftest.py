import os

os.environ.setdefault("MUJOCO_GL", "egl")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

from khepmj.world.world import World  # noqa: E402


@pytest.fixture(scope="session")
def corner_world():
    return World("corner")


@pytest.fixture(scope="session")
def empty_world():
    return World("empty")


@pytest.fixture
def rng():
    return np.random.default_rng(12345)


@pytest.fixture(scope="session", params=["wheeled", "upright", "planar"])
def model_empty_world(request):
    """The empty arena with each robot model (world.model)."""
    return World("empty", model=request.param)


@pytest.fixture(scope="session")
def planar_corner_world():
    return World("corner", model="planar")
