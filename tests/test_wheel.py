"""The wheel carries what wpgen needs: installed in a fresh venv, it plans, simulates and reports outside the checkout.

The wheel is built (``pip wheel``, build isolation as for ``make install``) from a copy of the files a
source distribution holds, so that nothing of the checkout (``build/``, ``*.egg-info``, ``models/*/assets``)
leaks in. To stay offline and fast the venv gets the dependencies by a ``.pth`` that adds the test
interpreter's site-packages *after* its own; wpgen itself must come from the wheel (checked).

It takes 15-25 s on a 2-core machine (the wheel build about 5 s), so ``make test`` skips it and ``.ci/run``
runs it with ``WPGEN_WHEEL_TEST=1``:

    WPGEN_WHEEL_TEST=1 .venv/bin/python -m pytest tests/test_wheel.py -q
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import sysconfig
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
SOURCES = ("pyproject.toml", "setup.py", "MANIFEST.in", "README.md", "LICENSE", "wpgen", "models")
"""What the build reads (the sdist's content)."""

TINY = """\
name: tiny
description: one short step, the smallest walk that plans, simulates and reports
robot: icub
duration: 5.2
reference: {kind: steps, count: 1, length: 0.05, duration: 1.3, double_support: 0.65}
"""


def run(command: list[str], cwd: Path, env: dict[str, str]) -> subprocess.CompletedProcess:
    result = subprocess.run(command, cwd=cwd, env=env, capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, f"{' '.join(command)} exited {result.returncode}:\n{result.stdout}\n{result.stderr}"
    return result


def venv_paths(venv: Path) -> tuple[Path, Path]:
    """(python, site-packages) of a venv."""
    python = venv / "bin" / "python"
    purelib = subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                             capture_output=True, text=True, check=True).stdout.strip()
    return python, Path(purelib)


pytestmark = pytest.mark.skipif(not os.environ.get("WPGEN_WHEEL_TEST"),
                                reason="wheel build + fresh venv (~20 s): run by .ci/run, or set WPGEN_WHEEL_TEST=1")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    tmp = tmp_path_factory.mktemp("wheel")
    source = tmp / "source"
    source.mkdir()
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", "assets", "_data")
    for name in SOURCES:
        path = REPO / name
        if path.is_dir():
            shutil.copytree(path, source / name, ignore=ignore)
        else:
            shutil.copy2(path, source / name)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--quiet", "-w", str(tmp / "dist"), str(source)], tmp, env)
    (built,) = (tmp / "dist").glob("wpgen-*.whl")
    return built


def test_wheel_plans_simulates_and_reports_outside_the_checkout(wheel: Path, tmp_path: Path) -> None:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["MUJOCO_GL"] = env.get("MUJOCO_GL", "egl")
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", "--without-pip", str(venv)], tmp_path, env)
    python, site_packages = venv_paths(venv)
    run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index", "--quiet",
         str(wheel)], tmp_path, env)
    outer = sorted({sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]})
    (site_packages / "_wpgen_test_deps.pth").write_text(
        "".join(f"import site; site.addsitedir({path!r})\n" for path in outer))

    work = tmp_path / "work"
    (work / "elsewhere").mkdir(parents=True)
    scenario = work / "elsewhere" / "tiny.yaml"
    scenario.write_text(TINY)
    where = run([str(python), "-c", "import wpgen.robot as r; print(r.__file__); print(r.MODELS_DIR)"], work, env)
    module, models = where.stdout.split()
    assert Path(module).is_relative_to(site_packages) and Path(models).is_relative_to(site_packages), where.stdout
    assert (Path(models) / "icub" / "LICENSE").is_file()  # CC BY-SA: the licence travels with the derived files

    wpgen = str(venv / "bin" / "wpgen")
    run([wpgen, "plan", str(scenario), "--quiet"], work, env)
    run([wpgen, "simulate", "runs/tiny", "--mode", "torque", "--quiet"], work, env)
    info = json.loads((work / "runs" / "tiny" / "sim_torque.json").read_text())
    assert info["completed"] and not info["fell"]
    run([wpgen, "report", "runs/tiny", "--modes", "torque", "--video-seconds", "0", "--quiet"], work, env)
    assert (work / "reports" / "tiny" / "index.html").is_file()


ROBOT_WALK = """\
name: {robot}_tiny
description: a few seconds of joystick walk, enough to plan and simulate the robot from the wheel
robot: {robot}
duration: 6.0
reference:
  kind: joystick
  keyframes:
    - {{t: 0.0, x: 0.0, y: 0.0}}
    - {{t: 0.5, x: 1.0, y: 0.0}}
    - {{t: 2.0, x: 0.0, y: 0.0}}
"""


@pytest.mark.parametrize("robot", ["talos", "g1"])
def test_wheel_plans_and_simulates_the_other_robots(wheel: Path, tmp_path: Path, robot: str) -> None:
    """Issue 20: Talos' and the G1's descriptions install with the wheel (their URDFs and meshes from the declared
    example-robot-data), and a fresh venv plans and simulates each outside the checkout."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["MUJOCO_GL"] = env.get("MUJOCO_GL", "egl")
    venv = tmp_path / "venv"
    run([sys.executable, "-m", "venv", "--without-pip", str(venv)], tmp_path, env)
    python, site_packages = venv_paths(venv)
    run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--no-index", "--quiet",
         str(wheel)], tmp_path, env)
    outer = sorted({sysconfig.get_paths()["purelib"], sysconfig.get_paths()["platlib"]})
    (site_packages / "_wpgen_test_deps.pth").write_text(
        "".join(f"import site; site.addsitedir({path!r})\n" for path in outer))
    work = tmp_path / "work"
    work.mkdir()
    where = run([str(python), "-c", "import wpgen.robot as r; print(r.MODELS_DIR)"], work, env)
    models = Path(where.stdout.split()[0])
    assert models.is_relative_to(site_packages) and (models / robot / "robot.yaml").is_file()
    scenario = work / f"{robot}.yaml"
    scenario.write_text(ROBOT_WALK.format(robot=robot))
    wpgen = str(venv / "bin" / "wpgen")
    run([wpgen, "plan", str(scenario), "--quiet"], work, env)
    run([wpgen, "simulate", f"runs/{robot}_tiny", "--mode", "position", "--quiet"], work, env)
    info = json.loads((work / "runs" / f"{robot}_tiny" / "sim_position.json").read_text())
    assert info["completed"] and not info["fell"]
