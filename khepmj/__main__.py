"""python -m khepmj == the `khepmj` console command."""

from khepmj.cli.main import console

console()
