"""A decision-tree controller: the 16 sensor readings in, one of the paper's four actions out.

The tree is plain arrays (no scikit-learn needed to run one): node k splits on reading
feature[k] (0..7 the IR counts of sensors 0..7, 8..15 their light readings), going to
children[k, 0] when the reading is <= threshold[k] and to children[k, 1] otherwise; a leaf
has feature -1 and children -1 and acts action[k] (khepmj.world.motion: 0 forward, 1 back,
2 turn right, 3 turn left). Children come after their parent, so every walk ends.
Readings are in the sensors' own units: IR counts 0..1023 (high: an obstacle close),
light 50..500 (low: a lamp close and in view), noise included, as the MLP sees them
before controller.inputs scales them. A tree runs in the evaluator's numpy loop
(khepmj.sim.simulator; the C loop knows only the MLP) and in khepmj.envs.dm through `act`.
tree.npz holds feature, threshold, children, action and, where known, the arena and
robot model of the controller it was distilled from; it loads with allow_pickle=False.
"""

import io
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.files import read_npz
from khepmj.world import motion

N_FEATURES = 16
KEYS = ("feature", "threshold", "children", "action")
# where each of the 8 sensors faces (models/khepera*.xml): two look ahead, two back
SENSOR_PLACES = ("left", "left 45 deg", "front left", "front right", "right 45 deg", "right",
                 "back right", "back left")


def feature_name(f: int) -> str:
    """'IR 2 (front left)' or 'light 5 (right)'."""
    kind = "IR" if f < 8 else "light"
    return f"{kind} {f % 8} ({SENSOR_PLACES[f % 8]})"


@dataclass(frozen=True, eq=False)
class TreeController:
    """One decision tree as a controller (see the module docstring for the arrays)."""

    feature: np.ndarray
    threshold: np.ndarray
    children: np.ndarray
    action: np.ndarray
    arena: str = ""
    model: str = ""

    def __post_init__(self):
        check_arrays(self.feature, self.threshold, self.children, self.action)

    def __len__(self) -> int:
        return 1  # one controller: jobs name it as genome index 0

    @property
    def leaf_ids(self) -> np.ndarray:
        return np.nonzero(self.feature < 0)[0]

    @property
    def depth(self) -> int:
        level = np.zeros(len(self.feature), dtype=np.int64)
        for k in range(len(self.feature)):  # parents come first
            if self.feature[k] >= 0:
                level[self.children[k]] = level[k] + 1
        return int(level.max())

    def leaves(self, ir: np.ndarray, light: np.ndarray) -> np.ndarray:
        """The leaf (node id) in force for each robot, from IR counts and light readings (B, 8) each."""
        x = np.concatenate([np.asarray(ir, dtype=float), np.asarray(light, dtype=float)], axis=1)
        node = np.zeros(len(x), dtype=np.int64)
        rows = np.arange(len(x))
        while True:
            f = self.feature[node]
            split = f >= 0
            if not split.any():
                return node
            right = x[rows, np.maximum(f, 0)] > self.threshold[node]
            node = np.where(split, self.children[node, right.astype(np.int64)], node)

    def actions(self, ir: np.ndarray, light: np.ndarray) -> np.ndarray:
        """The action (B,) of each robot."""
        return self.action[self.leaves(ir, light)]

    def act(self, observation: dict) -> int:
        """The action for one khepmj.envs.dm observation (its 'ir' and 'light')."""
        return int(self.actions(observation["ir"][None], observation["light"][None])[0])

    # --- words -------------------------------------------------------------------
    def conditions(self, leaf: int) -> list[tuple[int, float | None, float | None]]:
        """(feature, above, at_most) bounds on the way to a leaf: above < reading <= at_most."""
        parent = {int(c): (k, side) for k in range(len(self.feature)) if self.feature[k] >= 0
                  for side, c in enumerate(self.children[k])}
        bounds: dict[int, list] = {}
        node = int(leaf)
        while node in parent:
            node, side = parent[node]
            f, t = int(self.feature[node]), float(self.threshold[node])
            lo, hi = bounds.setdefault(f, [None, None])
            if side == 1:  # reading > t; the deepest split is the tightest, met first on the way up
                bounds[f][0] = t if lo is None else max(lo, t)
            else:
                bounds[f][1] = t if hi is None else min(hi, t)
        return [(f, lo, hi) for f, (lo, hi) in sorted(bounds.items())]

    def rule(self, leaf: int) -> str:
        """The leaf as one readable rule, e.g. 'IR 2 (front left) > 612.3 and ...: turn right'."""
        words = []
        for f, lo, hi in self.conditions(leaf):
            name = feature_name(f)
            if lo is not None and hi is not None:
                words.append(f"{lo:.1f} < {name} <= {hi:.1f}")
            elif lo is not None:
                words.append(f"{name} > {lo:.1f}")
            else:
                words.append(f"{name} <= {hi:.1f}")
        when = " and ".join(words) if words else "always"
        return f"{when}: {motion.ACTION_NAMES[int(self.action[leaf])]}"

    # --- files -------------------------------------------------------------------
    def save(self, path) -> None:
        """tree.npz, written atomically (a temporary file, then a rename)."""
        path = Path(path)
        buf = io.BytesIO()
        np.savez(buf, feature=self.feature, threshold=self.threshold, children=self.children,
                 action=self.action, arena=np.str_(self.arena), model=np.str_(self.model))
        tmp = path.with_name(f".{path.name}.tmp")
        tmp.write_bytes(buf.getvalue())
        os.replace(tmp, path)


def check_arrays(feature, threshold, children, action) -> None:
    """Refuse arrays that are not one walkable tree over the 16 readings and four actions."""
    n = len(feature)
    if n == 0 or np.shape(threshold) != (n,) or np.shape(children) != (n, 2) or np.shape(action) != (n,):
        raise KhepmjError(f"a tree needs feature (N,), threshold (N,), children (N, 2), action (N,) with N >= 1; "
                          f"got {np.shape(feature)}, {np.shape(threshold)}, {np.shape(children)}, "
                          f"{np.shape(action)}")
    split = feature >= 0
    if (feature < -1).any() or (feature >= N_FEATURES).any():
        raise KhepmjError(f"tree features must be -1 (a leaf) or 0..{N_FEATURES - 1} (IR 0..7, light 0..7)")
    own = np.arange(n)[:, None]
    ok_splits = ((children[split] > own[split]) & (children[split] < n)).all()
    if not ok_splits or not (children[~split] == -1).all():
        raise KhepmjError("tree children must come after their parent (node ids < N); a leaf's children are -1")
    if not np.isfinite(threshold[split]).all():
        raise KhepmjError("tree thresholds must be finite numbers")
    if ((action < 0) | (action > 3)).any():
        raise KhepmjError("tree actions must be 0 forward, 1 back, 2 turn right or 3 turn left")


def is_tree_file(keys) -> bool:
    return all(k in keys for k in KEYS)


def load(path) -> TreeController:
    """A tree.npz, or one clear error naming the file."""
    path = Path(path)
    arrays = read_npz(path, "a tree .npz")
    if not is_tree_file(arrays):
        raise KhepmjError(f"{path}: not a tree .npz (needs the arrays {', '.join(KEYS)})")
    try:
        return from_arrays(arrays)
    except KhepmjError as exc:
        raise KhepmjError(f"{path}: {exc}") from None


def from_arrays(arrays: dict) -> TreeController:
    """A tree from tree.npz's arrays (numbers cast to their types; arena and model optional)."""
    def ints(a):
        a = np.asarray(a)
        if not np.issubdtype(a.dtype, np.integer):
            raise KhepmjError(f"tree arrays feature, children and action must be integers, got {a.dtype}")
        return a.astype(np.int64)

    return TreeController(ints(arrays["feature"]).reshape(-1), np.asarray(arrays["threshold"], dtype=float),
                          ints(arrays["children"]), ints(arrays["action"]),
                          str(arrays.get("arena", "")), str(arrays.get("model", "")))


def merge_leaves(tree: TreeController) -> TreeController:
    """The same controller with every split whose two sides act alike made one leaf (renumbered)."""
    feature, children, action = tree.feature.copy(), tree.children.copy(), tree.action.copy()
    for k in range(len(feature) - 1, -1, -1):  # children first
        a, b = children[k]
        if feature[k] >= 0 and feature[a] < 0 and feature[b] < 0 and action[a] == action[b]:
            feature[k], children[k], action[k] = -1, (-1, -1), action[a]
    keep, stack = [], [0]
    while stack:  # the nodes still reachable, in walk order (parents first)
        k = stack.pop()
        keep.append(k)
        if feature[k] >= 0:
            stack.extend(children[k][::-1])
    keep = np.array(sorted(keep))
    new_id = np.full(len(feature), -1)
    new_id[keep] = np.arange(len(keep))
    kids = np.where(children[keep] >= 0, new_id[np.maximum(children[keep], 0)], -1)
    return TreeController(feature[keep], tree.threshold[keep], kids, action[keep], tree.arena, tree.model)
