"""khepmj view (khepmj.viz.viewer, khepmj.cli.view): in a window on a virtual display (Xvfb) the controller
drives the evaluator's job to the evaluator's end, the window is not blank and the keys change the
episode; without a display, and for a bad input, one line and exit 2."""

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from cli import one_line_error
from xdisplay import Lines, press, screenshot, virtual_display, wait_for_window

from khepmj.cli.view import main as view_command_argv
from khepmj.errors import KhepmjError
from khepmj.sim.protocol import test_jobs
from khepmj.sim.simulator import BatchSimulator, Jobs
from khepmj.sim.tree import TreeController
from khepmj.viz import viewer
from khepmj.world.world import World

ROOT = Path(__file__).resolve().parent.parent
RUN = ROOT / "studies" / "paper" / "m8-s0"  # a committed method-8 run: arena/paper.xml, 2000 steps, noise on
GENOME = np.load(RUN / "best.npz")["genome"]
WORLD = World("paper")
# IR 2 (front left) above 500 counts: turn right, else forward (light readings unused)
TREE = TreeController(feature=np.array([2, -1, -1]), threshold=np.array([500.0, 0.0, 0.0]),
                      children=np.array([[1, 2], [-1, -1], [-1, -1]]), action=np.array([0, 0, 2]),
                      arena="paper", model="wheeled")


@pytest.fixture(scope="module")
def display():
    with virtual_display() as name:
        yield name


def view(*args, display: str | None = None, **popen) -> subprocess.Popen:
    """scripts/view.py in a process of its own (the shim imports this checkout's khepmj)."""
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY", "MUJOCO_GL")}
    env["PYTHONPATH"] = str(ROOT)
    if display is not None:
        env.update(DISPLAY=display, MUJOCO_GL="glfw")  # the viewer draws through GLFW on that display
    return subprocess.Popen([sys.executable, str(ROOT / "scripts" / "view.py"), *map(str, args)], env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **popen)


def view_command(*args):
    """The command in this process, with no display (so that a good input would stop at the window)."""
    return view_command_argv([str(a) for a in args])


def evaluator(controller, job: Jobs, world: World = WORLD):
    """The job's outcome and path from the evaluator (the native loop where it builds) and from the numpy loop."""
    with BatchSimulator(world, max_steps=2000) as fast, BatchSimulator(world, threads=1, native=False) as numpy:
        return [sim.evaluate(controller, job, trajectory=True) for sim in (fast, numpy)]


def test_viewer_ends_the_episode_where_the_evaluator_does(display):
    proc = view(RUN, "--start", "37", "--speed", "2", "--steps", "2000", display=display)
    lines = Lines(proc)
    first = lines.next()
    assert first.startswith("test start 37/100: (650, 350) mm"), first
    wait_for_window(display, "MuJoCo")
    time.sleep(1.0)  # a few frames drawn, while the controller drives (the episode lasts about 5 s)
    assert proc.poll() is None, "the viewer closed before its screenshot"
    shot = screenshot(display)
    rest, err = lines.rest()
    lines_seen = [first, *rest]
    assert proc.returncode == 0 and "Traceback" not in err, err
    # the screen shows a picture: the arena's floor, walls, robot and overlay, not one colour
    assert shot.std() > 10.0 and len(np.unique(shot.reshape(-1, 3), axis=0)) > 30
    result = json.loads(lines_seen[-1])
    job = test_jobs(WORLD, 1, 0).take([36])  # test start 37 is trial 0 of `evaluate --seed 0` from point 37
    assert result["start"] == [job.x_mm[0], job.y_mm[0], job.heading[0]] and result["noise_seed"] == job.noise_seed[0]
    for out in evaluator(GENOME, job):
        assert result["steps"] == out.steps[0] and result["reached"] == bool(out.reached[0])
        assert result["over"] and result["pose"] == out.trajectories[0][-1].tolist()  # bit for bit
    assert out.reached[0] and result["steps"] < 2000  # this start reaches the lamp: the episode ended there
    assert lines_seen[1].strip().startswith(f"reached the lamp in {out.steps[0]} steps")


def test_keys_change_the_episode_and_close_the_window(display):
    proc = view(RUN, "--speed", "0.5", "--steps", "2000", display=display)
    lines = Lines(proc)
    assert lines.next().startswith("test start 1/100")
    wait_for_window(display, "MuJoCo")  # at the screen's corner, under the pointer: it takes the keys
    press(display, "Right")
    assert lines.next().startswith("test start 2/100")
    press(display, "Left")
    assert lines.next().startswith("test start 1/100")
    press(display, "Left")
    assert lines.next().startswith("test start 100/100")
    press(display, "Return")
    drawn = lines.next()
    assert drawn.startswith("random start 1: (")
    press(display, "BackSpace")
    assert lines.next() == drawn  # the same job again
    press(display, "ctrl+q")  # MuJoCo's own Quit
    rest, err = lines.rest()
    assert proc.returncode == 0, err
    result = json.loads(rest[-1])
    x, y, heading = result["start"]
    assert result["label"] == "random start 1" and drawn.startswith(f"random start 1: ({x:.0f}, {y:.0f}) mm")
    assert WORLD.is_free(x, y) and np.hypot(*(np.array([x, y]) - WORLD.goal_mm)) >= 100.0
    assert 0 < result["steps"] < 2000 and not result["over"]


def test_a_tree_drives_the_viewer_as_the_evaluator_runs_it(display, tmp_path):
    TREE.save(tmp_path / "tree.npz")
    proc = view(tmp_path / "tree.npz", "--start", "200,500,45deg", "--speed", "5", "--steps", "150",
                display=display)
    out, err = proc.communicate(timeout=180)
    assert proc.returncode == 0, err
    result = json.loads(out.splitlines()[-1])
    assert result["start"] == [200.0, 500.0, pytest.approx(np.pi / 4, abs=1e-15)] and result["steps"] == 150
    job = Jobs.make(0, 200.0, 500.0, np.radians(45.0), result["noise_seed"])
    assert result["pose"] == evaluator(TREE, job)[0].trajectories[0][150].tolist()


@pytest.mark.parametrize("display, why", [(None, "no display (DISPLAY is not set)"),
                                          (":4747", "GLFW cannot start (X11: Failed to open display :4747)")])
def test_without_a_display_one_line_says_what_to_do(display, why):
    proc = view(RUN, display=display)  # no DISPLAY at all, or one that no X server serves
    out, err = proc.communicate(timeout=120)
    line = one_line_error(subprocess.CompletedProcess(proc.args, proc.returncode, out, err))
    assert why in line and "xvfb-run" in line and "khepmj render" in line
    assert out == ""  # nothing announced: no episode was shown


def test_a_bad_input_is_one_line():
    proc = view(RUN, "--start", "0,0,0")
    out, err = proc.communicate(timeout=120)
    line = one_line_error(subprocess.CompletedProcess(proc.args, proc.returncode, out, err))
    assert "--start (0, 0) mm overlaps 'wall_south'" in line


@pytest.mark.parametrize("args, needle", [
    (["--start", "101"], "test start number 1..100"),
    (["--start", "800,780,0"], "within 50 mm of the lamp"),
    (["--start", "1,2"], "X,Y,HEADING"),
    (["--start", "1,2,nan"], "finite"),
    (["--speed", "0"], "real-time factor"),
    (["--steps", "0"], "1 or more"),
    (["--arena", "nope"], "one of: corner"),
])
def test_each_bad_option_names_itself(args, needle):
    """khepmj.cli.view.main raises the KhepmjError that common.run prints as one line (as above)."""
    with pytest.raises(KhepmjError, match=re.escape(needle)):
        view_command(RUN, *args)


def test_a_missing_or_wrong_source_names_it(tmp_path):
    np.savez(tmp_path / "weights.npz", w=np.zeros(3))
    (tmp_path / "a.npz").write_text("not a zip")
    for source, needle in [(tmp_path / "nothere", "no such run folder"), (tmp_path / "weights.npz", "no key 'genome'"),
                           (tmp_path, "has no best.npz"), (tmp_path / "a.npz", "cut short or damaged")]:
        with pytest.raises(KhepmjError, match=re.escape(needle)):
            view_command(source)


def test_keys_step_through_the_test_starts_random_starts_and_speeds():
    """Viewer.press without a window: what each key does to the episode shown."""
    sim = BatchSimulator(WORLD, threads=1, native=False)
    v = viewer.Viewer(GENOME, sim, seed=3, out=open(os.devnull, "w"))
    tests = test_jobs(WORLD, 1, 3)
    assert v.episode.label == "test start 1/100" and v.episode.job.noise_seed[0] == tests.noise_seed[0]
    v.press(viewer.KEY_LEFT)
    assert v.episode.label == "test start 100/100" and v.episode.job.x_mm[0] == tests.x_mm[99]
    v.press(viewer.KEY_RIGHT)
    v.press(viewer.KEY_RIGHT)
    assert v.episode.label == "test start 2/100" and v.episode.job.heading[0] == tests.heading[1]
    for _ in range(5):
        v.step()
    v.press(viewer.KEY_BACKSPACE)
    assert v.episode.steps == 0 and v.episode.job.noise_seed[0] == tests.noise_seed[1]
    starts = set()
    for _ in range(20):
        v.press(viewer.KEY_ENTER)
        x, y = v.episode.job.x_mm[0], v.episode.job.y_mm[0]
        assert WORLD.is_free(x, y) and np.hypot(x - WORLD.goal_mm[0], y - WORLD.goal_mm[1]) >= 100.0
        starts.add((x, y))
    assert len(starts) == 20 and v.episode.label == "random start 20"
    v.press(viewer.KEY_RIGHT)  # from a random start, back to the test start last shown
    assert v.episode.label == "test start 2/100"
    speeds = []
    for key in [viewer.KEY_EQUAL] * 10 + [viewer.KEY_MINUS] * 10:
        v.press(key)
        speeds.append(v.speed)
    assert speeds[:4] == [2.0, 5.0, 10.0, 20.0] and speeds[9] == 20.0 and speeds[-1] == min(viewer.SPEEDS)
    v.press(viewer.KEY_SPACE)
    assert v.paused
    v.press(viewer.KEY_SPACE)
    assert not v.paused


def test_an_episode_is_the_evaluators_job_step_by_step():
    """Episode (the viewer's stepping, no window) against BatchSimulator's path, for a genome and a tree."""
    job = test_jobs(WORLD, 1, 0).take([36])
    sim = BatchSimulator(WORLD, threads=1, native=False)
    for controller in (GENOME, TREE):
        episode = viewer.Episode(sim, controller, job, "test")
        while not episode.over:
            episode.advance()
        out = evaluator(controller, job)[0]
        assert episode.steps == out.steps[0] and episode.reached == bool(out.reached[0])
        assert np.array_equal(np.array(episode.path), out.trajectories[0])
        assert episode.ir.shape == (8,) and episode.action in range(4)
