"""Run folders are written atomically: a failure leaves neither half-written files nor a destroyed previous run."""

from __future__ import annotations

import errno
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
import types
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq
import pytest

from wpgen.errors import RunFolderError, Terminated
from wpgen.io import (
    RunFiles,
    RunOwner,
    atomic_folder,
    check_replaceable,
    clean_stale_siblings,
    column_unit,
    column_units,
    dumps_json,
    read_meta,
    read_run,
    scenario_sha256,
    write_into_run,
    write_run,
)


def _files(value: float, scenario: str = "walk") -> RunFiles:
    return RunFiles(
        footsteps=pd.DataFrame({"foot": ["left", "right"], "x": [0.0, 0.0], "y": [0.07, -0.07], "yaw": [0.0, 0.0],
                                "impact_time": [0.0, 0.0], "lift_time": [float("nan")] * 2}),
        trajectory=pd.DataFrame({"t": [0.0, 0.01], "com_x": [value, value]}),
        meta={"format_version": 1, "scenario": scenario, "value": value},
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


def test_rewrite_replaces_whole_folder_and_drops_the_old_plans_simulations(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    write_into_run(run, "sim_position.json", {"mode": "position"})
    write_into_run(run, "sim_position.mp4", b"video")
    write_run(run, _files(2.0))
    assert read_run(run).meta["value"] == 2.0
    assert sorted(p.name for p in run.iterdir()) == ["footsteps.csv", "meta.json", "trajectory.parquet"]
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
    import stat

    old = os.umask(0o022)
    try:
        run = write_run(tmp_path / "run", _files(1.0))
    finally:
        os.umask(old)
    assert stat.S_IMODE(run.stat().st_mode) == 0o755


# --- Replacing a run folder: user files, other scenarios -------------------------------------------------------------


@pytest.mark.parametrize("extra", ["notes.txt", "figures/", ".hidden", "sim.txt"])
def test_replacing_a_run_never_deletes_files_wpgen_did_not_write(tmp_path: Path, extra: str) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    if extra.endswith("/"):
        (run / extra).mkdir()
        (run / extra / "fig.png").write_bytes(b"png")
    else:
        (run / extra).write_text("mine")
    with pytest.raises(RunFolderError, match=rf"holds files wpgen did not write \({extra}\); refusing to delete them"):
        write_run(run, _files(2.0))
    assert read_run(run).meta["value"] == 1.0
    assert (run / extra).exists()


def test_another_scenarios_run_is_replaced_only_with_force(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0, scenario="turn_right"))
    with pytest.raises(RunFolderError, match="holds the plan of scenario 'turn_right', not of 'straight'; use --force"):
        write_run(run, _files(2.0, scenario="straight"))
    assert read_run(run).meta["scenario"] == "turn_right"
    write_run(run, _files(2.0, scenario="straight"), force=True)
    assert read_run(run).meta["scenario"] == "straight"
    (run / "meta.json").write_text("{broken")
    with pytest.raises(RunFolderError, match=r"meta.json: not valid JSON \(line 1: .*\); use --force"):
        check_replaceable(run, "straight")
    check_replaceable(run, "straight", force=True)


# --- Durability: fsync before the renames; stale siblings of killed runs ---------------------------------------------


def test_files_and_folders_are_flushed_before_the_rename(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    events: list[tuple[str, str]] = []
    real_fsync, real_rename = os.fsync, os.rename

    def fsync(fd: int) -> None:
        events.append(("fsync", os.readlink(f"/proc/self/fd/{fd}")))
        real_fsync(fd)

    def rename(src: str, dst: str) -> None:
        events.append(("rename", str(src)))
        real_rename(src, dst)

    monkeypatch.setattr(os, "fsync", fsync)
    monkeypatch.setattr(os, "rename", rename)
    write_run(tmp_path / "run", _files(1.0))
    (rename_at, tmp), = [(i, p) for i, (kind, p) in enumerate(events) if kind == "rename"]
    flushed_before = {p for kind, p in events[:rename_at] if kind == "fsync"}
    assert {f"{tmp}/footsteps.csv", f"{tmp}/trajectory.parquet", f"{tmp}/meta.json", tmp} <= flushed_before
    assert ("fsync", str(tmp_path)) in events[rename_at:]  # the rename itself is made durable


def _dead_pid() -> int:
    child = subprocess.Popen([sys.executable, "-c", "pass"])
    child.wait()
    return child.pid


def test_stale_siblings_of_dead_runs_are_removed_live_ones_kept(tmp_path: Path) -> None:
    dead = _dead_pid()
    stale_tmp = tmp_path / f".run.tmp-{dead}-abc123"
    stale_tmp.mkdir()
    (stale_tmp / "meta.json").write_text("{half")
    stale_old = tmp_path / f".run.old-{dead}-def456"
    write_run(stale_old / "run", _files(0.5))
    live = tmp_path / f".run.tmp-{os.getppid()}-ghi789"  # e.g. a concurrent run still writing
    live.mkdir()
    other = tmp_path / f".other.tmp-{dead}-jkl012"  # another run's sibling: not ours to judge here
    other.mkdir()
    write_run(tmp_path / "run", _files(1.0))
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted([live.name, other.name, "run"])
    assert read_run(tmp_path / "run").meta["value"] == 1.0


def test_a_previous_run_caught_between_the_renames_is_put_back(tmp_path: Path) -> None:
    old = tmp_path / f".run.old-{_dead_pid()}-abc123"
    write_run(old / "run", _files(0.5))  # killed after moving the old run aside, before renaming the new one in
    clean_stale_siblings(tmp_path / "run")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]
    assert read_run(tmp_path / "run").meta["value"] == 0.5


def test_temporary_folders_carry_the_pid(tmp_path: Path) -> None:
    with atomic_folder(tmp_path / "run") as tmp:
        assert tmp.name.startswith(f".run.tmp-{os.getpid()}-")


# --- Signals: a SIGTERM while writing leaves the previous run; during the renames it waits --------------------------


def _raise_terminated(signum: int, frame: object) -> None:
    raise Terminated()


def test_sigterm_while_writing_keeps_the_previous_run(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    previous = signal.signal(signal.SIGTERM, _raise_terminated)
    try:
        with pytest.raises(Terminated):
            with atomic_folder(run) as tmp:
                (tmp / "meta.json").write_text("{half")
                os.kill(os.getpid(), signal.SIGTERM)
                time.sleep(1)  # the handler raises here
    finally:
        signal.signal(signal.SIGTERM, previous)
    assert read_run(run).meta["value"] == 1.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def test_signal_during_the_renames_is_held_until_the_new_run_is_in_place(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    real_rename = os.rename

    def rename(src: str, dst: str) -> None:
        os.kill(os.getpid(), signal.SIGINT)  # Ctrl-C between moving the old run aside and renaming the new one in
        time.sleep(0.05)
        real_rename(src, dst)

    monkeypatch.setattr(os, "rename", rename)
    with pytest.raises(KeyboardInterrupt):
        write_run(run, _files(2.0))
    monkeypatch.undo()
    assert read_run(run).meta["value"] == 2.0
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# --- Error messages name the cause ------------------------------------------------------------------------------------


@pytest.mark.parametrize(("code", "reason"), [(errno.EROFS, "read-only file system"), (errno.EACCES, "permission denied")])
def test_write_errors_name_their_cause(tmp_path: Path, monkeypatch: pytest.MonkeyPatch, code: int, reason: str) -> None:
    def refuse(*args: object, **kwargs: object) -> str:
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(tempfile, "mkdtemp", refuse)
    with pytest.raises(RunFolderError, match=rf"run: cannot be written \({reason}\)$"):
        write_run(tmp_path / "run", _files(1.0))


def test_read_only_file_system_is_named_before_any_work(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    real = os.statvfs
    monkeypatch.setattr(os, "statvfs", lambda p: types.SimpleNamespace(f_flag=real(p).f_flag | os.ST_RDONLY))
    with pytest.raises(RunFolderError, match=r"cannot write into .* \(read-only file system\)"):
        check_replaceable(tmp_path / "run")
    monkeypatch.setattr(os, "statvfs", real)
    monkeypatch.setattr(os, "access", lambda p, mode: False)
    with pytest.raises(RunFolderError, match=r"cannot write into .* \(permission denied\)"):
        check_replaceable(tmp_path / "run")


# --- One extra file into a run folder (for `wpgen simulate`) ---------------------------------------------------------


def test_write_into_run(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    frame = pd.DataFrame({"t": [0.0, 0.01], "lfoot_fz": [100.0, 101.0], "tau_l_knee": [1.0, 2.0]})
    path = write_into_run(run, "sim_position.parquet", frame)
    assert path == run / "sim_position.parquet"
    assert pd.read_parquet(path).equals(frame)
    assert column_units(path) == {"t": "s", "lfoot_fz": "N", "tau_l_knee": "N.m"}
    write_into_run(run, "sim_position.json", {"rms": -0.053500000000000006})
    assert (run / "sim_position.json").read_text() == '{\n  "rms": -0.0535\n}\n'
    write_into_run(run, "sim_position.json", "replaced")
    assert (run / "sim_position.json").read_text() == "replaced"
    assert sorted(p.name for p in run.iterdir()) == [
        "footsteps.csv", "meta.json", "sim_position.json", "sim_position.parquet", "trajectory.parquet"]
    assert read_run(write_run(run, _files(2.0))).meta["value"] == 2.0  # wpgen's own files do not block a re-plan


@pytest.mark.parametrize("name", ["notes.txt", "meta.json", "../sim_x.json", "sub/sim_x.json", ""])
def test_write_into_run_refuses_other_names(tmp_path: Path, name: str) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    with pytest.raises(ValueError, match="files added to a run folder are named sim_"):
        write_into_run(run, name, b"x")
    assert read_run(run).meta["value"] == 1.0


def test_write_into_run_needs_a_run_folder_and_is_atomic(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    with pytest.raises(RunFolderError, match="not a complete run folder"):
        write_into_run(tmp_path, "sim_position.json", b"{}")
    run = write_run(tmp_path / "run", _files(1.0))
    write_into_run(run, "sim_position.json", b"old")

    def fail(src: str, dst: str) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(os, "replace", fail)
    with pytest.raises(RunFolderError, match=r"sim_position.json: cannot be written \(no space left on device\)"):
        write_into_run(run, "sim_position.json", b"new")
    monkeypatch.undo()
    assert (run / "sim_position.json").read_bytes() == b"old"
    assert sorted(p.name for p in run.iterdir()) == ["footsteps.csv", "meta.json", "sim_position.json", "trajectory.parquet"]


def test_write_into_run_removes_its_stale_temporary_files(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    (run / f".sim_position.parquet.tmp-{_dead_pid()}-abc").write_bytes(b"half")
    write_run(run, _files(2.0))  # a killed write_into_run's temporary file is wpgen's own: no refusal
    (run / f".sim_position.json.tmp-{_dead_pid()}-abc").write_bytes(b"half")
    write_into_run(run, "sim_position.json", b"{}")
    assert sorted(p.name for p in run.iterdir()) == ["footsteps.csv", "meta.json", "sim_position.json", "trajectory.parquet"]


# --- File formats ------------------------------------------------------------------------------------------------------


def test_meta_floats_have_no_binary_noise_except_the_scenario() -> None:
    text = dumps_json({"a": -0.053500000000000006, "b": [0.1 + 0.2, 1e-20 / 3], "c": float("nan"), "n": 3,
                       "scenario_spec": {"x": 0.1 + 0.2}})
    assert json.loads(text) == {"a": -0.0535, "b": [0.3, 3.33333333333e-21], "c": None, "n": 3,
                                "scenario_spec": {"x": 0.30000000000000004}}


@pytest.mark.parametrize(("column", "unit"), [
    ("t", "s"), ("com_x", "m"), ("zmp_ref_y", "m"), ("lfoot_yaw", "rad"), ("rfoot_z", "m"), ("lfoot_contact", "1"),
    ("left_load", "1"), ("base_qw", "1"), ("base_z", "m"), ("q_l_knee", "rad"), ("com_vx", "m/s"), ("com_ay", "m/s2"),
    ("zmp_slack", "m"), ("lfoot_ref_yaw", "rad"), ("cop_x", "m"), ("rfoot_fz", "N"), ("tau_torso_pitch", "N.m"),
    ("mystery", None),
])
def test_column_units(column: str, unit: str | None) -> None:
    assert column_unit(column) == unit


def test_parquet_fields_carry_units(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    assert column_units(run / "trajectory.parquet") == {"t": "s", "com_x": "m"}
    assert pq.read_schema(run / "trajectory.parquet").field("t").metadata == {b"unit": b"s"}


def test_unnamed_siblings_of_older_versions_are_stale_after_an_hour(tmp_path: Path) -> None:
    old, fresh = tmp_path / ".run.tmp-k2x9_q0a", tmp_path / ".run.old-z8y7w6v5"
    old.mkdir()
    fresh.mkdir()
    os.utime(old, (time.time() - 7200, time.time() - 7200))
    write_run(tmp_path / "run", _files(1.0))
    assert sorted(p.name for p in tmp_path.iterdir()) == [fresh.name, "run"]


def _planned(spec: dict, scenario: str = "walk") -> RunFiles:
    files = _files(1.0, scenario)
    return RunFiles(files.footsteps, files.trajectory, {**files.meta, "scenario_spec": spec})


def test_a_run_folder_belongs_to_one_scenario_content_or_file(tmp_path: Path) -> None:
    """Same name, other file, other content: refused without --force, naming the file that made the folder."""
    spec, tweaked = {"name": "walk", "duration": 6.5}, {"name": "walk", "duration": 7.0}
    first, second = tmp_path / "walk.yaml", tmp_path / "walk_tweaked.yaml"
    run = write_run(tmp_path / "run", _planned(spec), source=first)
    meta = read_meta(run)
    assert meta["scenario_sha256"] == scenario_sha256(spec) == scenario_sha256(dict(reversed(spec.items())))
    assert meta["scenario_file"] == str(first.resolve())
    write_into_run(run, "sim_position.json", {"completed": True})
    with pytest.raises(RunFolderError, match=rf"holds the plan made from {first.resolve()} \(scenario 'walk'\), whose "
                                             rf"content differs from {second.resolve()} .*use --force"):
        write_run(run, _planned(tweaked), source=second)
    assert (run / "sim_position.json").is_file()
    check_replaceable(run, owner=RunOwner.of(spec, tmp_path / "copy.yaml"))  # the same content from another path
    check_replaceable(run, owner=RunOwner.of(tweaked, first))  # the same file, edited
    check_replaceable(run, owner=RunOwner.of(tweaked, None), force=True)
    write_run(run, _planned(tweaked), source=second, force=True)
    assert read_meta(run)["scenario_file"] == str(second.resolve())


def test_run_folders_of_older_wpgen_are_compared_by_name(tmp_path: Path) -> None:
    run = write_run(tmp_path / "run", _files(1.0, "walk"))  # no scenario_spec: no content hash recorded
    assert "scenario_sha256" not in read_meta(run)
    check_replaceable(run, owner=RunOwner.of({"name": "walk"}, tmp_path / "walk.yaml"))
    with pytest.raises(RunFolderError, match="holds the plan of scenario 'walk', not of 'run'"):
        check_replaceable(run, owner=RunOwner.of({"name": "run"}, tmp_path / "walk.yaml"))


@pytest.mark.parametrize(("text", "words"), [
    ('{"scenario": "walk",', "meta.json: not valid JSON (line 1"),
    ("[1, 2]", "meta.json: expected a JSON object, got list"),
    ('{"format_version": 2, "scenario": "walk"}', "meta.json: format_version 2 is not one this wpgen"),
])
def test_unreadable_meta_is_named(tmp_path: Path, text: str, words: str) -> None:
    run = write_run(tmp_path / "run", _files(1.0))
    (run / "meta.json").write_text(text)
    for read in (read_meta, read_run):
        with pytest.raises(RunFolderError) as info:
            read(run)
        assert words in str(info.value) and "\n" not in str(info.value)
