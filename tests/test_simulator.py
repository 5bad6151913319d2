"""A job's result depends only on the job and the world."""

import numpy as np
import pytest
from outcomes import assert_same_outcomes

from khepmj.errors import KhepmjError
from khepmj.sim.controller import GENOME_LENGTH
from khepmj.sim.simulator import BatchSimulator, Jobs


def _jobs(world, rng, n):
    pts = world.sample_free(rng, n)
    return Jobs.make(np.arange(n) % 50, pts[:, 0], pts[:, 1], rng.uniform(-np.pi, np.pi, n),
                     rng.integers(0, 2**62, n))


@pytest.mark.parametrize("native", [None, False], ids=["native-loop", "numpy-loop"])
def test_same_job_alone_in_batch_and_threads(corner_world, rng, native):
    genomes = rng.normal(0, 1, (50, GENOME_LENGTH))
    jobs = _jobs(corner_world, rng, 500)
    kw = dict(max_steps=150, native=native)
    big2 = BatchSimulator(corner_world, threads=2, **kw).evaluate(genomes, jobs, trajectory=True)
    big1 = BatchSimulator(corner_world, threads=1, **kw).evaluate(genomes, jobs)
    np.testing.assert_array_equal(big2.final_distance_mm, big1.final_distance_mm)
    np.testing.assert_array_equal(big2.steps, big1.steps)
    alone = BatchSimulator(corner_world, threads=1, **kw)
    for i in (0, 137, 499):
        one = alone.evaluate(genomes, jobs.take([i]), trajectory=True)
        assert one.final_distance_mm[0] == big2.final_distance_mm[i]
        assert one.steps[0] == big2.steps[i]
        np.testing.assert_array_equal(one.trajectories[0], big2.trajectories[i])
    assert len({float(d) for d in big2.final_distance_mm}) > 400, "different jobs differ"


def test_noise_seed_changes_the_result(corner_world, rng):
    genome = rng.normal(0, 1, (1, GENOME_LENGTH))
    sim = BatchSimulator(corner_world, threads=1, max_steps=200)
    a = sim.evaluate(genome, Jobs.make(0, 500, 500, 0.0, [1, 2]))
    assert a.final_distance_mm[0] != a.final_distance_mm[1]


def test_robot_stops_at_goal(empty_world):
    sim = BatchSimulator(empty_world, threads=1, noise=False)
    # start just west of the lamp facing it; a genome that always goes forward (large positive weights)
    genome = np.ones((1, GENOME_LENGTH))
    out = sim.evaluate(genome, Jobs.make(0, empty_world.goal_mm[0] - 150, empty_world.goal_mm[1], 0.0, 0),
                       trajectory=True)
    assert out.reached[0] and 25 <= out.steps[0] <= 30
    assert out.final_distance_mm[0] < 50
    assert len(out.trajectories[0]) == out.steps[0] + 1
    assert out.fitness[0] > 84


def test_bad_jobs_refused(corner_world):
    sim = BatchSimulator(corner_world, threads=1, max_steps=10)
    with pytest.raises(KhepmjError, match="323 weights"):
        sim.evaluate(np.zeros((1, 100)), Jobs.make(0, 500, 500, 0, 0))
    with pytest.raises(KhepmjError, match="overlaps"):
        sim.evaluate(np.zeros((1, GENOME_LENGTH)), Jobs.make(0, 700, 250, 0, 0))


def test_rollout_cut_anywhere_equals_one_rollout(corner_world, rng):
    """No solver warm start: a step depends on the state alone, so per-step calls change nothing."""
    import mujoco
    from mujoco import rollout

    from khepmj.world import motion

    m = corner_world.model
    pts = corner_world.sample_free(rng, 20)
    s0 = corner_world.initial_states(pts[:, 0], pts[:, 1], rng.uniform(-3, 3, 20))
    ctrl = np.repeat(rng.choice([-1.0, 1.0], (20, 12, 2)), 10, axis=1) * motion.WHEEL_SPEED_RAD_S
    with rollout.Rollout(nthread=2) as r:
        datas = [mujoco.MjData(m) for _ in range(2)]
        whole, _ = r.rollout([m] * 20, datas, s0, ctrl)
        s = s0
        for k in range(ctrl.shape[1]):
            part, _ = r.rollout([m] * 20, datas, s, ctrl[:, k:k + 1])
            s = part[:, -1].copy()
    np.testing.assert_array_equal(s, whole[:, -1])


def _lamp_jobs(world, rng, n):
    """Starts within the light range of a lamp, so that light sensors, the goal and walls all play."""
    lamps = world.lamps_mm
    pick = lamps[rng.integers(0, len(lamps), 4 * n)]
    angle, radius = rng.uniform(-np.pi, np.pi, 4 * n), rng.uniform(60, 400, 4 * n)
    x, y = pick[:, 0] + radius * np.cos(angle), pick[:, 1] + radius * np.sin(angle)
    free = world.is_free(x, y)
    x, y = x[free][:n], y[free][:n]
    return Jobs.make(np.arange(len(x)) % 40, x, y, rng.uniform(-np.pi, np.pi, len(x)), rng.integers(0, 2**62, len(x)))


@pytest.mark.parametrize("arena,noise,model", [("paper", True, "wheeled"), ("paper", False, "wheeled"),
                                               ("ks-T", True, "wheeled"), ("paper", True, "planar"),
                                               ("ks-T", True, "planar"), ("ks-T", True, "upright")])
def test_native_loop_is_the_numpy_loop(arena, noise, model, rng, monkeypatch):
    """The C loop and the numpy loop give the same outcomes and paths, bit for bit, on each model
    (the C loop casting its own rays where they can see something, the numpy loop reading
    MuJoCo's rangefinders)."""
    from khepmj.sim import simulator
    from khepmj.world.world import World

    monkeypatch.setattr(simulator, "NATIVE_CHUNK_JOBS", 16)  # several native calls per batch

    world = World(arena, model=model)
    genomes = rng.normal(0, 1, (40, GENOME_LENGTH))
    genomes[:20, -34:] += 1.5  # output weights biased to 'forward': many reach the goal
    jobs = _lamp_jobs(world, rng, 160)
    kw = dict(threads=2, max_steps=300, noise=noise)
    c_loop = BatchSimulator(world, native=True, **kw)
    numpy_loop = BatchSimulator(world, native=False, **kw)
    assert (c_loop.loop, numpy_loop.loop) == ("native", "numpy")
    a = c_loop.evaluate(genomes, jobs, trajectory=True)
    b = numpy_loop.evaluate(genomes, jobs, trajectory=True)
    numpy_loop.close()
    assert_same_outcomes(a, b)
    assert 0 < a.reached.sum() < len(jobs), "the batch mixes robots that reach the lamp and robots that do not"


def test_without_a_compiler_the_numpy_loop_runs(corner_world, monkeypatch, capfd):
    from khepmj.sim import native

    monkeypatch.setattr(native, "_loaded", None)
    monkeypatch.setattr(native, "_warned", False)
    monkeypatch.setattr(native, "_compiler", lambda: None)
    sim = BatchSimulator(corner_world, threads=1, max_steps=20)
    assert sim.loop == "numpy"
    assert "numpy loop" in capfd.readouterr().err
    assert sim.evaluate(np.zeros((1, GENOME_LENGTH)), Jobs.make(0, 500, 500, 0, 0)).steps[0] == 20
    with pytest.raises(KhepmjError, match="could not be built"):
        BatchSimulator(corner_world, threads=1, native=True)
    monkeypatch.undo()
    assert BatchSimulator(corner_world, threads=1, occlusion=True).loop == "numpy"
    with pytest.raises(KhepmjError, match="casts no shadows"):
        BatchSimulator(corner_world, threads=1, occlusion=True, native=True)


def test_a_cached_build_that_does_not_load_is_rebuilt(tmp_path, monkeypatch):
    from khepmj.sim import native

    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    monkeypatch.setattr(native, "_loaded", None)
    path = native.build()
    path.write_bytes(b"not a library")
    assert native.load() is not None
    assert path.read_bytes()[:4] == b"\x7fELF"


@pytest.mark.parametrize("model", ["wheeled", "upright", "planar"])
def test_skipped_rays_read_what_cast_rays_read(model, rng):
    """The C loop leaves uncast the rays that cannot reach an obstacle within the IR range: the
    same paths as casting every ray, and as MuJoCo's own rangefinders, near and far from walls."""
    from khepmj.world.world import World

    world = World("corner", model=model)
    genomes = rng.normal(0, 1, (40, GENOME_LENGTH))
    near = _lamp_jobs(world, rng, 60)  # starts near the L-shaped wall, the lamp and the walls
    pts = world.sample_free(rng, 60)
    jobs = Jobs.concatenate([near, Jobs.make(np.arange(60) % 30, pts[:, 0], pts[:, 1],
                                             rng.uniform(-np.pi, np.pi, 60), rng.integers(0, 2**62, 60))])
    out = {rays: BatchSimulator(world, threads=2, max_steps=300, native=True, native_rays=rays)
           .evaluate(genomes, jobs, trajectory=True) for rays in ("skip", "all", "mujoco")}
    gaps = np.concatenate([world.clearance_mm(t[:, 0], t[:, 1]) for t in out["all"].trajectories])
    assert gaps.min() < 30 and gaps.max() > 200, "robots touching obstacles, and far from all of them"
    for rays in ("skip", "mujoco"):
        np.testing.assert_array_equal(out[rays].steps, out["all"].steps)
        for ta, tb in zip(out[rays].trajectories, out["all"].trajectories):
            np.testing.assert_array_equal(ta, tb)
