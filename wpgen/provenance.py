"""Where a run comes from: the wpgen version and the git commit of its source tree (no network, no clock)."""

from __future__ import annotations

import functools
import subprocess
from pathlib import Path
from typing import Any

import wpgen

SOURCE_ROOT = Path(wpgen.__file__).resolve().parent.parent
"""The folder holding the wpgen package (the repository root in an editable install)."""


@functools.lru_cache(maxsize=1)
def source_commit() -> str | None:
    """The commit of the source tree (``git rev-parse HEAD``) when wpgen runs from a git checkout, else None.

    A checkout is recognised only when SOURCE_ROOT itself is the top of the work tree, so a wpgen installed
    into a virtual environment that happens to sit inside some other repository reports None.
    """
    if not (SOURCE_ROOT / ".git").exists():
        return None
    try:
        out = subprocess.run(
            ["git", "-C", str(SOURCE_ROOT), "rev-parse", "--show-toplevel", "HEAD"],
            capture_output=True, text=True, timeout=5, check=True,
        ).stdout.split()
    except (OSError, subprocess.SubprocessError):
        return None
    if len(out) != 2 or Path(out[0]).resolve() != SOURCE_ROOT:
        return None
    return out[1]


def scenario_spec(scenario: Any) -> dict[str, Any]:
    """The scenario as loaded, JSON-ready (meta.json ``scenario_spec``): written back as YAML it re-plans the same run."""
    return scenario.model_dump(mode="json", exclude_none=True)


def version_text() -> str:
    """``wpgen 0.1.0 (commit 1a2b3c4d5e6f)``, for ``wpgen --version``."""
    commit = source_commit()
    return f"wpgen {wpgen.__version__}" + (f" (commit {commit[:12]})" if commit else "")


__all__ = ["SOURCE_ROOT", "scenario_spec", "source_commit", "version_text"]
