import numpy as np
import pytest

from panelbot.drives.motors import load_motors
from panelbot.exceptions import InputError
from panelbot.plots.torques import envelope, plot_torques

MAGIC = {".png": b"\x89PNG", ".svg": b"<?xml", ".pdf": b"%PDF"}


def data(n=400):
    t = np.linspace(0, 2, n)
    tau = np.column_stack([100 + np.sin(t), np.cos(t)])
    qd = np.column_stack([0.01 * np.ones(n), np.sin(t)])
    return t, tau, qd, np.zeros_like(qd)


@pytest.mark.parametrize("suffix", sorted(MAGIC))
def test_writes_each_format_atomically(tmp_path, suffix):
    t, tau, qd, qdd = data()
    drives = load_motors()
    path = tmp_path / f"torques{suffix}"
    plot_torques(
        path,
        t,
        tau,
        qd,
        qdd,
        ["joint1", "joint2"],
        [True, False],
        np.array([700.0, np.inf]),
        {"joint1": drives["joint1"]},
    )
    assert path.read_bytes().startswith(MAGIC[suffix])
    assert [p.name for p in tmp_path.iterdir()] == [path.name]


def test_bad_extension_writes_nothing(tmp_path):
    t, tau, qd, qdd = data()
    with pytest.raises(InputError, match="plot format"):
        plot_torques(
            tmp_path / "x.jpg", t, tau, qd, qdd, ["a", "b"], [False, False], np.ones(2), {}
        )
    assert list(tmp_path.iterdir()) == []


def test_envelope_keeps_extremes(rng):
    t = np.arange(100000.0)
    values = rng.normal(size=t.size)
    tt, reduced = envelope(t, values, bins=100)
    assert tt.size == reduced.size == 200
    assert reduced.max() == values.max() and reduced.min() == values.min()
    short = envelope(t[:10], values[:10])
    assert short[1] is values[:10] or np.array_equal(short[1], values[:10])
