"""write_atomic: all or nothing, no temporary files left behind, mode from the umask."""

from __future__ import annotations

import os
import stat

import pytest

from likeme.base.errors import DataError, ModelFileError
from likeme.base.files import write_atomic


def test_writes_text_and_bytes(tmp_path):
    write_atomic(tmp_path / "a.txt", "héllo\n")
    write_atomic(tmp_path / "b.bin", b"\x00\x01")
    assert (tmp_path / "a.txt").read_text(encoding="utf-8") == "héllo\n"
    assert (tmp_path / "b.bin").read_bytes() == b"\x00\x01"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["a.txt", "b.bin"]


def test_replaces_an_old_file(tmp_path):
    path = tmp_path / "m.json"
    path.write_text("old")
    write_atomic(path, "new")
    assert path.read_text() == "new"


def test_a_failed_write_changes_nothing_and_leaves_no_temporary(tmp_path):
    target = tmp_path / "taken"
    target.mkdir()  # renaming a file over a directory fails
    (target / "keep").write_text("x")
    with pytest.raises(ModelFileError, match=r"taken: cannot write"):
        write_atomic(target, "data", error=ModelFileError)
    assert (target / "keep").read_text() == "x"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["taken"]


def test_missing_folder_is_one_clear_error(tmp_path):
    with pytest.raises(DataError, match=r"nowhere.*cannot write"):
        write_atomic(tmp_path / "nowhere" / "f.txt", "x")


def test_mode_follows_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        path = write_atomic(tmp_path / "f.txt", "x")
    finally:
        os.umask(old)
    assert stat.S_IMODE(path.stat().st_mode) == 0o644
