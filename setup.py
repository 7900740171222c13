"""Build hook of the wheel: ship the robot descriptions of ``models/`` inside the package.

Everything else is configured in pyproject.toml. The repository keeps ``models/<robot>/`` at its top
level (robot.yaml, the generated MJCF, README and licence); a wheel holds only packages, so the build
copies each robot folder's files into ``wpgen/_data/models/<robot>/`` of the built package, where
``wpgen.robot.MODELS_DIR`` finds them once installed. ``models/<robot>/assets/`` (links to the meshes,
made by ``wpgen models assets``) is never shipped: wpgen finds the meshes in the installed icub-models.
An editable install (``make install``) copies nothing and reads ``models/`` of the checkout.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from setuptools import setup
from setuptools.command.build_py import build_py

MODELS = Path(__file__).resolve().parent / "models"
PACKAGED_MODELS = Path("wpgen") / "_data" / "models"
ROBOT_FILES = ("robot.yaml", "*.xml", "README.md", "LICENSE")
"""What a robot folder ships (glob patterns); keep in sync with MANIFEST.in (the sdist)."""


def robot_files() -> list[Path]:
    """The files of every robot folder to ship, relative to ``models/``."""
    found: set[Path] = set()
    for robot in sorted(p for p in MODELS.iterdir() if (p / "robot.yaml").is_file()):
        for pattern in ROBOT_FILES:
            found.update(p.relative_to(MODELS) for p in robot.glob(pattern) if p.is_file())
    return sorted(found)


class BuildPyWithModels(build_py):
    """``build_py`` that also copies ``models/<robot>/`` files into ``wpgen/_data/models/<robot>/``."""

    def run(self) -> None:
        super().run()
        if getattr(self, "editable_mode", False):
            return  # the editable install reads models/ of the checkout
        packaged = Path(self.build_lib) / PACKAGED_MODELS
        shutil.rmtree(packaged, ignore_errors=True)  # no robot of an earlier build left in build/lib
        for relative in robot_files():
            target = packaged / relative
            target.parent.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(MODELS / relative, target)

    def get_outputs(self, include_bytecode: bool = True) -> list[str]:
        outputs = list(super().get_outputs(include_bytecode))
        if not getattr(self, "editable_mode", False):
            outputs += [str(Path(self.build_lib) / PACKAGED_MODELS / r) for r in robot_files()]
        return outputs


setup(cmdclass={"build_py": BuildPyWithModels})
