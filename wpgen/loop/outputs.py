"""Simulation outputs in the run folder (CONTRACT.md "Simulation output"), written atomically.

``sim_<mode>.parquet`` (one row per 10 ms plan sample, units in the schema metadata) and
``sim_<mode>.json`` are each written to a temporary sibling, flushed to disk and renamed into
place (:func:`wpgen.io.write_into_run`), so a reader never sees half a file and an interrupted
run leaves the previous outputs as they were.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pandas as pd

from wpgen.io import write_into_run


def write_sim(folder: Path, mode: str, frame: pd.DataFrame, info: dict[str, Any]) -> tuple[Path, Path]:
    """Write ``sim_<mode>.parquet`` and ``sim_<mode>.json`` into a run folder; returns their paths.

    Raises:
        RunFolderError: The folder is not a run folder or cannot be written.
    """
    return write_into_run(folder, f"sim_{mode}.parquet", frame), write_into_run(folder, f"sim_{mode}.json", info)


__all__ = ["write_sim"]
