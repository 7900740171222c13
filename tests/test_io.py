"""Run folders are written atomically: a failure leaves neither half-written files nor a destroyed previous run."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from wpgen.errors import RunFolderError
from wpgen.io import RunFiles, atomic_folder, read_run, write_run


def _files(value: float) -> RunFiles:
    return RunFiles(
        footsteps=pd.DataFrame({"foot": ["left", "right"], "x": [0.0, 0.0], "y": [0.07, -0.07], "yaw": [0.0, 0.0],
                                "impact_time": [0.0, 0.0], "lift_time": [float("nan")] * 2}),
        trajectory=pd.DataFrame({"t": [0.0, 0.01], "com_x": [value, value]}),
        meta={"format_version": 1, "value": value},
    )


def test_write_and_read_back(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    back = read_run(run)
    assert back.meta["value"] == 1.0
    assert back.trajectory.com_x.tolist() == [1.0, 1.0]
    assert pd.isna(back.footsteps.lift_time).all()


def test_failure_keeps_previous_run(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    with pytest.raises(RuntimeError):
        with atomic_folder(run) as tmp:
            (tmp / "meta.json").write_text("{half")
            raise RuntimeError("interrupted")
    assert read_run(run).meta["value"] == 1.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_rewrite_replaces_whole_folder(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    (run / "stale.txt").write_text("old")
    write_run(run, _files(2.0))
    assert read_run(run).meta["value"] == 2.0
    assert not (run / "stale.txt").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_deterministic_parquet(tmp_path: Path) -> None:
    a = write_run(tmp_path / "a", _files(3.0))
    b = write_run(tmp_path / "b", _files(3.0))
    assert (a / "trajectory.parquet").read_bytes() == (b / "trajectory.parquet").read_bytes()


def test_read_incomplete_folder(tmp_path: Path) -> None:
    (tmp_path / "meta.json").write_text("{}")
    with pytest.raises(RunFolderError, match="missing footsteps.csv, trajectory.parquet"):
        read_run(tmp_path)


def test_never_replaces_what_is_not_a_run(tmp_path: Path) -> None:
    precious = tmp_path / "notes"
    precious.mkdir()
    (precious / "thesis.tex").write_text("years of work")
    with pytest.raises(RunFolderError, match="not a wpgen run folder"):
        write_run(precious, _files(1.0))
    assert (precious / "thesis.tex").read_text() == "years of work"
    a_file = tmp_path / "file.txt"
    a_file.write_text("keep")
    with pytest.raises(RunFolderError, match="not a folder"):
        write_run(a_file, _files(1.0))
    assert a_file.read_text() == "keep"
    empty = tmp_path / "empty"
    empty.mkdir()
    assert read_run(write_run(empty, _files(4.0))).meta["value"] == 4.0


def test_run_folder_permissions_follow_the_umask(tmp_path: Path) -> None:
    import os
    import stat

    old = os.umask(0o022)
    try:
        run = write_run(tmp_path / "run", _files(1.0))
    finally:
        os.umask(old)
    assert stat.S_IMODE(run.stat().st_mode) == 0o755
