"""Off-screen videos and the grid picture: real files, decoded back and looked at."""

import os
import subprocess
import sys
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from cli import one_line_error

from khepmj.errors import KhepmjError
from khepmj.sim.controller import GENOME_LENGTH, N_HIDDEN, N_INPUTS
from khepmj.sim.simulator import BatchSimulator
from khepmj.viz import render

ROOT = Path(__file__).resolve().parent.parent
SCRIPT = ROOT / "scripts" / "render.py"
START = np.array([[150.0, 480.0, 0.3]])  # open floor, 200 mm of straight line ahead


@pytest.fixture(scope="module")
def forward():
    """A controller that always drives forward: every hidden unit pushes both outputs high."""
    genome = np.zeros(GENOME_LENGTH)
    genome[N_INPUTS * N_HIDDEN:] = 1.0
    return genome


def robot_centroid(frame: np.ndarray) -> np.ndarray | None:
    """Mean pixel (column, row) of the green chassis (rgba 0.15 0.55 0.25), or None."""
    f = frame.astype(int)
    mask = (f[..., 1] - f[..., 0] > 25) & (f[..., 1] - f[..., 2] > 15)  # H.264 blurs its colour
    if mask.sum() < 3:
        return None
    rows, cols = np.nonzero(mask)
    return np.array([cols.mean(), rows.mean()])


def test_mp4_has_the_frames_and_the_robot_moves_as_recorded(corner_world, forward, tmp_path):
    out = tmp_path / "run.mp4"
    n = render.write_video(forward, corner_world, out, starts=START, max_steps=40, size=(96, 96),
                           every=1, hold_s=0)
    assert n == 41 == render.frame_count([40], 1, 30, hold_s=0)
    frames = iio.imread(out, index=None)
    assert frames.shape == (41, 96, 96, 3)
    assert frames.std() > 10  # not blank
    assert np.abs(frames[-1].astype(int) - frames[0]).mean() > 0.3  # changes over time
    path = render.record(forward, corner_world, START, max_steps=40).trajectories[0]
    assert len(path) == 41
    moved_mm = path[-1, :2] - path[0, :2]
    assert np.hypot(*moved_mm) > 150  # it did drive
    first, last = robot_centroid(frames[0]), robot_centroid(frames[-1])
    assert first is not None and last is not None
    moved_px = (last - first) * [1, -1]  # image rows grow downwards, y upwards
    cos = moved_px @ moved_mm / (np.hypot(*moved_px) * np.hypot(*moved_mm))
    assert cos > 0.95
    # the whole arena (~1040 mm) fits the frame: 200 mm is about a fifth of it
    assert 0.12 < np.hypot(*moved_px) / 96 < 0.25


def test_planar_video_poses_the_recorded_path(planar_corner_world, forward, tmp_path):
    out = tmp_path / "planar.mp4"
    n = render.write_video(forward, planar_corner_world, out, starts=START, max_steps=40, size=(96, 96),
                           every=1, hold_s=0)
    frames = iio.imread(out, index=None)
    assert n == 41 and frames.shape == (41, 96, 96, 3)
    first, last = robot_centroid(frames[0]), robot_centroid(frames[-1])
    assert first is not None and last is not None and np.hypot(*(last - first)) > 10


def test_gif_from_spread_test_points(corner_world, forward, tmp_path):
    out = tmp_path / "run.gif"
    n = render.write_video(forward, corner_world, out, starts=2, max_steps=10, size=(64, 48), fps=20,
                           every=5, hold_s=0.1)
    assert n == 2 * (3 + 2)  # steps 0, 5, 10 and two held frames, per start
    frames = iio.imread(out, index=None)
    assert frames.shape == (n, 48, 64, 3)
    assert frames.std() > 10


def test_grid_png(corner_world, forward, tmp_path):
    out = tmp_path / "grid.png"
    sim = BatchSimulator(corner_world, max_steps=20)
    result = render.write_grid_png(forward, corner_world, out, trials=1, simulator=sim)
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    image = iio.imread(out)
    assert image.shape[0] >= 400 and image.shape[1] >= 400
    assert image[..., :3].std() > 20
    assert len(result["per_point"]) == 100 and 0.0 <= result["success_rate"] <= 1.0


def test_mp4_refuses_odd_sizes(corner_world, forward, tmp_path):
    with pytest.raises(KhepmjError, match="even"):
        render.write_video(forward, corner_world, tmp_path / "a.mp4", starts=START, size=(95, 96))
    with pytest.raises(KhepmjError, match=r"\.mp4 or \.gif"):
        render.write_video(forward, corner_world, tmp_path / "a.avi", starts=START)


def run_script(*args, env=None):
    env = dict(os.environ, **(env or {}))
    env.pop("PYOPENGL_PLATFORM", None)  # set by this process's own GL context; a user's shell has none
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          env=env, timeout=120)


def assert_one_line_error(done, *words):
    line = one_line_error(done)
    for word in words:
        assert word in line


def test_an_existing_video_or_picture_is_kept_unless_force(forward, tmp_path):
    npz = tmp_path / "c.npz"
    np.savez(npz, genome=forward)
    video, grid = tmp_path / "mine.mp4", tmp_path / "mine.png"
    video.write_bytes(b"my video")
    grid.write_bytes(b"my picture")
    assert_one_line_error(run_script(npz, "--out", video, "--steps", "2"), f"--out {video}: exists", "--force")
    assert_one_line_error(run_script(npz, "--grid-png", grid, "--trials", "1", "--steps", "2"),
                          f"--grid-png {grid}: exists", "--force")
    assert video.read_bytes() == b"my video" and grid.read_bytes() == b"my picture"
    done = run_script(npz, "--out", video, "--steps", "2", "--size", "32x32", "--starts", "1", "--force")
    assert done.returncode == 0, done.stderr
    assert video.read_bytes() != b"my video"


def test_script_renders_a_run_folder(forward, tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    np.savez(run / "best.npz", genome=forward)
    (run / "config.yaml").write_text("arena: empty\nevaluation:\n  max_steps: 6\n")
    done = run_script(run, "--out", tmp_path / "v.mp4", "--size", "48x48", "--starts", "1", "--every", "3")
    assert done.returncode == 0, done.stderr
    assert iio.imread(tmp_path / "v.mp4", index=None).shape == (3 + 15, 48, 48, 3)  # 0, 3, 6; 0.5 s held


def test_script_bad_inputs(forward, tmp_path):
    npz = tmp_path / "c.npz"
    np.savez(npz, genome=forward)
    np.savez(tmp_path / "w.npz", weights=forward)
    out = tmp_path / "x.mp4"
    assert_one_line_error(run_script(tmp_path / "nope.npz", "--out", out), "nope.npz", "not found")
    assert_one_line_error(run_script(tmp_path / "w.npz", "--out", out), "genome", "weights")
    assert_one_line_error(run_script(npz, "--out", out, "--size", "big"), "--size", "WIDTHxHEIGHT")
    assert_one_line_error(run_script(npz, "--out", out, "--arena", "corner", "--starts", "280,320,0"), "obstacle_block")
    assert not out.exists()


def test_missing_gl_names_the_debian_package(forward, tmp_path, monkeypatch):
    # glfw needs a display: without one it is a back end that cannot work
    monkeypatch.delenv("DISPLAY", raising=False)
    npz = tmp_path / "c.npz"
    np.savez(npz, genome=forward)
    done = run_script(npz, "--out", tmp_path / "x.mp4", "--steps", "2", env={"MUJOCO_GL": "glfw"})
    assert_one_line_error(done, "libegl1", "MUJOCO_GL=glfw")
    done = run_script(npz, "--out", tmp_path / "x.mp4", "--steps", "2", env={"MUJOCO_GL": "bogus"})
    assert_one_line_error(done, "libosmesa6", "MUJOCO_GL=bogus")


@pytest.fixture(scope="module")
def long_path():
    """A 2000-step curve over the paper arena's open floor: the trail holds its full TRAIL_POINTS."""
    t = np.linspace(0.0, 1.0, 2001)
    return np.column_stack([100 + 800 * t, 500 + 300 * np.sin(6 * t), np.full_like(t, 0.3)])


@pytest.mark.parametrize("size", [(480, 480), (96, 64)])
def test_the_overlay_trail_looks_as_the_geoms_trail(long_path, size):
    """The trail painted over the picture (the default) shows what the boxes in the scene show: as much
    colour on the same pixels, and none on the robot."""
    from khepmj.world.world import World

    world = World("paper")
    frames, bares = {}, {}
    for trail in ("geoms", "overlay"):
        view = render.TopDownView(world, size, trail)
        frames[trail] = view.frame(long_path, 1500).astype(int)
        bares[trail] = view.frame(long_path[1500:1501], 0).astype(int)  # the robot where it stands, no trail
        view.close()
    ink = {k: np.abs(f - bares[k]).sum(axis=-1) for k, f in frames.items()}  # the trail and the start mark
    bare = bares["overlay"]
    assert 0.75 < ink["overlay"].sum() / ink["geoms"].sum() < 1.33, {k: v.sum() for k, v in ink.items()}
    seen = ink["geoms"] > 40
    assert seen.sum() > 3 and (ink["overlay"][seen] > 15).mean() > 0.9  # where the boxes show, the line does
    robot = (bare[..., 1] - bare[..., 0] > 25) & (bare[..., 1] - bare[..., 2] > 15)
    assert robot.sum() > 3 and np.array_equal(frames["overlay"][robot], bare[robot])


@pytest.mark.parametrize("size, goal", [((480, 480), None), ((96, 64), None), ((480, 480), (300.0, 700.0))])
def test_a_frame_of_the_still_and_the_robots_square_is_the_whole_scenes(long_path, size, goal):
    """The default frame (a still rendered once, the robot's square rendered into it: khepmj.viz.patch)
    shows what rendering the whole scene shows: the same pixels everywhere but at the robot's edges,
    sampled 2 x 2 instead of multisampled; the lamp where the job has it."""
    from khepmj.world.world import World

    world = World("paper")
    views = [render.TopDownView(world, size), render.TopDownView(world, size, patch=False)]
    for step in (0, 700, 1500, 2000):
        fast, whole = (v.frame(long_path, step, goal).astype(int) for v in views)
        off = np.abs(fast - whole).max(axis=-1)
        rows, cols = np.nonzero(off)
        col, row = views[0].overlay.project(long_path[step:step + 1, :2] / 1000.0, 0.0)[0]
        n = views[0].patch.size
        assert np.all(np.abs(cols + 0.5 - col) <= n) and np.all(np.abs(rows + 0.5 - row) <= n), step  # near the robot
        assert (off > 8).sum() <= 0.15 * n * n and off.sum() <= 4.0 * n * n, (step, (off > 8).sum(), off.sum(), n)
    views[0].patch.size = 3  # a robot too large for its square: the frame is rendered whole, exactly
    assert np.array_equal(views[0].frame(long_path, 900, goal), views[1].frame(long_path, 900, goal))
    for view in views:
        view.close()


def test_a_view_refuses_an_unknown_trail(corner_world):
    with pytest.raises(KhepmjError, match="overlay, geoms"):
        render.TopDownView(corner_world, (32, 32), "lines")


def test_a_video_with_progress_says_so_on_stderr(corner_world, forward, tmp_path, capsys):
    n = render.write_video(forward, corner_world, tmp_path / "p.mp4", starts=START, max_steps=10, size=(32, 32),
                           every=2, hold_s=0.1, progress=True)
    err = capsys.readouterr().err.splitlines()
    assert err == [f"video p.mp4: {n} frames, started", err[1]] and err[1].startswith(f"video p.mp4: done, {n} frames")
