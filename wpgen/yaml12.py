"""A safe YAML loader that reads YAML 1.2 floats (``1e-3``, ``1.0e6``) as numbers.

PyYAML follows YAML 1.1, where a float needs a dot and a signed exponent, so
``1e-3`` and ``1.0e6`` silently become strings. wpgen reads every YAML file
(scenarios, robot.yaml) through :class:`SafeLoader12`.
"""

from __future__ import annotations

import re

import yaml


class SafeLoader12(yaml.SafeLoader):
    """``yaml.SafeLoader`` with the YAML 1.2 float syntax."""


SafeLoader12.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


def safe_load(text: str):
    """Parse one YAML document with :class:`SafeLoader12`."""
    return yaml.load(text, Loader=SafeLoader12)  # noqa: S506 - a SafeLoader


__all__ = ["SafeLoader12", "safe_load"]
