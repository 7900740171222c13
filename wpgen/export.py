"""``wpgen export RUN``: the planned joint trajectory of a run folder, for a robot (csv, npz or json).

What is written, at the plan's 10 ms samples or resampled at ``--rate`` [Hz]:

- ``t`` [s]; per joint, in ``meta.json``'s ``joints`` order, the position ``q_<joint>`` [rad],
  velocity ``dq_<joint>`` [rad/s] and acceleration ``ddq_<joint>`` [rad/s2] (``--degrees``: deg, deg/s, deg/s2);
- the references: base pose ``base_x|y|z`` [m], ``base_qw|qx|qy|qz``; CoM ``com_x|y|z`` [m];
  planned ZMP ``zmp_x|y`` [m]; sole poses ``lfoot_x|y|z`` [m], ``lfoot_yaw`` [rad], ``rfoot_*``;
- the contact schedule: ``lfoot_contact``, ``rfoot_contact`` (1 on the ground) and ``left_load`` (share of
  the weight on the left foot, in [0, 1]).

**Interpolation: linear, as wpgen plays the set-points.** The simulator's position mode
(:meth:`wpgen.sim.plant.MujocoPlant.step_position`) moves each joint set-point linearly from one 10 ms
sample to the next, so the commanded motion *is* the piecewise-linear interpolant of the samples. The
export describes that motion:

- position at time t: the linear interpolation between the samples around t (exactly the samples at
  the sample times);
- velocity: the slope of the segment that contains t (piecewise constant; 0 after the last sample,
  where the set-point is held), so ``q_{k+1} = q_k + dt dq_k`` holds exactly at the samples;
- acceleration: the jump of that slope at the segment's first sample spread over the 10 ms,
  ``ddq_k = (dq_k - dq_{k-1}) / dt = (q_{k+1} - 2 q_k + q_{k-1}) / dt^2`` (the second difference; the
  motion starts from rest, ``dq_{-1} = 0``), held over the segment. The true acceleration of a
  piecewise-linear motion is zero between samples and impulsive at them: this is its finite,
  consistent counterpart (``dq_k = dq_{k-1} + dt ddq_k`` exactly).

A cubic spline would give smooth velocities, but it would command positions between the samples
that the simulation never validated (and overshoot around the steps' corners); the samples come
from an IK solved every 10 ms, with no smoother signal behind them. Resampling at a multiple of
100 Hz loses nothing and finite differences of the exported positions equal the exported velocities;
at a lower rate the positions are samples of the same motion and the velocities its slope at those
instants (not the chords between exported samples).

Base and CoM positions, ZMP, sole positions and the load share are interpolated linearly too (yaws along
the shorter arc, the base quaternion component-wise then normalised); the contact flags are held from
the last sample at or before t (they switch at samples).

Units are in the file: a ``# units:`` comment line in csv (one per column, read with
``pandas.read_csv(path, comment="#")``), a ``units`` JSON entry in npz and json (one per array). The file is
written atomically; :func:`read_export` reads any of the three formats back into the flat columns.
"""

from __future__ import annotations

import io
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from wpgen.errors import InputError, RunFolderError
from wpgen.io import describe_os_error, is_run_folder, read_run, write_file_atomically

FORMATS = ("csv", "npz", "json")
"""The file formats of ``wpgen export``."""

EXPORT_FORMAT_VERSION = 1
"""Version of the exported file layout (``info.format_version``)."""

MAX_RATE = 1000.0
"""Largest ``--rate`` [Hz]: the physics rate and iCub's joint loops (a 30 s walk is then 30 001 rows, ~50 MB of csv)."""

TIME_TOLERANCE = 1e-9
"""[s] an export time this close to a sample counts as that sample."""

INTERPOLATION = (
    "positions linear between the plan's samples (as wpgen's position mode plays the set-points); velocities the "
    "slope of the segment holding t (0 after the last sample); accelerations (dq_k - dq_(k-1))/dt held over the "
    "segment (dq_(-1) = 0); contacts held from the last sample"
)

REFERENCE_GROUPS: tuple[tuple[str, tuple[str, ...], str], ...] = (
    ("base_position", ("base_x", "base_y", "base_z"), "m"),
    ("base_quat_wxyz", ("base_qw", "base_qx", "base_qy", "base_qz"), "1"),
    ("com", ("com_x", "com_y", "com_z"), "m"),
    ("zmp", ("zmp_x", "zmp_y"), "m"),
    ("lfoot_position", ("lfoot_x", "lfoot_y", "lfoot_z"), "m"),
    ("lfoot_yaw", ("lfoot_yaw",), "angle"),
    ("rfoot_position", ("rfoot_x", "rfoot_y", "rfoot_z"), "m"),
    ("rfoot_yaw", ("rfoot_yaw",), "angle"),
    ("contact", ("lfoot_contact", "rfoot_contact"), "1"),
    ("left_load", ("left_load",), "1"),
)
"""(array name in npz/json, its columns in trajectory.parquet and csv, unit; "angle": rad or deg)."""

YAW_COLUMNS = ("lfoot_yaw", "rfoot_yaw")
QUATERNION_COLUMNS = ("base_qw", "base_qx", "base_qy", "base_qz")
CONTACT_COLUMNS = ("lfoot_contact", "rfoot_contact")


@dataclass(frozen=True)
class Export:
    """A run's joint trajectory ready to write.

    Attributes:
        frame: One row per export time, the flat columns (csv's).
        groups: Array name -> its columns in `frame` (npz/json arrays; the joint groups are ``q``, ``dq``, ``ddq``).
        units: Array name -> unit (UCUM: "rad", "deg/s", "m", "1", ...).
        info: Run, scenario, robot, joints, rate [Hz], interpolation, format version.
    """

    frame: pd.DataFrame
    groups: dict[str, tuple[str, ...]]
    units: dict[str, str]
    info: dict[str, Any]

    def column_units(self) -> list[str]:
        """The unit of every column of `frame`, in order."""
        by_column = {c: self.units[g] for g, columns in self.groups.items() for c in columns}
        return [by_column[c] for c in self.frame.columns]


def parse_rate(value: str | float | None) -> float | None:
    """The ``--rate`` [Hz], or None for the plan's own samples.

    Raises:
        InputError: not a number, not finite, <= 0 or above :data:`MAX_RATE`.
    """
    if value is None:
        return None
    try:
        rate = float(value)
    except (TypeError, ValueError):
        raise InputError(f"--rate: expected a rate in Hz, got {value!r}") from None
    if not math.isfinite(rate) or rate <= 0:
        raise InputError(f"--rate: must be a finite rate > 0 Hz, got {value}")
    if rate > MAX_RATE:
        raise InputError(f"--rate: at most {MAX_RATE:g} Hz, got {value}")
    return rate


def parse_format(fmt: str | None, out: Path | None) -> str:
    """The file format: ``fmt``, else ``out``'s suffix when it is one of :data:`FORMATS`, else csv.

    Raises:
        InputError: an unknown format, or one that contradicts the suffix of `out`.
    """
    suffix = out.suffix.lower().lstrip(".") if out is not None else ""
    if fmt is None:
        return suffix if suffix in FORMATS else "csv"
    chosen = str(fmt).lower()
    if chosen not in FORMATS:
        raise InputError(f"--format: unknown format {fmt!r}; expected one of {', '.join(FORMATS)}")
    if suffix in FORMATS and suffix != chosen:
        raise InputError(f"--out {out}: the suffix .{suffix} contradicts --format {chosen}")
    return chosen


def _segments(t: np.ndarray, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(index k of the sample starting the segment that holds each time, time since that sample [s])."""
    k = np.clip(np.searchsorted(t, times + TIME_TOLERANCE, side="right") - 1, 0, len(t) - 1)
    return k, np.maximum(times - t[k], 0.0)


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2 * np.pi) - np.pi


def joint_motion(q: np.ndarray, t: np.ndarray, times: np.ndarray, dt: float) -> tuple[np.ndarray, ...]:
    """Positions, velocities and accelerations at `times` of the piecewise-linear motion through samples `q`.

    Args:
        q: (N, J) samples [rad] at the uniform times `t` (N,) [s], spaced `dt` [s].
        times: (M,) export times [s] within [t[0], t[-1]].
        dt: Sample period [s].

    Returns:
        (M, J) positions [rad], velocities [rad/s] (slope of the segment; 0 after the last sample) and
        accelerations [rad/s2] ((v_k - v_(k-1)) / dt, v_(-1) = 0, held over segment k).
    """
    slope = np.zeros_like(q)
    slope[:-1] = np.diff(q, axis=0) / dt
    accel = np.diff(slope, axis=0, prepend=np.zeros((1, q.shape[1]))) / dt
    k, tau = _segments(t, times)
    return q[k] + tau[:, None] * slope[k], slope[k], accel[k]


def _linear(values: np.ndarray, k: np.ndarray, fraction: np.ndarray) -> np.ndarray:
    """Linear interpolation of (N, C) `values` at fraction [0, 1) of segment k (the last sample is held)."""
    following = values[np.minimum(k + 1, len(values) - 1)]
    return values[k] + fraction[:, None] * (following - values[k])


def resample(trajectory: pd.DataFrame, joints: list[str], dt: float, rate: float | None,
             degrees: bool = False) -> pd.DataFrame:
    """The flat export columns of a plan's trajectory, at its samples (`rate` None) or every 1/`rate` s.

    Args:
        trajectory: trajectory.parquet (``t``, ``q_<joint>``, base, CoM, ZMP, soles, contacts).
        joints: Joint names, in the order to write.
        dt: The plan's sample period [s].
        rate: Export rate [Hz], or None for the plan's own sample times.
        degrees: Angles (joints, their rates, yaws) in degrees instead of radians.
    """
    t = trajectory["t"].to_numpy(float)
    times = t.copy() if rate is None else t[0] + np.arange(int(math.floor((t[-1] - t[0]) * rate + 1e-6)) + 1) / rate
    k, tau = _segments(t, times)
    fraction = tau / dt
    q_columns = [f"q_{j}" for j in joints]
    q, dq, ddq = joint_motion(trajectory[q_columns].to_numpy(float), t, times, dt)
    scale = 180.0 / math.pi if degrees else 1.0
    columns: dict[str, np.ndarray] = {"t": times}
    columns.update({f"q_{j}": scale * q[:, i] for i, j in enumerate(joints)})
    columns.update({f"dq_{j}": scale * dq[:, i] for i, j in enumerate(joints)})
    columns.update({f"ddq_{j}": scale * ddq[:, i] for i, j in enumerate(joints)})
    for _, names, _unit in REFERENCE_GROUPS:
        for name in names:
            values = trajectory[name].to_numpy(float)
            if name in CONTACT_COLUMNS:
                columns[name] = trajectory[name].to_numpy()[k]
            elif name in YAW_COLUMNS:
                step = _wrap(np.diff(values, append=values[-1]))
                columns[name] = scale * (values[k] + fraction * step[k])
            elif name not in QUATERNION_COLUMNS:
                columns[name] = _linear(values[:, None], k, fraction)[:, 0]
    quat = trajectory[list(QUATERNION_COLUMNS)].to_numpy(float)
    following = quat[np.minimum(k + 1, len(quat) - 1)]
    following *= np.where(np.sum(quat[k] * following, axis=1) < 0, -1.0, 1.0)[:, None]  # same hemisphere
    blended = quat[k] + fraction[:, None] * (following - quat[k])
    blended /= np.linalg.norm(blended, axis=1, keepdims=True)
    for i, name in enumerate(QUATERNION_COLUMNS):
        columns[name] = blended[:, i]
    order = ["t", *(f"{p}_{j}" for p in ("q", "dq", "ddq") for j in joints),
             *(name for _, names, _unit in REFERENCE_GROUPS for name in names)]
    return pd.DataFrame({name: columns[name] for name in order})


def _required_columns(joints: list[str]) -> list[str]:
    return ["t", *(f"q_{j}" for j in joints), *(name for _, names, _unit in REFERENCE_GROUPS for name in names)]


def build_export(run: Path, rate: str | float | None = None, degrees: bool = False) -> Export:
    """Read run folder `run` and compute its export (see the module docstring).

    Raises:
        RunFolderError: not a run folder, unreadable, or missing columns / joints.
        InputError: a bad `rate`.
    """
    run = Path(run)
    hz = parse_rate(rate)
    if not is_run_folder(run):
        raise RunFolderError(f"{run}: not a run folder (no footsteps.csv, trajectory.parquet and meta.json); "
                             "give a folder written by `wpgen plan`")
    files = read_run(run)
    meta, trajectory = files.meta, files.trajectory
    joints = meta.get("joints") if isinstance(meta, dict) else None
    if not isinstance(joints, list) or not joints or not all(isinstance(j, str) for j in joints):
        raise RunFolderError(f"{run / 'meta.json'}: no list of joint names under 'joints'")
    missing = [c for c in _required_columns(joints) if c not in trajectory.columns]
    if missing:
        shown = ", ".join(missing[:5]) + (f" and {len(missing) - 5} more" if len(missing) > 5 else "")
        raise RunFolderError(f"{run / 'trajectory.parquet'}: missing columns {shown}")
    t = trajectory["t"].to_numpy(float)
    if len(t) < 2:
        raise RunFolderError(f"{run / 'trajectory.parquet'}: fewer than 2 samples")
    dt = float(np.median(np.diff(t)))
    values = trajectory[_required_columns(joints)].to_numpy(float)
    if not (dt > 0 and np.all(np.abs(np.diff(t) - dt) <= TIME_TOLERANCE)):
        raise RunFolderError(f"{run / 'trajectory.parquet'}: the samples are not evenly spaced in t")
    if not np.all(np.isfinite(values)):
        raise RunFolderError(f"{run / 'trajectory.parquet'}: holds non-finite values")
    frame = resample(trajectory, joints, dt, hz, degrees)
    angle = "deg" if degrees else "rad"
    groups: dict[str, tuple[str, ...]] = {"t": ("t",)}
    units = {"t": "s"}
    for prefix, unit in (("q", angle), ("dq", f"{angle}/s"), ("ddq", f"{angle}/s2")):
        groups[prefix] = tuple(f"{prefix}_{j}" for j in joints)
        units[prefix] = unit
    for name, columns, unit in REFERENCE_GROUPS:
        groups[name] = columns
        units[name] = angle if unit == "angle" else unit
    info = {
        "format": "wpgen joint trajectory",
        "format_version": EXPORT_FORMAT_VERSION,
        "run": str(run),
        "scenario": meta.get("scenario"),
        "robot": meta.get("robot"),
        "plan_wpgen_version": meta.get("wpgen_version"),
        "joints": list(joints),
        "plan_dt": round(dt, 12),
        "rate": hz if hz is not None else round(1.0 / dt, 9),
        "resampled": hz is not None,
        "samples": len(frame),
        "degrees": bool(degrees),
        "interpolation": INTERPOLATION,
    }
    return Export(frame=frame, groups=groups, units=units, info=info)


def _csv_bytes(export: Export) -> bytes:
    info = export.info
    header = [
        f"# {info['format']} (format {info['format_version']}) of run {info['run']}: scenario {info['scenario']}, "
        f"robot {info['robot']}, {info['samples']} samples at {info['rate']:g} Hz"
        + (" (resampled)" if info["resampled"] else " (the plan's samples)"),
        f"# joints: {' '.join(info['joints'])}",
        f"# interpolation: {info['interpolation']}",
        "# units: " + ",".join(export.column_units()),
    ]
    text = io.StringIO()
    text.write("\n".join(header) + "\n")
    export.frame.to_csv(text, index=False, lineterminator="\n")
    return text.getvalue().encode()


def _arrays(export: Export) -> dict[str, np.ndarray]:
    out: dict[str, np.ndarray] = {}
    for name, columns in export.groups.items():
        block = export.frame[list(columns)].to_numpy()
        out[name] = block[:, 0] if len(columns) == 1 and name not in ("q", "dq", "ddq") else block
    return out


def _npz_bytes(export: Export) -> bytes:
    buffer = io.BytesIO()
    arrays: dict[str, Any] = dict(_arrays(export))
    arrays.update(
        joints=np.array(export.info["joints"]),
        units=np.array(json.dumps(export.units)),
        columns=np.array(json.dumps({k: list(v) for k, v in export.groups.items()})),
        info=np.array(json.dumps(export.info)),
    )
    np.savez_compressed(buffer, **arrays)
    return buffer.getvalue()


def _json_bytes(export: Export) -> bytes:
    data: dict[str, Any] = {"info": export.info, "units": export.units,
                            "columns": {k: list(v) for k, v in export.groups.items()}}
    data.update({name: array.tolist() for name, array in _arrays(export).items()})
    return (json.dumps(data, allow_nan=False) + "\n").encode()


WRITERS = {"csv": _csv_bytes, "npz": _npz_bytes, "json": _json_bytes}


def default_output(run: Path, fmt: str) -> Path:
    """``<RUN>_joints.<format>`` beside the run folder (a file inside it would be foreign to re-planning)."""
    run = Path(run)
    parent = run.parent if run.name not in ("", ".", "..") else run.resolve().parent
    return parent / f"{run.resolve().name}_joints.{fmt}"


def _check_output(out: Path, run: Path) -> None:
    if out.is_dir():
        raise InputError(f"--out {out}: is a folder; give a file name")
    parent = out.parent if str(out.parent) else Path(".")
    if not parent.is_dir():
        raise InputError(f"--out {out}: no such folder {parent}")
    if parent.resolve() == Path(run).resolve():
        raise InputError(f"--out {out}: inside the run folder, where `wpgen plan` could no longer replace it; "
                         "write it elsewhere")


def export_run(run: Path, out: Path | None = None, *, fmt: str | None = None, rate: str | float | None = None,
               degrees: bool = False) -> Path:
    """Write the joint trajectory of run folder `run` (``wpgen export``); returns the written file.

    Args:
        run: A run folder written by ``wpgen plan``.
        out: The file (default :func:`default_output`).
        fmt: "csv", "npz" or "json" (default: `out`'s suffix, else csv).
        rate: Export rate [Hz] (default: the plan's samples, 100 Hz).
        degrees: Angles in degrees.

    Raises:
        InputError: bad format, rate, output path or run folder (exit 2); nothing is written.
    """
    chosen = parse_format(fmt, Path(out) if out is not None else None)
    parse_rate(rate)
    target = Path(out) if out is not None else default_output(run, chosen)
    if is_run_folder(Path(run)):
        _check_output(target, run)
    export = build_export(run, rate, degrees)
    payload = WRITERS[chosen](export)
    try:
        write_file_atomically(target, payload)
    except OSError as exc:
        raise InputError(f"--out {target}: cannot be written ({describe_os_error(exc)})") from None
    return target


def read_export(path: Path) -> tuple[pd.DataFrame, dict[str, str], dict[str, Any]]:
    """Read a file of ``wpgen export`` back: (flat columns as in csv, unit per column, info).

    The format is taken from the suffix (.csv, .npz, .json). The info of a csv is its first header line
    and joints only.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix == ".csv":
        lines = []
        with path.open() as handle:
            for line in handle:
                if not line.startswith("#"):
                    break
                lines.append(line[1:].strip())
        frame = pd.read_csv(path, comment="#")
        unit_line = next(line for line in lines if line.startswith("units:"))
        csv_units = dict(zip(frame.columns, unit_line.split(":", 1)[1].strip().split(","), strict=True))
        joints_line = next(line for line in lines if line.startswith("joints:"))
        return frame, csv_units, {"header": lines[0], "joints": joints_line.split(":", 1)[1].split()}
    if suffix == ".npz":
        with np.load(path, allow_pickle=False) as data:
            groups = json.loads(str(data["columns"]))
            group_units = json.loads(str(data["units"]))
            info = json.loads(str(data["info"]))
            arrays = {name: data[name] for name in groups}
    elif suffix == ".json":
        raw = json.loads(path.read_text())
        groups, group_units, info = raw["columns"], raw["units"], raw["info"]
        arrays = {name: np.asarray(raw[name]) for name in groups}
    else:
        raise InputError(f"{path}: unknown export format {suffix!r}; expected .csv, .npz or .json")
    columns: dict[str, np.ndarray] = {}
    units: dict[str, str] = {}
    for name, names in groups.items():
        block = arrays[name].reshape(len(arrays["t"]), -1)
        for i, column in enumerate(names):
            columns[column] = block[:, i]
            units[column] = group_units[name]
    return pd.DataFrame(columns), units, info


__all__ = [
    "EXPORT_FORMAT_VERSION",
    "FORMATS",
    "INTERPOLATION",
    "MAX_RATE",
    "Export",
    "build_export",
    "default_output",
    "export_run",
    "joint_motion",
    "parse_format",
    "parse_rate",
    "read_export",
    "resample",
]
