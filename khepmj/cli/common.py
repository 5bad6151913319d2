"""What every command line shares: one clear line and exit code 2 for a user's mistake."""

import argparse
import os
import sys
from pathlib import Path

from khepmj.errors import KhepmjError

# MuJoCo's GLFW import warns about a missing display on every headless machine
os.environ.setdefault("PYGLFW_PREVIEW", "1")


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """The description as written, and each option's default where it has one (`--help` shows them)."""

    def _get_help_string(self, action):
        text = action.help or ""
        # a flag (store_true, store_false) takes no value: its default is the dest's, not the flag's
        # (--no-before's True means "off unless given"), so showing it misleads
        if action.nargs == 0:
            return text
        if action.default not in (None, False, [], argparse.SUPPRESS) and "default" not in text:
            text += " (default: %(default)s)"
        return text


class Parser(argparse.ArgumentParser):
    """argparse's, but a mistake on the command line is one line and exit 2, like every other mistake
    (argparse's own prints the whole usage first); --help shows the description as written and the
    defaults (HelpFormatter)."""

    def __init__(self, *args, formatter_class=HelpFormatter, **kwargs):
        super().__init__(*args, formatter_class=formatter_class, **kwargs)

    def error(self, message: str):
        raise KhepmjError(f"{self.prog}: {message} (see {self.prog} --help)")


def parser(command: str, doc: str | None) -> argparse.ArgumentParser:
    """A subcommand's parser: `khepmj COMMAND`, its module's docstring as the description."""
    return Parser(prog=f"khepmj {command}", description=doc)


def whole_number(least: int):
    """An argparse type: a whole number `least` or more, so that argparse refuses `--seed -1` in one line
    (numpy's own refusal comes as a traceback, and after the work has started)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
        if value < least:
            raise argparse.ArgumentTypeError(f"{value}: give {least} or more")
        return value

    parse.__name__ = f"whole number >= {least}"
    return parse


non_negative_int = whole_number(0)  # seeds
positive_int = whole_number(1)  # sizes, counts, threads


def refuse_existing(outputs: list[tuple[str, object]], force: bool) -> None:
    """The files a command is about to write, with the option that names each ([("--out", path)]; a path
    None: not asked for), checked before any work: one that exists is refused in one line unless --force,
    so that nothing there is replaced; a folder, or a path under a file, is refused whatever --force says
    (no replacing could make it writable). A missing folder above it is made when it is written
    (make_parent)."""
    for option, path in outputs:
        if path is None:
            continue
        path = Path(path)
        if path.is_dir():
            raise KhepmjError(f"{option} {path}: is a folder, not a file: give a file name")
        refuse_under_file(option, path)
        if os.path.lexists(path) and not force:
            raise KhepmjError(f"{option} {path}: exists; pass --force to replace it")


def refuse_under_file(option: str, path) -> None:
    """An output (file or folder) whose nearest existing path above is a file: no folder can be made there,
    so it is refused before the work rather than after."""
    above = next((a for a in Path(path).parents if os.path.lexists(a)), None)
    if above is not None and not above.is_dir():
        raise KhepmjError(f"{option} {path}: {above} is a file, not a folder")


def make_parent(path) -> Path:
    """`path` once the folders above it exist (every output of a command: --json, --png, --out alike)."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    return path


def json_output(p: argparse.ArgumentParser, what: str = "also write the figures here") -> None:
    """A benchmark's --json FILE and the --force that alone lets it replace one (refuse_existing)."""
    p.add_argument("--json", type=Path, help=f"{what} (an existing file: only with --force)")
    p.add_argument("--force", action="store_true", help="replace an existing --json")


def run(main) -> None:
    """Call main(); a KhepmjError becomes `error: ...` on stderr and exit status 2."""
    try:
        code = main()
    except KhepmjError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        sys.exit(130)
    except BrokenPipeError:  # output piped into head and the like
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(0)
    sys.exit(code or 0)


def settings(text: str, table: dict, flags=(), option: str = "--variant") -> dict[str, float]:
    """`KEY=VALUE[,KEY=VALUE]` as {key: value}. Each key is one of `table`'s, whose entry is (what it is
    and the values accepted, the lowest value, whether the lowest itself is accepted, the highest
    accepted, ...); a key in `flags` takes 0 or 1 only."""
    out = {}
    for item in text.split(","):
        key, sep, value = item.partition("=")
        if key not in table or not sep:
            raise KhepmjError(f"{option} {text}: {item!r} is not KEY=VALUE with KEY one of {', '.join(table)}")
        try:
            number = float(value)
        except ValueError:
            raise KhepmjError(f"{option} {text}: {key} must be a number, got {value!r}") from None
        what, low, low_ok, high = table[key][:4]
        in_range = (number > low or (low_ok and number == low)) and number <= high
        if not in_range or (key in flags and number not in (0, 1)):
            raise KhepmjError(f"{option} {text}: {key} = {value}: {what}")
        out[key] = number
    return out
