"""Many runs: a grid of methods x seeds on one arena, each cell a run folder with its success rate.

    khepmj study --methods 1-8 --seeds 0-9 --arena open --out studies/open
    khepmj study --out studies/open            # resume (or the same command again)
    khepmj study --report studies/open         # rewrite report.md, summary.csv, figures
"""


from pathlib import Path

from khepmj.cli.common import parser as cli_parser


def parse(argv=None):
    p = cli_parser("study", __doc__)
    p.add_argument("--out", type=Path, help="the study folder, e.g. studies/NAME (new, empty, or a study)")
    p.add_argument("--report", type=Path, metavar="DIR", help="only write the report of the study DIR")
    p.add_argument("--methods", help="1-12, e.g. 1-8, 2,5,8 or 11-12 (new study: 1-8; existing: its own)")
    p.add_argument("--seeds", help="e.g. 0-9 or 0,3 (new study: 0-9; existing: its own)")
    p.add_argument("--arena", help="arena file or name (default arena/paper.xml)")
    p.add_argument("--config", type=Path, help="a study file holding these keys (methods, seeds, arena, preset, "
                   "generations, set, test_trials, test_seed, threads, backend, ray_address); flags override it")
    p.add_argument("--preset", help="quick: 8 generations, 30 robots, 8 patterns, 400 steps; "
                                    "demo: the paper's sizes on the planar robot, with videos")
    p.add_argument("--generations", type=int, help="default: the config's (100 in configs/base.yaml)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a run's config key, as for khepmj evolve (repeatable)")
    p.add_argument("--test-trials", type=int, help="trials from each of the 100 test points (paper and default: 10)")
    p.add_argument("--threads", type=int, help="cores to use (default all)")
    p.add_argument("--backend", choices=["local", "ray"], help="default: the config's run.backend, local")
    p.add_argument("--ray-address", help="auto or HOST:PORT of a running Ray cluster")
    p.add_argument("--no-progress", action="store_true", help="no progress bar or lines on stderr")
    return p.parse_args(argv)


def main(argv=None):
    args = parse(argv)
    from khepmj.errors import KhepmjError

    if args.report is not None:
        if args.out is not None:
            raise KhepmjError("--report DIR writes a report only: give it without --out")
        from khepmj.study.report import write_report

        print(write_report(args.report))
        return 0
    if args.out is None:
        raise KhepmjError("--out is needed: the study folder, e.g. --out studies/NAME (or --report DIR)")
    from khepmj.study import grid as study

    opts = study.Options(args.out, args.methods, args.seeds, args.arena, list(args.set), args.preset,
                         args.generations, args.test_trials, args.config, args.threads, args.backend,
                         args.ray_address, progress=not args.no_progress)
    return study.run(opts)

