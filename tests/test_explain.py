"""Decision trees read off a controller (khepmj.sim.tree, khepmj.explain, scripts/explain.py)."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from khepmj.envs.dm import KheperaEnv
from khepmj.errors import KhepmjError
from khepmj.sim import controller
from khepmj.sim.protocol import success_rate
from khepmj.sim.simulator import BatchSimulator, Jobs
from khepmj.sim.tree import TreeController, from_arrays, load, merge_leaves
from khepmj.sim.visits import visit
from khepmj.viz.render import rules_in_force
from khepmj.world import motion

ROOT = Path(__file__).resolve().parent.parent
EXPLAIN = [sys.executable, str(ROOT / "scripts" / "explain.py")]
AT = 500.0  # the hand-made rule's IR threshold: no noisy IR count lies within 308..693 (khepmj.world.sensors)


def hand_genome(front: int = 2, side: int = 5) -> np.ndarray:
    """An MLP that does 'IR front > 500: turn right; else IR side > 500: turn left; else forward'.

    Hidden unit 0 is 'front obstacle', 1 'side obstacle', 2 always 1; output 1 is low only for
    a left turn (side and not front), output 2 only for a right turn (front).
    """
    w_in, w_out = np.zeros((17, 17)), np.zeros((17, 2))
    steep = 1000.0
    w_in[front, 0], w_in[16, 0] = steep, -steep * AT / 1023.0
    w_in[side, 1], w_in[16, 1] = steep, -steep * AT / 1023.0
    w_in[16, 2] = 50.0
    w_out[[0, 1, 2], 0] = 100.0, -100.0, 50.0
    w_out[[0, 2], 1] = -100.0, 50.0
    return np.concatenate([w_in.ravel(), w_out.ravel()])


def hand_rule(ir: np.ndarray) -> np.ndarray:
    return np.where(ir[:, 2] > AT, motion.TURN_RIGHT, np.where(ir[:, 5] > AT, motion.TURN_LEFT, motion.FORWARD))


def small_tree() -> TreeController:
    """IR 2 > 400: turn left; else light 0 <= 450: turn right; else forward."""
    return TreeController(np.array([2, 8, -1, -1, -1]), np.array([400.0, 450.0, 0, 0, 0]),
                          np.array([[1, 4], [2, 3], [-1, -1], [-1, -1], [-1, -1]]),
                          np.array([motion.FORWARD, motion.TURN_RIGHT, motion.TURN_RIGHT, motion.FORWARD,
                                    motion.TURN_LEFT]))


def test_the_hand_made_genome_is_the_rule():
    ir = np.random.default_rng(0).choice([0.0, 40.0, 280.0, 770.0, 1023.0], size=(400, 8))
    out = controller.outputs(*controller.split(hand_genome()[None]), controller.inputs(ir, np.full((400, 8), 500.0)))
    assert np.array_equal(controller.actions(out), hand_rule(ir))
    assert len(set(hand_rule(ir))) == 3


def test_explain_recovers_a_rule_of_two_sensors(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    np.savez(run / "best.npz", genome=hand_genome())
    (run / "config.yaml").write_text(yaml.safe_dump({"arena": "corner", "world": {"model": "planar"},
                                                     "evaluation": {"max_steps": 150}}))
    out = tmp_path / "explained"
    res = subprocess.run(EXPLAIN + [str(run), "--depth", "2", "--rounds", "1", "--random-starts", "20", "--trials",
                                    "1", "--out", str(out)], capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 0, res.stderr
    report = json.loads((out / "fidelity.json").read_text())
    assert report["agreement"] == 1.0
    assert report["tree_success_rate"] == report["mlp_success_rate"]
    tree = load(out / "tree.npz")
    assert (tree.arena, tree.model, tree.depth, len(tree.leaf_ids)) == ("corner", "planar", 2, 3)
    ir = np.random.default_rng(1).choice([0.0, 6.0, 44.0, 308.0, 693.0, 1023.0], size=(2000, 8))
    light = np.random.default_rng(2).uniform(50.0, 525.0, size=(2000, 8))
    assert np.array_equal(tree.actions(ir, light), hand_rule(ir))  # the rule itself, not only its visited states
    rules = (out / "rules.txt").read_text().splitlines()
    lines = [r for r in rules if r.startswith("rule ")]
    assert len(lines) == 3 and any("IR 2 (front left) >" in r and r.endswith("turn right") for r in lines)
    assert (out / "rules.png").stat().st_size > 1000
    assert sum(r["share"] for r in report["rules"]) == pytest.approx(1.0)


def test_tree_npz_round_trips_without_pickle(tmp_path):
    tree = TreeController(*(getattr(small_tree(), k) for k in ("feature", "threshold", "children", "action")),
                          "paper", "wheeled")
    tree.save(tmp_path / "tree.npz")
    with np.load(tmp_path / "tree.npz", allow_pickle=False) as a:
        arrays = {k: a[k] for k in a.files}
    back = from_arrays(arrays)
    for key in ("feature", "threshold", "children", "action"):
        assert np.array_equal(getattr(back, key), getattr(tree, key))
    assert (back.arena, back.model) == ("paper", "wheeled")
    ir, light = np.full((3, 8), 0.0), np.full((3, 8), 500.0)
    ir[0, 2], light[1, 0] = 700.0, 300.0
    assert list(back.actions(ir, light)) == [motion.TURN_LEFT, motion.TURN_RIGHT, motion.FORWARD]
    assert back.rule(4) == "IR 2 (front left) > 400.0: turn left"
    # the split whose two sides turn right is one leaf once merged
    merged = merge_leaves(TreeController(np.array([2, 8, -1, -1, -1]), np.zeros(5), tree.children,
                                         np.array([0, 2, 2, 2, 3])))
    assert len(merged.leaf_ids) == 2 and merged.depth == 1
    bad = dict(arrays, children=np.array([[1, 4], [0, 3], [-1, -1], [-1, -1], [-1, -1]]))
    with pytest.raises(KhepmjError, match="after their parent"):
        from_arrays(bad)
    np.savez(tmp_path / "other.npz", genome=np.zeros(3))
    with pytest.raises(KhepmjError, match="not a tree"):
        load(tmp_path / "other.npz")


def test_a_tree_in_the_evaluator_is_the_tree_stepped_in_the_env(planar_corner_world):
    tree = small_tree()
    env = KheperaEnv(planar_corner_world, random=3, max_steps=120)
    ts = env.reset()
    poses, actions = [ts.observation["pose"]], []
    while not ts.last():
        actions.append(tree.act(ts.observation))
        ts = env.step(np.int64(actions[-1]))
        poses.append(ts.observation["pose"])
    assert len(set(actions)) >= 2  # the tree changed its mind: the comparison means something
    with BatchSimulator(planar_corner_world, max_steps=120) as sim:
        out = sim.evaluate(tree, env.job, trajectory=True)
        seen = visit(sim, tree, env.job)
        assert sim.loop == "native"  # the tree went to the numpy loop all the same
    assert env.steps == out.steps[0]
    assert np.array_equal(np.array(poses), out.trajectories[0])  # bit for bit
    assert np.array_equal(seen.action, actions) and np.array_equal(seen.pose, np.array(poses)[:-1])
    assert rules_in_force(tree, sim, [env.start], seed=0)[0][0].startswith("rule ")


def test_protocol_and_workers_take_a_tree(planar_corner_world):
    tree = small_tree()
    with BatchSimulator(planar_corner_world, max_steps=40, threads=2, native=False) as sim:
        res = success_rate(tree, simulator=sim, trials=1)
        jobs = Jobs.make(0, [150.0, 700.0], [150.0, 800.0], [0.0, 1.0], [1, 2])
        many = Jobs.concatenate([jobs] * 16)  # enough jobs to go to the two worker processes
        out = sim.evaluate(tree, many)
        alone = sim.evaluate(tree, jobs)
    assert res["trials"] == 1 and len(res["per_point"]) == 100
    assert np.array_equal(out.steps[:2], alone.steps) and np.array_equal(out.final_distance_mm[:2],
                                                                         alone.final_distance_mm)


@pytest.mark.parametrize("args, message", [
    (["{run}"], "has no best.npz"),
    (["{npz}", "--depth", "0"], "--depth 0"),
    (["{tree}"], "is a tree already"),
])
def test_bad_input_is_one_line_and_exit_2(tmp_path, args, message):
    run = tmp_path / "run"
    run.mkdir()
    (run / "config.yaml").write_text("arena: corner\n")
    np.savez(tmp_path / "best.npz", genome=hand_genome())
    small_tree().save(tmp_path / "tree.npz")
    names = {"run": run, "npz": tmp_path / "best.npz", "tree": tmp_path / "tree.npz"}
    res = subprocess.run(EXPLAIN + [a.format(**names) for a in args] + ["--out", str(tmp_path / "out")],
                         capture_output=True, text=True, cwd=ROOT)
    assert res.returncode == 2
    assert len(res.stderr.strip().splitlines()) == 1 and message in res.stderr
    assert not (tmp_path / "out").exists()


def test_render_takes_a_tree_npz(tmp_path):
    import imageio.v3 as iio

    tree = small_tree()
    TreeController(tree.feature, tree.threshold, tree.children, tree.action, "corner", "planar").save(
        tmp_path / "tree.npz")
    done = subprocess.run([sys.executable, str(ROOT / "scripts" / "render.py"), str(tmp_path / "tree.npz"),
                           "--out", str(tmp_path / "t.gif"), "--size", "64x64", "--starts", "1", "--steps", "6",
                           "--every", "3"], capture_output=True, text=True, cwd=ROOT)
    assert done.returncode == 0, done.stderr
    assert iio.imread(tmp_path / "t.gif", index=None).shape[0] == 3 + 15  # steps 0, 3, 6; 0.5 s held
