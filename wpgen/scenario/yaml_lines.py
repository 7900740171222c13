"""YAML text to data and a map of every field path to its line, so messages can point at the line.

One parse: the node tree gives the lines (and refuses duplicate keys and alias bombs), then the data.
"""

from __future__ import annotations

from typing import Any

import yaml

from wpgen.errors import ScenarioError
from wpgen.yaml12 import SafeLoader12

MAX_YAML_NODES = 200_000
"""YAML node budget: refuses alias bombs before they expand."""

Lines = dict[tuple[Any, ...], int]
"""YAML path (tuple of keys and indices) -> 1-based line."""


def line_map(node: yaml.Node) -> Lines:
    """Map every YAML path (tuple of keys / indices) to its 1-based line; refuses duplicate keys and alias bombs."""
    lines: Lines = {}
    budget = [MAX_YAML_NODES]

    def walk(n: yaml.Node, path: tuple[Any, ...]) -> None:
        budget[0] -= 1
        if budget[0] < 0:
            raise YamlProblem("the document is too large or uses too many aliases", n.start_mark.line + 1)
        lines[path] = n.start_mark.line + 1
        if isinstance(n, yaml.MappingNode):
            seen: set[Any] = set()
            for key_node, value_node in n.value:
                key = key_node.value if isinstance(key_node, yaml.ScalarNode) else str(key_node.start_mark)
                if key in seen:
                    raise YamlProblem(f"duplicate key '{key}'", key_node.start_mark.line + 1, path + (key,))
                seen.add(key)
                walk(value_node, path + (key,))
                lines[path + (key,)] = key_node.start_mark.line + 1
        elif isinstance(n, yaml.SequenceNode):
            for i, item in enumerate(n.value):
                walk(item, path + (i,))

    walk(node, ())
    return lines


class YamlProblem(Exception):
    def __init__(self, message: str, line: int | None, path: tuple[Any, ...] = ()) -> None:
        super().__init__(message)
        self.message = message
        self.line = line
        self.path = path


def dotted(path: tuple[Any, ...]) -> str:
    return ".".join(str(p) for p in path)


def nearest_line(lines: Lines, path: tuple[Any, ...]) -> int | None:
    for n in range(len(path), -1, -1):
        if path[:n] in lines:
            return lines[path[:n]]
    return None


def read_yaml(text: str, source: str) -> tuple[Any, Lines]:
    """The data of a YAML document and its line map; :class:`ScenarioError` naming `source` when it is not YAML."""
    if not text.strip():
        raise ScenarioError(source, "", "the file is empty; expected a scenario mapping (see `wpgen validate --schema`)")
    loader = None
    try:
        loader = SafeLoader12(text)
        node = loader.get_single_node()
        if node is None:
            raise ScenarioError(source, "", "the file is empty (no YAML document); expected a scenario mapping")
        lines = line_map(node)
        data = loader.construct_document(node)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None) or getattr(exc, "context_mark", None)
        problem = getattr(exc, "problem", None) or str(exc).splitlines()[0]
        raise ScenarioError(source, "", f"not valid YAML: {problem}", mark.line + 1 if mark else None) from None
    except YamlProblem as exc:
        raise ScenarioError(source, dotted(exc.path), exc.message, exc.line) from None
    except RecursionError:
        raise ScenarioError(source, "", "the YAML document nests too deeply") from None
    finally:
        if loader is not None:
            loader.dispose()
    return data, lines


__all__ = ["Lines", "MAX_YAML_NODES", "YamlProblem", "dotted", "line_map", "nearest_line", "read_yaml"]
