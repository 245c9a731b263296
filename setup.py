"""Build hook: ship the validation cases inside the package.

The top-level ``validation/`` folder is the one source of the cases; a built package (``pip
install .``, a wheel) carries a copy of its ``*.toml`` files in ``icaro/data/cases/``, where
``icaro.validation.cases.default_cases_dir`` finds them when icaro runs outside a checkout.
Everything else about the package is in pyproject.toml.
"""

from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py


class BuildPyWithCases(build_py):
    def run(self) -> None:
        super().run()
        target = Path(self.build_lib) / "icaro" / "data" / "cases"
        self.mkpath(str(target))
        for case in sorted((Path(__file__).resolve().parent / "validation").glob("*.toml")):
            self.copy_file(str(case), str(target / case.name))


setup(cmdclass={"build_py": BuildPyWithCases})
