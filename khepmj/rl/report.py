"""The RL comparison's report (issue 19): PPO beside methods 2 and 8 at equal environment steps.

Read from the JSON that `research/rl_study.sh` leaves in its folder alone: each finished PPO run's
result.json (`ppo-<policy>-s<seed>/`, its learning curve tested every million steps) and each
replayed evolution run's steps.json (`m<method>-s<seed>/`, `research/env_steps.py`). Writes
report.md, summary.csv and curve.png; like a study's report, report.md and summary.csv depend on
nothing but those files, so regenerating them gives the same bytes.
"""

import csv
import io
import json
import math
import re
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from khepmj.errors import KhepmjError
from khepmj.evolution.runs import atomic_write
from khepmj.study import stats

MARKS = (5_000_000, 20_000_000)  # the two budgets
SUMMARY_COLUMNS = ("learner", "seed", "mark", "env_steps", "success_rate", "checked", "note")
_PPO = re.compile(r"ppo-(?P<policy>.+)-s(?P<seed>\d+)")
_REPLAY = re.compile(r"m(?P<method>\d+)-s(?P<seed>\d+)")


def ppo_at(curve: list, mark: int) -> tuple[int, float] | None:
    """The first curve point at or past `mark` steps (points fall on whole rollouts just past each million)."""
    for steps, rate in curve:
        if steps >= mark:
            return int(steps), float(rate)
    return None


def rows(folder: Path) -> list[dict]:
    """One row per learner, seed and mark: PPO's curve point there, or an evolution run's best controller
    of the first generation whose cumulative steps reach it; a run ending before a mark gives its whole
    run instead (noted)."""
    out = []
    for d in sorted(folder.iterdir()):
        try:
            out += _rows_of(d)
        except (KeyError, TypeError, IndexError) as e:
            name = "result.json" if _PPO.fullmatch(d.name) else "steps.json"
            raise KhepmjError(f"{d}: its JSON {_why(e)} ({name} must be {_LAYOUT[name]}, as "
                              f"{_WRITER[name]} writes it)") from None
    return out


def _rows_of(d: Path) -> list[dict]:
    """The rows of one folder: a finished PPO run, a replay, or nothing (any other folder or file)."""
    out = []
    m = _PPO.fullmatch(d.name)
    if m and (d / "result.json").is_file():
        r = _read(d / "result.json")
        for mark in MARKS:
            point = ppo_at(r["curve"], mark)
            if point:
                out.append({"learner": f"PPO {m['policy']}", "seed": int(m["seed"]), "mark": mark,
                            "env_steps": point[0], "success_rate": point[1], "checked": "", "note": ""})
    m = _REPLAY.fullmatch(d.name)
    if m and (d / "steps.json").is_file():
        s = _read(d / "steps.json")
        learner, seed = f"method {int(m['method'])}", int(m["seed"])
        # the replay matched the run's own log.csv generation by generation (0: no log to check)
        checked = s["generations_checked_against_log"] == s["generations"]
        note = f"{s['generations_checked_against_log']}/{s['generations']} generations checked against log.csv"
        reached = {a["mark"]: a for a in s["at_marks"]}
        for mark in MARKS:
            if mark in reached:
                a = reached[mark]
                out.append({"learner": learner, "seed": seed, "mark": mark, "env_steps": a["env_steps"],
                            "success_rate": a["success_rate"], "checked": checked,
                            "note": f"generation {a['generation']}; {note}"})
            elif "full_run_success_rate" in s:
                out.append({"learner": learner, "seed": seed, "mark": mark, "env_steps": s["env_steps_total"],
                            "success_rate": s["full_run_success_rate"], "checked": checked,
                            "note": f"the whole run ({s['generations']} generations) ends before the mark; {note}"})
    return out


# what each file must hold, for the message that refuses one that does not
_LAYOUT = {"result.json": "a mapping with 'curve', a list of [env steps, success rate]",
           "steps.json": "a mapping with 'generations', 'generations_checked_against_log' and 'at_marks', a list "
                         "of mappings with 'mark', 'env_steps', 'success_rate' and 'generation'"}

_WRITER = {"result.json": "khepmj rl", "steps.json": "research/env_steps.py"}


def _why(e: Exception) -> str:
    return f"lacks {e}" if isinstance(e, KeyError) else f"holds the wrong kind of value ({e})"


def _read(path: Path) -> dict:
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as e:
        raise KhepmjError(f"{path}: not readable JSON ({e})") from None
    if not isinstance(data, dict):  # a list's r["curve"] would be a TypeError without a key to name
        raise KhepmjError(f"{path}: holds a JSON {type(data).__name__}, not {_LAYOUT[path.name]} (as "
                          f"{_WRITER[path.name]} writes it)")
    return data


def _ppo_curves(folder: Path) -> dict:
    """{run folder name: (policy, learning curve)} of the finished PPO runs, the one reading of result.json
    that the report and the figure share."""
    out = {}
    for d in sorted(folder.iterdir()):
        m = _PPO.fullmatch(d.name)
        if m and (d / "result.json").is_file():
            try:
                out[d.name] = (m["policy"], _read(d / "result.json")["curve"])
            except (KeyError, TypeError) as e:
                raise KhepmjError(f"{d}: its JSON {_why(e)} (result.json must be {_LAYOUT['result.json']}, as "
                                  "khepmj rl writes it)") from None
    return out


def _learners(table: list) -> list[str]:
    order = lambda name: (not name.startswith("PPO"), name)  # noqa: E731  PPO first, then the methods
    return sorted({r["learner"] for r in table}, key=order)


def _rates(table: list, learner: str, mark: int) -> list[float]:
    return [r["success_rate"] for r in sorted(table, key=lambda r: r["seed"])
            if r["learner"] == learner and r["mark"] == mark]


def write_report(folder: Path) -> Path:
    """Write report.md, summary.csv and curve.png into `folder`; return report.md's path."""
    folder = Path(folder)
    if not folder.is_dir():
        raise KhepmjError(f"{folder}: no such folder (the RL comparison's output, research/rl_study.sh)")
    table = rows(folder)
    if not table:
        raise KhepmjError(f"{folder}: no finished PPO run (ppo-*/result.json) and no replay (m*-s*/steps.json)")
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=SUMMARY_COLUMNS, lineterminator="\n")
    w.writeheader()
    for r in table:
        w.writerow({**r, "success_rate": f"{r['success_rate']:.3f}"})
    atomic_write(folder / "summary.csv", buf.getvalue().encode())
    curves = _ppo_curves(folder)
    _curve_figure(folder, table, curves)
    atomic_write(folder / "report.md", _markdown(table, curves).encode())
    return folder / "report.md"


def _markdown(table: list, curves: dict) -> str:
    learners = _learners(table)
    lines = ["# PPO beside methods 2 and 8 at equal environment steps", "",
             "Success rate on the paper's test (100 start points x 10 trials, greedy PPO actions), at the "
             "first point past each budget of environment (control) steps taken in training. "
             "Generated by `python scripts/rl_report.py` from this folder's JSON alone; "
             "the setup is in docs/REPRODUCTION.md.", ""]
    for mark in MARKS:
        lines += [f"## {mark // 1_000_000}M environment steps", "",
                  "| learner | runs | per seed | mean | range | replays checked |", "|---|---|---|---|---|---|"]
        for name in learners:
            rates = _rates(table, name, mark)
            if not rates:
                continue
            seeds = [r for r in table if r["learner"] == name and r["mark"] == mark]
            short = any(r["env_steps"] < mark for r in seeds)
            per = ", ".join(f"{v:.3f}" for v in rates)
            checked = "" if name.startswith("PPO") else \
                f"{sum(r['checked'] is True for r in seeds)} of {len(seeds)} against their log.csv"
            lines.append(f"| {name}{' (whole runs, fewer steps)' if short else ''} | {len(rates)} | {per} | "
                         f"{np.mean(rates):.3f} | {min(rates):.3f}-{max(rates):.3f} | {checked} |")
        lines += [""]
        tests = []
        for evo in (n for n in learners if not n.startswith("PPO")):
            for ppo in (n for n in learners if n.startswith("PPO")):
                x, y = _rates(table, evo, mark), _rates(table, ppo, mark)
                if len(x) >= 2 and len(y) >= 2:
                    _, p, how = stats.mann_whitney_greater(x, y)
                    floor = 1 / math.comb(len(x) + len(y), len(x))  # the exact test's smallest p
                    tests.append(f"- {evo} > {ppo}: {np.mean(x) - np.mean(y):+.3f}, one-sided rank test "
                                 f"p = {p:.3f} ({how}; {len(x)} vs {len(y)} runs, the smallest p possible "
                                 f"{floor:.3f})")
        if tests:
            lines += tests + [""]
    lines += ["## PPO's learning curves", "", "| run | peak (env steps) | last point |", "|---|---|---|"]
    for name, (_, curve) in curves.items():
        best = max(curve, key=lambda p: p[1])
        lines.append(f"| {name} | {best[1]:.3f} ({best[0]:,}) | {curve[-1][1]:.3f} ({curve[-1][0]:,}) |")
    lines += ["", "![success rate against environment steps](curve.png)", "",
              "Every row, with its exact step count and notes, is in summary.csv.", ""]
    return "\n".join(lines)


def _curve_figure(folder: Path, table: list, curves: dict) -> None:
    fig = Figure(figsize=(7, 4.2), dpi=110)
    ax = fig.add_subplot()
    colours = {}
    for policy, curve in curves.values():
        colour = colours.setdefault(f"PPO {policy}", f"C{len(colours)}")
        curve = np.asarray(curve, dtype=float)
        ax.plot(curve[:, 0] / 1e6, curve[:, 1], color=colour, alpha=0.7, lw=1.2)
    for name in _learners(table):
        colour = colours.setdefault(name, f"C{len(colours)}")
        if not name.startswith("PPO"):
            pts = [(r["env_steps"] / 1e6, r["success_rate"]) for r in table if r["learner"] == name]
            ax.scatter(*zip(*pts), color=colour, marker="D", s=22, zorder=3)
        ax.plot([], [], color=colour, marker="D" if not name.startswith("PPO") else None, label=name)
    ax.set_xlabel("environment steps (millions)")
    ax.set_ylabel("success rate (paper's test)")
    ax.set_ylim(-0.02, 1.02)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    FigureCanvasAgg(fig).print_png(str(folder / "curve.png"))
