"""The shared CLI contract: one-line errors, exit 2, atomic outputs with normal permissions."""

import os

import pytest

from panelbot.cli._common import parse_xacro_args, run_cli
from panelbot.exceptions import InputError, PanelbotError
from panelbot.files import atomic_output, atomic_path


def test_panelbot_error_becomes_one_line_and_exit_2(capsys):
    def body():
        raise InputError("traj.csv: row 3, column q2: not a number")

    assert run_cli("prog", body) == 2
    err = capsys.readouterr().err
    assert err == "prog: error: traj.csv: row 3, column q2: not a number\n"


def test_body_status_is_returned():
    assert run_cli("prog", lambda: 1) == 1


def test_atomic_output_replaces_only_on_success(tmp_path):
    target = tmp_path / "out.csv"
    target.write_text("old")
    with pytest.raises(RuntimeError), atomic_output(target) as stream:
        stream.write("half")
        raise RuntimeError("boom")
    assert target.read_text() == "old"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.csv"]
    with atomic_output(target) as stream:
        stream.write("new")
    assert target.read_text() == "new"


def test_outputs_get_umask_permissions_not_mkstemp_0600(tmp_path):
    umask = os.umask(0o022)
    try:
        with atomic_output(tmp_path / "a.csv") as stream:
            stream.write("x")
        with atomic_path(tmp_path / "b.png") as path:
            path.write_bytes(b"x")
    finally:
        os.umask(umask)
    assert (tmp_path / "a.csv").stat().st_mode & 0o777 == 0o644
    assert (tmp_path / "b.png").stat().st_mode & 0o777 == 0o644


def test_atomic_path_keeps_suffix_for_format_detection(tmp_path):
    with atomic_path(tmp_path / "plot.svg") as path:
        assert path.suffix == ".svg" and path.parent == tmp_path
        path.write_text("<svg/>")
    assert (tmp_path / "plot.svg").read_text() == "<svg/>"


def test_missing_output_folder_is_a_user_error(tmp_path):
    with pytest.raises(PanelbotError, match="does not exist"):
        with atomic_output(tmp_path / "nope" / "x.csv"):
            pass


def test_parse_xacro_args():
    assert parse_xacro_args(["payload=0.2", "a=b=c"]) == {"payload": "0.2", "a": "b=c"}
    with pytest.raises(InputError, match="expected NAME=VALUE"):
        parse_xacro_args(["payload"])
