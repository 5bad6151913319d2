import os
import time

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


@pytest.fixture(scope="session")
def local_ray():
    """One private Ray instance for the whole session (starting one costs about 7 s), never a cluster the
    machine may have: a call waits until both its CPUs are free (a killed actor hands its CPU back a moment
    later) and returns its address, for a subprocess to join with --ray-address."""
    ray = pytest.importorskip("ray")  # only a guard for machines without the `ray` extra
    cpus = 2
    ray.init(address="local", num_cpus=cpus, include_dashboard=False, log_to_driver=False)
    address = ray.get_runtime_context().gcs_address

    def idle(timeout_s: float = 60.0) -> str:
        deadline = time.monotonic() + timeout_s
        while ray.available_resources().get("CPU", 0) < cpus:
            assert time.monotonic() < deadline, f"the test Ray's CPUs were not free within {timeout_s:.0f} s"
            time.sleep(0.05)
        return address

    yield idle
    ray.shutdown()
