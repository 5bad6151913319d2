"""Turn a Khepera Simulator 2.0 `.world` file into an arena file (see docs/KS-WORLDS.md).

Bricks and corks become obstacles (the bricks around the world become the arena's
walls), lamps become lamp sites that all shine. The file's y runs down the screen;
the arena's runs up: y_ours = 1000 - y_file. The output is checked with
khepmj.World before it is written.

WORLD is a path, or the name of a file in the folder the environment variable
KHEPMJ_KS_WORLDS names (e.g. KHEPMJ_KS_WORLDS=../shared/ks-worlds, then `lamp.world` or `lamp`).
"""

import os
import sys
import tempfile
from pathlib import Path

from khepmj.cli.common import make_parent, refuse_existing
from khepmj.cli.common import parser as cli_parser
from khepmj.errors import KhepmjError


def _point(text: str) -> tuple[float, float]:
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise KhepmjError(f"--lamp '{text}': give X,Y in mm in the arena's frame (y up), "
                          "e.g. --lamp 850,850") from None
    return x, y


def main(argv: list[str] | None = None) -> int:
    p = cli_parser("import-world", __doc__)
    p.add_argument("world", type=Path, help="the .world file: a path, or a name looked up in $KHEPMJ_KS_WORLDS "
                   "when no such path exists")
    p.add_argument("--out", type=Path, required=True, help="the arena file to write, e.g. arena/ks-lamp.xml")
    p.add_argument("--goal-lamp", type=int, metavar="K",
                   help="which of the file's lamps is the goal: 0-based, in file order (default 0); "
                        "every lamp shines")
    p.add_argument("--lamp", metavar="X,Y",
                   help="put the goal lamp here, in mm in the ARENA's frame (x right, y UP, 0..1000), "
                        "not the file's; needed for a world without a lamp (the file's lamps still shine)")
    p.add_argument("--force", action="store_true", help="replace an existing --out")
    args = p.parse_args(argv)
    lamp = _point(args.lamp) if args.lamp is not None else None
    if args.out.suffix.lower() != ".xml":  # an arena file is MJCF, and World finds arenas by .xml
        raise KhepmjError(f"--out {args.out}: give a name ending in .xml (an arena file, e.g. arena/ks-lamp.xml)")
    refuse_existing([("--out", args.out)], args.force)

    from khepmj.world import ksworld

    source = ksworld.find_world(args.world)
    world = ksworld.read_world(source)
    conv = ksworld.convert(world, args.out.stem, args.goal_lamp, lamp)
    warning = conv.warning(source)
    if warning:
        print(f"warning: {warning}", file=sys.stderr)
    made = [a for a in args.out.parents if not a.exists()]  # innermost first
    try:
        _write_checked(conv.xml, make_parent(args.out), source)
    except KhepmjError:
        for folder in made:  # the folders made for it go again with the refused arena
            folder.rmdir()
        raise
    gx, gy = conv.lamps_mm[0]
    print(f"wrote {args.out}: {conv.n_walls} wall bricks, {conv.n_bricks} other bricks, "
          f"{conv.n_corks} corks, {len(conv.lamps_mm)} lamp(s), the goal at ({gx:g}, {gy:g}) mm; "
          f"bitmap IoU {conv.bitmap_iou:.3f}")
    return 0


def _write_checked(xml: str, out: Path, source: Path) -> None:
    """Write atomically, and only an arena khepmj.World accepts."""
    from khepmj.world.world import World

    fd, tmp = tempfile.mkstemp(prefix=f".{out.stem}-", suffix=".xml", dir=out.parent)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(xml)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it private; an arena is an ordinary file
        try:
            World(tmp)
        except KhepmjError as exc:
            why = str(exc).replace(tmp, str(out))
            raise KhepmjError(f"{source}: the imported arena is refused: {why}") from None
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)

