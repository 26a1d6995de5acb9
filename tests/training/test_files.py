"""The one atomic writer: all or nothing, the user's umask, no temporary left behind."""

import os
import stat

import pytest

from pixelreach.training.files import atomic_path, write_csv, write_json, write_text


def mode(path) -> int:
    return stat.S_IMODE(os.stat(path).st_mode)


@pytest.mark.parametrize("umask", [0o022, 0o077, 0o002])
def test_files_keep_the_umask(tmp_path, umask):
    old = os.umask(umask)
    try:
        path = write_json({"a": 1}, tmp_path / "results.json")
    finally:
        os.umask(old)
    assert mode(path) == 0o666 & ~umask


def test_a_failed_write_keeps_the_old_file_and_leaves_no_temporary(tmp_path):
    path = write_text("old\n", tmp_path / "notes.txt")
    with pytest.raises(RuntimeError), atomic_path(path) as tmp:
        tmp.write_text("half of the new")
        raise RuntimeError("disk full, say")
    assert path.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["notes.txt"]


def test_the_temporary_keeps_the_suffix_and_the_folder(tmp_path):
    target = tmp_path / "deep" / "greedy_0.mp4"
    with atomic_path(target) as tmp:
        assert tmp.parent == target.parent and tmp.suffix == ".mp4" and tmp.name.startswith(".")
        tmp.write_bytes(b"video")
    assert target.read_bytes() == b"video"
    assert [p.name for p in target.parent.iterdir()] == ["greedy_0.mp4"]


def test_csv_quotes_what_needs_quoting(tmp_path):
    path = write_csv([{"a": 1, "b": "x,y"}, {"a": 2.5, "b": "z"}], tmp_path / "t.csv")
    assert path.read_text() == 'a,b\n1,"x,y"\n2.5,z\n'
