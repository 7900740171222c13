"""Run folders (CONTRACT.md "Run folder"): atomic writing and reading back.

A run folder is written into a temporary sibling folder, every file and the
folder are flushed to disk (fsync), and the folder is renamed into place only
then, so an interrupted, failed or killed run never leaves a half-written
folder and never destroys a previous complete run (the old folder is moved
aside first and removed only after the new one is in place).

Temporary siblings are named ``.NAME.tmp-<pid>-<random>`` (the new folder being
written) and ``.NAME.old-<pid>-<random>`` (the previous run, for the instant
between the two renames). A run killed outright (SIGKILL, power loss) can leave
them behind; the next write of NAME removes those whose process ``<pid>`` is no
longer alive (siblings of a live process, e.g. a concurrent run, are left
alone), after putting a previous run that was caught between the two renames
back in place.

Replacing a run folder drops wpgen's own files in it (the plan's three files
and the simulation outputs ``sim_*``, which belong to the old plan) but never a
file wpgen did not write: a run folder holding such a file is refused.
"""

from __future__ import annotations

import errno
import fnmatch
import hashlib
import json
import math
import os
import re
import shutil
import signal
import tempfile
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterator, Union

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from wpgen.errors import RunFolderError

FORMAT_VERSION = 1
RUN_FILES = ("footsteps.csv", "trajectory.parquet", "meta.json")
EXTRA_FILE_PATTERNS = ("sim_*",)
"""Files other wpgen commands add into a run folder (`wpgen simulate`: sim_<mode>.parquet|json, an interrupted
run's sim_<mode>.partial.parquet|json, stills).

They belong to the plan of the folder: a re-plan that replaces the folder drops them.
:func:`write_into_run` writes only names matching these patterns.
"""

FLOAT_DIGITS = 12
"""Significant digits of the floats in meta.json (drops binary noise: -0.0535, not -0.053500000000000006)."""

LEGACY_STALE_AGE = 3600.0
"""Age [s] after which a temporary sibling without a pid in its name (older wpgen) counts as stale."""

UNITS: tuple[tuple[str, str], ...] = (
    ("t", "s"),
    ("*_contact", "1"),
    ("*_contact_ref", "1"),
    ("left_load", "1"),
    ("left_load_ref", "1"),
    ("command_status", "1"),
    ("*_f[xy]", "N"),
    ("*_t[xyz]", "N.m"),
    ("base_q[wxyz]", "1"),
    ("*_yaw", "rad"),
    ("q_*", "rad"),
    ("dq_*", "rad/s"),
    ("tau_*", "N.m"),
    ("*_fz", "N"),
    ("com_v[xyz]", "m/s"),
    ("com_a[xyz]", "m/s2"),
    ("zmp_slack", "m"),
    ("*_x", "m"),
    ("*_y", "m"),
    ("*_z", "m"),
)
"""Unit of each parquet column (UCUM symbols, "1" for dimensionless), by name pattern; the first match wins."""


# ---------------------------------------------------------------------------------------------------------------------
# Durable, signal-safe file operations


def describe_os_error(exc: OSError) -> str:
    """A short lower-case reason for an OS error ("read-only file system", "permission denied", ...)."""
    reasons = {
        errno.EROFS: "read-only file system",
        errno.EACCES: "permission denied",
        errno.EPERM: "permission denied",
        errno.ENOSPC: "no space left on device",
        errno.EDQUOT: "disk quota exceeded",
    }
    if exc.errno in reasons:
        return reasons[exc.errno]
    return (exc.strerror or str(exc)).lower()


def _fsync_path(path: Path) -> None:
    fd = os.open(path, os.O_RDONLY)
    try:
        os.fsync(fd)
    finally:
        os.close(fd)


def _fsync_tree(folder: Path) -> None:
    """Flush every file under `folder`, then the folders themselves (deepest first)."""
    for root, _dirs, names in os.walk(folder, topdown=False):
        for name in names:
            _fsync_path(Path(root) / name)
        _fsync_path(Path(root))


@contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold SIGINT and SIGTERM during a block (the renames that swap a run in) and deliver them after it.

    Python runs signal handlers in the main thread only, so elsewhere this is a no-op.
    """
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    pending: list[int] = []
    previous = {}
    for sig in (signal.SIGINT, signal.SIGTERM):
        handler = signal.getsignal(sig)
        if handler is None:  # installed outside Python: cannot be restored, leave it
            continue
        previous[sig] = handler
        signal.signal(sig, lambda signum, frame: pending.append(signum))
    try:
        yield
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
        if pending:
            signal.raise_signal(pending[0])


def _sibling_pattern(name: str, kinds: str = "tmp|old") -> re.Pattern[str]:
    return re.compile(rf"^\.{re.escape(name)}\.({kinds})-(?:(\d+)-)?[A-Za-z0-9_]+$")


def _pid_alive(pid: int) -> bool:
    if pid == os.getpid():
        return True
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # alive, owned by someone else
        return True
    return True


def _is_stale(path: Path, pid: str | None) -> bool:
    """Stale: the pid in its name is not a live process; without a pid (older wpgen), untouched for an hour."""
    if pid is not None:
        return not _pid_alive(int(pid))
    try:
        return time.time() - path.lstat().st_mtime > LEGACY_STALE_AGE
    except FileNotFoundError:
        return False


def stale_siblings(target: Path) -> list[Path]:
    """Temporary siblings ``.NAME.tmp-*`` / ``.NAME.old-*`` of `target` left behind by a killed run."""
    target = Path(target)
    if not target.parent.is_dir():
        return []
    pattern = _sibling_pattern(target.name)
    found = []
    for entry in sorted(target.parent.iterdir()):
        match = pattern.match(entry.name)
        if match and _is_stale(entry, match.group(2)):
            found.append(entry)
    return found


def _remove(path: Path) -> None:
    if path.is_dir() and not path.is_symlink():
        shutil.rmtree(path, ignore_errors=True)
    else:
        path.unlink(missing_ok=True)


def clean_stale_siblings(target: Path) -> None:
    """Remove what a killed run left beside `target`; a previous run caught between two renames is put back first."""
    target = Path(target)
    stale = stale_siblings(target)
    for entry in stale:
        kept = entry / target.name
        if ".old-" in entry.name and not os.path.lexists(target) and is_run_folder(kept):
            os.rename(kept, target)
    for entry in stale:
        _remove(entry)


def _mkdtemp(target: Path, kind: str) -> Path:
    return Path(tempfile.mkdtemp(prefix=f".{target.name}.{kind}-{os.getpid()}-", dir=target.parent))


@contextmanager
def atomic_folder(target: Path) -> Iterator[Path]:
    """Yield a temporary folder that replaces `target` when the block succeeds.

    On an exception the temporary folder is removed and `target` is left as it was.
    """
    target = Path(target)
    target.parent.mkdir(parents=True, exist_ok=True)
    clean_stale_siblings(target)
    tmp = _mkdtemp(target, "tmp")
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o777 & ~umask)  # mkdtemp makes 0700; a run folder is an ordinary folder
    try:
        yield tmp
        _fsync_tree(tmp)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    with _signals_deferred():
        old = None
        try:
            if target.exists():
                old = _mkdtemp(target, "old")
                os.rename(target, old / target.name)
            os.rename(tmp, target)
        except BaseException:
            if old is not None and (old / target.name).exists():
                os.rename(old / target.name, target)
            shutil.rmtree(tmp, ignore_errors=True)
            if old is not None:
                shutil.rmtree(old, ignore_errors=True)
            raise
        _fsync_path(target.parent)
        if old is not None:
            shutil.rmtree(old, ignore_errors=True)


def write_file_atomically(path: Path, payload: bytes) -> None:
    """Write `payload` to `path` through a flushed temporary sibling and an atomic rename.

    Raises:
        OSError: the file cannot be written; `path` is then left as it was.
    """
    path = Path(path)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.tmp-{os.getpid()}-", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(payload)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        with _signals_deferred():
            os.replace(tmp, path)
            _fsync_path(path.parent)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


# ---------------------------------------------------------------------------------------------------------------------
# File formats


def _json_default(value: Any) -> Any:
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, Path):
        return str(value)
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")


def _clean(value: Any, digits: int | None = FLOAT_DIGITS) -> Any:
    """Strict-JSON values: non-finite floats become None, floats keep `digits` significant digits (None: exact)."""
    if isinstance(value, dict):
        return {k: _clean(v, digits) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v, digits) for v in value]
    if isinstance(value, np.ndarray):
        return _clean(value.tolist(), digits)
    if isinstance(value, (float, np.floating)):
        number = float(value)
        if not math.isfinite(number):
            return None
        return float(f"{number:.{digits}g}") if digits else number
    return value


EXACT_META_KEYS = ("scenario_spec",)
"""meta.json entries written with every digit (the scenario as loaded, so that re-planning it is exact)."""


def dumps_json(data: dict[str, Any]) -> str:
    """JSON text of meta files: strict (no NaN), floats to 12 significant digits except :data:`EXACT_META_KEYS`."""
    cleaned = {k: _clean(v, None if k in EXACT_META_KEYS else FLOAT_DIGITS) for k, v in data.items()}
    return json.dumps(cleaned, indent=2, sort_keys=False, default=_json_default) + "\n"


def column_unit(name: str) -> str | None:
    """Unit of a parquet column from its name (:data:`UNITS`), None when unknown."""
    for pattern, unit in UNITS:
        if fnmatch.fnmatchcase(name, pattern):
            return unit
    return None


def _table(frame: pd.DataFrame) -> pa.Table:
    """Arrow table of `frame` whose fields carry their unit in their metadata (b"unit")."""
    table = pa.Table.from_pandas(frame, preserve_index=False)
    fields = []
    for field in table.schema:
        unit = column_unit(field.name)
        fields.append(field.with_metadata({b"unit": unit.encode()}) if unit else field)
    return table.cast(pa.schema(fields, metadata=table.schema.metadata))


def parquet_bytes(frame: pd.DataFrame) -> bytes:
    """Parquet with deterministic bytes for identical data (no pandas index, fixed options) and column units."""
    sink = pa.BufferOutputStream()
    pq.write_table(_table(frame), sink, compression="zstd", write_statistics=False)
    return sink.getvalue().to_pybytes()


def write_table(path: Path, frame: pd.DataFrame) -> None:
    """Write `frame` as deterministic parquet (see :func:`parquet_bytes`)."""
    Path(path).write_bytes(parquet_bytes(frame))


def column_units(path: Path) -> dict[str, str | None]:
    """The unit of every column of a parquet file, from its schema metadata."""
    schema = pq.read_schema(path)
    return {f.name: (f.metadata or {}).get(b"unit", b"").decode() or None for f in schema}


# ---------------------------------------------------------------------------------------------------------------------
# Run folders


@dataclass(frozen=True)
class RunFiles:
    """What `wpgen plan` writes: footsteps rows, trajectory columns, meta."""

    footsteps: pd.DataFrame
    trajectory: pd.DataFrame
    meta: dict[str, Any]


def _is_own_file(name: str) -> bool:
    if name in RUN_FILES or any(fnmatch.fnmatchcase(name, p) for p in EXTRA_FILE_PATTERNS):
        return True
    match = re.match(r"^\.(.+)\.tmp-(?:\d+-)?[A-Za-z0-9_]+$", name)  # write_into_run's temporary file
    return match is not None and _is_own_file(match.group(1))


def foreign_entries(run: Path) -> list[str]:
    """Names in run folder `run` that wpgen did not write (a replacing run would otherwise delete them)."""
    return sorted(
        p.name + ("/" if p.is_dir() else "")
        for p in Path(run).iterdir()
        if p.is_symlink() or not p.is_file() or not _is_own_file(p.name)
    )


def _writable_reason(folder: Path) -> str | None:
    """Why files cannot be created in `folder` (None when they can)."""
    try:
        if os.statvfs(folder).f_flag & os.ST_RDONLY:
            return "read-only file system"
    except OSError:
        pass
    if not os.access(folder, os.W_OK | os.X_OK):
        return "permission denied"
    return None


@dataclass(frozen=True)
class RunOwner:
    """What a run folder belongs to: the content of the scenario it was planned from and the file it was read from.

    Attributes:
        scenario: The scenario's name.
        sha256: :func:`scenario_sha256` of the scenario as loaded (meta.json ``scenario_spec``).
        file: The scenario file, resolved (None: not planned from a file).
    """

    scenario: str
    sha256: str
    file: str | None = None

    @classmethod
    def of(cls, spec: dict[str, Any], source: Path | str | None) -> "RunOwner":
        """The owner of a plan of scenario `spec` (its JSON form) read from file `source`."""
        resolved = str(Path(source).resolve()) if source is not None else None
        return cls(str(spec.get("name")), scenario_sha256(spec), resolved)

    def describe(self) -> str:
        return f"{self.file} (scenario '{self.scenario}')" if self.file else f"scenario '{self.scenario}'"


def scenario_sha256(spec: dict[str, Any]) -> str:
    """SHA-256 of a scenario as loaded (its JSON form, keys sorted): equal for equal content, whatever the file's layout."""
    text = json.dumps(spec, sort_keys=True, separators=(",", ":"), default=_json_default)
    return hashlib.sha256(text.encode()).hexdigest()


def _owner_problem(meta: dict[str, Any], scenario: str | None, owner: RunOwner | None) -> str | None:
    """Why a run folder of meta.json `meta` is not the plan of `owner` (or of scenario `scenario`), None when it is.

    A folder planned from the same content (from any file, by any wpgen version) or from the same file (edited
    since) is the same run's; a folder from an older wpgen that recorded no content hash is compared by name.
    """
    previous_sha = meta.get("scenario_sha256")
    previous_file = meta.get("scenario_file")
    previous_name = meta.get("scenario") if isinstance(meta.get("scenario"), str) else None
    if owner is not None and isinstance(previous_sha, str):
        if previous_sha == owner.sha256 or (previous_file and owner.file and previous_file == owner.file):
            return None
        made = f"{previous_file} (scenario '{previous_name}')" if previous_file else f"scenario '{previous_name}'"
        return f"holds the plan made from {made}, whose content differs from {owner.describe()}"
    wanted = owner.scenario if owner is not None else scenario
    if wanted is None or previous_name == wanted:
        return None
    held = f"the plan of scenario '{previous_name}'" if previous_name else "a plan whose meta.json does not name its scenario"
    return f"holds {held}, not of '{wanted}'"


def check_replaceable(out_dir: Path, scenario: str | None = None, *, force: bool = False, owner: RunOwner | None = None,
                      hint: str = "use --force to replace it (its simulations go with it), or choose another --out") -> Path:
    """Refuse to replace anything but a previous run folder (or an empty folder); returns the resolved path.

    `--out` may point anywhere: an existing file, a home folder or a source tree
    must never be moved aside and deleted by a run. A previous run folder is
    replaced only if it holds no file wpgen did not write and, unless `force`,
    if it is the plan of the same scenario: of `owner` (same content, or the
    same file) when given, else of the same `scenario` name (when given). A
    run folder whose meta.json cannot be read is replaced only with `force`.
    `hint` ends the refusal (what the user can do).
    """
    out_dir = Path(out_dir)
    if out_dir.is_symlink():
        raise RunFolderError(f"{out_dir}: is a symbolic link; choose another --out")
    resolved = out_dir.resolve()
    if resolved.parent == resolved or resolved == Path.cwd().resolve() or resolved in Path.cwd().resolve().parents:
        raise RunFolderError(f"{out_dir}: refusing to write a run into the current folder or one of its parents")
    if resolved.exists() and not resolved.is_dir():
        raise RunFolderError(f"{out_dir}: exists and is not a folder; choose another --out")
    if resolved.is_dir() and any(resolved.iterdir()):
        if not is_run_folder(resolved):
            raise RunFolderError(
                f"{out_dir}: exists and is not a wpgen run folder (no footsteps.csv, trajectory.parquet and meta.json); "
                "refusing to replace it; choose another --out"
            )
        foreign = foreign_entries(resolved)
        if foreign:
            shown = ", ".join(foreign[:5]) + (f" and {len(foreign) - 5} more" if len(foreign) > 5 else "")
            raise RunFolderError(
                f"{out_dir}: the run folder holds files wpgen did not write ({shown}); refusing to delete them: "
                "move them out of the folder or choose another --out"
            )
        if (scenario is not None or owner is not None) and not force:
            try:
                meta = read_meta(resolved)
            except RunFolderError as exc:
                raise RunFolderError(f"{exc}; {hint}") from None
            problem = _owner_problem(meta, scenario, owner)
            if problem:
                raise RunFolderError(f"{out_dir}: {problem}; {hint}")
    ancestor = resolved.parent
    while not ancestor.exists():
        ancestor = ancestor.parent
    if not ancestor.is_dir():
        raise RunFolderError(f"{out_dir}: {ancestor} is not a folder")
    reason = _writable_reason(ancestor)
    if reason:
        raise RunFolderError(f"{out_dir}: cannot write into {ancestor} ({reason})")
    return resolved


def read_meta(run: Path) -> dict[str, Any]:
    """meta.json of run folder `run`, checked: a JSON object of a format this wpgen reads.

    Raises:
        RunFolderError: naming the file: missing, unreadable, not JSON, not an object, or another format_version.
    """
    path = Path(run) / "meta.json"
    try:
        meta = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise RunFolderError(f"{path}: no such file (not a run folder; run `wpgen plan` first)") from None
    except json.JSONDecodeError as exc:
        raise RunFolderError(f"{path}: not valid JSON (line {exc.lineno}: {exc.msg})") from None
    except UnicodeDecodeError as exc:
        raise RunFolderError(f"{path}: not UTF-8 text (byte {exc.start})") from None
    except OSError as exc:
        raise RunFolderError(f"{path}: cannot be read ({describe_os_error(exc)})") from None
    if not isinstance(meta, dict):
        raise RunFolderError(f"{path}: expected a JSON object, got {type(meta).__name__}")
    check_format_version(path, meta)
    return meta


def check_format_version(path: Path, data: dict[str, Any]) -> None:
    """Refuse a run-folder file (meta.json, sim_*.json) whose ``format_version`` is not :data:`FORMAT_VERSION`.

    A file without one (written by hand, or by a test) is read as the current format.
    """
    version = data.get("format_version", FORMAT_VERSION)
    if version != FORMAT_VERSION or isinstance(version, bool):
        import wpgen

        raise RunFolderError(f"{path}: format_version {version!r} is not one this wpgen ({wpgen.__version__}) reads "
                             f"(format {FORMAT_VERSION}); re-plan the scenario with this wpgen, or use the wpgen that wrote it")


def check_plan_readable(run: Path) -> None:
    """The plan files of run folder `run` can be read (meta.json checked, the CSV and the parquet parsed).

    Raises:
        RunFolderError: naming the first file that cannot be read, and why.
    """
    run = Path(run)
    read_meta(run)
    for name, reader in (("footsteps.csv", pd.read_csv), ("trajectory.parquet", pq.read_table)):
        try:
            reader(run / name)
        except FileNotFoundError:
            raise RunFolderError(f"{run / name}: no such file (not a complete run folder; run `wpgen plan` first)") from None
        except (ValueError, OSError, pa.ArrowException, pd.errors.ParserError) as exc:
            raise RunFolderError(f"{run / name}: cannot be read ({short_reason(exc)})") from None


def short_reason(exc: BaseException) -> str:
    """The first line of an exception's message, at most 200 characters."""
    text = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
    text = re.sub(r"^Could not open Parquet input source '[^']*': ", "", text)
    return text[:200] + ("..." if len(text) > 200 else "")


def write_run(out_dir: Path, files: RunFiles, *, force: bool = False, source: Path | str | None = None) -> Path:
    """Write a complete run folder atomically; returns its path.

    When ``files.meta`` holds the scenario as loaded (``scenario_spec``), meta.json also records what the folder
    belongs to (:class:`RunOwner`): ``scenario_sha256`` (its content) and ``scenario_file`` (`source`, resolved).

    Args:
        out_dir: The run folder.
        files: Its contents; ``files.meta["scenario"]`` names the scenario.
        force: Replace a previous run folder even if it holds another scenario's plan.
        source: The scenario file the plan was read from (None: not from a file).

    Raises:
        RunFolderError: `out_dir` exists and may not be replaced (see :func:`check_replaceable`), or cannot be written.
    """
    meta = dict(files.meta)
    owner = None
    if isinstance(meta.get("scenario_spec"), dict):
        owner = RunOwner.of(meta["scenario_spec"], source)
        meta["scenario_sha256"], meta["scenario_file"] = owner.sha256, owner.file
    target = check_replaceable(out_dir, files.meta.get("scenario"), force=force, owner=owner)
    try:
        with atomic_folder(target) as tmp:
            files.footsteps.to_csv(tmp / "footsteps.csv", index=False, float_format="%.6f")
            write_table(tmp / "trajectory.parquet", files.trajectory)
            (tmp / "meta.json").write_text(dumps_json(meta))
    except OSError as exc:
        raise RunFolderError(f"{out_dir}: cannot be written ({describe_os_error(exc)})") from None
    return Path(out_dir)


Payload = Union[bytes, str, pd.DataFrame, dict]


def write_into_run(folder: Path, name: str, data: Payload) -> Path:
    """Atomically write one extra file (e.g. ``sim_position.parquet``) into the existing run folder `folder`.

    Args:
        folder: A complete run folder (written by `wpgen plan`).
        name: A file name matching :data:`EXTRA_FILE_PATTERNS` (``sim_*``); an existing file of that name is replaced.
        data: bytes or text as they are, a DataFrame as deterministic parquet with units, a dict as meta-style JSON.

    Returns:
        The path of the file written.

    Raises:
        RunFolderError: `folder` is not a run folder, or the file cannot be written (the folder is then unchanged).
        ValueError: `name` is not a plain file name matching :data:`EXTRA_FILE_PATTERNS`.
    """
    folder = Path(folder)
    if "/" in name or os.sep in name or name in {"", ".", ".."} or not any(fnmatch.fnmatchcase(name, p) for p in EXTRA_FILE_PATTERNS):
        raise ValueError(f"{name!r}: files added to a run folder are named {' or '.join(EXTRA_FILE_PATTERNS)}")
    if not is_run_folder(folder):
        raise RunFolderError(f"{folder}: not a complete run folder; run `wpgen plan` first")
    if isinstance(data, pd.DataFrame):
        payload = parquet_bytes(data)
    elif isinstance(data, dict):
        payload = dumps_json(data).encode()
    elif isinstance(data, str):
        payload = data.encode()
    else:
        payload = bytes(data)
    path = folder / name
    pattern = _sibling_pattern(name, "tmp")
    try:
        for entry in folder.iterdir():
            match = pattern.match(entry.name)
            if match and _is_stale(entry, match.group(2)):
                entry.unlink(missing_ok=True)
        write_file_atomically(path, payload)
    except OSError as exc:
        raise RunFolderError(f"{path}: cannot be written ({describe_os_error(exc)})") from None
    return path


def remove_from_run(folder: Path, name: str) -> None:
    """Remove the extra file `name` (``sim_*``) from run folder `folder`, if it is there.

    Raises:
        RunFolderError: The file cannot be removed.
    """
    if "/" in name or os.sep in name or not any(fnmatch.fnmatchcase(name, p) for p in EXTRA_FILE_PATTERNS):
        raise ValueError(f"{name!r}: only files named {' or '.join(EXTRA_FILE_PATTERNS)} are removed from a run folder")
    path = Path(folder) / name
    try:
        with _signals_deferred():
            path.unlink(missing_ok=True)
    except OSError as exc:
        raise RunFolderError(f"{path}: cannot be removed ({describe_os_error(exc)})") from None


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
    meta = read_meta(path)
    frames = {}
    for name, reader in (("footsteps.csv", pd.read_csv), ("trajectory.parquet", pd.read_parquet)):
        try:
            frames[name] = reader(path / name)
        except (ValueError, OSError, pa.ArrowException) as exc:
            raise RunFolderError(f"{path / name}: cannot be read ({short_reason(exc)})") from None
    return RunFiles(footsteps=frames["footsteps.csv"], trajectory=frames["trajectory.parquet"], meta=meta)


__all__ = [
    "EXTRA_FILE_PATTERNS",
    "FORMAT_VERSION",
    "RUN_FILES",
    "UNITS",
    "RunFiles",
    "RunOwner",
    "atomic_folder",
    "check_format_version",
    "check_plan_readable",
    "check_replaceable",
    "clean_stale_siblings",
    "column_unit",
    "column_units",
    "describe_os_error",
    "dumps_json",
    "foreign_entries",
    "is_run_folder",
    "parquet_bytes",
    "read_meta",
    "read_run",
    "remove_from_run",
    "scenario_sha256",
    "short_reason",
    "stale_siblings",
    "write_file_atomically",
    "write_into_run",
    "write_run",
    "write_table",
]
