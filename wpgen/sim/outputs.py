"""Simulation outputs in the run folder (CONTRACT.md "Simulation output"), written atomically.

``sim_<mode>.parquet`` (one row per 10 ms plan sample) and ``sim_<mode>.json`` are each written
to a temporary sibling, flushed to disk and renamed into place, so a reader never sees half a file
and an interrupted run leaves the previous outputs as they were.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path
from typing import Any

import pandas as pd

from wpgen.errors import RunFolderError
from wpgen.io import dumps_json, write_table



def _atomic_write(path: Path, write) -> None:
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.tmp-", dir=path.parent)
    os.close(fd)
    try:
        write(Path(tmp))
        with open(tmp, "rb") as handle:
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o644)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def write_sim(folder: Path, mode: str, frame: pd.DataFrame, info: dict[str, Any]) -> tuple[Path, Path]:
    """Write ``sim_<mode>.parquet`` and ``sim_<mode>.json`` into a run folder; returns their paths.

    Raises:
        RunFolderError: The folder is missing or not writable.
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise RunFolderError(f"{folder}: no such run folder")
    table, summary = folder / f"sim_{mode}.parquet", folder / f"sim_{mode}.json"
    try:
        _atomic_write(table, lambda p: write_table(p, frame))
        _atomic_write(summary, lambda p: p.write_text(dumps_json(info)))
    except OSError as exc:
        raise RunFolderError(f"{folder}: cannot write the simulation outputs: {exc.strerror or exc}") from None
    return table, summary


__all__ = ["write_sim"]
