#!/usr/bin/env python3
"""Would another planar base drive the wheels' controllers as the wheels do? (docs/MODEL.md, issue 11)

Each best controller of a study's cells of one method is tested (the paper's success rate: the 100
start points x --trials, with the test's noise, seed 0) on the planar base as it is and on the planar
base with some of its settings changed (SETTINGS; one planar base per --variant). A variant that moved the planar
rates of controllers evolved on wheels up to their wheeled rates would be the lead for a next planar
model; the free-space response of each variant is printed beside it (the first steps from rest).

    python research/planar_variants.py studies/paper --method 2 --trials 10 \\
        --variant lateral_force=0.2 --variant lag_s=0.01 --variant wheel_spheres=1
"""

import json
import statistics
import sys
import tempfile
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import numpy as np  # noqa: E402
from model_failures import action_ctrl, best_controllers, place  # noqa: E402  # research/model_failures.py, beside this one

from khepmj.cli.common import Parser, json_output, make_parent, refuse_existing, run, settings  # noqa: E402
from khepmj.errors import KhepmjError  # noqa: E402

INF = float("inf")
# the planar base's settings a --variant may change: (what it is and the values accepted, the lowest value,
# whether the lowest itself is accepted, the highest accepted, the model's own value)
SETTINGS = {
    "servo_kv": ("the wheel servos' gain, N s/m, above 0", 0.0, False, INF, 2.0),
    "servo_force": ("the wheel servos' force limit, N, above 0", 0.0, False, INF, 0.18),
    "lateral_kv": ("the sideways servo's gain, N s/m, above 0", 0.0, False, INF, 5.0),
    "lateral_force": ("the sideways servo's force limit (the wheels' grip), N, above 0", 0.0, False, INF, 0.66),
    # a wheel's command reaches its servo through a first-order filter: the spin-up's lag
    "lag_s": ("the time constant of a lag on the wheel servos' commands, s, 0 (none) or more", 0.0, True, INF, 0.0),
    "chassis_friction": ("the chassis' sliding friction against walls and obstacles, 0 or more", 0.0, True, INF, 1.0),
    "chassis_stiff": ("1 (the chassis' stiff contact with its 1 mm margin) or 0 (MuJoCo's default contact, no "
                      "margin)", 0.0, True, 1.0, 1.0),
    "wheel_spheres": ("1 (the wheeled robot's two 6.5 mm wheel spheres meet walls too) or 0 (only the chassis)",
                      0.0, True, 1.0, 0.0),
    "yaw_inertia": ("the base's yaw inertia, kg m^2, above 0", 0.0, False, INF, 3.44e-5),
    # stiff servos need it: Euler is stable only while kv dt / m stays below 1
    "implicit": ("1 (MuJoCo's implicitfast integrator) or 0 (Euler)", 0.0, True, 1.0, 0.0),
}
FLAGS = ("chassis_stiff", "wheel_spheres", "implicit")  # 0 or 1, nothing between


def parse(argv=None):
    p = Parser(description=__doc__)
    p.add_argument("study", type=Path, help="a study folder (its cells' best.npz are tested)")
    p.add_argument("--method", type=int, default=2, help="the method whose cells are tested (default 2)")
    p.add_argument("--arena", default="paper", help="the arena of the success test (default paper)")
    p.add_argument("--trials", type=int, default=10, help="trials from each start point (default 10)")
    p.add_argument("--variant", action="append", default=[], metavar="KEY=VALUE[,KEY=VALUE]",
                   help="a planar base with these settings changed (repeatable; keys: " + ", ".join(SETTINGS) + ")")
    json_output(p, "write the figures to this file")
    args = p.parse_args(argv)
    refuse_existing([("--json", args.json)], args.force)  # before the work, not after
    args.variant = [settings(text, SETTINGS, FLAGS) for text in args.variant]
    if args.trials < 1:
        raise KhepmjError(f"--trials {args.trials}: give 1 or more")
    return args


def planar_xml(changes: dict[str, float]) -> str:
    """models/khepera-planar.xml with `changes` (SETTINGS) made."""
    import xml.etree.ElementTree as ET

    from khepmj.world.world import ROBOT_MODELS

    root = ET.parse(ROBOT_MODELS["planar"]).getroot()
    s = {k: v[4] for k, v in SETTINGS.items()} | changes
    body = root.find("./worldbody/body[@name='chassis']")
    chassis = body.find("./geom[@name='chassis']")
    friction = chassis.get("friction").split()
    chassis.set("friction", " ".join([f"{s['chassis_friction']:g}", *friction[1:]]))
    if not s["chassis_stiff"]:
        del chassis.attrib["solimp"], chassis.attrib["margin"]
    if s["wheel_spheres"]:
        for name, y in (("wheel_left_contact", "0.025"), ("wheel_right_contact", "-0.025")):
            ET.SubElement(body, "geom", name=name, type="sphere", size="0.0065", pos=f"0 {y} 0.0065", mass="0",
                          group="3", condim="3", friction=chassis.get("friction"), priority="1")
    inertial = body.find("inertial")
    # the base cannot roll or pitch, so its other two moments only need to let MuJoCo accept the third
    ix, iy = (float(v) for v in inertial.get("diaginertia").split()[:2])
    if s["yaw_inertia"] > ix + iy:
        ix, iy = max(ix, s["yaw_inertia"] / 2), max(iy, s["yaw_inertia"] / 2)
    inertial.set("diaginertia", f"{ix:g} {iy:g} {s['yaw_inertia']:g}")
    # the three servos, rebuilt in the order both closed loops write them (world.MOTORS)
    actuators = root.find("actuator")
    old = {a.get("name"): a for a in actuators}
    for a in old.values():
        actuators.remove(a)
    for name in ("left", "right", "lateral"):
        kv, force = (s["lateral_kv"], s["lateral_force"]) if name == "lateral" else (s["servo_kv"], s["servo_force"])
        lag = {} if name == "lateral" or not s["lag_s"] else {"dyntype": "filterexact", "dynprm": f"{s['lag_s']:g}"}
        ET.SubElement(actuators, "general", name=name, site=old[name].get("site"), gear=old[name].get("gear"),
                      gaintype="fixed", gainprm=f"{kv:g}", biastype="affine", biasprm=f"0 0 {-kv:g}",
                      forcelimited="true", forcerange=f"{-force:g} {force:g}", **lag)
    return ET.tostring(root, encoding="unicode")


def planar_world(arena, changes: dict[str, float], folder: Path):
    """World(arena, model="planar") of the planar base with `changes` (SETTINGS) made."""
    import mujoco

    from khepmj.world import world as world_module

    path = folder / "khepera-planar-variant.xml"
    path.write_text(planar_xml(changes))
    own = world_module.ROBOT_MODELS["planar"]
    # World compiles the robot (and the native loop's copy of it) from this table, in this process
    world_module.ROBOT_MODELS["planar"] = path
    try:
        world = world_module.World(arena, model="planar")
        if changes.get("implicit"):
            world.model.opt.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        _ = world.evaluator_model  # compiled now, while the table points at the variant
    finally:
        world_module.ROBOT_MODELS["planar"] = own
    return world


def from_rest(world, steps: int = 4) -> dict:
    """Open-floor response, noise off: the first `steps` forward steps (mm) and turn steps (rad) from rest."""
    import mujoco

    from khepmj.world import motion

    d = mujoco.MjData(world.model)
    out = {}
    for name, action in (("forward_mm", motion.FORWARD), ("turn_rad", motion.TURN_LEFT)):
        place(world, d, 500.0, 500.0, 0.0)
        d.ctrl[:] = action_ctrl(world, action)
        poses = []
        for _ in range(steps + 1):
            poses.append([float(v[0]) for v in world.poses(d.qpos[None])])
            mujoco.mj_step(world.model, d)
        p = np.array(poses)
        moves = np.hypot(*np.diff(p[:, :2], axis=0).T) if action == motion.FORWARD else np.diff(p[:, 2])
        out[name] = [round(float(v), 3) for v in moves]
    return out


def rates(world, genomes, trials: int) -> list[float]:
    from khepmj.sim.protocol import success_rate
    from khepmj.sim.simulator import BatchSimulator

    with BatchSimulator(world, noise=True) as sim:
        return [round(success_rate(g, world, trials, seed=0, simulator=sim)["success_rate"], 4) for g in genomes]


def main(argv=None):
    args = parse(argv)
    from khepmj.world.world import World

    cells = best_controllers(args.study, args.method)
    genomes = [genome for _, genome in cells]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for changes in [{}, *args.variant]:
            world = planar_world(args.arena, changes, Path(tmp)) if changes else World(args.arena, model="planar")
            row = {"changes": changes, "from_rest": from_rest(world), "rates": rates(world, genomes, args.trials)}
            row["mean"] = round(statistics.mean(row["rates"]), 4)
            rows.append(row)
            label = ", ".join(f"{k}={v:g}" for k, v in changes.items()) or "the planar base as it is"
            print(f"{label}: mean success {row['mean']:.3f} over {len(genomes)} controllers {row['rates']}; from "
                  f"rest {row['from_rest']}", flush=True)
    if args.json:
        make_parent(args.json).write_text(json.dumps({
                                         "study": str(args.study), "method": args.method, "arena": args.arena,
                                         "trials": args.trials, "noise": True, "test_seed": 0,
                                         "cells": [name for name, _ in cells], "variants": rows}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    run(main)
