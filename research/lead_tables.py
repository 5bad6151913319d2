#!/usr/bin/env python3
"""The tables docs/REPRODUCTION.md leads with, written from the studies' methods.csv and claims.csv, so
that the page a reader opens first says what the committed cells say and nothing staler. Docs upkeep, not
part of the installed package; research/commit_study_cells.sh runs it after writing the studies' reports.

    python3 research/lead_tables.py            # rewrite the tables
    python3 research/lead_tables.py --check    # exit 1 if the page is behind the studies, changing nothing

A table sits between two marker lines naming its kind and its study (studies, for the layouts):
    <!-- lead table: studies/paper -->      (the methods: runs, mean success and its interval)
    <!-- lead claims: studies/paper -->     (the paper's claims that have runs on both sides, judged)
    <!-- lead layouts: studies/paper studies/open studies/ks-lamp -->   (every claim on each layout)
    <!-- lead cost: studies/paper studies/calibration/* -->   (cells and their wall time; * : a row for all)
    ...
    <!-- end of lead table -->
`updated` replaces what is between them and leaves every other line of the page as it was.
"""

import csv
import re
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
if str(ROOT) not in sys.path:  # run as a script, research/ is first on the path, not the checkout
    sys.path.insert(0, str(ROOT))

from khepmj.cli.common import Parser, run  # noqa: E402  (first: it quietens the headless GLFW warning)
from khepmj.errors import KhepmjError  # noqa: E402
from khepmj.study.folder import cell_name, load_definition, on_calibrated_layout, read_json  # noqa: E402
from khepmj.study.paper_results import NAMES, PAPER  # noqa: E402
from khepmj.study.report import BEYOND, CLAIMS, holm_test  # noqa: E402

BEGIN = re.compile(r"^<!-- lead (table|claims|layouts|cost): (\S+(?: \S+)*) -->$")
END = "<!-- end of lead table -->"
# where the paper's number is no test of ours: the default layout was chosen for these two to land near it
# (on any other layout, e.g. arena/open.xml, they are as much a test as the rest)
NOT_A_TEST = {1: "the layout was chosen on methods 1 and 2", 2: "the layout was chosen on methods 1 and 2"}
TEXTS = [c[0] for c in CLAIMS + BEYOND]


def table(methods_csv: Path, calibrated: bool) -> list:
    """The lead table's lines for one study: a row per method of its methods.csv (`calibrated`: on the
    layout chosen on methods 1 and 2, whose paper numbers it then marks as no test)."""
    out = ["| method | runs | mean success % [95 % CI] | best, worst % | paper: mean (best) % |",
           "|---|---|---|---|---|"]
    with open(methods_csv, newline="") as f:
        for r in csv.DictReader(f):
            m, runs = int(r["method"]), int(r["runs"])
            mean = 100 * float(r["mean_success"])
            spread = (f" [{100 * float(r['ci_low']):.1f}, {100 * float(r['ci_high']):.1f}]",
                      f"{100 * float(r['best']):.1f}, {100 * float(r['worst']):.1f}") if runs > 1 else ("", "")
            if m in PAPER:
                note = f": {NOT_A_TEST[m]}" if calibrated and m in NOT_A_TEST else ""
                paper = f"{PAPER[m][0]:.1f} ({PAPER[m][1]}){note}"
            else:
                paper = "not in our copy" if m <= 8 else "beyond the paper"
            out.append(f"| {m} {NAMES[m]} | {runs} | {mean:.1f}{spread[0]} | {spread[1]} | {paper} |")
    return out


UNITS = {"success": "points", "sharp_drops": "sharp drops a run", "nn_distance_mm": "mm"}
HOLM_COLUMNS = ("p_reverse", "holm_adjusted_p", "holm_survives")


def read_claims(claims_csv: Path) -> list:
    """claims.csv's rows, refused in one line where they predate the Holm-Bonferroni columns."""
    with open(claims_csv, newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and any(c not in rows[0] for c in HOLM_COLUMNS):
        raise KhepmjError(f"{claims_csv}: no {'/'.join(HOLM_COLUMNS)} columns (an older report); rewrite it with "
                          f"`python scripts/study.py --report {claims_csv.parent}`")
    return rows


def _digits(r: dict) -> int:
    return 2 if r["measure"] == "sharp_drops" else 1


def _effect(r: dict, units: bool = True) -> str:
    d = _digits(r)
    unit = f" {UNITS[r['measure']]}" if units else ""
    return f"{float(r['effect']):+.{d}f}{unit} [{float(r['ci_low']):+.{d}f}, {float(r['ci_high']):+.{d}f}]"


def _p(p: float) -> str:
    return f"{p:.4f}" if p < 0.01 else f"{p:.3f}"


def _holm(r: dict) -> str:
    adjusted = _p(float(r["holm_adjusted_p"]))
    return adjusted + {"yes": ", survives", "no": ", does not survive", "": ""}[r["holm_survives"]]


def claims_table(claims_csv: Path) -> list:
    """The lead claims table's lines for one study: a row per claim of its claims.csv that has runs on both
    sides (the rest are "not run" there), in report.md's words and numbers, rounded for reading."""
    rows = [r for r in read_claims(claims_csv) if r["verdict"] != "not run"]
    out = [f"| # | claim | runs | effect [95 % CI] | p (one-sided) | verdict | Holm (m = {len(rows)}): adjusted p |",
           "|---|---|---|---|---|---|---|"]
    for r in rows:
        k = int(r["claim"])
        out.append(f"| {k} | {TEXTS[k - 1]}: {r['first']} {r['sense']} {r['second']} | {r['runs']} | {_effect(r)} "
                   f"| {float(r['p_one_sided']):.3f} | {r['verdict']} | {_holm(r)} |")
    return out


SHORT = {"confirmed": "confirmed", "refuted": "refuted", "not shown at this number of runs": "not shown"}


def layout_cell(r: dict | None) -> str:
    """One claim on one layout: effect [interval], the p Holm's correction took (its direction), the verdict,
    the adjusted p and whether the verdict survives it; "not run" without runs on both sides."""
    if r is None or r["verdict"] == "not run":
        return "not run"
    p, direction = holm_test({"verdict": r["verdict"], "p": float(r["p_one_sided"]),
                              "p_reverse": float(r["p_reverse"]), "first": r["first"], "second": r["second"]})
    return f"{_effect(r, units=False)}, p {_p(p)} ({direction}), {SHORT[r['verdict']]}; Holm {_holm(r)}"


def across(verdicts: list, names: list) -> str:
    """Whether a claim holds the same way on every layout: robust only with one verdict everywhere, and that
    one a finding (confirmed or refuted)."""
    missing = [n for n, v in zip(names, verdicts) if v in (None, "not run")]
    if missing:
        return "no: not run on " + ", ".join(missing)
    if len(set(verdicts)) > 1:
        return "no: the verdicts differ"
    if verdicts[0] not in ("confirmed", "refuted"):
        return "no: not shown on any"
    return f"**robust**: {verdicts[0]} on all {len(names)}"


def layouts_table(root: Path, studies: list) -> list:
    """The cross-layout table: a row per claim, a column per study (layout), and a line under it naming the
    robust claims. A study that does not exist yet leaves its column "not run"."""
    found = []
    for study in studies:
        source = root / study / "claims.csv"
        if (root / study).is_dir() and not source.is_file():
            raise KhepmjError(f"lead layouts: {source} does not exist (run `python scripts/study.py --report "
                              f"{study}` first)")
        found.append({int(r["claim"]): r for r in read_claims(source)} if source.is_file() else {})
    names = [Path(s).name for s in studies]
    columns = " | ".join(f"{n} (`{s}`)" for n, s in zip(names, studies))
    out = [f"| # | claim (1-{len(CLAIMS)}: the paper's, in its words; {len(CLAIMS) + 1}-{len(CLAIMS) + len(BEYOND)}: "
           f"beyond it) | {columns} | on all {len(studies)} "
           "layouts |", "|---|---|" + "---|" * (len(studies) + 1)]
    robust, everywhere = [], 0
    for k, (text, measure, first, second, sense) in enumerate(CLAIMS + BEYOND, 1):
        rows = [f.get(k) for f in found]
        verdicts = [r["verdict"] if r else None for r in rows]
        verdict = across(verdicts, names)
        everywhere += "not run on" not in verdict
        if verdict.startswith("**robust**"):
            robust.append(f"{k} ({verdicts[0]})")
        out.append(f"| {k} | {text}: {first} {sense} {second} ({UNITS[measure]}) | "
                   + " | ".join(layout_cell(r) for r in rows) + f" | {verdict} |")
    out += ["", f"Robust (one verdict, confirmed or refuted, on all {len(studies)} layouts): "
            + (", ".join(robust) if robust else "none")
            + f". Judged on all {len(studies)}: {everywhere} of the {len(CLAIMS + BEYOND)} claims."]
    return out


def cost_table(root: Path, studies: list) -> list:
    """What the studies cost: a row per study (a name with * : one row for every study it matches) with its
    cells, the sum of their `wall_seconds` in summary.csv (every generation of every run, as timed on
    whatever machine ran it) and of their success tests' `test_wall_seconds` (each cell's success.json),
    and the total."""
    out = ["| study | cells | evolution (h) | success tests (h) |", "|---|---|---|---|"]
    totals = np.zeros(3)
    for name in studies:
        folders = sorted(f for f in root.glob(name) if f.is_dir()) if "*" in name else [root / name]
        sums = np.zeros(3)  # cells, seconds of evolution, seconds of success tests
        for folder in folders:
            summary = folder / "summary.csv"
            if not summary.is_file():
                raise KhepmjError(f"lead cost: {summary} does not exist (run "
                                  f"`python scripts/study.py --report {folder.relative_to(root)}` first)")
            with open(summary, newline="") as f:
                for r in csv.DictReader(f):
                    success = folder / cell_name(r["method"], r["seed"]) / "success.json"
                    test = read_json(success).get("test_wall_seconds", 0.0) if success.is_file() else 0.0
                    sums += (1, float(r["wall_seconds"]), test)
        label = f"{name} ({len(folders)} studies)" if "*" in name else name
        out.append(f"| {label} | {sums[0]:.0f} | {sums[1] / 3600:.1f} | {sums[2] / 3600:.1f} |")
        totals += sums
    out.append(f"| all | {totals[0]:.0f} | {totals[1] / 3600:.1f} | {totals[2] / 3600:.1f} |")
    return out


def updated(page: Path, root: Path) -> str:
    """The text of `page` with every lead table written from `root`/<study>/methods.csv or claims.csv."""
    lines = page.read_text().split("\n")
    out, i = [], 0
    while i < len(lines):
        out.append(lines[i])
        begin = BEGIN.match(lines[i])
        i += 1
        if not begin:
            continue
        end = next((j for j in range(i, len(lines)) if lines[j] == END), None)
        kind, studies = begin[1], begin[2].split(" ")
        if end is None:
            raise KhepmjError(f"{page}: the lead {kind} of {begin[2]} has no '{END}' line after it")
        if kind in ("layouts", "cost"):
            out += (layouts_table if kind == "layouts" else cost_table)(root, studies)
            i = end
            continue
        if len(studies) > 1:
            raise KhepmjError(f"{page}: a lead {kind} names one study, not {len(studies)} ({begin[2]})")
        study = studies[0]
        source = root / study / ("methods.csv" if kind == "table" else "claims.csv")
        if not source.is_file():
            raise KhepmjError(f"{page}: lead {kind} of {study}: {source} does not exist (run "
                              f"`python scripts/study.py --report {study}` first)")
        out += (table(source, on_calibrated_layout(load_definition(root / study))) if kind == "table"
                else claims_table(source))
        i = end
    return "\n".join(out)


def rewrite(page: Path, root: Path) -> bool:
    """Write `updated` over `page`; True if the page changed."""
    text = updated(page, root)
    if text == page.read_text():
        return False
    page.write_text(text)
    return True


def main(argv=None):
    p = Parser(description=__doc__)
    p.add_argument("--page", type=Path, default=ROOT / "docs/REPRODUCTION.md")
    p.add_argument("--check", action="store_true", help="only say whether the page is up to date")
    args = p.parse_args(argv)
    if not args.check:
        print(f"{args.page}: {'rewritten' if rewrite(args.page, ROOT) else 'up to date'}")
        return 0
    stale = updated(args.page, ROOT) != args.page.read_text()
    print(f"{args.page}: {'behind the studies (run research/lead_tables.py)' if stale else 'up to date'}")
    return 1 if stale else 0


if __name__ == "__main__":
    run(main)
