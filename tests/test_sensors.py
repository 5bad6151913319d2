"""Sensor curves against a wall and a lamp, with the shapes of Khepera Simulator 2.0, on both models."""

import numpy as np
import pytest

from khepmj.sim import controller
from khepmj.sim.simulator import BatchSimulator, Jobs, LockstepBatch
from khepmj.world import sensors


def _readings(world, x, y, heading, noisy=False, step=0):
    sim = BatchSimulator(world, threads=1, noise=noisy)
    jobs = Jobs.make(0, x, y, heading, np.arange(len(np.atleast_1d(x))))
    w_in, w_out = controller.split(np.zeros((1, controller.GENOME_LENGTH)))
    batch = LockstepBatch(sim, w_in[[0] * len(jobs)], w_out[[0] * len(jobs)], jobs)
    return batch.readings(step)


def _reference_wall_reading(gap_mm: float) -> float:
    """Khepera Simulator 2.0's IR reading for a wall square to the sensor, recomputed here from
    its table (docs reference): each of the three rays adds the value of its first sample
    point that lies in the wall; the sum is clipped at 1023."""
    centre = [(12, 900), (20, 750), (32, 650), (44, 160), (58, 40)]
    side = [(6, 1023), (11, 800), (19, 600), (30, 400), (44, 60)]

    def ray(points):
        inside = [v for at, v in points if at >= gap_mm]
        return inside[0] if inside else 0

    return min(ray(centre) + 2 * ray(side), 1023)


def test_ir_curve_is_the_reference_table():
    # the table's own levels: 1023 to 30 mm, then 770, 280 and 40, nothing beyond 58 mm
    assert sensors.IR_EDGES_MM.tolist() == [30.0, 32.0, 44.0, 58.0]
    assert sensors.IR_COUNTS.tolist() == [1023.0, 770.0, 280.0, 40.0, 0.0]
    gaps = np.linspace(0.0, 70.0, 701)
    expected = [_reference_wall_reading(g) for g in gaps]
    assert sensors.ir_counts(gaps[None, :], None)[0].tolist() == expected


def test_ir_against_a_wall_at_ten_distances(model_empty_world):
    # front sensors (2, 3) facing the east wall (inner face at x = 1000 mm), site 24.5 mm ahead
    gaps = np.array([2.0, 10.0, 20.0, 29.0, 31.0, 35.0, 43.0, 50.0, 57.0, 70.0])
    x = 1000.0 - 24.5 - gaps
    ir, _, _ = _readings(model_empty_world, x, np.full_like(x, 500.0), np.zeros_like(x))
    assert ir[:, 2].tolist() == [_reference_wall_reading(g) for g in gaps]
    assert ir[:, 6].max() == 0, "the back sensors see nothing"


def test_ir_noise_shape(model_empty_world):
    ir, _, _ = _readings(model_empty_world, np.full(200, 500.0), np.full(200, 500.0), np.zeros(200), noisy=True)
    assert ir.min() >= 0 and ir.max() <= 6, "nothing in range reads 0..6"
    x = np.full(200, 1000.0 - 24.5 - 36.0)
    ir, _, _ = _readings(model_empty_world, x, np.full(200, 500.0), np.zeros(200), noisy=True)
    clean = _reference_wall_reading(36.0)
    assert ir[:, 2].min() >= 0.9 * clean - 1e-9 and ir[:, 2].max() <= 1.1 * clean + 1e-9
    assert ir[:, 2].std() > 10


def test_light_curve_against_the_lamp(model_empty_world):
    lamp = model_empty_world.goal_mm
    # robot west of the lamp facing it: front sensors 2, 3 look straight at it
    d = np.array([5.0, 60.0, 120.0, 200.0, 240.0, 260.0, 400.0])
    x = lamp[0] - 24.5 - d
    # sensor 2 sits 5.5 mm left of the axis: put it on the lamp's line
    _, light, _ = _readings(model_empty_world, x, np.full_like(x, lamp[1] - 5.5), np.zeros_like(x))
    front = light[:, 2]
    assert front[0] < 100, "about 50 facing the lamp close up"
    assert np.all(np.diff(front[:6]) > 0), "dimmer with distance"
    assert front[-2] == pytest.approx(500.0) and front[-1] == pytest.approx(500.0), "nothing beyond 250 mm"
    assert light[:, 6].max() == pytest.approx(500.0), "the back sensors face away: dark"
    # 60 degrees off axis: nothing
    xy, direction = sensors.sensor_poses(np.array([lamp[0] - 100.0]), np.array([lamp[1]]),
                                         np.array([np.deg2rad(61)]), model_empty_world.sensor_pos_mm,
                                         model_empty_world.sensor_angle)
    off = sensors.light_readings(xy, direction, model_empty_world.lamps_mm, None)
    assert off[0, 2] == pytest.approx(500.0)


def test_light_noise_is_5_percent(model_empty_world):
    _, light, _ = _readings(model_empty_world, np.full(300, 300.0), np.full(300, 300.0), np.zeros(300), noisy=True)
    assert light.min() >= 475 and light.max() <= 525 and light.std() > 5


def test_occlusion_is_a_switch(tmp_path):
    from khepmj.world.world import ARENA_DIR, World

    # the empty arena with a thin wall between the robot and the lamp (at 800, 800 mm)
    text = (ARENA_DIR / "empty.xml").read_text().replace(
        "<site name=\"lamp\"",
        '<geom name="screen" type="box" pos="0.8 0.7 0.03" size="0.1 0.005 0.03"/><site name="lamp"')
    path = tmp_path / "screen.xml"
    path.write_text(text)
    world = World(path)
    heading = np.array([np.pi / 2])
    args = dict(noisy=False)
    _, through, _ = _readings(world, np.array([805.5]), np.array([655.0]), heading, **args)
    assert through[0, 2] < 450, "faithful default: light passes through obstacles"
    sim = BatchSimulator(world, threads=1, noise=False, occlusion=True)
    w_in, w_out = controller.split(np.zeros((1, controller.GENOME_LENGTH)))
    batch = LockstepBatch(sim, w_in, w_out, Jobs.make(0, 805.5, 655.0, np.pi / 2, 0))
    _, shadowed, _ = batch.readings(0)
    assert shadowed[0, 2] == pytest.approx(500.0), "with occlusion the screen casts a shadow"
