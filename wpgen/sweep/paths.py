"""Override paths of a sweep: ``planner.t_min``, ``pushes[0].force[1]``, ``reference.keyframes[1].x``.

A path is dotted keys with ``[n]`` list indices. Applying it to a scenario's data (the mapping a scenario file
holds) sets that one value: a missing stage key (``planner.t_min`` on a scenario without ``planner:``) is
created; a list item must already exist (``pushes[0]`` needs a push in the base scenario).
"""

from __future__ import annotations

import copy
import re
from typing import Any

_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)")


class PathError(ValueError):
    """An override path that is malformed or does not lead to a value of the scenario."""


def parse_path(path: str) -> tuple[str | int, ...]:
    """``"pushes[0].force[1]"`` -> ``("pushes", 0, "force", 1)``; :class:`PathError` when malformed."""
    if not isinstance(path, str) or not path:
        raise PathError("an override path is a non-empty string such as planner.t_min or pushes[0].force[1]")
    parts: list[str | int] = []
    for piece in path.split("."):
        match = _TOKEN.fullmatch(piece)
        if match is None:
            raise PathError(f"'{path}' is not an override path (keys separated by '.', list items as [n], "
                            "e.g. planner.t_min, pushes[0].force[1])")
        parts.append(match.group(1))
        parts += [int(i) for i in re.findall(r"\[(\d+)\]", match.group(2))]
    return tuple(parts)


def apply_override(data: dict[str, Any], path: str, value: Any) -> dict[str, Any]:
    """A deep copy of `data` with the value at `path` set to `value`; :class:`PathError` when it cannot be."""
    keys = parse_path(path)
    result = copy.deepcopy(data)
    node: Any = result
    for depth, key in enumerate(keys):
        last = depth == len(keys) - 1
        where = _shown(keys[:depth]) or "the scenario"
        if isinstance(key, int):
            if not isinstance(node, list):
                raise PathError(f"{path}: {where} is not a list")
            if key >= len(node):
                raise PathError(f"{path}: {where} has {len(node)} item{'s' if len(node) != 1 else ''}, no item {key} "
                                "(add it to the base scenario)")
        else:
            if not isinstance(node, dict):
                raise PathError(f"{path}: {where} is not a mapping")
            if key not in node and not last:
                if depth > 0 or key not in _STAGES:
                    raise PathError(f"{path}: {where} has no '{key}'")
                node[key] = {}
        if last:
            node[key] = value
        else:
            node = node[key]
    return result


_STAGES = ("planner", "mpc", "ik", "controller", "plant")
"""Top-level scenario sections that may be absent (their overrides are created)."""


def _shown(keys: tuple[str | int, ...]) -> str:
    text = ""
    for key in keys:
        text += f"[{key}]" if isinstance(key, int) else (f".{key}" if text else key)
    return text


__all__ = ["PathError", "apply_override", "parse_path"]
