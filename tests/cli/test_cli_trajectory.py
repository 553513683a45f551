from pathlib import Path

import numpy as np
import pytest

import panelbot
from cases import TWO_VIA_TASK
from panelbot.cli.trajectory import build_parser, main, plan
from panelbot.trajectory.csv_io import read_trajectory
from panelbot.trajectory.task_file import load_task
from round_off import perturb_kinematics

EXAMPLES = Path(__file__).resolve().parents[2] / "examples"
CSV_TOL = 1e-9  # the CSV keeps 12 significant digits


def test_parser_has_documented_options():
    args = build_parser().parse_args(["t.toml", "-o", "x.csv", "--scale-to-limits"])
    assert args.scale_to_limits and args.picture is None


def test_committed_wiring_csv_is_regenerated(tmp_path, capsys):
    out = tmp_path / "wiring.csv"
    assert main([str(EXAMPLES / "wiring.toml"), "-o", str(out)]) == 0
    assert "% of the URDF limit" in capsys.readouterr().out
    new, old = read_trajectory(out, 6), read_trajectory(EXAMPLES / "wiring.csv", 6)
    assert new.q.shape == old.q.shape
    for a, b in ((new.t, old.t), (new.q, old.q), (new.qd, old.qd), (new.qdd, old.qdd)):
        np.testing.assert_allclose(a, b, atol=CSV_TOL, rtol=0)
    assert out.read_text().splitlines()[0] == (EXAMPLES / "wiring.csv").read_text().splitlines()[0]


def test_writes_csv_and_picture(tmp_path):
    task = tmp_path / "t.toml"
    task.write_text(TWO_VIA_TASK.format(duration=5.0))
    out, picture = tmp_path / "t.csv", tmp_path / "arm.png"
    assert main([str(task), "-o", str(out), "--picture", str(picture)]) == 0
    trajectory = read_trajectory(out, 6)
    assert trajectory.t[-1] == 5.0 and picture.stat().st_size > 0
    np.testing.assert_allclose(trajectory.q[-1], [0.3, 0.9, 0.9, -1.2, -1.4, 0.4], atol=CSV_TOL)


def test_velocity_limits_reported_then_scaled(tmp_path, capsys):
    task = tmp_path / "fast.toml"
    task.write_text(TWO_VIA_TASK.format(duration=0.5))  # the lift needs 0.1 m in 0.5 s > 0.05 m/s
    out = tmp_path / "fast.csv"
    assert main([str(task), "-o", str(out)]) == 1
    assert "joint1 peaks at" in capsys.readouterr().err
    assert main([str(task), "-o", str(out), "--scale-to-limits"]) == 0
    trajectory = read_trajectory(out, 6)
    assert np.abs(trajectory.qd[:, 0]).max() <= 0.05


@pytest.mark.parametrize(
    ("text", "words"),
    [
        ("[task\n", "invalid TOML"),
        (TWO_VIA_TASK.format(duration="-1"), "via[1].duration"),
        (
            TWO_VIA_TASK.format(duration=1).replace(
                "q = [0.3, 0.9, 0.9, -1.2, -1.4, 0.4]",
                "position = [3, 0, 0.3]\napproach = [0, 0, -1]",
            ),
            "out of reach",
        ),
    ],
)
def test_bad_task_one_line_exit_2_nothing_written(tmp_path, capsys, text, words):
    task = tmp_path / "bad.toml"
    task.write_text(text)
    out = tmp_path / "out.csv"
    assert main([str(task), "-o", str(out), "--picture", str(tmp_path / "p.png")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and words in err and str(task) in err
    assert list(tmp_path.iterdir()) == [task]


def test_missing_output_folder(tmp_path, capsys):
    task = tmp_path / "t.toml"
    task.write_text(TWO_VIA_TASK.format(duration=5.0))
    assert main([str(task), "-o", str(tmp_path / "no" / "t.csv")]) == 2
    assert "does not exist" in capsys.readouterr().err


NOISE_MOVE_TOL = 1e-9  # how far round_off.NOISE on FK and J may move the wiring trajectory


def test_wiring_trajectory_is_unmoved_by_round_off(monkeypatch, tmp_path):
    """The 5-DoF vias and line subdivisions must not depend on the last bits of FK and J."""
    old = read_trajectory(EXAMPLES / "wiring.csv", 6)
    with monkeypatch.context() as patch:
        perturb_kinematics(patch, seed=0)
        robot = panelbot.load_robot()
        task = load_task(EXAMPLES / "wiring.toml", robot.nq)
        t, q, qd, qdd = plan(task, robot)[0].sample(dt=task.dt)
    for a, b in ((t, old.t), (q, old.q), (qd, old.qd), (qdd, old.qdd)):
        np.testing.assert_allclose(a, b, atol=NOISE_MOVE_TOL, rtol=0)
    with monkeypatch.context() as patch:  # and the committed file regenerates under noise
        perturb_kinematics(patch, seed=1)
        out = tmp_path / "wiring.csv"
        assert main([str(EXAMPLES / "wiring.toml"), "-o", str(out)]) == 0
    new = read_trajectory(out, 6)
    for a, b in ((new.t, old.t), (new.q, old.q), (new.qd, old.qd), (new.qdd, old.qdd)):
        np.testing.assert_allclose(a, b, atol=CSV_TOL, rtol=0)
