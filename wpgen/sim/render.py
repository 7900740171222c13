"""Offscreen pictures of a simulation: MP4 videos and PNG stills from its logged states.

The measured base pose and joints of each logged sample are put back into the MuJoCo scene
and rendered from the tracking camera (``track``, following the CoM). Headless rendering
uses EGL (``MUJOCO_GL=egl``, on the CPU with Mesa here). Video frames are rendered without
shadows and reflections (6x cheaper on a CPU); stills keep them.
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path
from typing import Iterable

import numpy as np
import pandas as pd

from wpgen.errors import InputError, WpgenError
from wpgen.robot import Robot
from wpgen.sim.mjcf_names import CAMERA

VIDEO_SIZE = (640, 360)
"""Video width and height [px]."""

STILL_SIZE = (960, 540)
"""Still width and height [px]."""


class RenderError(WpgenError):
    """Offscreen rendering is not available (no OpenGL context)."""


def check_video_path(path: Path) -> Path:
    """Refuse, before any simulation, a video path that cannot be written (an .mp4 file in a writable folder).

    The folder is probed by creating (and removing) a temporary file in it, as the video is written: a
    temporary sibling renamed into place.

    Raises:
        InputError: One line naming the path and why.
    """
    from wpgen.io import describe_os_error

    path = Path(path)
    if path.suffix.lower() != ".mp4":
        raise InputError(f"--video {path}: the file must end in .mp4")
    if path.is_dir():
        raise InputError(f"--video {path}: is a folder; give the .mp4 file to write")
    folder = path.parent
    if not folder.is_dir():
        raise InputError(f"--video {path}: no such folder {folder}")
    try:
        fd, probe = tempfile.mkstemp(prefix=f".{path.stem}.probe-", suffix=path.suffix, dir=folder)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise InputError(f"--video {path}: cannot write into {folder} ({describe_os_error(exc)})") from None
    if path.exists() and not os.access(path, os.W_OK) and not os.access(folder, os.W_OK):
        raise InputError(f"--video {path}: cannot be replaced (permission denied)")
    return path


def check_snapshot_times(times: Iterable[float], duration: float) -> list[float]:
    """The still times [s], each finite and within the walk (0 to `duration`); raises :class:`InputError` otherwise."""
    times = list(times)
    for t in times:
        if not math.isfinite(t):
            raise InputError(f"--snapshots: {t} is not a time; give finite times in seconds, e.g. 0,1,2")
        if not 0.0 <= t <= duration + 1e-9:
            raise InputError(f"--snapshots: {t:g} s is outside the walk (0 to {duration:g} s)")
    return times


def _renderer(robot: Robot, width: int, height: int):
    import mujoco

    from wpgen.sim.mujoco_index import mujoco_index
    from wpgen.sim.mujoco_model import load_scene

    model = load_scene(robot)
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    try:
        renderer = mujoco.Renderer(model, height, width)
    except Exception as exc:  # no GL context: say what to set, not a traceback
        raise RenderError(f"offscreen rendering failed ({type(exc).__name__}: {exc}); MUJOCO_GL="
                          f"{os.environ.get('MUJOCO_GL')} (egl works headless on the CPU with Mesa)") from exc
    return mujoco, model, mujoco.MjData(model), mujoco_index(robot, model), renderer


def _pose(mujoco, model, data, index, row: pd.Series, joints: tuple[str, ...]) -> None:
    b = index.base_qpos
    data.qpos[:] = model.qpos0
    data.qpos[b : b + 3] = [row["base_x"], row["base_y"], row["base_z"]]
    data.qpos[b + 3 : b + 7] = [row["base_qw"], row["base_qx"], row["base_qy"], row["base_qz"]]
    data.qpos[index.qpos] = [row[f"q_{j}"] for j in joints]
    mujoco.mj_forward(model, data)


def _rows_at(frame: pd.DataFrame, times: Iterable[float]) -> list[pd.Series]:
    t = frame["t"].to_numpy()
    return [frame.iloc[min(int(np.searchsorted(t, s - 1e-9)), len(t) - 1)] for s in times]


def render_video(robot: Robot, frame: pd.DataFrame, path: Path, fps: int = 30, size: tuple[int, int] = VIDEO_SIZE,
                 on_frame=None) -> int:
    """Write an H.264 MP4 of the logged motion at `fps` frames per second; returns the number of frames.

    Written to a temporary sibling and renamed into place when complete.
    """
    import imageio_ffmpeg

    mujoco, model, data, index, renderer = _renderer(robot, *size)
    duration = float(frame["t"].iloc[-1])
    times = np.arange(0.0, duration + 1e-9, 1.0 / fps)
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.tmp-{os.getpid()}{path.suffix}")
    writer = imageio_ffmpeg.write_frames(str(tmp), size, fps=fps, codec="libx264", pix_fmt_out="yuv420p",
                                         quality=6, macro_block_size=8, ffmpeg_log_level="error")
    writer.send(None)
    try:
        for i, row in enumerate(_rows_at(frame, times)):
            _pose(mujoco, model, data, index, row, robot.joints)
            renderer.update_scene(data, camera=CAMERA)
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
            renderer.scene.flags[mujoco.mjtRndFlag.mjRND_REFLECTION] = 0
            writer.send(renderer.render())
            if on_frame is not None:
                on_frame(i + 1, len(times))
        writer.close()
        os.replace(tmp, path)
    except BaseException:
        writer.close()
        tmp.unlink(missing_ok=True)
        raise
    finally:
        renderer.close()
    return len(times)


def render_stills(robot: Robot, frame: pd.DataFrame, times: list[float], folder: Path, prefix: str,
                  size: tuple[int, int] = STILL_SIZE) -> list[Path]:
    """PNG stills of the logged motion at `times` [s], named ``<prefix>_<t>s.png`` in `folder`."""
    from PIL import Image

    mujoco, model, data, index, renderer = _renderer(robot, *size)
    paths = []
    try:
        for t, row in zip(times, _rows_at(frame, times)):
            _pose(mujoco, model, data, index, row, robot.joints)
            renderer.update_scene(data, camera=CAMERA)
            path = Path(folder) / f"{prefix}_{t:g}s.png"
            tmp = path.with_name(f".{path.name}.tmp-{os.getpid()}")
            Image.fromarray(renderer.render()).save(tmp, format="PNG")
            os.replace(tmp, path)
            paths.append(path)
    finally:
        renderer.close()
    return paths


__all__ = ["CAMERA", "RenderError", "check_snapshot_times", "check_video_path", "render_stills", "render_video"]
