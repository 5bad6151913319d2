"""Where the robot models, arenas and configs are: inside the installed wheel (khepmj/_data, copied
there by setup.py's build step) or, in a checkout, at the repository root (the design card's folders).

Both hold the same three folders, so a path recorded relative to either (a run's
`arena: arena/paper.xml`) resolves from a wheel as from a clone.
"""

from importlib import resources
from pathlib import Path

FOLDERS = ("models", "arena", "configs")
_PACKAGED = Path(str(resources.files("khepmj"))) / "_data"
_CHECKOUT = Path(__file__).resolve().parent.parent


def data_root() -> Path:
    """The folder holding models/, arena/ and configs/: the wheel's copy, else the checkout's root."""
    if (_PACKAGED / "arena").is_dir():
        return _PACKAGED
    return _CHECKOUT


def checkout_root() -> Path | None:
    """The git checkout khepmj runs from, or None for an installed wheel (for provenance only)."""
    return _CHECKOUT if (_CHECKOUT / "pyproject.toml").is_file() and (_CHECKOUT / "arena").is_dir() else None


DATA = data_root()
MODELS_DIR, ARENA_DIR, CONFIG_DIR = (DATA / f for f in FOLDERS)
