"""Arena files as users write them (issue 14): lamps in bodies, unreachable lamps, plain obstacles drawn."""

import subprocess
import sys

import numpy as np
import pytest

from khepmj.sim import controller
from khepmj.sim.simulator import BatchSimulator, Jobs, LockstepBatch
from khepmj.world.world import ARENA_DIR, ROOT, World

EMPTY = (ARENA_DIR / "empty.xml").read_text()
LAMP = '<site name="lamp" type="sphere" pos="0.8 0.8 0.03" size="0.017" rgba="1 0.9 0.1 1"/>'


def _arena(tmp_path, name, lamp_xml, extra=""):
    assert LAMP in EMPTY
    path = tmp_path / f"{name}.xml"
    path.write_text(EMPTY.replace(LAMP, extra + lamp_xml))
    return path


def test_a_lamp_in_a_body_is_where_the_body_puts_it(tmp_path):
    top = World(_arena(tmp_path, "top", '<site name="lamp" pos="0.8 0.8 0.03"/>'
                                         '<site name="lamp_2" pos="0.3 0.7 0.03"/>'))
    inner = World(_arena(tmp_path, "inner", '<body name="stand" pos="0.8 0.8 0"><site name="lamp" pos="0 0 0.03"/>'
                                            '</body><body name="shelf" pos="0.2 0.6 0" euler="0 0 90">'
                                            '<site name="lamp_2" pos="0.1 -0.1 0.03"/></body>'))
    np.testing.assert_allclose(inner.goal_mm, [800.0, 800.0], atol=1e-9)
    np.testing.assert_allclose(inner.lamps_mm, top.lamps_mm, atol=1e-9)
    genomes = np.random.default_rng(0).normal(size=(4, controller.GENOME_LENGTH))
    jobs = Jobs.make(np.arange(4), [700.0, 300.0, 600.0, 250.0], [650.0, 600.0, 300.0, 250.0], 0.5, np.arange(4))
    a = BatchSimulator(top, threads=1, max_steps=300).evaluate(genomes, jobs, trajectory=True)
    b = BatchSimulator(inner, threads=1, max_steps=300).evaluate(genomes, jobs, trajectory=True)
    # positions composed through a body differ from the top level's in the last bit at most
    assert (a.steps == b.steps).all() and (a.reached == b.reached).all()
    np.testing.assert_allclose(a.final_distance_mm, b.final_distance_mm, rtol=0, atol=1e-6)
    w_in, w_out = controller.split(genomes)
    for world in (top, inner):
        batch = LockstepBatch(BatchSimulator(world, threads=1, noise=False), w_in, w_out, jobs)
        _, light, _ = batch.readings(0)
        if world is top:
            expected = light
    np.testing.assert_allclose(light, expected, rtol=0, atol=1e-9)
    assert light.min() < 500, "the first robot sees the lamp"


UNREACHABLE = {
    "in_a_post": ('<geom name="post" type="cylinder" pos="0.70 0.30 0.03" size="0.0225 0.03"/>'
                  '<site name="lamp" pos="0.70 0.30 0.03"/>', "too close to 'post'"),
    "outside": ('<body name="stand" pos="0.9 0.9 0"><site name="lamp" pos="0.3 0 0.03"/></body>', "outside the walls"),
    "closed_room": ('<geom name="room_s" type="box" pos="0.8 0.77 0.03" size="0.05 0.005 0.03"/>'
                    '<geom name="room_n" type="box" pos="0.8 0.83 0.03" size="0.05 0.005 0.03"/>'
                    '<geom name="room_w" type="box" pos="0.75 0.8 0.03" size="0.005 0.035 0.03"/>'
                    '<geom name="room_e" type="box" pos="0.85 0.8 0.03" size="0.005 0.035 0.03"/>'
                    '<site name="lamp" pos="0.8 0.8 0.03"/>', "too close to 'room_"),
}


@pytest.mark.parametrize("case", sorted(UNREACHABLE))
@pytest.mark.parametrize("script", ["coevolve", "evaluate", "render"])
def test_an_unreachable_lamp_is_refused_in_one_line(tmp_path, case, script):
    lamp_xml, why = UNREACHABLE[case]
    arena = _arena(tmp_path, case, lamp_xml)
    npz = tmp_path / "c.npz"
    np.savez(npz, genome=np.zeros(controller.GENOME_LENGTH))
    args = {"coevolve": ["--method", "2", "--arena", str(arena), "--out", str(tmp_path / "run")],
            "evaluate": [str(npz), "--arena", str(arena)],
            "render": [str(npz), "--arena", str(arena), "--out", str(tmp_path / "v.mp4")]}[script]
    res = subprocess.run([sys.executable, str(ROOT / "scripts" / f"{script}.py"), *args],
                         capture_output=True, text=True, timeout=120)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and "lamp" in lines[0] and why in lines[0], res.stderr
    assert not (tmp_path / "run").exists() and not (tmp_path / "v.mp4").exists()


def test_obstacles_without_a_material_are_drawn_in_the_arenas_colours(tmp_path):
    from khepmj.viz import render

    plain = EMPTY.replace(' material="wall"', "").replace(
        LAMP, '<geom name="block" type="box" pos="0.5 0.5 0.03" size="0.1 0.1 0.03"/>' + LAMP)
    path = tmp_path / "plain.xml"
    path.write_text(plain)
    world = World(path)
    view = render.TopDownView(world, (96, 96))
    frame = view.frame(np.array([[150.0, 150.0, 0.0]]), 0)
    view.close()
    centre = frame[44:52, 44:52].reshape(-1, 3).mean(axis=0)  # the block fills the middle of the view
    floor = frame[20:24, 70:74].reshape(-1, 3).mean(axis=0)
    # MuJoCo's default grey is about the floor's; the project's obstacle brown is red over blue
    assert (centre[0] - centre[2]) - (floor[0] - floor[2]) > 20, (centre, floor)
