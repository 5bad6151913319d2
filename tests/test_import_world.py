"""The .world importer: every classic world against its own bitmap, and bad input refused."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from khepmj.errors import KhepmjError
from khepmj.world import ksworld
from khepmj.world.world import World

ROOT = Path(__file__).resolve().parents[1]
SCRIPT = ROOT / "scripts" / "import_world.py"
# CI checks the repository out beside shared/; a clone elsewhere names the folder in KHEPMJ_KS_WORLDS
KS_WORLDS = Path(os.environ.get("KHEPMJ_KS_WORLDS") or Path(__file__).resolve().parents[2] / "shared" / "ks-worlds")


@pytest.fixture(autouse=True)
def _ks_worlds_present():
    if not (KS_WORLDS / "lamp.world").is_file():
        pytest.fail(f"the Khepera Simulator worlds are not in {KS_WORLDS}: clone the repository beside "
                    "shared/ (as CI does), or set KHEPMJ_KS_WORLDS to the folder of .world files", pytrace=False)
NAMES = ["T", "circle", "first", "home", "labo", "lamp", "lamp2", "lamps", "maze", "summer", "teach",
         "test", "test2", "test3"]
# test3.world's bitmap has every cell set: it pictures nothing, so there is nothing to compare with
NO_PICTURE = {"test3"}


def _world(name: str) -> Path:
    return KS_WORLDS / f"{name}.world"


def _convert(name: str, **kw) -> ksworld.Conversion:
    world = ksworld.read_world(_world(name))
    if not world.of_kind("lamp") and "lamp_mm" not in kw:
        kw["lamp_mm"] = _open_point(world)
    return ksworld.convert(world, f"ks-{name}", **kw)


def _open_point(world) -> tuple[float, float]:
    """The point nearest the centre with 40 mm of clearance: a lamp the robot can reach."""
    fp, _ = ksworld.footprints(world)
    xs, ys = np.meshgrid(np.arange(100.0, 901.0, 10.0), np.arange(100.0, 901.0, 10.0))
    pts = np.stack([xs.ravel(), ys.ravel()], -1)
    pts = pts[fp.distance(pts) >= 40.0]
    best = pts[np.argmin(np.hypot(*(pts - 500.0).T))]
    return float(best[0]), float(best[1])


def test_the_fourteen_worlds_are_there():
    assert sorted(p.stem for p in KS_WORLDS.glob("*.world")) == sorted(NAMES), KS_WORLDS


def test_lamp_world_parses():
    world = ksworld.read_world(_world("lamp"))
    kinds = [o.kind for o in world.objects]
    assert (kinds.count("brick"), kinds.count("lamp"), kinds.count("cork")) == (78, 1, 1)
    lamp, cork = world.of_kind("lamp")[0], world.of_kind("cork")[0]
    assert (lamp.x_mm, lamp.y_mm, lamp.line) == (500, 500, 9)
    assert (cork.x_mm, cork.y_mm, cork.line, cork.index) == (500, 500, 88, 79)
    assert world.bitmap.shape == (500, 500)
    assert world.bitmap[250, 0:5].all()  # the west border brick at x = 10 mm
    assert world.bitmap[250, 250] and not world.bitmap[150, 150]  # the cork; open floor


def test_lamps_glued_to_the_bitmap_line_are_read():
    # first.world and lamp2.world start their object list on the bitmap's own line
    first = ksworld.read_world(_world("first")).of_kind("lamp")
    assert [(o.x_mm, o.y_mm, o.line) for o in first] == [(500, 800, 8), (500, 500, 9)]
    assert [(o.x_mm, o.y_mm) for o in ksworld.read_world(_world("lamp2")).of_kind("lamp")] == [(442, 270)]


def test_frames_y_flips_and_brick_angles_turn_clockwise():
    assert ksworld.to_arena_xy(442, 270) == (442.0, 730.0)
    assert [ksworld.brick_yaw(a) for a in (0, 45, 90, 180, 270, 345)] == [0, -45, -90, 180, 90, 15]
    # circle.world's slanted bricks pin the sign: the other one pictures the world much worse
    world = ksworld.read_world(_world("circle"))
    fp, _ = ksworld.footprints(world)
    mirrored = ksworld.Footprints(fp.box_centre, fp.box_half, -fp.box_yaw, fp.box_names,
                                  fp.disc_centre, fp.disc_radius, fp.disc_names)
    right = ksworld.iou(ksworld.file_frame_grid(fp), world.bitmap)
    wrong = ksworld.iou(ksworld.file_frame_grid(mirrored), world.bitmap)
    assert right > 0.95 and wrong < right - 0.08


def test_rasteriser_matches_footprints_occupancy():
    fp, _ = ksworld.footprints(ksworld.read_world(_world("T")))
    expected = fp.occupancy(2.0, (0.0, 0.0), (500, 500))
    assert np.array_equal(ksworld.rasterise(fp, 2.0, (0.0, 0.0), (500, 500)), expected)
    assert expected.sum() > 1000


@pytest.mark.parametrize("name", [n for n in NAMES if n not in NO_PICTURE])
def test_imported_arena_pictures_the_bitmap(name, tmp_path):
    conv = _convert(name)
    path = tmp_path / f"ks-{name}.xml"
    path.write_text(conv.xml)
    world = World(path)  # the whole pipeline: XML -> MuJoCo -> footprints
    score = ksworld.iou(ksworld.file_frame_grid(world.footprints), ksworld.read_world(_world(name)).bitmap)
    assert score >= 0.9, f"{name}: IoU {score:.3f}"
    assert conv.warning(_world(name)) is None
    assert len(world.lamps_mm) == len(conv.lamps_mm)


def test_test3_is_imported_from_its_objects_with_a_warning(tmp_path):
    world = ksworld.read_world(_world("test3"))
    assert world.bitmap.mean() > 0.99
    out = tmp_path / "ks-test3.xml"
    res = _script(_world("test3"), "--out", out, "--lamp", "500,500")
    assert res.returncode == 0, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("warning: test3.world") and "bitmap" in lines[0]
    assert len(World(out).footprints.box_names) == 78


def test_walls_are_the_bricks_facing_outside():
    lamp = _convert("lamp")
    assert (lamp.n_walls, lamp.n_bricks, lamp.n_corks) == (78, 0, 1)
    assert 'name="cork_079"' in lamp.xml and lamp.xml.count('name="wall_') == 78
    maze = _convert("maze")
    assert (maze.n_walls, maze.n_bricks) == (78, 105)
    # T.world has no border: its T-shaped outline is the wall
    t = _convert("T")
    assert (t.n_walls, t.n_bricks) == (46, 0)


@pytest.mark.parametrize("name, source", [("ks-lamp", "lamp"), ("ks-T", "T")])
def test_committed_arenas_are_current(name, source):
    text = (ROOT / "arena" / f"{name}.xml").read_text()
    assert text == _convert(source).xml, f"regenerate arena/{name}.xml with scripts/import_world.py"
    assert text.startswith("<!--") and "Copyright (c) 1995 Olivier MICHEL" in text.split("-->")[0]
    assert "Commercial use is forbidden." in text.split("-->")[0]


def test_ks_lamp_loads_with_the_goal_on_its_cork():
    world = World("ks-lamp")
    assert np.allclose(world.goal_mm, (500, 500))
    assert world.clearance_mm(500, 500) == 0.0  # the cork stands under the lamp
    assert not world.is_free(500, 500) and world.is_free(500, 400)


def test_ks_t_has_three_lamps_and_the_first_is_the_goal():
    world = World("ks-T")
    assert world.lamp_names == ("lamp", "lamp_1", "lamp_2")
    assert np.allclose(world.lamps_mm, [(526, 66), (830, 442), (218, 442)])
    assert world.is_free(526, 150) and not world.inside(100, 100)  # the stem; outside the T


def test_goal_lamp_picks_one_of_the_file_lamps():
    conv = _convert("T", goal_lamp=2)
    assert np.allclose(conv.lamps_mm, [(218, 442), (526, 66), (830, 442)])
    with pytest.raises(KhepmjError, match="numbered 0..2"):
        _convert("T", goal_lamp=-1)


# --- the command line --------------------------------------------------------------------
def _script(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, args)], capture_output=True, text=True,
                          cwd=ROOT, timeout=120)


def _edited(tmp_path: Path, source: str, edit) -> Path:
    lines = _world(source).read_text().splitlines(keepends=True)
    path = tmp_path / f"bad-{source}.world"
    path.write_text("".join(edit(lines)))
    return path


def _replace_line(number: int, text: str):
    return lambda lines: lines[:number - 1] + [text + "\n"] + lines[number:]


BAD = {
    "truncated bitmap": ("lamp", lambda ls: ls[:7] + [ls[7][:9000]], (), "truncated at line 8"),
    "truncated objects": ("lamp", lambda ls: ls[:-1], (), "truncated at line 87"),
    "bad bitmap word": ("lamp", lambda ls: ls[:7] + ["zz," + ls[7].split(",", 1)[1]] + ls[8:], (),
                        "line 8: bitmap word 'zz'"),
    "bad header": ("lamp", _replace_line(1, "x,1"), (), "line 1: the header starts with OBJ = 'x'"),
    "gap in the walls": ("lamp", lambda ls: ls[:9] + ls[10:], (), "its bricks enclose no space"),
    "unknown type": ("lamp", _replace_line(88, "7,500,500,0,0"), (), "line 88: unknown object type 7"),
    "bad number": ("lamp", _replace_line(88, "2,500,5x0,0,0"), (), "line 88: Y '5x0'"),
    "goal lamp out of range": ("T", None, ("--goal-lamp", "3"), "--goal-lamp 3: T.world has 3 lamp(s)"),
    "lamp in a cork": ("lamps", None, ("--lamp", "564,534"), "inside the cork at line 98"),
    "lamp outside the walls": ("T", None, ("--lamp", "100,100"), "outside the walls of T.world"),
    "lamp off the world": ("maze", None, ("--lamp", "500,1200"), "outside the 1000 x 1000 mm world"),
    "no lamp": ("maze", None, (), "has no lamp; give the goal with --lamp X,Y"),
    "bad --lamp": ("maze", None, ("--lamp", "5x5"), "--lamp '5x5'"),
}


@pytest.mark.parametrize("case", sorted(BAD))
def test_bad_input_is_one_line_and_writes_nothing(case, tmp_path):
    source, edit, extra, expected = BAD[case]
    world = _world(source) if edit is None else _edited(tmp_path, source, edit)
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    res = _script(world, "--out", out_dir / "arena.xml", *extra)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:"), res.stderr
    assert expected in lines[0] and "Traceback" not in res.stderr
    assert list(out_dir.iterdir()) == []  # neither the arena nor a temporary file


def test_existing_out_is_kept_without_force(tmp_path):
    out = tmp_path / "arena.xml"
    out.write_text("mine")
    res = _script(_world("lamp"), "--out", out)
    assert res.returncode == 2 and res.stderr.startswith("error: --out") and "--force" in res.stderr
    assert out.read_text() == "mine"
    res = _script(_world("lamp"), "--out", out, "--force")
    assert res.returncode == 0, res.stderr
    assert World(out).lamp_names == ("lamp",)


def test_a_name_is_looked_up_in_ks_worlds(tmp_path):
    """`lamp.world` (or `lamp`) that is no path here is read from the folder KHEPMJ_KS_WORLDS names, as
    --help says; a name found nowhere is one line naming each place looked."""
    env = dict(os.environ, KHEPMJ_KS_WORLDS=str(KS_WORLDS))
    for name in ("lamp.world", "lamp"):
        out = tmp_path / f"{name}.xml"
        res = subprocess.run([sys.executable, str(SCRIPT), name, "--out", str(out)], capture_output=True, text=True,
                             cwd=tmp_path, env=env, timeout=120)
        assert res.returncode == 0, res.stderr
        assert out.read_text() == ksworld.convert(ksworld.read_world(_world("lamp")), out.stem).xml
    res = subprocess.run([sys.executable, str(SCRIPT), "nope.world", "--out", str(tmp_path / "n.xml")],
                         capture_output=True, text=True, cwd=tmp_path, env=env, timeout=120)
    assert res.returncode == 2 and "Traceback" not in res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: nope.world: no such .world file"), res.stderr
    assert str(tmp_path / "nope.world") in lines[0] and str(KS_WORLDS / "nope.world") in lines[0]
    unset = {k: v for k, v in env.items() if k != "KHEPMJ_KS_WORLDS"}
    res = subprocess.run([sys.executable, str(SCRIPT), "lamp.world", "--out", str(tmp_path / "n.xml")],
                         capture_output=True, text=True, cwd=tmp_path, env=unset, timeout=120)
    assert res.returncode == 2 and "KHEPMJ_KS_WORLDS is not set" in res.stderr
    assert not (tmp_path / "n.xml").exists()
    assert "KHEPMJ_KS_WORLDS" in _script("--help").stdout


def test_a_refused_arena_takes_back_the_folders_made_for_it(monkeypatch, tmp_path):
    # World's check after conversion is the last guard (the importer's own checks come first): forced to
    # refuse here, the folders made for --out go with the arena, and the one that was there stays
    from khepmj.cli import import_world

    def refuse(path, **kw):
        raise KhepmjError(f"{path}: refused for the test")

    monkeypatch.setattr("khepmj.world.world.World", refuse)
    out = tmp_path / "new" / "deeper" / "a.xml"
    with pytest.raises(KhepmjError, match="the imported arena is refused"):
        import_world.main([str(_world("lamp")), "--out", str(out)])
    assert list(tmp_path.iterdir()) == []
