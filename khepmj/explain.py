"""Rules read off an evolved controller: its MLP distilled into a decision tree (VIPER, DAgger).

Bastani, Pu & Solar-Lezama, "Verifiable Reinforcement Learning via Policy Extraction"
(NeurIPS 2018): fit a tree on states labelled by the network, run the tree, label the states
the tree itself visits, add them and refit; keep the round's tree that does best. Here the
states are the evaluator's own episodes (khepmj.sim.visits): each round runs the 100 test start
points once and as many random free starts, with noise seeds of their own (never the test's),
and the best round is the one whose tree reaches the lamp most often on that round's
episodes. The tree is scikit-learn's DecisionTreeClassifier over the 16 readings in their own
units (this module is the only one that imports scikit-learn, the optional extra `explain`);
the result is a khepmj.sim.tree.TreeController, which runs without it. `fidelity` then runs the
paper's test (protocol.py) with the tree as the controller and measures how often it acts as
the MLP would on the states it visits.
"""

from dataclasses import dataclass, field

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.sim import protocol
from khepmj.sim.simulator import BatchSimulator, Jobs
from khepmj.sim.tree import TreeController, merge_leaves
from khepmj.sim.visits import Visits, visit
from khepmj.world import motion
from khepmj.world.noise import derive_seed

ROUNDS = 6                 # DAgger rounds after the MLP's own episodes
RANDOM_STARTS = 100        # random free starts per round, beside the 100 test starts
STATES_PER_ROUND = 100_000  # a round adds at most this many states (a random sample), so fits stay quick
TOLERANCE = 0.05           # a tree "matches" when its success rate is within 5 points of the MLP's
MAX_DEPTH = 10             # the depth search stops here
# tab10 without its brown and grey, which are the obstacles' and the floor's colours
RULE_COLOURS = ("C0", "C1", "C2", "C3", "C4", "C6", "C8", "C9", "black", "navy", "lime", "teal")
_SEED_ROLE = 7_201         # training episodes' noise seeds and starts (the test uses 7_001)


def _tree_library():
    try:
        from sklearn.tree import DecisionTreeClassifier
    except ImportError:
        raise KhepmjError('explaining a controller needs scikit-learn: pip install -e ".[explain]"') from None
    return DecisionTreeClassifier


def training_jobs(sim: BatchSimulator, round_: int, random_starts: int = RANDOM_STARTS, seed: int = 0) -> Jobs:
    """Round r's episodes: the 100 test starts, then random free starts (heading uniform) outside
    the goal by protocol's margin; noise seeds and starts keyed by (seed, round)."""
    world = sim.world
    points = protocol.test_points(world, sim.goal_radius_mm)
    rng = np.random.default_rng(derive_seed(seed, _SEED_ROLE, round_, 0))
    reach = sim.goal_radius_mm + protocol.GOAL_MARGIN_MM
    starts = []
    while len(starts) < random_starts:
        x, y = world.sample_free(rng, 1)[0]
        heading = rng.uniform(-np.pi, np.pi)
        if np.hypot(x - world.goal_mm[0], y - world.goal_mm[1]) >= reach:
            starts.append((x, y, heading))
    pts = np.concatenate([points, np.reshape(starts, (-1, 3))])
    seeds = np.array([derive_seed(seed, _SEED_ROLE, round_, 1 + k) for k in range(len(pts))], dtype=np.uint64)
    return Jobs.make(0, pts[:, 0], pts[:, 1], pts[:, 2], seeds)


def fit(readings: np.ndarray, labels: np.ndarray, depth: int, seed: int = 0) -> TreeController:
    """The tree of at most `depth` splits that best predicts `labels` (actions) from readings (N, 16)."""
    classifier = _tree_library()(max_depth=int(depth), random_state=seed)
    classifier.fit(readings, labels)
    t = classifier.tree_
    split = t.children_left >= 0
    action = classifier.classes_[t.value[:, 0].argmax(axis=1)].astype(np.int64)
    tree = TreeController(np.where(split, t.feature, -1).astype(np.int64), np.where(split, t.threshold, 0.0),
                          np.stack([t.children_left, t.children_right], -1).astype(np.int64), action)
    return merge_leaves(tree)


@dataclass
class Distillation:
    tree: TreeController
    rounds: list = field(default_factory=list)  # per round: states, success, agreement on its episodes


def distil(genome, sim: BatchSimulator, depth: int, rounds: int = ROUNDS, random_starts: int = RANDOM_STARTS,
           seed: int = 0, progress=None) -> Distillation:
    """DAgger: fit on the MLP's episodes, then `rounds` times run the tree, label, add, refit."""
    if int(depth) < 1:
        raise KhepmjError(f"--depth {depth}: give 1 or more")
    rng = np.random.default_rng(derive_seed(seed, _SEED_ROLE, 0, 2**31))
    own = visit(sim, genome, training_jobs(sim, 0, random_starts, seed))
    xs, ys = [], []
    _add(xs, ys, own, rng)
    best, best_key, history = None, None, []
    for r in range(1, rounds + 1):
        tree = fit(np.concatenate(xs), np.concatenate(ys), depth, seed)
        run = visit(sim, tree, training_jobs(sim, r, random_starts, seed), teacher=genome)
        success = float(run.outcomes.reached.mean())
        agreement = float((run.action == run.teacher).mean())
        history.append({"round": r, "states": int(sum(len(y) for y in ys)), "leaves": len(tree.leaf_ids),
                        "success_rate": success, "agreement": agreement})
        if progress:
            progress(history[-1])
        if best_key is None or (success, agreement) > best_key:
            best, best_key = tree, (success, agreement)
        _add(xs, ys, run, rng)
    return Distillation(best, history)


def _add(xs: list, ys: list, run: Visits, rng) -> None:
    """A round's states (a random sample of STATES_PER_ROUND at most), labelled by the MLP."""
    x = np.concatenate([run.ir, run.light], axis=1)
    keep = np.arange(len(x)) if len(x) <= STATES_PER_ROUND else np.sort(rng.choice(len(x), STATES_PER_ROUND,
                                                                                   replace=False))
    xs.append(x[keep].astype(np.float32))
    ys.append(run.teacher[keep])


def fidelity(genome, tree: TreeController, sim: BatchSimulator, trials: int = 10, seed: int = 0,
             mlp: dict | None = None) -> tuple[dict, Visits]:
    """The paper's test for the tree and for the MLP, and the tree's agreement with the MLP.

    Agreement is over every control step of the tree's own test episodes: the share of steps
    at which the tree picks the action the MLP would pick on the same readings.
    """
    mlp = mlp or protocol.success_rate(genome, sim.world, trials, seed, simulator=sim)
    seen: list[Visits] = []

    def evaluate(_tree, jobs):
        seen.append(visit(sim, tree, jobs, teacher=genome, readings=False))
        return seen[-1].outcomes

    ours = protocol.success_rate(tree, sim.world, trials, seed, evaluate=evaluate, goal_radius_mm=sim.goal_radius_mm)
    run = seen[0]
    leaves = tree.leaf_ids
    fires = np.array([(run.leaf == k).sum() for k in leaves])
    agrees = np.array([((run.leaf == k) & (run.action == run.teacher)).sum() for k in leaves])
    report = {
        "agreement": float((run.action == run.teacher).mean()),
        "tree_success_rate": ours["success_rate"],
        "mlp_success_rate": mlp["success_rate"],
        "within_5_points": bool(abs(ours["success_rate"] - mlp["success_rate"]) <= TOLERANCE + 1e-12),
        "depth": tree.depth,
        "leaves": len(leaves),
        "trials": int(trials),
        "test_seed": int(seed),
        "steps": int(len(run.leaf)),
        "rules": [{"rule": i + 1, "node": int(k), "action": motion.ACTION_NAMES[int(tree.action[k])],
                   "text": tree.rule(k), "share": float(f / max(len(run.leaf), 1)),
                   "agreement": float(a / f) if f else None}
                  for i, (k, f, a) in enumerate(zip(leaves, fires, agrees))],
        "tree_per_trial": ours["per_trial"],
        "mlp_per_trial": mlp["per_trial"],
    }
    return report, run


def rules_text(report: dict, source: str) -> str:
    """rules.txt: one line per leaf, with how often it fires on the tree's own test episodes."""
    lines = [f"# decision tree distilled from {source}: depth {report['depth']}, {report['leaves']} rules",
             f"# success rate {100 * report['tree_success_rate']:.1f} % (the MLP: "
             f"{100 * report['mlp_success_rate']:.1f} %), agreement with the MLP {100 * report['agreement']:.1f} % "
             f"of {report['steps']} control steps ({report['trials']} trials x 100 test starts)",
             "# IR in counts 0..1023 (high: an obstacle close); light in 50..500 (low: a lamp close and in view);",
             "# thresholds to 0.1 (exact values in tree.npz); 'fires' is the share of the tree's own steps"]
    for r in report["rules"]:
        agree = "" if r["agreement"] is None else f", agrees {100 * r['agreement']:.0f} %"
        lines.append(f"rule {r['rule']} (fires {100 * r['share']:.1f} %{agree}): {r['text']}")
    return "\n".join(lines) + "\n"


def rules_figure(world, report: dict, run: Visits, trials_shown: int = 1, shown_rules: int = 10):
    """The arena coloured by the rule in force along the tree's test paths (the first trials),
    beside the share of control steps each rule holds: the `shown_rules` most used rules that
    hold 1 % or more each, the others together in grey."""
    from matplotlib.figure import Figure

    from khepmj.viz.pictures import draw_arena

    figure = Figure(figsize=(11, 5.2), dpi=80)
    ax, bars = figure.add_subplot(1, 2, 1), figure.add_subplot(1, 2, 2)
    draw_arena(ax, world)
    rules = report["rules"]
    by_use = np.argsort([-r["share"] for r in rules], kind="stable")[:shown_rules]
    top = sorted(int(i) for i in by_use if rules[i]["share"] >= 0.01)  # in rule order
    colour = {rules[i]["node"]: RULE_COLOURS[k % len(RULE_COLOURS)] for k, i in enumerate(top)}
    shown = (run.job < 100 * trials_shown) & (run.step % 3 == 0)  # protocol's jobs are trial-major; 15 mm apart
    others = shown & ~np.isin(run.leaf, list(colour))
    ax.scatter(run.pose[others, 0], run.pose[others, 1], s=1.5, color="dimgrey", zorder=2, linewidths=0)
    for node in sorted(colour, key=lambda n: -next(r["share"] for r in rules if r["node"] == n)):  # rare on top
        at = shown & (run.leaf == node)
        ax.scatter(run.pose[at, 0], run.pose[at, 1], s=1.5, color=colour[node], zorder=2, linewidths=0)
    ax.set_title(f"rule in force along the tree's paths ({trials_shown} trial x 100 starts)", fontsize=10)
    names = [f"rule {rules[i]['rule']}: {rules[i]['action']}" for i in top]
    shares = [100 * rules[i]["share"] for i in top]
    rest = [r for k, r in enumerate(rules) if k not in top]
    if rest:
        names.append(f"{len(rest)} other rules")
        shares.append(100 * sum(r["share"] for r in rest))
    bars.barh(names[::-1], shares[::-1], color=([colour[rules[i]["node"]] for i in top] + ["dimgrey"] * bool(rest))
              [::-1])
    bars.set_xlabel("share of the tree's control steps (%)")
    bars.set_title(f"depth {report['depth']}, {report['leaves']} rules: success {100 * report['tree_success_rate']:.1f}"
                   f" % (MLP {100 * report['mlp_success_rate']:.1f} %)\nagreement with the MLP "
                   f"{100 * report['agreement']:.1f} % of the tree's steps", fontsize=10)
    figure.tight_layout()
    return figure
