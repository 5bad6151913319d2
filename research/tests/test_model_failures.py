"""research/model_failures.py: the wall probe's finding (docs/MODEL.md) and its bad input."""

import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np
import pytest

from khepmj.world.world import ROBOT_PREFIX

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "research"))

import model_failures  # noqa: E402


def test_backed_into_a_wall_wheels_settle_past_the_perpendicular_the_planar_base_short_of_it():
    wheeled, planar = model_failures.backing("wheeled"), model_failures.backing("planar")
    angles = model_failures.BACK_ANGLES_DEG
    assert wheeled[0] == 0.0 and planar[0] == 0.0, "square on: both stay square"
    assert all(w < -1.0 for a, w in zip(angles, wheeled) if a > 0), wheeled
    assert all(0.0 <= p < a for a, p in zip(angles, planar) if a > 0), planar


def test_a_folder_without_cells_is_refused_in_one_line(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "research" / "model_failures.py"), str(tmp_path)],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.strip().splitlines() == [f"error: {tmp_path}: no finished cells of method 2 (m2-sK with "
                                             "best.npz and success.json)"]


def test_backed_into_a_wall_the_wheeled_robot_tips_and_bounces_the_planar_base_stays_pressed():
    wheeled, planar = model_failures.bouncing("wheeled"), model_failures.bouncing("planar")
    # the wheeled robot lifts a wheel in most steps it touches the wall, and leaves the wall often
    assert min(wheeled["wheel_off_share"]) > 0.5 and min(wheeled["max_pitch_deg"]) > 2.0, wheeled
    assert max(wheeled["wall_share"]) < min(planar["wall_share"]) - 0.1, (wheeled, planar)
    assert planar["wheel_off_share"] == [0.0] * len(planar["wall_share"]) and max(planar["max_pitch_deg"]) == 0.0
    # from any angle, the wheeled robot's rear swings past the wall's normal; the planar base's never crosses it
    angles = model_failures.BACK_ANGLES_DEG
    assert all(lo < -1.0 for a, (lo, _) in zip(angles, wheeled["heading_range_deg"]) if a > 0), wheeled
    assert all(lo >= 0.0 for a, (lo, _) in zip(angles, planar["heading_range_deg"]) if a > 0), planar



def test_with_a_motor_too_weak_to_slip_its_wheels_the_wheeled_robot_still_tips_at_walls():
    # 0.0015 N m pushes 0.23 N at a 6.5 mm wheel's rim, under the 0.33 N it grips (friction 1, half of
    # 67 g): the wheels cannot slip on the floor, yet from 3-40 degrees the robot lifts one at the wall
    weak = model_failures.bouncing("wheeled", {"motor_limit": 0.0015})
    angles = model_failures.BACK_ANGLES_DEG
    assert all(w > 0.9 for a, w in zip(angles, weak["wheel_off_share"]) if a >= 3), weak
    assert all(p > 4.0 for a, p in zip(angles, weak["max_pitch_deg"]) if a >= 3), weak
    # and it still reaches full speed, later than with the model's own limit
    assert model_failures.spin_up({"motor_limit": 0.0015})["steps_to_full_speed"] > \
        model_failures.spin_up()["steps_to_full_speed"]


def test_each_variant_key_names_the_models_own_value():
    world, servo = model_failures.wheeled_world()
    m = world.model
    assert servo is None
    chassis = m.geom(ROBOT_PREFIX + "chassis").id
    walls = [g for g in range(m.ngeom) if m.geom_bodyid[g] == 0 and m.geom_type[g] != mujoco.mjtGeom.mjGEOM_PLANE]
    own = {k: v[4] for k, v in model_failures.VARIANTS.items()}
    assert np.allclose(m.actuator_forcerange, [[-own["motor_limit"], own["motor_limit"]]] * 2)
    assert m.geom_pos[chassis, 2] * 1000 == pytest.approx(own["chassis_height_mm"])
    assert max(m.geom_friction[chassis, 0], *m.geom_friction[walls, 0]) == own["wall_friction"]
    assert m.geom_solref[chassis, 0] == own["wall_timeconst_s"]
    casters = [m.geom(ROBOT_PREFIX + n).id for n in ("caster_front", "caster_back")]
    assert np.allclose(m.geom_pos[casters, 0] * 1000, [own["caster_x_mm"], -own["caster_x_mm"]])
    assert np.allclose((m.geom_pos[casters, 2] - m.geom_size[casters, 0]) * 1000, own["caster_clearance_mm"])
    wheels = [m.geom(ROBOT_PREFIX + n).id for n in ("wheel_left", "wheel_right")]
    assert m.geom_friction[wheels, 0].tolist() == [own["wheel_friction"]] * 2
    floor = [g for g in range(m.ngeom) if m.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE]
    assert m.geom_priority[wheels].min() > m.geom_priority[floor].max()  # so the wheels' friction decides
    dofs = [m.joint(ROBOT_PREFIX + n).dofadr[0] for n in ("wheel_left", "wheel_right")]
    assert m.dof_armature[dofs].tolist() == [own["armature"]] * 2
    # a variant's change lands where the probe meets the wall
    changed = model_failures.wheeled_world({"wall_friction": 0.0, "chassis_height_mm": 6.5})[0].model
    assert changed.geom_friction[chassis, 0] == 0.0
    assert changed.geom_priority[chassis] > changed.geom_priority[walls].max()
    assert changed.geom_pos[chassis, 2] == pytest.approx(0.0065)
    moved = model_failures.wheeled_world({"caster_x_mm": 24.0, "caster_clearance_mm": 0.0})[0].model
    assert np.allclose(moved.geom_pos[casters, 0], [0.024, -0.024])
    assert np.allclose(moved.geom_pos[casters, 2], moved.geom_size[casters, 0])  # touching the floor


def test_wheels_driven_from_outside_the_robot_move_it_as_its_motors_do():
    # the same servo law and limit, without the reaction on the chassis: the same spin-up on the floor
    own, outside = model_failures.spin_up(), model_failures.spin_up({"motor_reaction": 0})
    assert abs(own["steps_to_full_speed"] - outside["steps_to_full_speed"]) <= 1
    assert outside["median_step_mm"] == pytest.approx(own["median_step_mm"], abs=0.1)


def test_bad_variants_are_refused_in_one_line():
    keys = ("motor_limit, chassis_height_mm, wall_friction, wall_timeconst_s, motor_reaction, caster_x_mm, "
            "caster_clearance_mm, wheel_friction, armature, wheel_speed")
    for args, line in (
            (["--variant", "motor_limit=0"], "--variant motor_limit=0: motor_limit = 0: the wheel motors' torque "
             "limit, N m, above 0"),
            (["--variant", "wall_timeconst_s=0.01"], "--variant wall_timeconst_s=0.01: wall_timeconst_s = 0.01: the "
             "time constant of the chassis' contacts (solref), s, 0.02 (two time steps) or more"),
            (["--variant", "motor_limit=0.002,mass=3"], f"--variant motor_limit=0.002,mass=3: 'mass=3' is not "
             f"KEY=VALUE with KEY one of {keys}"),
            (["--variant", "motor_reaction=0.5"], "--variant motor_reaction=0.5: motor_reaction = 0.5: 1 (the "
             "motors push back on the chassis) or 0 (they do not)"),
            (["--variant", "caster_x_mm=30"], "--variant caster_x_mm=30: caster_x_mm = 30: how far the casters sit "
             "before and behind the axle, mm, above 0 and at most 24.5 (inside the chassis)"),
            (["--variant", "wheel_speed=1.5"], "--variant wheel_speed=1.5: wheel_speed = 1.5: the wheels' target "
             "speed as a share of the calibrated one (5 mm a step), above 0 and at most 1"),
            (["--variant", "wall_friction=high"], "--variant wall_friction=high: wall_friction must be a number, "
             "got 'high'"),
            ([], "give a study folder, --variant, or both")):
        r = subprocess.run([sys.executable, str(ROOT / "research" / "model_failures.py"), *args],
                           capture_output=True, text=True, cwd=ROOT)
        assert r.returncode == 2 and "Traceback" not in r.stderr
        assert r.stderr.strip().splitlines() == [f"error: {line}"], r.stderr


def test_the_hop_goes_with_how_fast_the_robot_meets_the_wall_not_with_its_casters_or_grip():
    angles = model_failures.BACK_ANGLES_DEG
    own = model_failures.bouncing("wheeled")
    # a quarter of the speed: under 2.5 degrees of pitch from every angle, where its own speed gives over 5
    slow = model_failures.bouncing("wheeled", {"wheel_speed": 0.25})
    assert max(slow["max_pitch_deg"]) < 2.5 < 5.0 < min(own["max_pitch_deg"]), (slow, own)
    # casters wider apart and on the floor, or wheels that grip a third as hard, still lift a wheel
    for change in ({"caster_x_mm": 24.0, "caster_clearance_mm": 0.0}, {"wheel_friction": 0.3}):
        row = model_failures.bouncing("wheeled", change)
        assert all(w > 0.85 for a, w in zip(angles, row["wheel_off_share"]) if a >= 3), (change, row)
        assert all(p > 3.0 for a, p in zip(angles, row["max_pitch_deg"]) if a >= 3), (change, row)


def test_held_upright_the_wheeled_robot_cannot_tip_and_backed_in_slightly_off_square_it_stays_off():
    # world.model=upright: no pitch from any angle; from 1 and 3 degrees it settles short of the
    # perpendicular, as the planar base does, where the free wheeled robot swings past it
    upright, wheeled = model_failures.bouncing("upright"), model_failures.backing("wheeled")
    assert max(upright["max_pitch_deg"]) == 0.0 and min(upright["wall_share"]) > 0.5, upright
    settles = dict(zip(model_failures.BACK_ANGLES_DEG, model_failures.backing("upright")))
    assert all(0.0 < settles[a] < a for a in (1, 3)), settles
    assert all(w < 0.0 for a, w in zip(model_failures.BACK_ANGLES_DEG, wheeled) if a in (1, 3)), wheeled


def test_in_free_space_the_planar_base_steps_as_the_upright_robot_after_every_change_of_action():
    # noise off, open floor: within 0.2 mm and 0.006 rad a step for the 8 steps after each of the 12 changes
    gaps = model_failures.transition_gaps()
    assert len(gaps["planar"]["after_change"]) == 12
    assert all(len(steps) == model_failures.AFTER_CHANGE_STEPS for steps in gaps["planar"]["after_change"].values())
    close = gaps["planar"]["gap_to_upright"]
    assert close["step_mm"] < 0.2 and close["turn_rad"] < 0.006, close
    # from full speed forward, "back" brakes it: each step shorter than the one before, none turning
    steps = gaps["planar"]["after_change"]["forward>back"]
    assert all(b[0] < a[0] for a, b in zip(steps, steps[1:])) and all(turn == 0 for _, turn in steps), steps


def test_an_episode_that_ends_without_moving_is_stuck_and_its_pose_is_read_against_the_nearest_face():
    from khepmj.sim.jobs import Outcomes
    from khepmj.world.world import World

    world = World("empty")
    n = model_failures.STUCK_STEPS + 50
    at_wall = np.tile([1000.0 - 28.5, 500.0, 0.0], (n, 1))  # square on the east wall, facing it
    at_wall[:50, 0] -= np.linspace(40, 0, 50)  # it drove there, then stopped
    backed = np.tile([500.0, 28.5, np.pi / 2 + 0.01], (n, 1))  # its rear 0.6 degrees off square on the south wall
    wandering = np.column_stack([500 + 50 * np.cos(np.arange(n) / 20), 500 + 50 * np.sin(np.arange(n) / 20),
                                 np.arange(n) / 20])
    turning = np.tile([500.0, 500.0, 0.0], (n, 1))
    turning[:, 2] = np.arange(n) * 0.2  # on the spot, never still
    out = Outcomes(final_distance_mm=np.zeros(5), steps=np.full(5, n),
                   reached=np.array([True, False, False, False, False]),
                   trajectories=[wandering, at_wall, backed, wandering, turning])
    row = model_failures.stuck(world, out)
    assert (row["episodes"], row["reached"], row["stuck"], row["other_failures"]) == (5, 1, 2, 2)
    (c1, a1, x1, y1), (c2, a2, x2, y2) = row["stuck_poses"]
    assert (x1, y1, x2, y2) == (971.5, 500.0, 500.0, 28.5)
    assert c1 == pytest.approx(28.5, abs=0.01) and a1 == pytest.approx(180.0, abs=0.01)
    assert c2 == pytest.approx(28.5, abs=0.01) and a2 == pytest.approx(np.degrees(0.01), abs=0.01)


def test_bad_trials_are_refused_in_one_line(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "research" / "model_failures.py"), str(tmp_path), "--trials", "0"],
                       capture_output=True, text=True, cwd=ROOT)
    assert r.returncode == 2 and r.stderr.strip().splitlines() == ["error: --trials 0: give 1 or more"]


def test_paths_that_part_are_told_apart_by_where_they_part():
    from khepmj.sim.jobs import Outcomes
    from khepmj.world.world import World

    world = World("empty")
    n = 60
    line = np.column_stack([np.linspace(200, 500, n), np.full(n, 500.0), np.zeros(n)])  # across the open floor
    veer = line.copy()
    veer[30:, 1] += np.arange(n - 30)  # parts from it 6 steps after step 30, far from any face
    wall = np.column_stack([np.minimum(900 + 2 * np.arange(n), 971.5), np.full(n, 500.0), np.zeros(n)])
    slid = wall.copy()  # the same up to the east wall (touching from step 36), then it slides along it
    slid[-5:, 1] += 10
    first = Outcomes(final_distance_mm=np.zeros(3), steps=np.full(3, n), reached=np.array([True, False, True]),
                     trajectories=[line, wall, line])
    second = Outcomes(final_distance_mm=np.zeros(3), steps=np.full(3, n), reached=np.array([False, False, True]),
                      trajectories=[veer, slid, line.copy()])
    assert model_failures.parting(world, first, second) == {"episodes": 3, "in_free_space": 1, "near_a_face": 1,
                                                            "never": 1, "outcome_differs": 1}


def test_stuck_places_are_pooled_and_read_as_square_to_their_face():
    from khepmj.world.world import World

    world = World("empty")
    # three episodes stuck with the rear on the east wall near y 500 (one 5 mm off), one front on at the north wall
    poses = [[28.5, 1.0, 971.5, 500.0], [28.5, 0.5, 971.5, 503.0], [28.5, 2.0, 971.0, 498.0],
             [28.5, 179.0, 300.0, 971.5]]
    first, second = model_failures.stall_points(world, poses, k=2)
    assert first == [971.5, 500.0, pytest.approx(np.pi, abs=1e-3)]  # rear on the wall: it faces west
    assert second == [300.0, 971.5, pytest.approx(np.pi / 2, abs=1e-3)]  # front on: it faces north


def test_backing_for_ever_into_a_wall_only_the_wheeled_robot_keeps_moving_unless_it_meets_it_square():
    from khepmj.world.world import World

    worlds = {m: World("empty", model=m) for m in model_failures.MODELS}
    backer = np.zeros(323)  # both outputs at 0.5, neither high: "back" on every step
    # the second point's start, 40 mm out from the east wall, would be 33 mm from the south one: left out
    into = model_failures.approaches([("zeros", backer)], worlds, [[971.5, 500.0, np.pi], [971.5, 33.0, np.pi]],
                                     trials=2)
    assert into["points"] == [[971.5, 500.0, np.pi]]
    for m in ("upright", "planar"):  # they come to rest against it from every angle
        assert into["stuck_share"][m]["by_angle"] == [1.0] * len(model_failures.APPROACH_DEG), (m, into)
    # the wheeled robot rocks and creeps along it, except when it meets it exactly square
    wheeled, planar = into["stuck_share"]["wheeled"], into["stuck_share"]["planar"]
    assert wheeled["by_angle"] == [float(a == 0) for a in model_failures.APPROACH_DEG], into
    assert wheeled["off_square_failed_tail_deg"] > 5.0 and planar["off_square_failed_tail_mm"] < 1.0, into


def test_the_wheeled_robot_stalls_at_the_door_only_when_it_meets_a_face_exactly_square():
    # the recorded method-2 controllers (studies/paper), into the door's faces where the planar base stalls
    from khepmj.world.world import World

    cells = model_failures.best_controllers(ROOT / "studies" / "paper", 2)
    worlds = {m: World("paper", model=m) for m in model_failures.MODELS}
    points = [[581.5, 822.5, np.pi], [632.1, 733.5, np.pi / 2]]  # rear on the two jambs' faces
    share = model_failures.approaches(cells, worlds, points, trials=3)["stuck_share"]
    square = model_failures.APPROACH_DEG.index(0)
    off = [i for i, a in enumerate(model_failures.APPROACH_DEG) if a != 0]
    assert max(share["wheeled"]["by_angle"][i] for i in off) == 0.0, share
    assert share["wheeled"]["by_angle"][square] > 0.0, share
    for m in ("upright", "planar"):  # they cannot tip: they stall from a few degrees off too
        assert sum(share[m]["by_angle"][i] for i in off) > 0.2, share


def test_pressed_into_a_wall_the_robots_on_wheels_turn_off_it_slowly_the_planar_base_at_once():
    turns = {m: model_failures.turn_off_wall(m) for m in model_failures.MODELS}
    share = {m: sum(t["after_pressing"]) / sum(t["from_rest"]) for m, t in turns.items()}
    assert share["planar"] > 0.9 and share["wheeled"] < 0.7 and share["upright"] < 0.7, share
    # and neither robot on wheels turns at all in the turn's first two steps
    assert all(t == 0.0 for m in ("wheeled", "upright") for t in turns[m]["after_pressing"][:2]), turns
