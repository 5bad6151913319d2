"""The wheel carries models/, arena/ and configs/ (kept at the repository root, the design card's folders)
as khepmj/_data/, where khepmj.resources finds them; everything else is in pyproject.toml."""

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

ROOT = Path(__file__).resolve().parent
DATA = ("models", "arena", "configs")


class BuildWithData(build_py):
    def run(self):
        super().run()
        if self.editable_mode:  # an editable install reads them where they are
            return
        target = Path(self.build_lib) / "khepmj" / "_data"
        for name in DATA:
            if (target / name).exists():
                shutil.rmtree(target / name)
            shutil.copytree(ROOT / name, target / name)


setup(cmdclass={"build_py": BuildWithData})
