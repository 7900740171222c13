"""The sweep folder: ``sweep.json`` (the sweep as loaded), ``variants/<id>.json`` (one result each, written
atomically as it arrives), ``results.parquet`` (one row per variant) and, for a bisection, ``bisect.json``.

A rerun reads ``variants/`` and skips every job whose result is there, so an interrupted sweep loses nothing
that finished. A folder holding another sweep (``sweep.json`` of another name) is refused.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pandas as pd

from wpgen.errors import InputError
from wpgen.io import describe_os_error, dumps_json, parquet_bytes, write_file_atomically

SWEEP_FILE = "sweep.json"
RESULTS_FILE = "results.parquet"
BISECT_FILE = "bisect.json"


def is_sweep_folder(path: Path) -> bool:
    return (Path(path) / SWEEP_FILE).is_file()


class SweepStore:
    """Reads and writes the results of one sweep under `folder`."""

    def __init__(self, folder: Path) -> None:
        self.folder = Path(folder)
        self.variants = self.folder / "variants"

    def open(self, name: str, description: dict[str, Any]) -> None:
        """Create the folder (or reuse it for the same sweep) and write ``sweep.json``."""
        if self.folder.exists() and not self.folder.is_dir():
            raise InputError(f"--out {self.folder}: not a folder")
        if self.folder.is_dir() and any(self.folder.iterdir()):
            if not is_sweep_folder(self.folder):
                raise InputError(f"--out {self.folder}: the folder holds files and is not a sweep folder "
                                 f"(no {SWEEP_FILE}); choose another folder or empty it")
            previous = self.read_sweep().get("name")
            if previous != name:
                raise InputError(f"--out {self.folder}: holds the results of sweep '{previous}', not '{name}'; "
                                 "choose another folder")
        try:
            self.variants.mkdir(parents=True, exist_ok=True)
            write_file_atomically(self.folder / SWEEP_FILE, dumps_json(description).encode())
        except OSError as exc:
            raise InputError(f"--out {self.folder}: {describe_os_error(exc)}") from None

    def read_sweep(self) -> dict[str, Any]:
        return json.loads((self.folder / SWEEP_FILE).read_text())

    def path(self, variant: str) -> Path:
        return self.variants / f"{variant}.json"

    def done(self, variant: str) -> dict[str, Any] | None:
        """The stored result of `variant`, or None (missing, or unreadable: run again)."""
        try:
            return json.loads(self.path(variant).read_text())
        except (OSError, ValueError):
            return None

    def write(self, result: dict[str, Any]) -> None:
        write_file_atomically(self.path(result["id"]), dumps_json(result).encode())

    def write_json(self, name: str, data: dict[str, Any]) -> None:
        write_file_atomically(self.folder / name, dumps_json(data).encode())

    def write_results(self, results: list[dict[str, Any]]) -> Path:
        """``results.parquet``: one row per result: id, mode, status, error, the swept values, the metrics, seconds."""
        path = self.folder / RESULTS_FILE
        write_file_atomically(path, parquet_bytes(results_frame(results)))
        return path


def results_frame(results: list[dict[str, Any]]) -> pd.DataFrame:
    rows = []
    for r in results:
        row = {"id": r["id"], "mode": r["mode"], "status": r["status"], "meets": r.get("meets"),
               "error": r.get("error") or ""}
        row.update({path: value for path, value in r["values"].items()})
        row.update({name: value for name, value in (r.get("metrics") or {}).items()})
        row["seconds"] = r.get("seconds")
        rows.append(row)
    frame = pd.DataFrame(rows)
    for column in frame.columns:
        if frame[column].dtype == object and column not in ("id", "mode", "status", "error", "meets"):
            converted = pd.to_numeric(frame[column], errors="coerce")
            if converted.notna().sum() == frame[column].notna().sum():
                frame[column] = converted
    return frame


__all__ = ["BISECT_FILE", "RESULTS_FILE", "SWEEP_FILE", "SweepStore", "is_sweep_folder", "results_frame"]
