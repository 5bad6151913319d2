#!/usr/bin/env python3
"""Watch a controller drive, live, in MuJoCo's viewer: `khepmj view` (khepmj/cli/view.py)."""

import sys

try:
    from khepmj.cli.view import main
except ImportError:
    print("khepmj is not installed: pip install -e . (from the checkout)", file=sys.stderr)
    sys.exit(2)

sys.exit(main())
