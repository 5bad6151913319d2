"""Several lamps: each shines on the light sensors and they add up; only `lamp` is the goal."""

import numpy as np
import pytest

from khepmj.world import sensors
from khepmj.world.world import World


def single_lamp(d_mm: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """Khepera Simulator 2.0's reading for one lamp at distance d and angle off the sensor axis."""
    lit = (d_mm < 250.0) & (np.abs(angle) < np.deg2rad(60.0))
    dim = np.where(lit, np.cos(1.5 * angle) * (250.0 - d_mm) / 250.0 * 450.0, 0.0)
    return np.maximum(500.0 - dim, 50.0)


def _sensors_facing_x(d_mm, angle):
    """Sensors at the origin facing +x, and the lamp positions at (d, angle) from each."""
    d, a = np.broadcast_arrays(np.asarray(d_mm, float), np.asarray(angle, float))
    xy = np.zeros((d.size, 1, 2))
    lamps = np.stack([d.ravel() * np.cos(a.ravel()), d.ravel() * np.sin(a.ravel())], -1)
    return xy, np.zeros((d.size, 1)), lamps


def test_one_lamp_is_the_simulators_formula():
    d = np.array([1.0, 10.0, 80.0, 180.0, 249.0, 251.0, 400.0])
    a = np.deg2rad(np.array([-75.0, -59.0, -30.0, 0.0, 20.0, 45.0, 59.5, 61.0]))
    dd, aa = (v.ravel() for v in np.meshgrid(d, a))
    xy, direction, lamps = _sensors_facing_x(dd, aa)
    got = np.array([sensors.light_readings(xy[i:i + 1], direction[i:i + 1], lamps[i:i + 1], None)[0, 0]
                    for i in range(len(dd))])
    np.testing.assert_allclose(got, single_lamp(dd, aa), rtol=0, atol=1e-9)
    assert got.min() < 60.0 and got.max() == 500.0  # next to the lamp; out of reach
    # on the lamp itself: straight ahead, full depth
    xy, direction, lamps = _sensors_facing_x(0.0, 0.0)
    assert sensors.light_readings(xy, direction, lamps, None)[0, 0] == 50.0


def test_several_lamps_add_up():
    xy, direction = np.zeros((1, 1, 2)), np.zeros((1, 1))
    lamps = np.array([[150.0, 0.0], [120.0, 60.0], [0.0, 100.0]])  # 0 deg, ~27 deg, 90 deg (unseen)
    d = np.hypot(lamps[:, 0], lamps[:, 1])
    a = np.arctan2(lamps[:, 1], lamps[:, 0])
    dims = 500.0 - single_lamp(d, a)
    assert dims[0] > 0 and dims[1] > 0 and dims[2] == 0
    got = sensors.light_readings(xy, direction, lamps, None)[0, 0]
    assert got == pytest.approx(500.0 - dims.sum())
    assert got < sensors.light_readings(xy, direction, lamps[:1], None)[0, 0]  # the second one counts


def test_the_sum_is_clamped_at_50():
    xy, direction = np.zeros((1, 1, 2)), np.zeros((1, 1))
    lamps = np.array([[60.0, 0.0], [60.0, 10.0]])  # each alone dims by more than 250
    assert (single_lamp(np.array([60.0]), np.array([0.0])) < 250).all()
    assert sensors.light_readings(xy, direction, lamps, None)[0, 0] == 50.0


def _light(world: World, x_mm: float, y_mm: float, heading: float) -> np.ndarray:
    ir = np.zeros((1, 8))
    _, light, _ = sensors.read(ir, np.array([x_mm]), np.array([y_mm]), np.array([heading]), world,
                               None, 0, noisy=False)
    return light[0]


def _expected(world: World, x_mm: float, y_mm: float, heading: float, lamps_mm: np.ndarray) -> np.ndarray:
    c, s = np.cos(heading), np.sin(heading)
    pos = np.array([x_mm, y_mm]) + world.sensor_pos_mm @ np.array([[c, s], [-s, c]])
    out = np.full(8, 500.0)
    for lamp in lamps_mm:
        delta = lamp - pos
        angle = np.arctan2(delta[:, 1], delta[:, 0]) - (heading + world.sensor_angle)
        angle = (angle + np.pi) % (2 * np.pi) - np.pi
        out -= 500.0 - single_lamp(np.hypot(delta[:, 0], delta[:, 1]), angle)
    return np.maximum(out, 50.0)


def test_a_one_lamp_arena_reads_the_formula(empty_world):
    assert empty_world.lamp_names == ("lamp",)
    np.testing.assert_allclose(empty_world.goal_mm, (800.0, 800.0))
    light = _light(empty_world, 700.0, 720.0, 0.6)
    np.testing.assert_allclose(light, _expected(empty_world, 700.0, 720.0, 0.6, empty_world.lamps_mm), atol=1e-9)
    assert light.min() < 300  # the front sensors see the lamp


def test_every_lamp_shines_but_only_lamp_is_the_goal():
    world = World("ks-T")  # three lamps (arena/ks-T.xml, imported from T.world)
    assert world.lamp_names == ("lamp", "lamp_1", "lamp_2")
    np.testing.assert_allclose(world.goal_mm, world.lamps_mm[0])
    # next to lamp_1, far from the goal: it still dims the sensors facing it
    x, y, heading = 760.0, 442.0, 0.0
    assert np.hypot(*(world.goal_mm - (x, y))) > 400
    light = _light(world, x, y, heading)
    np.testing.assert_allclose(light, _expected(world, x, y, heading, world.lamps_mm), atol=1e-9)
    assert light[2] < 300 and light[6] == 500.0


def test_the_goal_is_the_site_named_lamp_wherever_it_stands(tmp_path):
    text = (World("empty").arena_path).read_text()
    extra = '<worldbody>\n    <site name="lamp_1" type="sphere" pos="0.2 0.3 0.03" size="0.017"/>'
    path = tmp_path / "two-lamps.xml"
    path.write_text(text.replace("<worldbody>", extra, 1))
    world = World(path)
    assert world.lamp_names == ("lamp", "lamp_1")  # the goal first, though written second
    np.testing.assert_allclose(world.goal_mm, (800.0, 800.0))
    np.testing.assert_allclose(world.lamps_mm, [(800.0, 800.0), (200.0, 300.0)])
