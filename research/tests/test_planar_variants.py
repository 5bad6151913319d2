"""research/planar_variants.py: a variant changes what it names and nothing else; bad input is refused."""

import subprocess
import sys
from pathlib import Path

import mujoco
import numpy as np

from khepmj.world.world import ROBOT_PREFIX, World

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "research"))

import planar_variants  # noqa: E402

COMPARED = ("actuator_gainprm", "actuator_biasprm", "actuator_forcerange", "actuator_dyntype", "actuator_dynprm",
            "actuator_gear", "geom_friction", "geom_solimp", "geom_margin", "geom_size", "body_inertia", "body_mass")


def test_a_variant_of_the_models_own_values_is_the_planar_base(tmp_path):
    own = World("empty", model="planar")
    same = planar_variants.planar_world("empty", {k: v[4] for k, v in planar_variants.SETTINGS.items()}, tmp_path)
    for name in COMPARED:
        assert np.array_equal(getattr(own.model, name), getattr(same.model, name)), name
    assert same.evaluator_model.ngeom == own.evaluator_model.ngeom
    assert planar_variants.from_rest(same) == planar_variants.from_rest(own)


def test_each_setting_lands_in_the_model(tmp_path):
    own = World("empty", model="planar").model
    w = planar_variants.planar_world("empty", {"servo_force": 0.3, "lateral_kv": 9, "lateral_force": 0.2,
                                                "chassis_friction": 0.3, "chassis_stiff": 0, "yaw_inertia": 5e-5,
                                                "wheel_spheres": 1, "implicit": 1}, tmp_path)
    m = w.model
    assert m.actuator_forcerange.tolist() == [[-0.3, 0.3], [-0.3, 0.3], [-0.2, 0.2]]
    assert m.actuator_gainprm[2, 0] == 9 and m.actuator_biasprm[2, 2] == -9
    chassis = m.geom(ROBOT_PREFIX + "chassis").id
    assert m.geom_friction[chassis, 0] == 0.3 and m.geom_margin[chassis] == 0
    assert np.array_equal(m.geom_solimp[chassis], mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><geom size='1'/></worldbody></mujoco>").geom_solimp[0])
    assert m.body_inertia[m.body(ROBOT_PREFIX + "chassis").id, 2] == 5e-5
    spheres = [m.geom(ROBOT_PREFIX + n).id for n in ("wheel_left_contact", "wheel_right_contact")]
    assert m.ngeom == own.ngeom + 2 and m.geom_contype[spheres].tolist() == [1, 1]
    assert np.allclose(m.geom_pos[spheres, 1], [0.025, -0.025])
    assert w.evaluator_model.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    # a lag on the commands: from rest nothing moves in the first step, then the base's own response
    lagged = planar_variants.from_rest(planar_variants.planar_world("empty", {"lag_s": 0.01}, tmp_path))
    plain = planar_variants.from_rest(World("empty", model="planar"))
    assert lagged["forward_mm"][0] == 0.0 and lagged["forward_mm"][1:] == plain["forward_mm"][:-1]


def test_the_planar_table_is_left_as_it_was(tmp_path):
    from khepmj.world import world

    before = dict(world.ROBOT_MODELS)
    planar_variants.planar_world("empty", {"servo_kv": 3}, tmp_path)
    assert world.ROBOT_MODELS == before


def test_bad_input_is_refused_in_one_line(tmp_path):
    keys = ", ".join(planar_variants.SETTINGS)
    for args, line in (
            ([str(tmp_path)], f"{tmp_path}: no finished cells of method 2 (m2-sK with best.npz and success.json)"),
            ([str(tmp_path), "--variant", "servo_kv=0"], "--variant servo_kv=0: servo_kv = 0: the wheel servos' "
             "gain, N s/m, above 0"),
            ([str(tmp_path), "--variant", "implicit=0.5"], "--variant implicit=0.5: implicit = 0.5: 1 (MuJoCo's "
             "implicitfast integrator) or 0 (Euler)"),
            ([str(tmp_path), "--variant", "lag_s=-1"], "--variant lag_s=-1: lag_s = -1: the time constant of a lag "
             "on the wheel servos' commands, s, 0 (none) or more"),
            ([str(tmp_path), "--variant", "mass=2"], f"--variant mass=2: 'mass=2' is not KEY=VALUE with KEY one of "
             f"{keys}"),
            ([str(tmp_path), "--variant", "servo_force=big"], "--variant servo_force=big: servo_force must be a "
             "number, got 'big'"),
            ([str(tmp_path), "--trials", "0"], "--trials 0: give 1 or more")):
        r = subprocess.run([sys.executable, str(ROOT / "research" / "planar_variants.py"), *args],
                           capture_output=True, text=True, cwd=ROOT)
        assert r.returncode == 2 and "Traceback" not in r.stderr
        assert r.stderr.strip().splitlines() == [f"error: {line}"], r.stderr
