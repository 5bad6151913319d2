"""The tables docs/REPRODUCTION.md leads with, written from the studies' methods.csv and claims.csv, so
that the page a reader opens first says what the committed cells say and nothing staler.

A table sits between two marker lines naming its kind and its study:
    <!-- lead table: studies/paper -->      (the methods: runs, mean success and its interval)
    <!-- lead claims: studies/paper -->     (the paper's claims that have runs on both sides, judged)
    ...
    <!-- end of lead table -->
`updated` replaces what is between them and leaves every other line of the page as it was.
"""

import csv
import re
from pathlib import Path

from khepmj.errors import KhepmjError
from khepmj.study.folder import load_definition, on_calibrated_layout
from khepmj.study.paper_results import NAMES, PAPER
from khepmj.study.report import BEYOND, CLAIMS

BEGIN = re.compile(r"^<!-- lead (table|claims): (\S+) -->$")
END = "<!-- end of lead table -->"
# where the paper's number is no test of ours: the default layout was chosen for these two to land near it
# (on any other layout, e.g. arena/open.xml, they are as much a test as the rest)
NOT_A_TEST = {1: "the layout was chosen on methods 1 and 2", 2: "the layout was chosen on methods 1 and 2"}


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


def claims_table(claims_csv: Path) -> list:
    """The lead claims table's lines for one study: a row per claim of its claims.csv that has runs on both
    sides (the rest are "not run" there), in report.md's words and numbers, rounded for reading."""
    texts = [c[0] for c in CLAIMS + BEYOND]
    out = ["| # | claim | runs | effect [95 % CI] | p (one-sided) | verdict |", "|---|---|---|---|---|---|"]
    with open(claims_csv, newline="") as f:
        for r in csv.DictReader(f):
            if r["verdict"] == "not run":
                continue
            k, digits = int(r["claim"]), 2 if r["measure"] == "sharp_drops" else 1
            effect = (f"{float(r['effect']):+.{digits}f} {UNITS[r['measure']]} "
                      f"[{float(r['ci_low']):+.{digits}f}, {float(r['ci_high']):+.{digits}f}]")
            out.append(f"| {k} | {texts[k - 1]}: {r['first']} {r['sense']} {r['second']} | {r['runs']} | {effect} "
                       f"| {float(r['p_one_sided']):.3f} | {r['verdict']} |")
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
        if end is None:
            raise KhepmjError(f"{page}: the lead {begin[1]} of {begin[2]} has no '{END}' line after it")
        kind, study = begin[1], begin[2]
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
