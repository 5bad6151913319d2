"""The one loader of a controller: a run folder (its best.npz and config.yaml), a controller .npz
(key 'genome') or a decision tree (tree.npz), each damaged or wrong file refused in one line."""

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.files import read_npz, read_yaml
from khepmj.sim.controller import check_genomes
from khepmj.sim.tree import TreeController, is_tree_file
from khepmj.sim.tree import load as load_tree


@dataclass
class Loaded:
    """A controller and what its source says about how it was evolved (empty for a bare .npz)."""

    controller: np.ndarray | TreeController  # a (323,) MLP genome or a tree
    config: dict = field(default_factory=dict)  # the run's config.yaml; a tree's arena and model
    path: Path | None = None  # the folder or file it came from

    @property
    def is_tree(self) -> bool:
        return isinstance(self.controller, TreeController)

    def arena(self):
        """The run's arena: as recorded, or the file beside a run folder that was moved with it."""
        arena = self.config.get("arena")
        if arena and self.path is not None and self.path.is_dir() and not Path(arena).is_absolute() \
                and not Path(arena).exists() and (self.path / arena).exists():
            return self.path / arena
        return arena

    def model(self) -> str | None:
        world = self.config.get("world") or {}
        return world.get("model") if isinstance(world, dict) else None


# what SOURCE may be, for each refusal of one that is none of them
ACCEPTED = "a run folder (best.npz and config.yaml), a controller .npz (key 'genome') or a tree.npz"


def load_controller(source) -> Loaded:
    """The controller of a run folder, a controller .npz or a tree.npz."""
    path = Path(source)
    config: dict = {}
    if path.is_dir():
        npz_path = path / "best.npz"
        if not npz_path.exists():
            raise KhepmjError(f"run folder {source} has no best.npz yet (it has not finished a generation; "
                              "give a run folder holding best.npz or a controller .npz)")
        config = _run_config(path)
    elif path.exists():
        npz_path = path
    else:
        raise KhepmjError(f"{source}: not found, no such run folder or file (give {ACCEPTED})")
    arrays = read_npz(npz_path, ACCEPTED)
    if is_tree_file(arrays):
        tree = load_tree(npz_path)
        config = dict(config)
        if tree.arena:
            config["arena"] = tree.arena
        if tree.model:
            config["world"] = {"model": tree.model}
        return Loaded(tree, config, path)
    if "genome" not in arrays:
        raise KhepmjError(f"{npz_path} has no key 'genome' (keys: {', '.join(arrays) or 'none'})")
    try:
        genome = check_genomes(arrays["genome"])[0]
    except KhepmjError as exc:  # the check names no file: name it
        raise KhepmjError(f"{npz_path}: key 'genome': {exc}") from None
    return Loaded(genome, config, path)


def _run_config(folder: Path) -> dict:
    """A run folder's config.yaml, checked as `evolve --resume` checks it (unknown keys, types, ranges), over
    the defaults so that a hand-made folder may give only some keys. A folder without one is refused: its
    controller would be tested with the defaults unseen (a bare controller .npz says so by being one)."""
    from khepmj import config as configs

    path = folder / "config.yaml"
    if not path.is_file():
        raise KhepmjError(f"run folder {folder} has no config.yaml (not a complete run folder; to test its "
                          f"controller with the defaults, give the .npz itself: {folder / 'best.npz'})")
    data = read_yaml(path)
    configs.build(configs.merge(configs.load()[1], data), str(path))
    return data


def test_config(loaded: Loaded, arenas=None, model: str | None = None):
    """The config.Config a controller is tested under: its run's evaluation, robot model and arena (else the
    defaults', with a tree's arena and model); `arenas` (a list) and `model` override them."""
    from khepmj import config

    given = {k: loaded.config[k] for k in ("evaluation", "world") if isinstance(loaded.config.get(k), dict)}
    source = str(loaded.path / "config.yaml") if loaded.path is not None and loaded.path.is_dir() else str(loaded.path)
    cfg = config.build(config.merge(config.load()[1], given), source)
    if model is not None:
        cfg.world.model = model
    arenas = list(arenas or []) or [loaded.arena() or cfg.arena]
    cfg.arena, cfg.arenas = arenas[0], (arenas if len(arenas) > 1 else [])
    return cfg
