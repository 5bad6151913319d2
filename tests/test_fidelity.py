"""Protocol and fidelity fixes (issue 18): each test fails on the code before them."""

import subprocess
import sys

import numpy as np
import pytest
from recording import Recorder

from khepmj import config
from khepmj.errors import KhepmjError
from khepmj.evolution import ga
from khepmj.evolution.coevolution import Evolution, f_max, initial_state, repair, shared_difficulty
from khepmj.sim import controller
from khepmj.sim.protocol import GOAL_MARGIN_MM, MIN_SEPARATION_MM, test_points
from khepmj.sim.simulator import BatchSimulator, Jobs
from khepmj.world.world import ARENA_DIR, ROOT, World

SHIPPED = sorted(p.stem for p in ARENA_DIR.glob("*.xml"))


# --- 1. no test start on the goal ---------------------------------------------------
@pytest.mark.parametrize("arena", SHIPPED)
def test_test_starts_are_off_the_goal_distinct_and_free(arena):
    world = World(arena)
    pts = test_points(world)
    assert pts.shape == (100, 3)
    assert np.hypot(*(pts[:, :2] - world.goal_mm).T).min() >= 50.0 + GOAL_MARGIN_MM
    apart = np.hypot(*(pts[:, None, :2] - pts[None, :, :2]).transpose(2, 0, 1)) + np.eye(100) * 1e9
    assert apart.min() >= MIN_SEPARATION_MM
    assert world.is_free(pts[:, 0], pts[:, 1]).all()


def test_an_all_zero_genome_gets_no_free_success(corner_world):
    """Before: grid point (850, 850) lay on corner.xml's lamp (the default until 2026-12-14), a
    success at step 0 in every trial."""
    from khepmj.sim.protocol import success_rate

    sim = BatchSimulator(corner_world, max_steps=1)
    res = success_rate(np.zeros(controller.GENOME_LENGTH), simulator=sim, trials=1)
    assert res["success_rate"] == 0.0


CORRIDOR = """<mujoco model="corridor"><worldbody>
  <geom name="floor" type="plane" pos="0.5 0.5 0" size="0.5 0.5 0.01"/>
  <geom name="wall_south" type="box" pos="0.5 0.45 0.03" size="0.22 0.01 0.03"/>
  <geom name="wall_north" type="box" pos="0.5 0.55 0.03" size="0.22 0.01 0.03"/>
  <geom name="wall_west" type="box" pos="0.29 0.5 0.03" size="0.01 0.06 0.03"/>
  <geom name="wall_east" type="box" pos="0.71 0.5 0.03" size="0.01 0.06 0.03"/>
  <site name="lamp" pos="0.34 0.5 0.03" size="0.017"/>
</worldbody></mujoco>"""


def test_a_layout_too_small_for_100_starts_is_refused(tmp_path):
    # a corridor 400 x 80 mm: the robot's centre has a 330 x 10 mm strip, room for ~50 starts 10 mm apart
    path = tmp_path / "corridor.xml"
    path.write_text(CORRIDOR)
    world = World(path)
    with pytest.raises(KhepmjError, match="too small for 100 distinct test starts"):
        test_points(world)


# --- 4. elitism and selection rates --------------------------------------------------
def _evo(world, method, sets):
    cfg, _ = config.load(method, overrides=["robots.population=10", "patterns.population=10",
                                            "evaluation.max_steps=40", *sets])
    rec = Recorder(world, 40)
    return cfg, Evolution(cfg, world, rec), rec


def test_without_robot_elitism_the_top_k_are_last_generations_best(corner_world):
    cfg, evo, rec = _evo(corner_world, 6, ["robots.elitism=false"])
    state, _ = evo.step(initial_state(cfg, corner_world))
    genomes, jobs, out = rec.calls[1]  # the robots' evaluation of generation 0
    fit = out.fitness.reshape(10, -1).mean(axis=1)
    best3 = genomes[np.argsort(-fit, kind="stable")[:3]]
    rec.calls.clear()
    evo.step(state)
    evaluators = rec.calls[0][0]
    np.testing.assert_array_equal(evaluators, best3)
    assert not any((state.robots[:3] == e).all() for e in evaluators), "not the new population's first three"


@pytest.mark.parametrize("sets", [["patterns.elitism=false"], ["patterns.selection_rate=0.1"]])
def test_the_judges_are_patterns_that_were_evaluated(corner_world, sets):
    cfg, evo, rec = _evo(corner_world, 6, sets)
    state = initial_state(cfg, corner_world)
    for _ in range(3):
        evaluated = state.patterns.copy()
        rec.calls.clear()
        state, gen = evo.step(state)
        _, jobs, out1 = rec.calls[0]
        shared = shared_difficulty(out1.fitness.reshape(-1, len(evaluated)), np.ones(len(evaluated)), evo.f_max)
        top = evaluated[np.argsort(-shared, kind="stable")[:3]]
        robot0 = rec.calls[1][1].take(slice(0, 6, 2))  # robot 0's jobs: each judge twice
        np.testing.assert_array_equal(np.column_stack([robot0.x_mm, robot0.y_mm, robot0.heading]), top)


def test_inter_generation_fitness_without_elitism_is_refused():
    with pytest.raises(KhepmjError, match="robots.elitism"):
        config.load(5, overrides=["robots.elitism=false"])


# --- 5. F_MAX from max_steps ----------------------------------------------------------
def test_sharing_penalises_crowding_at_3000_steps():
    # a robot that reaches the goal in 10 of 3000 steps scores 227.7, above the old F_MAX of 148
    assert f_max(2000) == pytest.approx(148.0)
    assert f_max(3000) == pytest.approx(70 + 3000**2 * 0.000016 + 14)
    f = np.full((3, 3), 70 + 2990**2 * 0.000016 + 14)  # every robot solves every pattern
    crowded = np.array([2, 2, 1])                        # patterns 0 and 1 stand together
    shared = shared_difficulty(f, crowded, f_max(3000))
    assert (shared >= 0).all() and shared[2] > shared[0], "the lone pattern is worth more"
    cfg, _ = config.load(5, overrides=["evaluation.max_steps=3000"])
    assert Evolution(cfg, None, None).f_max == f_max(3000)


# --- 6. operators as documented ------------------------------------------------------
def test_crossover_always_splits_and_reaches_every_gene():
    rng = np.random.default_rng(0)
    a, b = np.array([1.0, 2.0, 3.0]), np.array([-1.0, -2.0, -3.0])
    seen = set()
    for _ in range(2000):
        child = ga.two_point_crossover(a, b, rng)
        from_b = tuple(child < 0)
        assert any(from_b) and not all(from_b), "a child takes genes from both parents"
        seen.add(from_b)
    assert len(seen) == 5  # b's gene 0, 0-1, 1, 1-2 or 2


def test_the_two_parents_are_distinct():
    rng = np.random.default_rng(1)
    pop = np.arange(20 * 3, dtype=float).reshape(20, 3)  # every gene value tells its parent
    ops = ga.Operators(0.2, 1.0, 0.0, 0.0, elitism=False)
    children, _ = ga.next_generation(pop, np.arange(20.0), ops, rng)
    parents = children // 3  # row of the parent each gene came from
    assert all(len(set(row)) == 2 for row in parents.astype(int))


def test_patterns_bred_into_obstacles_are_bred_again(corner_world):
    """Moving them to the nearest free cell piled them on the walls (share with less than 40 mm
    of clearance: 4.5 % of free space, 27 % after one round of nearest-cell repair)."""
    rng = np.random.default_rng(0)
    n = 2000
    xy = corner_world.sample_free(rng, n)
    patterns = np.column_stack([xy, rng.uniform(-np.pi, np.pi, n)])
    ops = ga.Operators(0.2, 0.8, 0.5, np.array([150.0, 150.0, 0.5]), True)
    new, _ = ga.next_generation(patterns, rng.random(n), ops, np.random.default_rng(1),
                                accept=lambda c: bool(corner_world.is_free(c[0], c[1])))
    new = repair(corner_world, new)[400:]
    near_wall = (corner_world.clearance_mm(new[:, 0], new[:, 1]) < 40.0).mean()
    free_share = (corner_world.clearance_mm(xy[:, 0], xy[:, 1]) < 40.0).mean()
    assert near_wall < 1.5 * free_share + 0.01


# --- 7. inputs that were accepted but wrong -------------------------------------------
@pytest.mark.parametrize("bad", [np.nan, np.inf])
def test_a_heading_that_is_not_finite_is_refused(corner_world, bad):
    sim = BatchSimulator(corner_world, threads=1, max_steps=5)
    with pytest.raises(KhepmjError, match="not finite"):
        sim.evaluate(np.zeros((1, controller.GENOME_LENGTH)), Jobs.make(0, 150.0, 150.0, bad, 0))


def test_a_huge_max_steps_is_refused(corner_world):
    with pytest.raises(KhepmjError, match="max_steps"):
        BatchSimulator(corner_world, max_steps=2**31)
    with pytest.raises(KhepmjError, match="evaluation.max_steps"):
        config.load(5, overrides=[f"evaluation.max_steps={2**31}"])


@pytest.mark.parametrize("native", [False, True])
def test_an_unstable_robot_is_reported_not_scored(native):
    world = World("empty")
    for model in (world.model, world.evaluator_model):  # the numpy loop's and the native loop's
        model.opt.gravity[2] = -1e11  # qacc beyond mjMAXVAL: MuJoCo resets the simulation
    sim = BatchSimulator(world, threads=1, max_steps=50, native=native)
    genomes = np.zeros((1, controller.GENOME_LENGTH))
    out = sim.evaluate(genomes, Jobs.make(0, [300.0, 400.0], [300.0, 400.0], 0.0, [1, 2]))
    assert out.unstable.all() and not out.reached.any()
    assert np.isnan(out.fitness).all()
    assert (out.steps < 50).all(), "the episode stops where the physics blew up"


def test_unstable_jobs_are_counted_in_the_log(monkeypatch, corner_world):
    cfg, _ = config.load(2, overrides=["robots.population=6", "evaluation.max_steps=20"])
    sim = BatchSimulator(corner_world, threads=1, max_steps=20)

    def evaluate(genomes, jobs):
        out = sim.evaluate(genomes, jobs)
        out.unstable[:2] = True  # as if two jobs had blown up
        return out

    state, gen = Evolution(cfg, corner_world, evaluate).step(initial_state(cfg, corner_world))
    assert gen.row["unstable"] == 2 and np.isfinite(gen.row["mean_fitness"])


def test_visual_geoms_are_invisible_to_the_ir(tmp_path):
    text = (ARENA_DIR / "empty.xml").read_text().replace(
        '<site name="lamp"', '<geom name="decal" type="box" pos="0.5 0.55 0.03" size="0.2 0.005 0.03" '
                             'contype="0" conaffinity="0" rgba="0.2 0.6 0.9 1"/><site name="lamp"')
    path = tmp_path / "decal.xml"
    path.write_text(text)
    world = World(path)
    sim = BatchSimulator(world, threads=1, noise=False)
    from khepmj.sim.simulator import LockstepBatch

    w_in, w_out = controller.split(np.zeros((1, controller.GENOME_LENGTH)))
    # facing +y, 20 mm from the decal's face: sensors 2 and 3 would read 1023
    batch = LockstepBatch(sim, w_in, w_out, Jobs.make(0, 500.0, 545.0 - 24.5 - 20.0, np.pi / 2, 0))
    ir, _, _ = batch.readings(0)
    assert ir.max() == 0
    # the native loop casts its own rays on its own model: a robot facing the decal drives through it
    genome = np.zeros((1, controller.GENOME_LENGTH))
    genome[0, controller.N_INPUTS * controller.N_HIDDEN:] = 1.0  # always forward
    for native in (False, True):
        out = BatchSimulator(world, threads=1, noise=False, max_steps=40, native=native).evaluate(
            genome, Jobs.make(0, 500.0, 450.0, np.pi / 2, 0), trajectory=True)
        assert out.trajectories[0][-1, 1] > 560.0, "no wall there"
    g = world.render_model.geom("decal").id
    assert world.render_model.geom_rgba[g, 3] == 1.0, "still drawn"


def test_a_closed_arena_with_2mm_walls_is_accepted(tmp_path):
    text = (ARENA_DIR / "empty.xml").read_text()
    import re

    # every wall 2 mm thick, inner faces where they were
    text = re.sub(r'size="0.52 0.01 0.03"', 'size="0.52 0.001 0.03"', text)
    text = re.sub(r'size="0.01 0.52 0.03"', 'size="0.001 0.52 0.03"', text)
    text = text.replace('pos="0.5 -0.01 0.03"', 'pos="0.5 -0.001 0.03"').replace(
        'pos="0.5 1.01 0.03"', 'pos="0.5 1.001 0.03"').replace(
        'pos="-0.01 0.5 0.03"', 'pos="-0.001 0.5 0.03"').replace('pos="1.01 0.5 0.03"', 'pos="1.001 0.5 0.03"')
    assert "0.001 0.52" in text
    path = tmp_path / "thin.xml"
    path.write_text(text)
    world = World(path)
    assert world.is_free(500.0, 500.0) and not world.inside(500.0, 1010.0)


def test_method_and_a_config_of_another_method_are_refused(tmp_path):
    res = subprocess.run([sys.executable, str(ROOT / "scripts" / "coevolve.py"), "--method", "5", "--config",
                          str(ROOT / "configs" / "method3.yaml"), "--out", str(tmp_path / "run")],
                         capture_output=True, text=True)
    assert res.returncode == 2
    assert res.stderr.count("\n") == 1 and "--method 5" in res.stderr and "method: 3" in res.stderr
    assert not (tmp_path / "run").exists()
