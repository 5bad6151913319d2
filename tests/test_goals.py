"""Per-job goal lamps (issue 16): a job's own lamp moves the light readings, the goal and the fitness,
in both loops of the evaluator alike."""

import numpy as np
import pytest
from outcomes import assert_same_outcomes

from khepmj.errors import KhepmjError
from khepmj.sim.controller import GENOME_LENGTH
from khepmj.sim.simulator import BatchSimulator, Jobs, LockstepBatch

MOVED = (250.0, 250.0)  # a free place in arena/paper.xml, far from its lamp (830, 780)


def _goal_jobs(world, rng, n):
    """Starts within the light range of each job's own lamp, lamps drawn over free space."""
    lamps = world.sample_free(rng, 4 * n)
    angle, radius = rng.uniform(-np.pi, np.pi, 4 * n), rng.uniform(60, 400, 4 * n)
    x, y = lamps[:, 0] + radius * np.cos(angle), lamps[:, 1] + radius * np.sin(angle)
    free = world.is_free(x, y)
    x, y, lamps = x[free][:n], y[free][:n], lamps[free][:n]
    return Jobs.make(np.arange(len(x)) % 40, x, y, rng.uniform(-np.pi, np.pi, len(x)),
                     rng.integers(0, 2**62, len(x)), lamps[:, 0], lamps[:, 1])


def test_a_jobs_lamp_moves_the_goal(rng):
    from khepmj.world.world import World

    world = World("paper", model="planar")
    sim = BatchSimulator(world, threads=1, max_steps=30)
    genome = np.zeros((1, GENOME_LENGTH))
    old = world.goal_mm
    # next to the moved lamp: reached at once; next to the old place: not, with the lamp moved
    jobs = Jobs.make(0, [MOVED[0] + 20, old[0] - 20], [MOVED[1], old[1]], 0.0, [1, 2], MOVED[0], MOVED[1])
    out = sim.evaluate(genome, jobs)
    assert out.reached.tolist() == [True, False]
    assert out.steps.tolist() == [0, 30]
    assert out.final_distance_mm[1] > np.hypot(old[0] - MOVED[0], old[1] - MOVED[1]) - 30 * 6  # 5 mm a step at most
    assert out.fitness[0] > out.fitness[1]
    # without its own lamp the second job starts next to the goal
    plain = sim.evaluate(genome, Jobs.make(0, old[0] - 20, old[1], 0.0, 2))
    assert plain.reached[0] and plain.steps[0] == 0


def test_a_jobs_lamp_moves_the_light_readings(rng):
    from khepmj.world.world import World

    world = World("paper", model="planar")
    sim = BatchSimulator(world, threads=1, max_steps=10, noise=False)
    w_in, w_out = np.zeros((2, 17, 17)), np.zeros((2, 17, 2))
    # the robot 100 mm west of the moved lamp, facing it; and 100 mm west of the arena's lamp
    goal = world.goal_mm
    here = Jobs.make(0, [MOVED[0] - 100, goal[0] - 100], [MOVED[1], goal[1]], 0.0, 0, [MOVED[0], goal[0]],
                     [MOVED[1], goal[1]])
    _, light, _ = LockstepBatch(sim, w_in, w_out, here).readings(0)
    assert light[0].min() < 300, "the moved lamp lights the sensors that face it"
    _, plain, _ = LockstepBatch(sim, w_in, w_out, Jobs.make(0, MOVED[0] - 100, MOVED[1], 0.0, 0)).readings(0)
    assert (plain[0] == 500).all(), "without its own lamp the robot there is in the dark"
    # a job whose own lamp is the arena's reads exactly what a job without one reads
    far = Jobs.make(0, goal[0] - 100, goal[1], 0.0, 0)
    _, same, _ = LockstepBatch(sim, w_in[:1], w_out[:1], far).readings(0)
    np.testing.assert_array_equal(same[0], light[1])


@pytest.mark.parametrize("arena,model", [("paper", "wheeled"), ("ks-T", "planar")])
def test_both_loops_agree_with_per_job_lamps(arena, model, rng, monkeypatch):
    """Bit for bit, with each job's own lamp (ks-T: two more lamps that stay where they stand)."""
    from khepmj.sim import simulator
    from khepmj.world.world import World

    monkeypatch.setattr(simulator, "NATIVE_CHUNK_JOBS", 16)
    world = World(arena, model=model)
    genomes = rng.normal(0, 1, (40, GENOME_LENGTH))
    genomes[:20, -34:] += 1.5
    jobs = _goal_jobs(world, rng, 80)
    kw = dict(threads=2, max_steps=250)
    a = BatchSimulator(world, native=True, **kw).evaluate(genomes, jobs, trajectory=True)
    numpy_loop = BatchSimulator(world, native=False, **kw)
    b = numpy_loop.evaluate(genomes, jobs, trajectory=True)
    numpy_loop.close()
    assert_same_outcomes(a, b)
    assert 0 < a.reached.sum() < len(jobs)
    # a job's own lamp counts: the same jobs with the arena's lamp end elsewhere
    plain = BatchSimulator(world, native=True, **kw).evaluate(
        genomes, Jobs.make(jobs.genome, jobs.x_mm, jobs.y_mm, jobs.heading, jobs.noise_seed))
    assert (plain.final_distance_mm != a.final_distance_mm).mean() > 0.5


def test_a_lamp_in_an_obstacle_is_refused():
    from khepmj.world.world import World

    world = World("paper", model="planar")
    sim = BatchSimulator(world, threads=1, max_steps=5)
    with pytest.raises(KhepmjError, match="inside or too close to 'room_south'"):
        sim.evaluate(np.zeros((1, GENOME_LENGTH)), Jobs.make(0, 300, 300, 0.0, 0, 800.0, 550.0))
    with pytest.raises(KhepmjError, match="outside the walls"):
        sim.evaluate(np.zeros((1, GENOME_LENGTH)), Jobs.make(0, 300, 300, 0.0, 0, 1200.0, 550.0))


def test_env_draws_a_lamp_each_episode_and_is_the_evaluators_job():
    from khepmj.envs.dm import KheperaEnv

    env = KheperaEnv("paper", lamp="random", random=5, model="planar", max_steps=40)
    goals = []
    for _ in range(2):
        ts = env.reset()
        goals.append(env.goal_mm.copy())
        assert env.world.is_free(*env.goal_mm)
        assert np.hypot(*(np.array(env.start[:2]) - env.goal_mm)) >= 100.0
        while not ts.last():
            ts = env.step(0)
        want = BatchSimulator(env.world, threads=1, max_steps=40, native=True).evaluate(
            np.zeros((1, GENOME_LENGTH)) + np.r_[np.zeros(GENOME_LENGTH - 34), np.ones(34)], env.job)
        assert env.distance_mm == want.final_distance_mm[0], "the episode is the job with its own lamp"
    assert not np.array_equal(goals[0], goals[1])
    with pytest.raises(KhepmjError, match="inside or too close"):
        KheperaEnv("paper", lamp=(800.0, 550.0), model="planar")


def test_a_picture_draws_the_lamp_where_the_job_had_it():
    import mujoco

    from khepmj.world.world import World

    world = World("paper", model="planar")
    model = world.render_model
    data = mujoco.MjData(model)
    mujoco.mj_kinematics(model, data)
    world.place_lamp(model, data, MOVED)
    np.testing.assert_allclose(data.site_xpos[model.site("lamp").id][:2], np.array(MOVED) / 1000.0)
