"""Run folders (CONTRACT.md "Run folder"): atomic writing and reading back.

A run folder is written into a temporary sibling folder and renamed into
place only when every file is complete, so an interrupted or failed run
never leaves a half-written folder and never destroys a previous complete
run (the old folder is moved aside first and removed only after the new one
is in place).
"""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from wpgen.errors import RunFolderError

FORMAT_VERSION = 1
RUN_FILES = ("footsteps.csv", "trajectory.parquet", "meta.json")


@contextmanager
def atomic_folder(target: Path) -> Iterator[Path]:
    """Yield a temporary folder that replaces `target` when the block succeeds.

    On an exception the temporary folder is removed and `target` is left as it was.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.tmp-", dir=target.parent))
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes 0700; a run folder is an ordinary folder
    try:
        yield tmp
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    old = None
    if target.exists():
        old = Path(tempfile.mkdtemp(prefix=f".{target.name}.old-", dir=target.parent))
        os.rename(target, old / target.name)
    try:
        os.rename(tmp, target)
    except BaseException:
        if old is not None:
            os.rename(old / target.name, target)
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    if old is not None:
        shutil.rmtree(old, ignore_errors=True)


def atomic_write_bytes(path: Path, payload: bytes) -> None:
    """Write `payload` to `path` through a temporary file and an atomic rename."""
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def _finite(value: Any) -> Any:
    """Replace non-finite floats by None so that meta.json is strict JSON."""
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(v) for v in value]
    if isinstance(value, (float, np.floating)) and not math.isfinite(float(value)):
        return None
    return value


def dumps_json(data: dict[str, Any]) -> str:
    return json.dumps(_finite(data), indent=2, sort_keys=False, default=_json_default) + "\n"


def write_table(path: Path, frame: pd.DataFrame) -> None:
    """Parquet with deterministic bytes for identical data (no pandas index, fixed options)."""
    table = pa.Table.from_pandas(frame, preserve_index=False)
    pq.write_table(table, path, compression="zstd", write_statistics=False)


@dataclass(frozen=True)
class RunFiles:
    """What `wpgen plan` writes: footsteps rows, trajectory columns, meta."""

    footsteps: pd.DataFrame
    trajectory: pd.DataFrame
    meta: dict[str, Any]


def check_replaceable(out_dir: Path) -> Path:
    """Refuse to replace anything but a previous run folder (or an empty folder); returns the resolved path.

    `--out` may point anywhere: an existing file, a home folder or a source tree
    must never be moved aside and deleted by a run.
    """
    out_dir = Path(out_dir)
    if out_dir.is_symlink():
        raise RunFolderError(f"{out_dir}: is a symbolic link; choose another --out")
    resolved = out_dir.resolve()
    if resolved.parent == resolved or resolved == Path.cwd().resolve() or resolved in Path.cwd().resolve().parents:
        raise RunFolderError(f"{out_dir}: refusing to write a run into the current folder or one of its parents")
    if resolved.exists() and not resolved.is_dir():
        raise RunFolderError(f"{out_dir}: exists and is not a folder; choose another --out")
    if resolved.is_dir() and any(resolved.iterdir()) and not is_run_folder(resolved):
        raise RunFolderError(
            f"{out_dir}: exists and is not a wpgen run folder (no footsteps.csv, trajectory.parquet and meta.json); "
            "refusing to replace it; choose another --out"
        )
    ancestor = resolved.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise RunFolderError(f"{out_dir}: {ancestor} is not a folder")
    if not os.access(ancestor, os.W_OK | os.X_OK):
        raise RunFolderError(f"{out_dir}: cannot write into {ancestor} (permission denied)")
    return resolved


def write_run(out_dir: Path, files: RunFiles) -> Path:
    """Write a complete run folder atomically; returns its path.

    Raises:
        RunFolderError: `out_dir` exists and is not a previous run folder, or cannot be written.
    """
    target = check_replaceable(out_dir)
    try:
        with atomic_folder(target) as tmp:
            files.footsteps.to_csv(tmp / "footsteps.csv", index=False, float_format="%.6f")
            write_table(tmp / "trajectory.parquet", files.trajectory)
            (tmp / "meta.json").write_text(dumps_json(files.meta))
    except OSError as exc:
        raise RunFolderError(f"{out_dir}: cannot be written: {exc.strerror or exc}") from None
    return Path(out_dir)


def is_run_folder(path: Path) -> bool:
    return Path(path).is_dir() and all((Path(path) / name).is_file() for name in RUN_FILES)


def read_run(path: Path) -> RunFiles:
    """Read a run folder back; raises :class:`RunFolderError` naming what is missing."""
    path = Path(path)
    if not path.is_dir():
        raise RunFolderError(f"{path}: no such run folder")
    missing = [name for name in RUN_FILES if not (path / name).is_file()]
    if missing:
        raise RunFolderError(f"{path}: not a complete run folder (missing {', '.join(missing)}); run `wpgen plan` first")
    try:
        meta = json.loads((path / "meta.json").read_text())
        return RunFiles(
            footsteps=pd.read_csv(path / "footsteps.csv"),
            trajectory=pd.read_parquet(path / "trajectory.parquet"),
            meta=meta,
        )
    except (ValueError, OSError, pa.ArrowException) as exc:
        raise RunFolderError(f"{path}: cannot be read: {exc}") from None


__all__ = ["FORMAT_VERSION", "RunFiles", "atomic_folder", "check_replaceable", "atomic_write_bytes", "dumps_json", "is_run_folder", "read_run", "write_run"]
