"""scripts/model_failures.py: the wall probe's finding (docs/MODEL.md) and its bad input."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

import model_failures  # noqa: E402


def test_backed_into_a_wall_wheels_settle_past_the_perpendicular_the_planar_base_short_of_it():
    wheeled, planar = model_failures.backing("wheeled"), model_failures.backing("planar")
    angles = model_failures.BACK_ANGLES_DEG
    assert wheeled[0] == 0.0 and planar[0] == 0.0, "square on: both stay square"
    assert all(w < -1.0 for a, w in zip(angles, wheeled) if a > 0), wheeled
    assert all(0.0 <= p < a for a, p in zip(angles, planar) if a > 0), planar


def test_a_folder_without_cells_is_refused_in_one_line(tmp_path):
    r = subprocess.run([sys.executable, str(ROOT / "scripts" / "model_failures.py"), str(tmp_path)],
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
    weak = model_failures.bouncing("wheeled", motor_limit_nm=0.0015)
    angles = model_failures.BACK_ANGLES_DEG
    assert all(w > 0.9 for a, w in zip(angles, weak["wheel_off_share"]) if a >= 3), weak
    assert all(p > 4.0 for a, p in zip(angles, weak["max_pitch_deg"]) if a >= 3), weak


def test_motor_limits_are_checked_in_one_line():
    for args, line in ((["--motor-limits", "0.002", "0"], "--motor-limits: 0: each is a torque in N m, above 0 and "
                        "below 1"), (["--motor-limits=-0.001"], "--motor-limits: -0.001: each is a torque in N m, "
                        "above 0 and below 1"), ([], "give a study folder, --motor-limits, or both")):
        r = subprocess.run([sys.executable, str(ROOT / "scripts" / "model_failures.py"), *args],
                           capture_output=True, text=True, cwd=ROOT)
        assert r.returncode == 2 and "Traceback" not in r.stderr
        assert r.stderr.strip().splitlines() == [f"error: {line}"], r.stderr
