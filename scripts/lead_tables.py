#!/usr/bin/env python3
"""Rewrite the tables docs/REPRODUCTION.md leads with from the studies' methods.csv and claims.csv
(research/lead_tables.py).

    python scripts/lead_tables.py            # rewrite them; research/commit_study_cells.sh runs this
    python scripts/lead_tables.py --check    # exit 1 if the page is behind the studies, changing nothing
"""

import argparse
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from khepmj.cli.common import run  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--page", type=Path, default=ROOT / "docs/REPRODUCTION.md")
    p.add_argument("--check", action="store_true", help="only say whether the page is up to date")
    args = p.parse_args(argv)
    from khepmj.study.lead_tables import rewrite, updated

    if not args.check:
        print(f"{args.page}: {'rewritten' if rewrite(args.page, ROOT) else 'up to date'}")
        return 0
    stale = updated(args.page, ROOT) != args.page.read_text()
    print(f"{args.page}: {'behind the studies (run scripts/lead_tables.py)' if stale else 'up to date'}")
    return 1 if stale else 0


if __name__ == "__main__":
    run(main)
