"""Where a robot's URDF and meshes come from, and the URDF text every stage reads.

robot.yaml's ``urdf`` section names an installed package and a file inside it; wpgen never keeps a
hand-written copy. Two packages are supported:

- ``icub_models`` (``urdf: {package: icub_models, model: iCubGazeboV2_5}``): the Python module's
  ``get_model_file(model)``; ``package://`` URIs resolve in ``<venv>/share`` (``iCub/meshes/...``).
- ``example-robot-data`` (``urdf: {package: example-robot-data, path: talos_data/robots/x.urdf,
  meshes: talos_data/meshes}``): a cmeel wheel without a Python module; its files sit in
  ``<site-packages>/cmeel.prefix/share/example-robot-data/robots/`` and ``package://example-robot-data/...``
  resolves in ``cmeel.prefix/share``. Found through the distribution's metadata, nothing is imported.

``meshes`` is the folder (under the package's robots folder, or under ``share`` for icub_models) the
MJCF's mesh file names are relative to: ``assets/`` beside the MJCF mirrors it.

A robot.yaml frame may be a URDF link, or a parent link plus an offset where the URDF has no such frame
(the G1's soles): :func:`urdf_tree` adds it to the URDF text as a massless link on a fixed joint, so
Pinocchio, placo and MuJoCo all see the same frame under the same name.
"""

from __future__ import annotations

import importlib
import importlib.metadata
import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from wpgen.errors import ModelError, RobotDescriptionError

ICUB_MODELS = "icub_models"
EXAMPLE_ROBOT_DATA = "example-robot-data"
SUPPORTED_PACKAGES = (ICUB_MODELS, EXAMPLE_ROBOT_DATA)
ERD_SHARE = Path("cmeel.prefix") / "share"
"""Folder of example-robot-data's wheel (relative to site-packages) that resolves its ``package://`` URIs."""
ERD_ROBOTS = Path("example-robot-data") / "robots"
"""The robots folder inside ``ERD_SHARE``: robot.yaml's ``path`` and ``meshes`` are relative to it."""
ICUB_MESHES = "iCub/meshes/simmechanics"
"""icub-models' mesh folder under ``share`` (``package://iCub/meshes/simmechanics/x.stl``)."""


@dataclass(frozen=True)
class UrdfSource:
    """The installed URDF of a robot.

    Attributes:
        package: Package name as robot.yaml gives it.
        urdf: The URDF file.
        package_dir: Folder that resolves ``package://`` URIs.
        mesh_root: Folder the MJCF's mesh file names are relative to.
        label: ``<package> <version> <file>``, with no path of this machine (the MJCF header).
    """

    package: str
    urdf: Path
    package_dir: Path
    mesh_root: Path
    label: str


@dataclass(frozen=True)
class OffsetFrame:
    """A frame the URDF lacks: ``offset`` [m] from link ``parent``'s origin, axes of the parent."""

    name: str
    parent: str
    offset: tuple[float, float, float]


def urdf_source(section: Any, where: str = "robot.yaml") -> UrdfSource:
    """The :class:`UrdfSource` of a robot.yaml ``urdf`` section.

    Raises:
        ModelError: an unsupported package, a package not installed, a missing file.
    """
    if not isinstance(section, dict) or "package" not in section:
        raise RobotDescriptionError(f"{where}: urdf must be a mapping with 'package'; "
                                    f"supported: {', '.join(SUPPORTED_PACKAGES)}")
    package = section["package"]
    if package == ICUB_MODELS:
        module = importlib.import_module(package)
        urdf = Path(module.get_model_file(section["model"]))
        share = Path(module.get_models_path()).parent.parent
        mesh_root = share / section.get("meshes", ICUB_MESHES)
        label = f"{package} {importlib.metadata.version(package)} {urdf.parent.name}/{urdf.name}"
    elif package == EXAMPLE_ROBOT_DATA:
        for key in ("path", "meshes"):
            if not isinstance(section.get(key), str):
                raise RobotDescriptionError(f"{where}: urdf.{key} (a path under {ERD_ROBOTS}) is required "
                                            f"for {package}")
        try:
            dist = importlib.metadata.distribution(package)
        except importlib.metadata.PackageNotFoundError:
            raise ModelError(f"{where}: package {package} is not installed (pip install example-robot-data)") from None
        share = Path(str(dist.locate_file(ERD_SHARE)))
        urdf = share / ERD_ROBOTS / section["path"]
        mesh_root = share / ERD_ROBOTS / section["meshes"]
        label = f"{package} {dist.version} {section['path']}"
    else:
        raise RobotDescriptionError(f"{where}: unsupported URDF package '{package}'; "
                                    f"supported: {', '.join(SUPPORTED_PACKAGES)}")
    if not urdf.is_file():
        raise ModelError(f"URDF not found: {urdf}")
    return UrdfSource(package=package, urdf=urdf, package_dir=share, mesh_root=mesh_root, label=label)


def offset_frame(name: str, value: Any, where: str) -> OffsetFrame:
    """An :class:`OffsetFrame` from robot.yaml's ``{parent: link, offset: [x, y, z]}`` (frame named `name`).

    Raises:
        RobotDescriptionError: anything else.
    """
    parent = value.get("parent") if isinstance(value, dict) else None
    offset = value.get("offset") if isinstance(value, dict) else None
    numbers = isinstance(offset, list) and len(offset) == 3 and all(
        isinstance(v, (int, float)) and not isinstance(v, bool) for v in offset)
    if not isinstance(parent, str) or not isinstance(offset, list) or not numbers:
        raise RobotDescriptionError(f"{where}: expected a link name or {{parent: <link>, offset: [x, y, z]}}, "
                                    f"got {value!r}")
    x, y, z = (float(v) for v in offset)
    return OffsetFrame(name=str(value.get("name", name)), parent=parent, offset=(x, y, z))


def urdf_tree(urdf: Path, added: tuple[OffsetFrame, ...] = ()) -> ET.Element:
    """The parsed URDF with every frame of `added` as a massless link on a fixed joint ``<name>_joint``.

    Raises:
        ModelError: a parent link the URDF lacks (naming the valid links), or a name that is taken.
    """
    root = ET.parse(urdf).getroot()
    links = [link.get("name") for link in root.iter("link")]
    for frame in added:
        if frame.parent not in links:
            raise RobotDescriptionError(f"frame '{frame.name}': no link '{frame.parent}' in {urdf.name}; "
                                        f"valid: {', '.join(map(str, links))}")
        if frame.name in links:
            raise RobotDescriptionError(f"frame '{frame.name}': {urdf.name} has a link of that name already "
                                        "(name it directly)")
        ET.SubElement(root, "link", name=frame.name)
        joint = ET.SubElement(root, "joint", name=f"{frame.name}_joint", type="fixed")
        ET.SubElement(joint, "origin", xyz=" ".join(repr(v) for v in frame.offset), rpy="0 0 0")
        ET.SubElement(joint, "parent", link=frame.parent)
        ET.SubElement(joint, "child", link=frame.name)
    return root


def without_meshes(root: ET.Element, *, keep_primitive_collisions: bool = True) -> str:
    """URDF text of `root` (left unchanged) without visuals and without mesh collision geometry.

    Planning needs joints, frames, inertias and the foot collision primitives only; dropping the meshes
    spares parsing some hundred mesh files (1.7 s for iCub). Primitive collision shapes (foot boxes or
    spheres) keep their place, hence their Pinocchio names ``<link>_<index>``, as long as no mesh precedes
    them in their link.
    """
    root = ET.fromstring(ET.tostring(root))
    for link in root.iter("link"):
        for element in link.findall("visual"):
            link.remove(element)
        for element in link.findall("collision"):
            if not keep_primitive_collisions or element.find("geometry/mesh") is not None:
                link.remove(element)
    return ET.tostring(root, encoding="unicode")


def link_names(root: ET.Element) -> list[str]:
    """Names of the URDF's links, in file order."""
    return [str(link.get("name")) for link in root.iter("link")]


__all__ = [
    "EXAMPLE_ROBOT_DATA",
    "ICUB_MODELS",
    "SUPPORTED_PACKAGES",
    "OffsetFrame",
    "UrdfSource",
    "link_names",
    "offset_frame",
    "urdf_source",
    "urdf_tree",
    "without_meshes",
]
