"""The RL comparison's report: PPO beside methods 2 and 8 at 5M and 20M environment steps (issue 19).

    khepmj rl-report studies/rl

Reads the folder's finished PPO runs (ppo-*/result.json) and replayed evolution runs
(m*-s*/steps.json), as research/rl_study.sh leaves them, and writes report.md, summary.csv and
curve.png there. Needs no PyTorch.
"""


from pathlib import Path

from khepmj.cli.common import parser as cli_parser


def main(argv=None):
    p = cli_parser("rl-report", __doc__)
    p.add_argument("folder", type=Path, nargs="?", default=Path("studies/rl"), help="default: studies/rl")
    args = p.parse_args(argv)
    from khepmj.rl.report import write_report

    print(write_report(args.folder))
    return 0

