"""The robot model compiles alone and in the world, with every part named."""

import mujoco
import numpy as np
import pytest

from khepmj.errors import KhepmjError
from khepmj.world.world import ROBOT_MODELS, ROBOT_XML, World


def test_robot_compiles_alone_with_named_parts():
    m = mujoco.MjModel.from_xml_path(str(ROBOT_XML))
    names = {m.body(i).name for i in range(m.nbody)} | {m.geom(i).name for i in range(m.ngeom)}
    for part in ["chassis", "wheel_left", "wheel_right", "caster_front", "caster_back"]:
        assert part in names
    assert [m.joint(i).name for i in range(m.njnt)] == ["wheel_left", "wheel_right"]
    assert all(m.joint(i).type == mujoco.mjtJoint.mjJNT_HINGE for i in range(m.njnt))
    assert [m.actuator(i).name for i in range(m.nu)] == ["motor_left", "motor_right"]
    assert [m.sensor(i).name for i in range(m.nsensor)] == [f"ir{i}" for i in range(8)]
    assert all(m.sensor(i).type == mujoco.mjtSensor.mjSENS_RANGEFINDER for i in range(8))
    assert all(m.geom(i).name for i in range(m.ngeom)), "every geom is named"
    mass = m.body_subtreemass[0]
    assert 0.06 <= mass <= 0.08, mass


def test_sensor_sites_at_khepera_poses(corner_world):
    expected = np.array([[9.5, 23], [18, 17.5], [24.5, 5.5], [24.5, -5.5],
                         [18, -17.5], [9.5, -23], [-23, -9.5], [-23, 9.5]])
    np.testing.assert_allclose(corner_world.sensor_pos_mm, expected, atol=1e-6)
    facing = np.rad2deg(corner_world.sensor_angle)
    np.testing.assert_allclose(np.cos(np.deg2rad(facing - [90, 45, 0, 0, -45, -90, 180, 180])), 1, atol=1e-9)


@pytest.mark.parametrize("arena", ["paper", "corner", "empty", "maze", "open"])
def test_arenas_load(arena):
    w = World(arena)
    assert w.lamp_names[0] == "lamp"
    assert 0 < w.goal_mm[0] < 1000 and 0 < w.goal_mm[1] < 1000
    assert len(w.free_cells()) > 10_000


def test_corner_layout_blocks_some_straight_lines(corner_world):
    from khepmj.sim.protocol import test_points

    pts = test_points(corner_world)[:, :2]
    blocked = corner_world.footprints.segment_blocked(pts, corner_world.goal_mm[None])
    far = np.hypot(*(pts - corner_world.goal_mm).T) > 250
    assert blocked.sum() >= 10, "the lamp is behind an obstacle from some start points"
    assert far.mean() > 0.7, "from most start points the lamp is beyond the light range"


def _write(tmp_path, body):
    p = tmp_path / "a.xml"
    p.write_text(body)
    return p


WALLS = """
    <geom name="floor" type="plane" pos="0.5 0.5 0" size="0.5 0.5 0.01"/>
    <geom name="wall_south" type="box" pos="0.5 -0.01 0.03" size="0.52 0.01 0.03"/>
    <geom name="wall_north" type="box" pos="0.5 1.01 0.03" size="0.52 0.01 0.03"/>
    <geom name="wall_west" type="box" pos="-0.01 0.5 0.03" size="0.01 0.52 0.03"/>
"""


def test_bad_arenas_are_refused_clearly(tmp_path):
    with pytest.raises(KhepmjError, match="not valid MJCF"):
        World(_write(tmp_path, "<mujoco><worldbody><geom</mujoco>"))
    no_lamp = f"<mujoco><worldbody>{WALLS}<geom name='wall_east' type='box' pos='1.01 0.5 0.03' " \
              "size='0.01 0.52 0.03'/></worldbody></mujoco>"
    with pytest.raises(KhepmjError, match="no site named 'lamp'"):
        World(_write(tmp_path, no_lamp))
    open_side = f"<mujoco><worldbody>{WALLS}<site name='lamp' pos='0.8 0.8 0.03'/></worldbody></mujoco>"
    with pytest.raises(KhepmjError, match="do not enclose"):
        World(_write(tmp_path, open_side))
    with pytest.raises(KhepmjError, match="not found"):
        World(tmp_path / "missing.xml")
    door = f"<mujoco><worldbody>{WALLS}<geom name='wall_east' type='box' pos='1.01 0.5 0.03' " \
           "size='0.01 0.52 0.03'/><site name='lamp' pos='0.8 0.8 0.03'/><body name='door' pos='0.5 0.5 0.02'>" \
           "<joint name='hinge' type='hinge'/><geom type='box' size='0.05 0.01 0.02'/></body></worldbody>" \
           "<actuator><motor name='door_motor' joint='hinge'/></actuator></mujoco>"
    with pytest.raises(KhepmjError, match="actuators of its own \\(door_motor\\)"):
        World(_write(tmp_path, door))


def test_start_inside_obstacle_refused(corner_world):
    with pytest.raises(KhepmjError, match="overlaps 'obstacle_pillar'"):
        corner_world.check_start(700, 250)
    with pytest.raises(KhepmjError, match="outside the walls"):
        corner_world.check_start(-100, 500)
    corner_world.check_start(500, 500)


def test_planar_model_has_the_same_chassis_and_sensors():
    wheeled = mujoco.MjModel.from_xml_path(str(ROBOT_XML))
    m = mujoco.MjModel.from_xml_path(str(ROBOT_MODELS["planar"]))
    assert [m.joint(i).name for i in range(m.njnt)] == ["x", "y", "yaw"]
    assert list(m.jnt_type) == [mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_SLIDE, mujoco.mjtJoint.mjJNT_HINGE]
    assert [m.actuator(i).name for i in range(m.nu)] == ["left", "right", "lateral"]
    assert m.body_subtreemass[0] == pytest.approx(wheeled.body_subtreemass[0])
    for i in range(8):
        np.testing.assert_array_equal(m.site(f"ir{i}").pos, wheeled.site(f"ir{i}").pos)
        np.testing.assert_array_equal(m.site(f"ir{i}").quat, wheeled.site(f"ir{i}").quat)
        assert m.sensor(f"ir{i}").cutoff == wheeled.sensor(f"ir{i}").cutoff
    for name in ("chassis", "chassis_visual"):
        np.testing.assert_array_equal(m.geom(name).size, wheeled.geom(name).size)


def test_planar_world_poses_and_motors(planar_corner_world):
    w = planar_corner_world
    assert w.pose_nq == 3 and w.model.nq == 3
    qpos = w.initial_states(300.0, 200.0, 3.5)[:, w.qpos_offset:w.qpos_offset + w.model.nq]
    x, y, heading = w.poses(qpos)
    assert (x[0], y[0]) == pytest.approx((300.0, 200.0)) and heading[0] == pytest.approx(3.5 - 2 * np.pi)
    ctrl = w.motor_ctrl(np.array([[10.0, 10.0], [-10.0, 10.0]]))
    assert ctrl.shape == (2, 3) and ctrl[0, 0] == ctrl[0, 1] > 0 and ctrl[1, 0] == -ctrl[1, 1] < 0
    assert (ctrl[:, 2] == 0).all(), "no sideways command"


def test_upright_world_is_the_wheeled_robot_that_cannot_tip():
    """world.model=upright: the wheeled robot's bodies, wheels and motors on slide x, y, z and a yaw
    hinge; its pose reads back, and driven hard into a wall its chassis stays exactly level."""
    wheeled, w = World("empty"), World("empty", model="upright")
    frame = int(w.model.body_parentid[w.chassis_body])
    joints = range(w.model.body_jntadr[frame], w.model.body_jntadr[frame] + w.model.body_jntnum[frame])
    names = [w.model.joint(j).name.rstrip("/") for j in joints]
    assert names == [f"khepera/{n}" for n in ("base_x", "base_y", "base_z", "base_yaw")]
    assert (w.pose_nq, w.model.nq, w.model.nu) == (4, 6, 2)
    assert w.model.body_subtreemass[0] == pytest.approx(wheeled.model.body_subtreemass[0])
    np.testing.assert_array_equal(w.model.geom_size, wheeled.model.geom_size)
    np.testing.assert_array_equal(w.motor_ctrl(np.array([[3.0, -2.0]])), [[3.0, -2.0]])
    qpos = w.initial_states(300.0, 200.0, 3.5)[:, w.qpos_offset:w.qpos_offset + w.model.nq]
    x, y, heading = w.poses(qpos)
    assert (x[0], y[0]) == pytest.approx((300.0, 200.0)) and heading[0] == pytest.approx(3.5 - 2 * np.pi)
    d = mujoco.MjData(w.model)
    d.qpos[w.base_qpos:w.base_qpos + 4] = w.pose_qpos(900.0, 500.0, 0.2)
    d.ctrl[:] = 100.0  # full torque into the +x wall
    for _ in range(300):
        mujoco.mj_step(w.model, d)
    assert w.poses(d.qpos[None])[0][0] > 960.0, "it reached the wall (at 1000 mm less its 27.5 mm radius)"
    np.testing.assert_allclose(d.xmat[w.chassis_body].reshape(3, 3)[:, 2], [0, 0, 1], atol=1e-12)


def test_world_model_config_key(tmp_path):
    from khepmj import config

    cfg, _ = config.load(5, overrides=["world.model=planar"])
    assert cfg.world.model == "planar" and cfg.to_dict()["world"] == {"model": "planar"}
    assert config.load(5)[0].world.model == "wheeled"
    with pytest.raises(KhepmjError, match="'world.model' = 'tracked' is not one of wheeled, upright, planar"):
        config.load(5, overrides=["world.model=tracked"])
    with pytest.raises(KhepmjError, match="robot model 'tracked' is not one of: wheeled, upright, planar"):
        World("paper", model="tracked")
