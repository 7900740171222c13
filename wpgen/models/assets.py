"""``models/<robot>/assets/``: the robot's meshes beside its MJCF, so that plain MuJoCo loads the scene.

The generated ``<robot>.xml`` names its meshes by file name under ``<compiler meshdir="assets"/>``
(mujoco_menagerie's layout). The meshes themselves are not committed (14 MB for iCub; icub-models and
example-robot-data ship them); ``wpgen models assets`` (run by ``make install``) links each mesh the MJCF names from the
installed package into the folder, or copies it with ``copy=True``. Then
``mujoco.MjModel.from_xml_path("models/icub/scene.xml")`` and ``python -m mujoco.viewer --mjcf
models/icub/scene.xml`` work. wpgen itself never reads the folder (:func:`wpgen.sim.mujoco_model.load_mjcf`
resolves the meshes in the installed package), so a wheel needs no ``assets/``.

Only robot.yaml and the URDF package are read (no Pinocchio model), so the command takes well under a second.
"""

from __future__ import annotations

import os
import shutil
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from wpgen.errors import InputError, ModelError
from wpgen.io import describe_os_error
from wpgen.robot import MODELS_DIR, read_robot_yaml, robot_folder
from wpgen.sim.mjcf_names import ASSETS_DIR
from wpgen.urdf_source import urdf_source


@dataclass(frozen=True)
class Assets:
    """What :func:`install_assets` did.

    Attributes:
        folder: The assets folder filled.
        files: Mesh file names now in it.
        source: The installed mesh folder they come from.
        copied: True when the files are copies, False when symbolic links.
    """

    folder: Path
    files: tuple[str, ...]
    source: Path
    copied: bool


def mesh_files(mjcf: Path) -> list[str]:
    """The mesh files an MJCF file names (``<asset><mesh file=...>``), sorted, relative to its meshdir.

    Bare names for iCub; Talos' keep their sub-folder of the package's mesh folder (``torso/base_link.STL``).

    Raises:
        InputError: the file is missing or cannot be read.
        ModelError: the file is not XML.
    """
    if not Path(mjcf).is_file():
        raise InputError(f"{mjcf}: no such MJCF file (run `wpgen models build`)")
    try:
        root = ET.parse(mjcf).getroot()
    except OSError as exc:
        raise InputError(f"{mjcf}: cannot be read ({describe_os_error(exc)})") from None
    except ET.ParseError as exc:
        raise ModelError(f"{mjcf}: not valid XML ({exc}); run `wpgen models build`") from None
    files = {Path(mesh.attrib["file"]) for mesh in root.iter("mesh") if "file" in mesh.attrib}
    unsafe = [str(f) for f in files if f.is_absolute() or ".." in f.parts]
    if unsafe:
        raise ModelError(f"{mjcf}: mesh files must be relative to meshdir, got {', '.join(sorted(unsafe)[:3])}")
    return sorted(f.as_posix() for f in files)


def installed_mesh_dir(name: str, models_dir: Path = MODELS_DIR) -> Path:
    """The installed folder holding robot `name`'s mesh files (robot.yaml ``urdf.meshes``; iCub's default
    ``<share>/iCub/meshes/simmechanics``)."""
    source = urdf_source(read_robot_yaml(name, models_dir).get("urdf"))
    folder = source.mesh_root
    if not folder.is_dir():
        raise ModelError(f"mesh folder not found: {folder} (is {source.package} installed?)")
    return folder


def _place(source: Path, target: Path, copy: bool) -> bool:
    """Put `source` at `target` as a symbolic link (or a copy), replacing what is there atomically.

    Returns:
        True when the file was copied (asked for, or links are not supported here).
    """
    tmp = target.with_name(f".{target.name}.tmp-{os.getpid()}")
    tmp.unlink(missing_ok=True)
    try:
        if not copy:
            try:
                os.symlink(source, tmp)
            except OSError:  # e.g. a file system without symbolic links: copy instead
                copy = True
        if copy:
            shutil.copyfile(source, tmp)
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
    return copy


def install_assets(name: str = "icub", folder: Path | None = None, *, copy: bool = False,
                   models_dir: Path = MODELS_DIR) -> Assets:
    """Fill ``<folder>/assets/`` with the meshes that ``<folder>/<name>.xml`` names, from the installed package.

    Args:
        name: The robot (a folder of `models_dir`).
        folder: The folder holding ``<name>.xml`` and ``scene.xml``; default the robot's folder.
        copy: Copy the files instead of linking them (a folder that survives the package's removal).
        models_dir: The robot folders.

    Returns:
        The assets folder and its files. Existing entries of the same names are replaced (a link left
        dangling by a removed venv is refreshed); other entries are left as they are.

    Raises:
        InputError: the MJCF is missing, or the assets folder cannot be written.
        ModelError: the MJCF names a mesh the installed package does not hold.
    """
    folder = Path(folder) if folder is not None else robot_folder(name, models_dir)
    files = mesh_files(folder / f"{name}.xml")
    source = installed_mesh_dir(name, models_dir)
    missing = [f for f in files if not (source / f).is_file()]
    if missing:
        raise ModelError(f"{folder / (name + '.xml')}: meshes not in {source}: {', '.join(missing[:5])}"
                         + (f" and {len(missing) - 5} more" if len(missing) > 5 else ""))
    target = folder / ASSETS_DIR
    copied = copy
    try:
        if target.is_symlink() or (target.exists() and not target.is_dir()):
            raise InputError(f"{target}: exists and is not a folder; remove it, then run `wpgen models assets`")
        target.mkdir(exist_ok=True)
        for file in files:
            (target / file).parent.mkdir(parents=True, exist_ok=True)
            copied = _place(source / file, target / file, copy) or copied
    except OSError as exc:
        raise InputError(f"{target}: cannot be written ({describe_os_error(exc)})") from None
    return Assets(folder=target, files=tuple(files), source=source, copied=copied)


__all__ = ["Assets", "install_assets", "installed_mesh_dir", "mesh_files"]
