#!/usr/bin/env python3
"""`khepmj render`, as a script: python scripts/render.py runs/NAME --out best.mp4"""
import sys

try:
    from khepmj.cli.main import script
except ModuleNotFoundError as exc:  # a bare checkout: the package is not installed
    sys.exit(print(f"{exc.name} is not installed: pip install -e . (in the checkout, README)", file=sys.stderr) or 2)
script("render")
