"""The tables docs/REPRODUCTION.md leads with, written from the studies' methods.csv, so that the page a
reader opens first says what the committed cells say and nothing staler.

A table sits between two marker lines naming its study:
    <!-- lead table: studies/paper -->
    ...
    <!-- end of lead table -->
`updated` replaces what is between them and leaves every other line of the page as it was.
"""

import csv
import re
from pathlib import Path

from khepmj.errors import KhepmjError
from khepmj.paper_results import NAMES, PAPER
from khepmj.study_folder import load_definition, on_calibrated_layout

BEGIN = re.compile(r"^<!-- lead table: (\S+) -->$")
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


def updated(page: Path, root: Path) -> str:
    """The text of `page` with every lead table written from `root`/<study>/methods.csv."""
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
            raise KhepmjError(f"{page}: the lead table of {begin[1]} has no '{END}' line after it")
        methods = root / begin[1] / "methods.csv"
        if not methods.is_file():
            raise KhepmjError(f"{page}: lead table of {begin[1]}: {methods} does not exist (run "
                              f"`python scripts/study.py --report {begin[1]}` first)")
        out += table(methods, on_calibrated_layout(load_definition(root / begin[1])))
        i = end
    return "\n".join(out)


def rewrite(page: Path, root: Path) -> bool:
    """Write `updated` over `page`; True if the page changed."""
    text = updated(page, root)
    if text == page.read_text():
        return False
    page.write_text(text)
    return True
