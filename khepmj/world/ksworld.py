"""Khepera Simulator 2.0 `.world` files: read one and turn it into an arena (MJCF) file.

The format is restated in docs/KS-WORLDS.md. A world file is in screen
coordinates (mm, y downwards); an arena is in ours (y upwards, metres in the
file): y_ours = 1000 - y_file. Brick angles turn clockwise on the screen (the
simulator rotates them in its y-down frame; the files' own bitmaps confirm it),
so a brick's yaw in our frame is -ANGLE. A robot heading alpha of that
simulator (x += v cos, y -= v sin) already turns counter-clockwise on the
screen and carries over unchanged.
"""

import os
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.world.geometry import Footprints

WORLD_MM = 1000.0
CELL_MM = 2.0  # the bitmap's cells
CELLS = 500
BITMAP_WORDS = 16 * CELLS
HEADER_FIELDS = 8  # OBJ,TYPE, then name and default angle of brick, lamp, cork
KINDS = {0: "brick", 1: "lamp", 2: "cork"}
# Nominal sizes are 50 x 20 mm and 16 mm; the simulator's bitmap fills every cell
# a shape touches (about one 2 mm cell more per dimension). +2.5 mm fits the
# bitmaps best (docs/KS-WORLDS.md) and keeps edges off the cell centres.
BRICK_LENGTH_MM = 52.5
BRICK_WIDTH_MM = 22.5
CORK_DIAMETER_MM = 18.5
LAMP_RADIUS_MM = 17.0  # drawn 34 mm across; a site, never an obstacle
HEIGHT_MM = 60.0  # bricks and corks stand as tall as paper.xml's walls
BITMAP_AGREEMENT = 0.9  # below this IoU with its own objects a bitmap is reported
KS_WORLDS_ENV = "KHEPMJ_KS_WORLDS"  # the folder of the simulator's .world files, for names that are not paths
NOTICE = (
    "Khepera Simulator, Copyright (c) 1995 Olivier MICHEL,\n"
    "MAGE team, i3S laboratory, CNRS, University of Nice - Sophia Antipolis, FRANCE.\n"
    "Permission is hereby granted to copy this package for free distribution.\n"
    "The author's name and this copyright notice must be included in any copy.\n"
    "Commercial use is forbidden."
)
_HEX = re.compile(r"[0-9a-fA-F]{1,16}")
_INT = re.compile(r"[+-]?\d+")


@dataclass(frozen=True)
class WorldObject:
    """One object line, in the file's own frame (mm, y downwards, angle in degrees)."""

    kind: str
    x_mm: float
    y_mm: float
    angle_deg: float
    line: int
    index: int  # 0-based in file order, lamps counted: names the geom (brick_017)


@dataclass(frozen=True)
class KsWorld:
    """A parsed `.world` file: its objects in file order and its bitmap [iy, ix] (file frame)."""

    path: Path
    objects: tuple[WorldObject, ...]
    bitmap: np.ndarray

    def of_kind(self, kind: str) -> list[WorldObject]:
        return [o for o in self.objects if o.kind == kind]


@dataclass(frozen=True)
class Conversion:
    """An arena file's text, and what the import found on the way."""

    xml: str
    n_walls: int
    n_bricks: int
    n_corks: int
    lamps_mm: np.ndarray  # (L, 2), our frame, the goal first
    bitmap_iou: float  # the calibrated objects against the file's own bitmap

    def warning(self, source: Path) -> str | None:
        if self.bitmap_iou >= BITMAP_AGREEMENT:
            return None
        return (f"{source.name}: its occupancy bitmap disagrees with its objects (IoU {self.bitmap_iou:.2f} "
                f"< {BITMAP_AGREEMENT}); imported from the object list")


# --- reading -------------------------------------------------------------------------
def find_world(name) -> Path:
    """A .world file: `name` where it is a file, else NAME (and NAME.world for a name without a suffix)
    in the folder KHEPMJ_KS_WORLDS names; a name found nowhere is one line saying where it looked."""
    name = Path(name)
    names = [name] if name.suffix else [name, name.with_name(name.name + ".world")]
    folder = os.environ.get(KS_WORLDS_ENV)
    tried = names + ([Path(folder) / n for n in names] if folder and not name.is_absolute() else [])
    for path in tried:
        if path.is_file():
            return path
    where = ", ".join(str(p.absolute()) for p in tried)
    if not folder:
        where += f" ({KS_WORLDS_ENV} is not set; set it to the folder of the .world files, e.g. ../shared/ks-worlds)"
    raise KhepmjError(f"{name}: no such .world file; looked for {where}")


def read_world(path: Path) -> KsWorld:
    """Parse a `.world` file; a malformed or truncated one raises naming the line."""
    path = Path(path)
    try:
        text = path.read_text(encoding="ascii")
    except FileNotFoundError:
        raise KhepmjError(f"{path}: no such .world file") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise KhepmjError(f"{path}: not a readable text .world file ({type(exc).__name__})") from None
    fields = _fields(path, text)
    if len(fields) < HEADER_FIELDS:
        raise KhepmjError(f"{path}: truncated: the header needs {HEADER_FIELDS} fields, "
                          f"the file has {len(fields)}")
    has_objects = _header(path, fields[:HEADER_FIELDS])
    words = fields[HEADER_FIELDS:HEADER_FIELDS + BITMAP_WORDS]
    if len(words) < BITMAP_WORDS:
        last = words[-1][0] if words else fields[-1][0]
        raise KhepmjError(f"{path}: truncated at line {last}: the occupancy bitmap has {len(words)} of "
                          f"{BITMAP_WORDS} words")
    bitmap = _bitmap(path, words)
    rest = fields[HEADER_FIELDS + BITMAP_WORDS:]
    objects = _objects(path, rest) if has_objects else ()
    if not has_objects and rest:
        raise KhepmjError(f"{path} line {rest[0][0]}: objects follow although the header says none (OBJ = 0)")
    return KsWorld(path, objects, bitmap)


def _fields(path: Path, text: str) -> list[tuple[int, str]]:
    # every field is followed by a comma or ends its line; records may share a line
    out = []
    for number, line in enumerate(text.splitlines(), 1):
        parts = [p.strip() for p in line.split(",")]
        if parts and parts[-1] == "":
            parts.pop()
        for p in parts:
            if p == "":
                raise KhepmjError(f"{path} line {number}: an empty field (two commas in a row)")
            out.append((number, p))
    return out


def _header(path: Path, head: list[tuple[int, str]]) -> bool:
    obj = head[0]
    if obj[1] not in ("0", "1"):
        raise KhepmjError(f"{path} line {obj[0]}: the header starts with OBJ = '{obj[1]}'; accepted: 0 or 1")
    for k, name in enumerate(("brick", "lamp", "cork")):
        line, value = head[2 + 2 * k]
        if value != name:
            raise KhepmjError(f"{path} line {line}: expected the object kind name '{name}', found '{value}'")
        _integer(path, head[3 + 2 * k], f"the default angle of '{name}'")
    _integer(path, head[1], "the header's TYPE")
    return obj[1] == "1"


def _bitmap(path: Path, words: list[tuple[int, str]]) -> np.ndarray:
    for line, w in words:
        if not _HEX.fullmatch(w):
            raise KhepmjError(f"{path} line {line}: bitmap word '{w[:20]}' is not hexadecimal "
                              "(1 to 16 digits)")
    low = np.array([int(w, 16) & 0xFFFFFFFF for _, w in words], dtype=np.uint64).reshape(16, CELLS)
    bits = (low[:, :, None] >> np.arange(32, dtype=np.uint64)) & np.uint64(1)  # [word, iy, bit]
    # cell (ix, iy) is bit ix % 32 of word[ix // 32][iy]
    return bits.transpose(1, 0, 2).reshape(CELLS, 16 * 32)[:, :CELLS].astype(bool)


def _objects(path: Path, fields: list[tuple[int, str]]) -> tuple[WorldObject, ...]:
    objects, i = [], 0
    while True:
        if i + 5 > len(fields):
            at = fields[-1][0] if fields else "end"
            raise KhepmjError(f"{path}: truncated at line {at}: the object list ends without a last object "
                              "(an object line TYPE,X,Y,ANGLE,MORE with MORE = 0)")
        rec = fields[i:i + 5]
        line = rec[0][0]
        kind = _integer(path, rec[0], "the object TYPE")
        if kind not in KINDS:
            raise KhepmjError(f"{path} line {line}: unknown object type {kind} "
                              "(accepted: 0 brick, 1 lamp, 2 cork)")
        x, y, angle = (_integer(path, f, what) for f, what in zip(rec[1:4], ("X", "Y", "ANGLE")))
        if not (0 <= x <= WORLD_MM and 0 <= y <= WORLD_MM):
            raise KhepmjError(f"{path} line {line}: {KINDS[kind]} at ({x}, {y}) mm lies outside the "
                              f"{WORLD_MM:g} x {WORLD_MM:g} mm world")
        more = _integer(path, rec[4], "MORE")
        if more not in (0, 1):
            raise KhepmjError(f"{path} line {rec[4][0]}: MORE = {more}; "
                              "accepted: 1 (another object follows) or 0 (the last)")
        objects.append(WorldObject(KINDS[kind], float(x), float(y), float(angle), line, len(objects)))
        i += 5
        if more == 0:
            break
    if i < len(fields):
        raise KhepmjError(f"{path} line {fields[i][0]}: text after the last object (MORE = 0): "
                          f"'{fields[i][1][:20]}'")
    return tuple(objects)


def _integer(path: Path, field: tuple[int, str], what: str) -> int:
    line, value = field
    if not _INT.fullmatch(value):
        raise KhepmjError(f"{path} line {line}: {what} '{value[:20]}' is not a whole number")
    return int(value)


# --- geometry ------------------------------------------------------------------------
def to_arena_xy(x_file: float, y_file: float) -> tuple[float, float]:
    """A point of the file (y downwards) in our frame (y upwards), mm."""
    return float(x_file), WORLD_MM - float(y_file)


def brick_yaw(angle_deg: float) -> float:
    """A brick's ANGLE (clockwise on the screen) as a yaw in our frame, degrees in (-180, 180]."""
    yaw = (-angle_deg) % 360.0
    return yaw - 360.0 if yaw > 180.0 else yaw


def footprints(world: KsWorld) -> tuple[Footprints, list[WorldObject]]:
    """The obstacles' calibrated footprints in our frame (bricks, then corks), with their objects."""
    bricks, corks = world.of_kind("brick"), world.of_kind("cork")
    half = np.array([BRICK_LENGTH_MM, BRICK_WIDTH_MM]) / 2
    fp = Footprints(
        box_centre=np.array([to_arena_xy(o.x_mm, o.y_mm) for o in bricks]).reshape(-1, 2),
        box_half=np.tile(half, (len(bricks), 1)),
        box_yaw=np.deg2rad([brick_yaw(o.angle_deg) for o in bricks]),
        box_names=tuple(f"brick at line {o.line}" for o in bricks),
        disc_centre=np.array([to_arena_xy(o.x_mm, o.y_mm) for o in corks]).reshape(-1, 2),
        disc_radius=np.full(len(corks), CORK_DIAMETER_MM / 2),
        disc_names=tuple(f"cork at line {o.line}" for o in corks),
    )
    return fp, bricks + corks


def footprint_cells(fp: Footprints, cell_mm: float, origin_mm, shape):
    """Each footprint's cells: (index, row slice, column slice, mask) over its bounding window.

    A cell belongs to a footprint when its centre lies inside or on the edge (as in
    Footprints.occupancy), computed only near the footprint: much faster on fine grids.
    """
    ny, nx = shape
    items = [(c, h, yaw) for c, h, yaw in zip(fp.box_centre, fp.box_half, fp.box_yaw)]
    items += [(c, None, r) for c, r in zip(fp.disc_centre, fp.disc_radius)]
    for k, (c, h, extra) in enumerate(items):
        reach = np.hypot(*h) if h is not None else extra
        lo = np.floor((c - reach - origin_mm) / cell_mm).astype(int)
        hi = np.ceil((c + reach - origin_mm) / cell_mm).astype(int) + 1
        cols, rows = slice(max(lo[0], 0), min(hi[0], nx)), slice(max(lo[1], 0), min(hi[1], ny))
        xs = origin_mm[0] + (np.arange(cols.start, cols.stop) + 0.5) * cell_mm - c[0]
        ys = origin_mm[1] + (np.arange(rows.start, rows.stop) + 0.5) * cell_mm - c[1]
        dx, dy = np.meshgrid(xs, ys)
        if h is None:
            mask = np.hypot(dx, dy) <= extra
        else:
            cs, sn = np.cos(extra), np.sin(extra)
            mask = (np.abs(dx * cs + dy * sn) <= h[0]) & (np.abs(-dx * sn + dy * cs) <= h[1])
        yield k, rows, cols, mask


def rasterise(fp: Footprints, cell_mm: float, origin_mm, shape) -> np.ndarray:
    """Boolean grid (ny, nx) of the cells the footprints cover (same rule as Footprints.occupancy)."""
    grid = np.zeros(shape, dtype=bool)
    for _, rows, cols, mask in footprint_cells(fp, cell_mm, np.asarray(origin_mm, float), shape):
        grid[rows, cols] |= mask
    return grid


def file_frame_grid(fp: Footprints) -> np.ndarray:
    """The footprints on the bitmap's own 500 x 500 grid of 2 mm cells, [iy, ix] with y downwards."""
    ours = rasterise(fp, CELL_MM, (0.0, 0.0), (CELLS, CELLS))
    return ours[::-1]  # our row j holds y = 2j + 1 mm, the file's row 499 - j


def iou(a: np.ndarray, b: np.ndarray) -> float:
    union = np.logical_or(a, b).sum()
    return float(np.logical_and(a, b).sum() / union) if union else 1.0


# --- enclosure -----------------------------------------------------------------------
ENCLOSURE_MARGIN_MM = 60.0  # the grid reaches past the border bricks, so its edge is outside


def _outside(fp: Footprints) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(blocked, outside, origin) on a 2 mm grid around the world; outside: reachable from its edge."""
    origin = np.array([-ENCLOSURE_MARGIN_MM, -ENCLOSURE_MARGIN_MM])
    n = int((WORLD_MM + 2 * ENCLOSURE_MARGIN_MM) / CELL_MM)
    blocked = rasterise(fp, CELL_MM, origin, (n, n))
    reached = np.zeros_like(blocked)
    reached[[0, -1], :] = True
    reached[:, [0, -1]] = True
    reached &= ~blocked
    while True:
        grown = _grow(reached) & ~blocked
        if (grown == reached).all():
            return blocked, reached, origin
        reached = grown


def _grow(mask: np.ndarray) -> np.ndarray:
    """The mask and its 4-neighbours."""
    out = mask.copy()
    out[1:] |= mask[:-1]
    out[:-1] |= mask[1:]
    out[:, 1:] |= mask[:, :-1]
    out[:, :-1] |= mask[:, 1:]
    return out


def _touches(mask_window: np.ndarray, region: np.ndarray, rows: slice, cols: slice) -> bool:
    """Whether a footprint's cells (over its window) border a region's cells."""
    return bool((mask_window & _grow(region[rows, cols])).any())


# --- conversion ----------------------------------------------------------------------
def convert(world: KsWorld, name: str, goal_lamp: int | None = None, lamp_mm=None) -> Conversion:
    """The arena file for a parsed world.

    goal_lamp: which of the file's lamps (0-based, file order) is the goal; default 0.
    lamp_mm: (x, y) in our frame: a goal lamp of one's own (the file's lamps still shine).
    Bricks that face the space outside the world become `wall_*`, the others `brick_*`.
    """
    fp, obstacles = footprints(world)
    blocked, outside, origin = _outside(fp)
    if not (~blocked & ~outside).any():
        raise KhepmjError(f"{world.path}: its bricks enclose no space (the border walls are missing or "
                          "leave a gap); an arena needs walls that close it")
    file_lamps = [to_arena_xy(o.x_mm, o.y_mm) for o in world.of_kind("lamp")]
    lamps = _lamps(world, fp, outside, origin, file_lamps, goal_lamp, lamp_mm)
    if lamp_mm is not None:
        goal = (f"--lamp {lamps[0][0]:g},{lamps[0][1]:g} (mm, our frame); "
                f"the file has {len(file_lamps)} lamp(s)")
    else:
        goal = f"lamp {goal_lamp or 0} of the file's {len(file_lamps)} (0-based, in file order)"
    n = int(blocked.shape[0])
    walls = set()
    for k, rows, cols, mask in footprint_cells(fp, CELL_MM, origin, (n, n)):
        if k < len(fp.box_names) and _touches(mask, outside, rows, cols):
            walls.add(k)
    score = iou(file_frame_grid(fp), world.bitmap)
    xml = _xml(world, name, fp, obstacles, walls, lamps, score, goal)
    return Conversion(xml, len(walls), len(fp.box_names) - len(walls), len(fp.disc_names),
                      np.array(lamps).reshape(-1, 2), score)


def _lamps(world, fp, outside, origin, file_lamps, goal_lamp, lamp_mm) -> list[tuple[float, float]]:
    if lamp_mm is not None:
        if goal_lamp is not None:
            raise KhepmjError("give either --goal-lamp (one of the file's lamps) or --lamp X,Y, not both")
        x, y = (float(v) for v in lamp_mm)
        _check_own_lamp(world, fp, outside, origin, x, y)
        return [(x, y)] + file_lamps
    if not file_lamps:
        raise KhepmjError(f"{world.path}: the world has no lamp; give the goal with --lamp X,Y "
                          "(mm, our frame: x right, y up, 0..1000)")
    k = 0 if goal_lamp is None else int(goal_lamp)
    if not 0 <= k < len(file_lamps):
        raise KhepmjError(f"--goal-lamp {k}: {world.path.name} has {len(file_lamps)} lamp(s), "
                          f"numbered 0..{len(file_lamps) - 1} in file order")
    return [file_lamps[k]] + file_lamps[:k] + file_lamps[k + 1:]


def _check_own_lamp(world, fp, outside, origin, x, y) -> None:
    where = f"--lamp {x:g},{y:g}"
    if not (np.isfinite([x, y]).all() and 0.0 <= x <= WORLD_MM and 0.0 <= y <= WORLD_MM):
        raise KhepmjError(f"{where}: outside the {WORLD_MM:g} x {WORLD_MM:g} mm world (mm, y up)")
    ix, iy = (int((v - o) // CELL_MM) for v, o in zip((x, y), origin))
    if outside[iy, ix]:
        raise KhepmjError(f"{where}: lies outside the walls of {world.path.name}")
    if float(fp.distance(np.array([[x, y]]))[0]) <= 0.0:
        raise KhepmjError(f"{where}: lies inside the {fp.nearest([x, y])} of {world.path.name}; "
                          "put the lamp in free space")


def _xml(world, name, fp, obstacles, walls, lamps, score, goal) -> str:
    m = 0.001
    z = HEIGHT_MM / 2 * m
    notice = "\n".join("  " + line for line in NOTICE.splitlines())
    head = (f"  Imported from the Khepera Simulator 2.0 world {world.path.name} by scripts/import_world.py\n"
            f"  (docs/KS-WORLDS.md). Bricks {BRICK_LENGTH_MM:g} x {BRICK_WIDTH_MM:g} mm, corks "
            f"{CORK_DIAMETER_MM:g} mm across: sizes calibrated\n"
            f"  against the file's own occupancy bitmap (IoU {score:.3f}). Geom numbers are the\n"
            f"  file's object order (0-based). The goal ('lamp') is {goal};\n"
            "  every lamp shines.\n"
            "  Units: metres (1 mm = 0.001); y upwards (the file's y is downwards); floor at z = 0.\n"
            "  The contract every arena file meets is in arena/README.md.\n\n"
            "  The layout is distributed with Khepera Simulator 2.0:\n")
    comment = (head + notice).replace("--", "- -")
    lines = [
        "<!--", comment, "-->", f'<mujoco model="{_attr(name)}">', "  <asset>",
        '    <texture name="grid" type="2d" builtin="checker" width="512" height="512"',
        '             rgb1="0.82 0.82 0.80" rgb2="0.76 0.76 0.74"/>',
        '    <material name="floor" texture="grid" texrepeat="10 10"/>',
        '    <material name="wall" rgba="0.45 0.32 0.22 1"/>',
        '    <material name="obstacle" rgba="0.55 0.40 0.28 1"/>',
        '    <material name="cork" rgba="0.72 0.58 0.38 1"/>', "  </asset>", "  <worldbody>",
        '    <light name="top" pos="0.5 0.5 2.0" dir="0 0 -1" directional="true" castshadow="false"/>',
        '    <geom name="floor" type="plane" pos="0.5 0.5 0" size="0.5 0.5 0.01" material="floor"',
        '          friction="1.0 0.005 0.0001"/>',
        "    <!-- bricks facing the outside close the arena: its walls -->",
    ]
    nb = len(fp.box_names)
    body = {True: [], False: []}
    for k, obj in enumerate(obstacles):
        x, y = to_arena_xy(obj.x_mm, obj.y_mm)
        pos = f'pos="{_n(x * m)} {_n(y * m)} {_n(z)}"'
        if k < nb:
            is_wall = k in walls
            yaw = brick_yaw(obj.angle_deg)
            euler = f' euler="0 0 {_n(yaw)}"' if yaw else ""
            size = f"{_n(BRICK_LENGTH_MM / 2 * m)} {_n(BRICK_WIDTH_MM / 2 * m)} {_n(z)}"
            kind, material = ("wall", "wall") if is_wall else ("brick", "obstacle")
            body[is_wall].append(f'    <geom name="{kind}_{obj.index:03d}" type="box" {pos} '
                                 f'size="{size}"{euler} material="{material}"/>')
        else:
            body[False].append(f'    <geom name="cork_{obj.index:03d}" type="cylinder" {pos} '
                               f'size="{_n(CORK_DIAMETER_MM / 2 * m)} {_n(z)}" material="cork"/>')
    lines += body[True] + ["    <!-- the other bricks and the corks: obstacles -->"] + body[False]
    lines.append("    <!-- lamps: sites (rays and contacts never see them); 'lamp' is the goal -->")
    for k, (x, y) in enumerate(lamps):
        site = "lamp" if k == 0 else f"lamp_{k}"
        lines.append(f'    <site name="{site}" type="sphere" pos="{_n(x * m)} {_n(y * m)} 0.03" '
                     f'size="{_n(LAMP_RADIUS_MM * m)}" rgba="1 0.9 0.1 1"/>')
        lines.append(f'    <light name="{site}" pos="{_n(x * m)} {_n(y * m)} 0.08" dir="0 0 -1" '
                     'diffuse="0.6 0.55 0.2" attenuation="1 0 20" castshadow="false"/>')
    lines += ["  </worldbody>", "</mujoco>", ""]
    return "\n".join(lines)


def _n(v: float) -> str:
    return f"{v:.6f}".rstrip("0").rstrip(".") if v else "0"


def _attr(text: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in text)
