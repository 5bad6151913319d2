#!/usr/bin/env python3
"""The RL comparison's report: PPO beside methods 2 and 8 at 5M and 20M environment steps (issue 19).

    python scripts/rl_report.py studies/rl

Reads the folder's finished PPO runs (ppo-*/result.json) and replayed evolution runs
(m*-s*/steps.json), as scripts/rl_study.sh leaves them, and writes report.md, summary.csv and
curve.png there. Needs no PyTorch.
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from khepmj.cli.common import run  # noqa: E402


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("folder", type=Path, nargs="?", default=Path("studies/rl"), help="default: studies/rl")
    args = p.parse_args(argv)
    from khepmj.rl.report import write_report

    print(write_report(args.folder))
    return 0


if __name__ == "__main__":
    run(main)
