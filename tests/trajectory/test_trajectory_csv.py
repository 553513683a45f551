import io
import math

import numpy as np
import pytest

from cases import BAD_TRAJECTORY_CSV as BAD
from panelbot.exceptions import InputError
from panelbot.trajectory.csv_io import parse_header, read_trajectory, write_columns

WRITE_RTOL = 1e-11  # %.12g output: relative rounding <= 5e-13


def write(tmp_path, text, name="traj.csv"):
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


GOOD = "t,q1,q2\n0,0.1,0.2\n0.5,0.2,0.3\n1.0,0.3,0.4\n"


def test_reads_positions(tmp_path):
    trajectory = read_trajectory(write(tmp_path, GOOD), 2)
    assert trajectory.t.tolist() == [0, 0.5, 1.0]
    assert trajectory.q.tolist() == [[0.1, 0.2], [0.2, 0.3], [0.3, 0.4]]
    assert trajectory.qd is None and trajectory.qdd is None


def test_any_column_order_and_rates_in_degrees(tmp_path):
    text = "qd2,q2,t,qdd1,q1,qdd2,qd1\n180,90,0,1,0.5,360,2\n180,91,1,1,0.6,360,2\n"
    trajectory = read_trajectory(write(tmp_path, text), 2, angular=[False, True], degrees=True)
    assert trajectory.q[0].tolist() == [0.5, math.pi / 2]
    assert trajectory.qd[0].tolist() == [2.0, math.pi]
    assert trajectory.qdd[0].tolist() == [1.0, 2 * math.pi]


def test_trailing_blank_lines_and_crlf_are_fine(tmp_path):
    text = GOOD.replace("\n", "\r\n") + "\r\n\r\n"
    assert read_trajectory(write(tmp_path, text), 2).t.size == 3


def test_round_trip(tmp_path, rng):
    values = rng.normal(size=(50, 3))
    stream = io.StringIO()
    write_columns(stream, ["t", "q1", "q2"], [np.arange(50.0), values[:, 1:]])
    trajectory = read_trajectory(write(tmp_path, stream.getvalue()), 2)
    assert np.allclose(trajectory.q, values[:, 1:], rtol=WRITE_RTOL, atol=0)


@pytest.mark.parametrize(("text", "message", "where"), BAD)
def test_bad_input_names_file_line_and_column(tmp_path, text, message, where):
    path = write(tmp_path, text)
    with pytest.raises(InputError) as error:
        read_trajectory(path, 2)
    line = str(error.value)
    assert line.startswith(str(path)) and message in line and "\n" not in line
    if where:
        assert where in line


def test_missing_directory_non_utf8_and_too_few(tmp_path):
    with pytest.raises(InputError, match="no such file"):
        read_trajectory(tmp_path / "nope.csv", 2)
    with pytest.raises(InputError, match="is a directory"):
        read_trajectory(tmp_path, 2)
    path = tmp_path / "latin1.csv"
    path.write_bytes(b"t,q1,q2\n0,1,2\n" + b"\xe9\n")
    with pytest.raises(InputError, match="UTF-8|not a number"):
        read_trajectory(path, 2)
    with pytest.raises(InputError, match="at least 5"):
        read_trajectory(write(tmp_path, GOOD), 2, min_samples=5)


def test_parse_header_maps_columns():
    names, index = parse_header(" t , q2,q1\n", 2)
    assert names == ["t", "q2", "q1"] and index == {"t": 0, "q2": 1, "q1": 2}


def test_write_columns_to_stdout(capsys):
    write_columns("-", ["t", "tau1"], [np.array([0.0, 1.0]), np.array([[1.5], [2.0 / 3.0]])])
    assert capsys.readouterr().out == "t,tau1\n0,1.5\n1,0.666666666667\n"
