"""A study's report from its cells' files alone: summary.csv, methods.csv, claims.csv, report.md, figures.

Nothing in report.md depends on when or where it was written (no timestamps, no absolute
paths, fixed float formats, seeded bootstraps): `--report` rewrites it byte for byte.
Cells simulated by different code (different fingerprints) never share a table.
"""

import csv
import io
import math
from pathlib import Path

import numpy as np

from khepmj.errors import KhepmjError
from khepmj.evolution.patterns import distances_mm, pairwise_mm
from khepmj.evolution.runs import RunDir, atomic_write
from khepmj.study import stats
from khepmj.study.folder import (
    CELL,
    STUDY,
    SUCCESS,
    finished_cells,
    load_definition,
    on_calibrated_layout,
    read_json,
    start_point_shares,
)
from khepmj.study.paper_results import NAMES, PAPER

SHARP_DROP = 0.2  # a generation whose population mean fitness falls more than 20 % below the previous one
SUMMARY_COLUMNS = ("method", "seed", "success_rate", "generations", "evaluations", "wall_seconds", "sharp_drops",
                   "nn_distance_mm", "best_fitness", "fingerprint")
# the paper's Tables 1 and 2 (success rates in %); its Table 3 (methods 6-8) is not in our copy
# (claim, measure, first, second, sense): the paper says measure(first) > or >= measure(second)
CLAIMS = (
    ("method 3 is below method 2 (co-evolution alone does not beat the GA with random starts)", "success", 2, 3, ">"),
    ("fitness sharing helps the standard co-evolution", "success", 4, 3, ">"),
    ("fitness sharing helps the modified co-evolution", "success", 7, 6, ">"),
    ("inter-generation fitness helps (standard)", "success", 5, 4, ">="),
    ("inter-generation fitness helps (modified)", "success", 8, 7, ">="),
    ("inter-generation fitness stabilises the run: fewer sharp drops (standard)", "sharp_drops", 4, 5, ">"),
    ("inter-generation fitness stabilises the run: fewer sharp drops (modified)", "sharp_drops", 7, 8, ">"),
    ("the modified co-evolution is at least as good as the standard one", "success", 6, 3, ">="),
    ("the modified co-evolution is at least as good as the standard one (+ sharing)", "success", 7, 4, ">="),
    ("the modified co-evolution is at least as good as the standard one (+ sharing, + inter-generation)",
     "success", 8, 5, ">="),
    ("fitness sharing spreads the patterns (standard)", "nn_distance_mm", 4, 3, ">"),
    ("fitness sharing spreads the patterns (modified)", "nn_distance_mm", 7, 6, ">"),
)
# beyond the paper (issue 13, docs/MODEL.md): methods 9 and 10 against the paper's best, in the same form,
# numbered after the paper's claims in claims.csv
BEYOND = (
    ("method 9 (the modified co-evolution with competitive sharing and a hall of fame) beats method 8", "success",
     9, 8, ">"),
    ("method 10 (the standard co-evolution with competitive sharing and a hall of fame) beats method 8", "success",
     10, 8, ">"),
    # issue 49 (docs/MODEL.md "The robots' optimiser"): the robots bred by CMA-ES instead of the paper's GA
    ("method 11 (the modified co-evolution with sharing and inter-generation fitness, and CMA-ES robots) beats "
     "method 8", "success", 11, 8, ">"),
    ("method 12 (a new random start each generation, and CMA-ES robots) beats method 2", "success", 12, 2, ">"),
    ("co-evolved patterns still pay with CMA-ES robots: method 11 beats method 12", "success", 11, 12, ">"),
)
HOLM_ALPHA = 0.05  # the family's error rate: the level each claim is judged at on its own
TARGET_PERCENT = 90.0  # issue 13's target for the mean success of methods 9 and 10 (the paper's best mean: 68.5)
MEASURES = {"success": "success rate (%)", "sharp_drops": "sharp drops per run",
            "nn_distance_mm": "nearest-neighbour distance of the last patterns (mm)"}


def sharp_drops(mean_fitness: np.ndarray) -> int:
    prev, cur = mean_fitness[:-1], mean_fitness[1:]
    return int((cur < prev - SHARP_DROP * np.abs(prev)).sum())


def nearest_neighbour_mm(patterns: np.ndarray) -> float:
    """Mean distance from each pattern to its nearest other one (NaN for fewer than two)."""
    if len(patterns) < 2:
        return math.nan
    d = pairwise_mm(patterns[:, :2])
    np.fill_diagonal(d, np.inf)
    return float(d.min(axis=1).mean())


def load_cells(root: Path) -> list:
    cells = []
    for method, seed, path in finished_cells(root):
        run = RunDir(path)
        log = run.log()
        last = [r for r in run.patterns() if log and int(r["generation"]) == int(log[-1]["generation"])]
        pats = np.array([[float(r["x_mm"]), float(r["y_mm"]), float(r["heading"])] for r in last]).reshape(-1, 3)
        prov = read_json(path / CELL) if (path / CELL).is_file() else {}
        success = read_json(path / SUCCESS)
        cells.append({
            "method": method, "seed": seed, "name": path.name,
            "success_rate": float(success["success_rate"]),
            # the test's start points and how many of its trials reached the goal from each
            "points": np.asarray(success.get("points", []), dtype=float).reshape(-1, 3),
            "per_point": np.asarray(success.get("per_point", []), dtype=float),
            "test_trials": int(success.get("trials", 0)),
            "generations": len(log),
            "evaluations": sum(int(r["evaluations"]) for r in log),
            # the most any generation ran (methods 9-10 grow as their archive fills)
            "evaluations_per_generation": max(int(r["evaluations"]) for r in log) if log else 0,
            "wall_seconds": sum(float(r["wall_seconds"]) for r in log),
            "mean_fitness": np.array([float(r["mean_fitness"]) for r in log]),
            "best_series": np.array([float(r["best_fitness"]) for r in log]),
            "best_fitness": float(log[-1]["best_fitness"]) if log else math.nan,
            "patterns": pats, "nn_distance_mm": nearest_neighbour_mm(pats),
            "fingerprint": prov.get("fingerprint"), "git_commit": prov.get("git_commit"),
            "khepmj": prov.get("khepmj"), "mujoco": prov.get("mujoco"), "loop": prov.get("loop"),
        })
        cells[-1]["sharp_drops"] = sharp_drops(cells[-1]["mean_fitness"])
    return cells


def check_fingerprints(cells: list) -> None:
    groups = {}
    for c in cells:
        groups.setdefault(c["fingerprint"], []).append(c["name"])
    if len(groups) > 1:
        parts = "; ".join(f"fingerprint {fp}: {', '.join(names)}" for fp, names in sorted(groups.items(), key=str))
        raise KhepmjError(f"cells simulated differently cannot share a table ({parts}); "
                          "rerun the odd cells with one checkout, or report them as separate studies")


def _f(v, digits: int) -> str:
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return ""
    text = f"{v:.{digits}f}"
    return text.lstrip("-") if float(text) == 0 else text  # no "-0.00"


def _csv(header, rows) -> bytes:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue().encode()


def method_rows(cells: list) -> list:
    rows = []
    for m in sorted({c["method"] for c in cells}):
        mine = [c for c in cells if c["method"] == m]
        rates = [c["success_rate"] for c in mine]
        mean, lo, hi = stats.bootstrap_mean(rates, key=(m,))
        rows.append({"method": m, "runs": len(mine), "mean": mean, "ci_low": lo, "ci_high": hi,
                     "best": max(rates), "worst": min(rates),
                     "mean_wall_seconds": sum(c["wall_seconds"] for c in mine) / len(mine),
                     "evaluations_per_generation": mine[0]["evaluations_per_generation"]})
    return rows


def claim_rows(cells: list) -> list:
    """The paper's claims, then the BEYOND ones, each judged by the same rank test and intervals."""
    rows = []
    for k, (text, measure, first, second, sense) in enumerate(CLAIMS + BEYOND, 1):
        scale = 100.0 if measure == "success" else 1.0
        key = "success_rate" if measure == "success" else measure
        x = [scale * c[key] for c in cells if c["method"] == first and not math.isnan(c[key])]
        y = [scale * c[key] for c in cells if c["method"] == second and not math.isnan(c[key])]
        row = {"claim": k, "text": text, "measure": measure, "first": first, "second": second, "sense": sense,
               "runs": f"{len(x)} / {len(y)}", "effect": None, "ci_low": None, "ci_high": None, "p": None,
               "p_reverse": None, "detectable": None}
        if not x or not y:
            row["verdict"] = "not run"
        else:
            effect, lo, hi = stats.bootstrap_difference(x, y, key=(100 + k,))
            p = stats.mann_whitney_greater(x, y)[1]
            p_reverse = stats.mann_whitney_greater(y, x)[1]
            # sharp drops are small counts with ties and outliers: no normal model of their spread
            detectable = stats.detectable_difference(x, y) if measure != "sharp_drops" else None
            row.update(effect=effect, ci_low=lo, ci_high=hi, p=p, p_reverse=p_reverse, detectable=detectable)
            row["verdict"] = ("confirmed" if lo > 0 and p < 0.05 else
                              "refuted" if hi < 0 and p_reverse < 0.05 else "not shown at this number of runs")
        if first >= 6 and second <= 5 and measure == "success":
            ev = {m: [c["evaluations_per_generation"] for c in cells if c["method"] == m] for m in (first, second)}
            if ev[first] and ev[second] and ev[second][0]:
                row["text"] += f", at {100 * ev[first][0] / ev[second][0]:.0f} % of the evaluations"
        rows.append(row)
    _holm(rows)
    return rows


def holm_test(row: dict) -> tuple[float, str]:
    """The p a judged claim brings to Holm's correction and its direction ("3 > 2"): the one-sided p of the
    direction its verdict names (the claimed one if confirmed, the opposite if refuted); for "not shown", the
    smaller of the two."""
    claimed = row["verdict"] == "confirmed" or (row["verdict"] != "refuted" and row["p"] <= row["p_reverse"])
    if claimed:
        return row["p"], f"{row['first']} > {row['second']}"
    return row["p_reverse"], f"{row['second']} > {row['first']}"


def _holm(rows: list) -> None:
    """Holm-Bonferroni over the study's family, the claims judged in it (runs on both sides): each row gets
    its adjusted p and whether its verdict survives ("" where it has none to survive: not shown, not run)."""
    judged = [r for r in rows if r["verdict"] != "not run"]
    adjusted, survives = stats.holm([holm_test(r)[0] for r in judged], HOLM_ALPHA)
    for r in rows:
        r.update(holm_m=len(judged), holm_adjusted=None, holm_survives="")
    for r, a, s in zip(judged, adjusted, survives):
        r["holm_adjusted"] = a
        if r["verdict"] in ("confirmed", "refuted"):
            r["holm_survives"] = "yes" if s else "no"


def write_report(root, figures: bool = True) -> Path:
    """Write summary.csv, methods.csv, claims.csv, report.md (and the figures) into the study root."""
    root = Path(root)
    if not (root / STUDY).is_file():
        raise KhepmjError(f"--report {root}: not a study folder (no {STUDY})")
    d = load_definition(root)
    cells = load_cells(root)
    check_fingerprints(cells)
    atomic_write(root / "summary.csv", _csv(SUMMARY_COLUMNS, [
        [c["method"], c["seed"], _f(c["success_rate"], 4), c["generations"], c["evaluations"],
         _f(c["wall_seconds"], 2), c["sharp_drops"], _f(c["nn_distance_mm"], 2), _f(c["best_fitness"], 4),
         c["fingerprint"]] for c in cells]))
    methods = method_rows(cells)
    atomic_write(root / "methods.csv", _csv(
        ("method", "runs", "mean_success", "ci_low", "ci_high", "best", "worst", "mean_wall_seconds",
         "evaluations_per_generation"),
        [[r["method"], r["runs"], _f(r["mean"], 6), _f(r["ci_low"], 6), _f(r["ci_high"], 6), _f(r["best"], 4),
          _f(r["worst"], 4), _f(r["mean_wall_seconds"], 2), r["evaluations_per_generation"]] for r in methods]))
    claims = claim_rows(cells)
    atomic_write(root / "claims.csv", _csv(
        ("claim", "measure", "first", "second", "sense", "runs", "effect", "ci_low", "ci_high", "p_one_sided",
         "p_reverse", "detectable_at_80_power", "verdict", "holm_adjusted_p", "holm_survives"),
        [[r["claim"], r["measure"], r["first"], r["second"], r["sense"], r["runs"], _f(r["effect"], 4),
          _f(r["ci_low"], 4), _f(r["ci_high"], 4), _f(r["p"], 4), _f(r["p_reverse"], 4), _f(r["detectable"], 4),
          r["verdict"], _f(r["holm_adjusted"], 4), r["holm_survives"]]
         for r in claims]))
    pictures = []
    if figures and cells:
        from khepmj.study import figures as study_figures

        pictures = study_figures.write_all(root, d, cells, methods)
    atomic_write(root / "report.md", markdown(root.name, d, cells, methods, claims, pictures).encode())
    return root / "report.md"


def markdown(name: str, d, cells: list, methods: list, claims: list, pictures: list) -> str:
    arena = d.arena if not Path(d.arena).is_absolute() else f"{Path(d.arena).name} (outside the repository)"
    sets = ", ".join(f"{k}={v}" for k, v in d.set.items()) or "none"
    trials = f"{d.test_trials} trial{'s' if d.test_trials > 1 else ''}"
    out = [f"# Study {name}", "",
           "Written by `python scripts/study.py --report <this folder>` (and after every finished cell) from the",
           "cells' files alone: summary.csv (a row per finished cell), methods.csv, claims.csv and this page.", "",
           "## Definition", "",
           f"- methods {_ranges(d.methods)}, seeds {_ranges(d.seeds)}, arena `{arena}`",
           f"- preset {d.preset or 'none'}, generations {d.generations or 'the config default'}, --set {sets}",
           f"- test: the best controller of each run, {trials} x the 100 start points, "
           f"noise seed {d.test_seed}",
           f"- finished cells: {len(cells)} of {len(d.methods) * len(d.seeds)}"]
    if cells:
        commits = sorted({str(c["git_commit"]) for c in cells})
        loops = sorted({str(c["loop"]) for c in cells})
        out.append(f"- simulated by: fingerprint `{cells[0]['fingerprint']}`, khepmj {cells[0]['khepmj']}, "
                   f"mujoco {cells[0]['mujoco']}, {'/'.join(loops)} loop, commit "
                   + ", ".join(c[:12] if c != "None" else "unknown" for c in commits))
    out += ["", "## Success rates (the paper's Tables 1 and 2)", "",
            "Success rate of a run: its best controller's share of goals reached in the test above. Interval: "
            "95 % percentile bootstrap over the runs (10,000 resamples, seeded).", "",
            "| method | runs | mean success % [95 % CI] | best % | worst % | mean wall time of a run | "
            "evaluations per generation | paper: mean % | paper: best % | paper's mean in our interval |",
            "|---|---|---|---|---|---|---|---|---|---|"]
    for r in methods:
        paper = PAPER.get(r["method"])
        if paper:
            inside = ("" if r["runs"] < 2 else  # one run has no interval
                      "yes" if 100 * r["ci_low"] <= paper[0] <= 100 * r["ci_high"] else "no")
            theirs = f"{paper[0]:.1f} | {paper[1]} | {inside} |"
        else:
            none = "not in our copy" if r["method"] <= 8 else "beyond the paper"
            theirs = f"{none} | {none} | |"
        out.append(f"| {r['method']} {NAMES[r['method']]} | {r['runs']} | {100 * r['mean']:.1f} "
                   f"[{100 * r['ci_low']:.1f}, {100 * r['ci_high']:.1f}] | {100 * r['best']:.1f} | "
                   f"{100 * r['worst']:.1f} | {_wall(r['mean_wall_seconds'])} | {r['evaluations_per_generation']:,} | "
                   + theirs)
    ones_and_twos = ("Methods 1 and 2 are not a test of the paper: the default layout was chosen for their means to "
                     "land near its Table 1 (docs/REPRODUCTION.md)." if on_calibrated_layout(d) else
                     "Methods 1 and 2 are a test of the paper here: only the default layout (arena/paper.xml) was "
                     "chosen for their means to land near its Table 1 (docs/REPRODUCTION.md), and this is another.")
    out += ["", "The paper's Table 3 (methods 6-8) is not in our copy of the paper: no numbers to compare with. "
            + ones_and_twos,
            "The paper's runs used its own layout (not available), 100 robots, 20 patterns and 100 or 1,000 "
            "generations.", "", "## The paper's claims", "",
            "Effect: the difference of the means (first minus second) with its 95 % bootstrap interval; p: one-sided "
            "Mann-Whitney U (exact, ties included, up to 10 runs against 10; beyond, normal with tie correction). "
            "Confirmed: the interval excludes 0 "
            "in the claimed direction and p < 0.05; refuted: both hold in the opposite direction. For an "
            "\"at least as good\" claim, \"not shown\" means no significant difference either way. Detectable: the "
            "smallest true difference that this test, on this many runs spread as these are (normally, with their "
            "pooled standard deviation), finds at p < 0.05 four times in five: an effect well below it being "
            "\"not shown\" says little, and for an \"at least as good\" claim it is the largest shortfall that "
            "could go unseen (not given for sharp drops, small counts that no normal model fits; \"none\": no "
            "outcome of so few runs reaches p < 0.05, however large the difference).", "", _holm_text(claims), ""]
    out += _claim_table(claims[:len(CLAIMS)])
    out += ["", f"A sharp drop: a generation whose population mean fitness (log.csv `mean_fitness`) falls more than "
            f"{100 * SHARP_DROP:.0f} % below the previous one's. Nearest-neighbour distance: the mean over the last "
            "generation's patterns (patterns.csv) of the distance to the nearest other pattern."]
    if any(r["method"] in (9, 10) for r in methods):
        out += ["", "## Beyond the paper: methods 9 and 10 (issue 13)", "",
                f"Target: a mean success of at least {TARGET_PERCENT:.0f} % and above method 8 (one-sided rank test, "
                "p < 0.05), at no more evaluations per generation than method 5; judged as the claims above.", "",
                f"| method | runs | mean success % [95 % CI] | mean >= {TARGET_PERCENT:.0f} % | "
                f"interval's low end >= {TARGET_PERCENT:.0f} % | evaluations per generation |",
                "|---|---|---|---|---|---|"]
        most = {r["method"]: r["evaluations_per_generation"] for r in methods}
        for r in methods:
            if r["method"] in (9, 10):
                cost = f"{most[r['method']]:,}" + (f" (method 5: {most[5]:,})" if 5 in most else "")
                out.append(f"| {r['method']} | {r['runs']} | {100 * r['mean']:.1f} [{100 * r['ci_low']:.1f}, "
                           f"{100 * r['ci_high']:.1f}] | {'yes' if 100 * r['mean'] >= TARGET_PERCENT else 'no'} | "
                           f"{'yes' if 100 * r['ci_low'] >= TARGET_PERCENT else 'no'} | {cost} |")
        out += [""] + _claim_table(claims[len(CLAIMS):])
    out += _where_they_fail(methods, cells)
    if pictures:
        out += ["", "## Figures", ""] + [f"![{alt}]({file})" for file, alt in pictures]
    return "\n".join(out) + "\n"


def _where_they_fail(methods: list, cells: list) -> list:
    rows = []
    for r in methods:
        found = start_point_shares(cells, r["method"])
        if found is None:
            continue
        points, shares = found
        mean = shares.mean(axis=0)
        hardest = ", ".join(f"({points[i, 0]:.0f}, {points[i, 1]:.0f}): {100 * mean[i]:.0f} %"
                            for i in np.argsort(mean, kind="stable")[:3])
        co_evolved = [c for c in cells if c["method"] == r["method"]] if r["method"] >= 3 else []
        raw = [near_patterns_gap(c) for c in co_evolved]
        # a run with no other run on its starts has no difficulty to take out: no relative gap
        relative = [near_patterns_gap(c, base) for c in co_evolved if (base := others_mean(cells, c)) is not None]
        gaps = [_mean_gap(raw), _mean_gap(relative)]
        rows.append(f"| {r['method']} | {len(shares)} | {int((shares == 1).all(axis=0).sum())} | "
                    f"{int((shares == 0).all(axis=0).sum())} | {int((mean < 0.5).sum())} | {hardest} | {gaps[0]} | "
                    f"{gaps[1]} |")
    if not rows:
        return []
    return ["", "## Where the runs fail", "",
            "Per method, over its runs' tests: the start points that every run reached in every trial, those that "
            "no run reached in any, those reached in under half of all the method's trials, and the three hardest "
            "(x, y in mm: share of the method's trials reaching the goal). points.png draws every start's share. "
            f"Near the last patterns (the co-evolutions, 3-10): a run's success from the test starts within "
            f"{NEAR_PATTERN_MM:.0f} mm (the test grid's spacing) of its last generation's patterns, minus its success "
            "from the others, in points, the mean over the runs (and in how many runs it is below 0): below 0, the "
            "patterns sit where the run's best controller fails more. Some starts are hard for every controller "
            "(far from the lamp, behind a wall), so the last column takes each start's difficulty out first: a "
            "run's success from each start less the mean success from it of all the study's other runs; below 0 "
            "there, the patterns sit where this run is weak, beyond what the start's difficulty explains.",
            "", "| method | runs | starts always reached | starts never reached | starts reached under half the "
            "time | hardest starts | near the last patterns | the same, less each start's difficulty |",
            "|---|---|---|---|---|---|---|---|"] + rows


NEAR_PATTERN_MM = 100.0


def _mean_gap(gaps: list) -> str:
    """Mean of the runs' gaps in points, and in how many runs it is below 0 ('' with none)."""
    found = [g for g in gaps if g is not None]
    return f"{100 * np.mean(found):+.1f} ({sum(g < 0 for g in found)} of {len(found)})" if found else ""


def others_mean(cells: list, cell: dict) -> np.ndarray | None:
    """Each test start's share of goals reached over all the study's other runs on the same starts."""
    others = [c["per_point"] / c["test_trials"] for c in cells if c is not cell and c["test_trials"] > 0
              and np.array_equal(c["points"], cell["points"])]
    return np.mean(others, axis=0) if others else None


def near_patterns_gap(cell: dict, baseline: np.ndarray | None = None) -> float | None:
    """Share of goals reached from the test starts within NEAR_PATTERN_MM of the cell's last patterns, minus
    the share from the other starts, each start's share less its baseline first if one is given (None without
    patterns, or when all or none are near)."""
    pats = cell["patterns"][:, :2]
    if not len(pats) or not len(cell["per_point"]) or cell["test_trials"] < 1:
        return None
    share = cell["per_point"] / cell["test_trials"] - (0.0 if baseline is None else baseline)
    near = distances_mm(cell["points"][:, :2], pats).min(axis=1) < NEAR_PATTERN_MM
    if near.all() or not near.any():
        return None
    return float(share[near].mean() - share[~near].mean())


def _detectable(v) -> str:
    return "none" if v == math.inf else _f(v, 2)  # 2 runs against 2 can never reach p < 0.05


def _holm_text(claims: list) -> str:
    m = sum(r["verdict"] != "not run" for r in claims)
    if not m:
        return "Holm-Bonferroni: no claim has runs on both sides here, so there is no family to correct."
    return (f"Holm-Bonferroni: the {m} claim{'s' if m > 1 else ''} judged here (those with runs on both sides, in "
            f"every claims table of this page) are one family, corrected together at {HOLM_ALPHA:g}. Each brings one "
            "p: the one-sided p of the direction its verdict names (the claimed direction if confirmed, the "
            "opposite one if refuted; for \"not shown\", the smaller of the two one-sided p's). With the m p's "
            "sorted, p(1) <= ... <= p(m), the claim of rank i survives while p(i) < "
            f"{HOLM_ALPHA:g} / (m - i + 1); the first to fail stops the procedure: it and every claim after it "
            "do not survive. Adjusted p of rank i: the largest of min(1, (m - j + 1) p(j)) over j <= i, below "
            f"{HOLM_ALPHA:g} exactly where the claim survives. A \"not shown\" verdict has nothing to survive (its "
            "adjusted p is given alone), but it counts in m and takes its place in the order.")


def _claim_table(claims: list) -> list:
    m = claims[0]["holm_m"] if claims else 0
    out = ["| # | claim | measure | runs | effect [95 % CI] | p | detectable (80 % power) | verdict | "
           f"Holm-Bonferroni (m = {m}): p entered (its direction), adjusted p, survives |",
           "|---|---|---|---|---|---|---|---|---|"]
    for r in claims:
        effect = ("" if r["effect"] is None else
                  f"{_f(r['effect'], 2)} [{_f(r['ci_low'], 2)}, {_f(r['ci_high'], 2)}]")
        holm = ""
        if r["holm_adjusted"] is not None:
            p, direction = holm_test(r)
            holm = (f"{_f(p, 4)} ({direction}), {_f(r['holm_adjusted'], 4)}"
                    + {"yes": ", survives", "no": ", does not survive", "": ""}[r["holm_survives"]])
        out.append(f"| {r['claim']} | {r['text']}: {r['first']} {r['sense']} {r['second']} | {MEASURES[r['measure']]} "
                   f"| {r['runs']} | {effect} | {_f(r['p'], 4)} | {_detectable(r['detectable'])} | {r['verdict']} "
                   f"| {holm} |")
    return out


def _ranges(values) -> str:
    parts, start = [], None
    for i, v in enumerate(values):
        if start is None:
            start = v
        if i + 1 == len(values) or values[i + 1] != v + 1:
            parts.append(str(v) if v == start else f"{start}-{v}")
            start = None
    return ",".join(parts)


def _wall(seconds: float) -> str:
    return f"{seconds:.1f} s" if seconds < 120 else f"{seconds / 60:.1f} min"
