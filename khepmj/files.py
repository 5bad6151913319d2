"""The files of a run folder read back, each refused in one line naming it when it is damaged.

A file cut short (a disk filled, a copy interrupted) or not what khepmj writes raises
KhepmjError naming the file and what is wrong, never zipfile's, numpy's, yaml's or csv's own
exception. Every file khepmj writes ends with a line break or is a whole zip archive, so a
text file that stops mid-line was cut.
"""

import csv
import io
import zipfile
from pathlib import Path

import numpy as np
import yaml

from khepmj.errors import KhepmjError

CUT = "cut short or damaged"


def read_npz(path, what: str = "an .npz file") -> dict[str, np.ndarray]:
    """Every array of an .npz (no pickles), read whole so that a damaged member fails here."""
    path = Path(path)
    damaged = (OSError, ValueError, EOFError, zipfile.BadZipFile, KeyError)
    try:
        a = np.load(path, allow_pickle=False)
    except damaged as exc:
        raise _not_npz(path, what, exc) from None
    if not isinstance(a, np.lib.npyio.NpzFile):  # an .npy file: an array, no archive
        raise KhepmjError(f"{path}: an .npy array, not {what}")
    try:
        with a:
            return {k: a[k] for k in a.files}
    except damaged as exc:
        raise _not_npz(path, what, exc) from None


def _not_npz(path: Path, what: str, exc: Exception) -> KhepmjError:
    # np.load names a file that is no zip at all a pickle it will not load: say what it is
    reason = "not a zip archive" if "pickle" in str(exc) or "zip file" in str(exc) else _first_line(exc)
    return KhepmjError(f"{path}: not {what} ({CUT}: {reason})")


def read_text(path) -> str:
    """A text file khepmj wrote: whole (ending with a line break, or empty) and readable."""
    path = Path(path)
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError:
        raise KhepmjError(f"{path}: not a text file ({CUT})") from None
    except OSError as exc:
        raise KhepmjError(f"{path}: cannot be read ({_first_line(exc)})") from None
    if text and not text.endswith("\n"):
        raise KhepmjError(f"{path}: {CUT}: it stops in the middle of a line (a file khepmj writes ends with a "
                          "line break)")
    return text


class _Duplicate(Exception):
    def __init__(self, key, line, first):
        self.key, self.line, self.first = key, line, first


class UniqueKeyLoader(yaml.SafeLoader):
    """yaml's SafeLoader, but a key given twice in one mapping is refused: plain YAML keeps the last
    silently, so `method: 5` and a later `method: 6` would run method 6 unnoticed."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            if not isinstance(key_node, yaml.ScalarNode) or key_node.tag == "tag:yaml.org,2002:merge":
                continue  # `<<: *anchor` merges may be overridden: that is what they are for
            key = self.construct_object(key_node)
            line = key_node.start_mark.line + 1
            if key in seen:
                raise _Duplicate(key, line, seen[key])
            seen[key] = line
        return super().construct_mapping(node, deep)


def read_yaml(path, what: str | None = None) -> dict:
    """A YAML mapping (an empty file is an empty one). what: for a file a user wrote, what to call it
    ("config file", "study file"): it may end without a line break, and a message names it so;
    None: a file khepmj wrote (into a run folder), cut short when it stops in the middle of a line. A key
    given twice in one mapping is refused (UniqueKeyLoader)."""
    path = Path(path)
    name = f"{what} {path}" if what else str(path)
    if what is None:
        text = read_text(path)
    else:
        try:
            text = path.read_text(encoding="utf-8")
        except FileNotFoundError:
            raise KhepmjError(f"{name} not found") from None
        except (OSError, UnicodeDecodeError) as exc:
            raise KhepmjError(f"{name}: cannot be read ({_first_line(exc)})") from None
    try:
        data = yaml.load(text, UniqueKeyLoader)  # noqa: S506 (a SafeLoader)
    except _Duplicate as d:
        raise KhepmjError(f"{name} line {d.line}: key {d.key!r} given twice (first at line {d.first}); "
                          "give it once") from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" line {mark.line + 1}" if mark else ""
        raise KhepmjError(f"{name}{where}: malformed YAML ({getattr(exc, 'problem', None) or _first_line(exc)})") \
            from None
    if data is None:
        return {}
    if not isinstance(data, dict):
        raise KhepmjError(f"{name}: must be a YAML mapping of keys to values, not a {type(data).__name__}")
    return data


def read_csv(path, columns=None) -> tuple[list[str], list[dict]]:
    """A CSV of numbers with a header: (its columns, one dict of strings per row). columns: the header
    it must have (None: any whose first column is 'generation')."""
    path = Path(path)
    try:
        rows = list(csv.reader(io.StringIO(read_text(path))))
    except csv.Error as exc:
        raise KhepmjError(f"{path}: not a CSV file ({CUT}: {_first_line(exc)})") from None
    header = rows[0] if rows else []
    if (columns is not None and header != list(columns)) or (columns is None and header[:1] != ["generation"]):
        want = ",".join(columns) if columns is not None else "generation,..."
        raise KhepmjError(f"{path}: its header is {','.join(header) or 'missing'!r}, not {want!r} ({CUT}?)")
    for n, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise KhepmjError(f"{path} line {n}: {len(row)} fields, the header has {len(header)} ({CUT})")
        for key, value in zip(header, row):
            try:
                float(value)
            except ValueError:
                raise KhepmjError(f"{path} line {n}: {key} = {value!r} is not a number ({CUT})") from None
    return header, [dict(zip(header, row)) for row in rows[1:]]


def _first_line(exc: Exception) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else type(exc).__name__
