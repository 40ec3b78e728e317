"""Atomic writes: all or nothing, no temporary left behind, umask permissions, errors name the file."""

import json
import os
import stat

import pytest

from common import files
from common.files import (
    atomic_dir,
    atomic_open,
    atomic_write_bytes,
    atomic_write_json,
    atomic_write_text,
    is_temp_name,
    sweep_temp_files,
)


@pytest.fixture
def umask_022():
    old = os.umask(0o022)
    yield
    os.umask(old)


def test_write_creates_parents_and_exact_bytes(tmp_path):
    p = tmp_path / "a" / "b" / "x.bin"
    assert atomic_write_bytes(p, b"\x00\x01abc") == p
    assert p.read_bytes() == b"\x00\x01abc"
    atomic_write_text(p, "é\n", encoding="utf-8")
    assert p.read_bytes() == b"\xc3\xa9\n"
    assert os.listdir(p.parent) == ["x.bin"]


def test_json_is_canonical(tmp_path):
    p = atomic_write_json(tmp_path / "x.json", {"b": 1, "a": [0.5]})
    assert p.read_text() == '{\n  "a": [\n    0.5\n  ],\n  "b": 1\n}\n'
    assert p.read_text() == json.dumps({"a": [0.5], "b": 1}, indent=2, sort_keys=True) + "\n"
    with pytest.raises(ValueError):
        atomic_write_json(tmp_path / "nan.json", {"x": float("nan")})
    assert not (tmp_path / "nan.json").exists()
    assert os.listdir(tmp_path) == ["x.json"]


def test_failed_replace_keeps_old_content_and_names_the_file(tmp_path, monkeypatch):
    p = tmp_path / "x.txt"
    p.write_text("old")

    def broken_replace(src, dst):
        raise PermissionError(13, "Permission denied")

    monkeypatch.setattr(files.os, "replace", broken_replace)
    with pytest.raises(PermissionError, match=str(p)):
        atomic_write_text(p, "new")
    assert p.read_text() == "old"
    assert os.listdir(tmp_path) == ["x.txt"]  # the temporary file is gone


def test_exception_midway_keeps_old_content(tmp_path):
    p = tmp_path / "x.bin"
    p.write_bytes(b"old")
    with pytest.raises(RuntimeError, match="boom"):
        with atomic_open(p) as fh:
            fh.write(b"half")
            raise RuntimeError("boom")
    assert p.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["x.bin"]


@pytest.mark.skipif(os.name != "posix" or os.geteuid() == 0, reason="needs POSIX permissions, not root")
def test_read_only_folder_error_names_the_file(tmp_path):
    d = tmp_path / "ro"
    d.mkdir()
    (d / "x.txt").write_text("old")
    d.chmod(0o555)
    try:
        with pytest.raises(PermissionError) as info:
            atomic_write_text(d / "x.txt", "new")
        assert str(d / "x.txt") in str(info.value)
        assert (d / "x.txt").read_text() == "old"
        assert os.listdir(d) == ["x.txt"]
    finally:
        d.chmod(0o755)


@pytest.mark.skipif(os.name != "posix", reason="POSIX permissions")
def test_mode_follows_umask(tmp_path, umask_022):
    p = atomic_write_bytes(tmp_path / "x", b"1")
    assert stat.S_IMODE(p.stat().st_mode) == 0o644
    d = atomic_dir(tmp_path / "d", lambda out: (out / "f").write_text("1"))
    assert stat.S_IMODE(d.stat().st_mode) == 0o755
    os.umask(0o077)
    assert stat.S_IMODE(atomic_write_bytes(tmp_path / "y", b"1").stat().st_mode) == 0o600


def test_atomic_dir_replaces_and_cleans_up(tmp_path):
    final = tmp_path / "entry"
    final.mkdir()
    (final / "stale").write_text("from a killed run")
    atomic_dir(final, lambda out: (out / "a").write_text("A"), lambda out: (out / ".done").write_text(""))
    assert sorted(os.listdir(final)) == [".done", "a"]

    def fail(out):
        (out / "b").write_text("B")
        raise KeyError("bad build")

    with pytest.raises(KeyError):
        atomic_dir(final, fail)
    assert sorted(os.listdir(final)) == [".done", "a"]  # the old folder is untouched
    assert os.listdir(tmp_path) == ["entry"]


def test_temp_names_and_sweep(tmp_path):
    assert is_temp_name(".x.png.0a1b2c3d.tmp")
    assert not is_temp_name("x.tmp") and not is_temp_name(".hidden") and not is_temp_name("a.png")
    (tmp_path / "s").mkdir()
    (tmp_path / "s" / ".1.png.deadbeef.tmp").write_bytes(b"half")
    (tmp_path / "s" / "1.png").write_bytes(b"whole")
    (tmp_path / ".complete").write_text("")
    assert sweep_temp_files(tmp_path) == 1
    assert sorted(p.name for p in tmp_path.rglob("*")) == [".complete", "1.png", "s"]


def test_fsync_is_on_by_default_and_can_be_skipped(tmp_path, monkeypatch):
    import os

    calls = []
    real = os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: calls.append(fd) or real(fd))
    atomic_write_bytes(tmp_path / "a.bin", b"x")
    assert len(calls) == 1
    atomic_write_bytes(tmp_path / "b.bin", b"y", fsync=False)
    assert len(calls) == 1 and (tmp_path / "b.bin").read_bytes() == b"y"
