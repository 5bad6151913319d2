"""`khepmj COMMAND ...` (and `python -m khepmj`): one console command over the subcommands' modules."""

import importlib
import os
import sys

from khepmj.cli.common import run
from khepmj.errors import KhepmjError

# command -> (module under khepmj.cli, what it does); each module has main(argv) -> int
COMMANDS = {
    "evolve": ("evolve", "run one of the methods (the paper's 1-8, 9-12 beyond it) into a run folder"),
    "evaluate": ("evaluate", "success rate of a controller from the paper's 100 test start points"),
    "render": ("render", "off-screen video or grid picture of a controller driving"),
    "view": ("view", "watch a controller drive live in MuJoCo's viewer (needs a display)"),
    "study": ("study", "a grid of methods x seeds on one arena, resumable, with its report"),
    "explain": ("explain", "distil a controller into a decision tree of rules (the [explain] extra)"),
    "import-world": ("import_world", "turn a Khepera Simulator 2.0 .world file into an arena file"),
    "rl": ("rl", "the PPO baseline at equal environment steps (the [rl] extra)"),
    "rl-report": ("rl_report", "the RL comparison's report from its runs"),
    "bench": ("bench", "the evaluator's speed on this machine, as JSON"),
}


def usage() -> str:
    width = max(map(len, COMMANDS))
    lines = ["usage: khepmj COMMAND [options]   (khepmj COMMAND --help for each command's options)", "",
             "commands:"]
    lines += [f"  {name:<{width}}  {what}" for name, (_, what) in COMMANDS.items()]
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or argv[0] in ("-h", "--help"):
        # `khepmj` alone is a request for help, as --help is (as pip's or cargo's): the commands, exit 0;
        # it changes nothing, so there is no mistake for an error line to name
        print(usage())
        return 0
    if argv[0] == "--version":
        from khepmj import __version__

        print(f"khepmj {__version__}")
        return 0
    name, rest = argv[0], argv[1:]
    if name not in COMMANDS:
        raise KhepmjError(f"unknown command {name!r} (accepted: {', '.join(COMMANDS)})")
    check_mujoco_loads()
    module = importlib.import_module(f"khepmj.cli.{COMMANDS[name][0]}")
    return module.main(rest)


def check_mujoco_loads() -> None:
    """MuJoCo and dm_control load the OpenGL back end MUJOCO_GL names when imported: a bad name or a missing
    library fails there, before any command could say so; say it in one line."""
    import warnings

    from khepmj.viz.gl import DEBIAN_PACKAGES  # imports no MuJoCo

    hint = "on Debian/Ubuntu apt-get install " + "; ".join(f"{p} for {b}" for b, p in DEBIAN_PACKAGES.items())
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # GLFW's "no DISPLAY": off-screen rendering needs none
            import mujoco  # noqa: F401
            from dm_control import mjcf  # noqa: F401
    except (ImportError, AttributeError, RuntimeError, OSError) as exc:
        detail = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
        raise KhepmjError(f"MUJOCO_GL={os.environ.get('MUJOCO_GL', '')}: mujoco cannot load this OpenGL back end "
                          f"({detail}); {hint}, or unset MUJOCO_GL to let khepmj choose") from None


def console() -> None:
    """The `khepmj` console script."""
    run(main)


def script(name: str) -> None:
    """scripts/NAME.py: the same as `khepmj NAME`, for the design card's commands."""
    run(lambda: main([name, *sys.argv[1:]]))
