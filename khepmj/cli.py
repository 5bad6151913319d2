"""What every command line shares: one clear line and exit code 2 for a user's mistake."""

import os
import sys

from khepmj.errors import KhepmjError

# MuJoCo's GLFW import warns about a missing display on every headless machine
os.environ.setdefault("PYGLFW_PREVIEW", "1")


def run(main) -> None:
    """Call main(); a KhepmjError becomes `error: ...` on stderr and exit status 2."""
    try:
        code = main()
    except KhepmjError as exc:
        print(f"error: {exc}", file=sys.stderr)
        sys.exit(2)
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        sys.exit(130)
    except BrokenPipeError:  # output piped into head and the like
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        sys.exit(0)
    sys.exit(code or 0)
