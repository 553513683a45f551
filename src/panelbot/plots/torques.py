"""Plot joint efforts along a trajectory: the report's Figures 10–14, for every joint.

One row per joint, two panels: the link-side effort with its URDF limit (and, for a
screw-driven joint, the drive's speed-dependent thrust: its force–speed curve), and the
motor-side torque with the pull-out torque available at the motor's speed. Long
trajectories are reduced to a min/max envelope per pixel column, so peaks survive.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from panelbot.drives.motor_check import available_effort, motor_speed, motor_torque
from panelbot.drives.motors import Drive
from panelbot.exceptions import InputError
from panelbot.files import atomic_path

FORMATS = (".png", ".svg", ".pdf")
_ENVELOPE_BINS = 2000


def envelope(t: np.ndarray, *series: np.ndarray, bins: int = _ENVELOPE_BINS):
    """Reduce series to their min and max per time bin, keeping every extreme.

    Args:
        t: times [s], shape (n,).
        *series: arrays of shape (n,), any unit.
        bins: number of bins; shorter inputs are returned unchanged.

    Returns:
        ``(t, *series)`` with at most ``2·bins`` samples each, in time order.
    """
    n = t.shape[0]
    if n <= 2 * bins:
        return (t, *series)
    edges = np.linspace(0, n, bins + 1).astype(int)
    out_t = np.repeat(t[edges[:-1]], 2)
    out = []
    for values in series:
        low = np.minimum.reduceat(values, edges[:-1])
        high = np.maximum.reduceat(values, edges[:-1])
        out.append(np.column_stack([low, high]).ravel())
    return (out_t, *out)


def plot_torques(
    path: str | Path,
    t: np.ndarray,
    tau: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    joint_names: Sequence[str],
    linear: Sequence[bool],
    effort_limit: np.ndarray,
    drives: dict[str, Drive],
    title: str = "",
) -> None:
    """Write the effort plot to ``path`` (format from its extension), atomically.

    Args:
        path: ``.png``, ``.svg`` or ``.pdf`` file.
        t: times [s], shape (n,).
        tau: link-side efforts without rotor inertia [N·m or N], shape (n, nv).
        qd: joint rates [rad/s or m/s], shape (n, nv).
        qdd: joint accelerations [rad/s² or m/s²], shape (n, nv).
        joint_names: names, length nv.
        linear: per joint, True for prismatic joints (efforts in N).
        effort_limit: URDF effort limits [N·m or N], shape (nv,).
        drives: joint name -> drive; joints without one get no motor panel curves.
        title: figure title.

    Raises:
        InputError: unsupported extension.
    """
    path = Path(path)
    if path.suffix.lower() not in FORMATS:
        raise InputError(f"{path}: plot format must be one of {', '.join(FORMATS)}")
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    rows = len(joint_names)
    figure = Figure(figsize=(12, 2.2 * rows + 0.8), layout="constrained")
    axes = figure.subplots(rows, 2, squeeze=False, sharex=True)
    for i, name in enumerate(joint_names):
        unit = "N" if linear[i] else "N·m"
        what = "force" if linear[i] else "torque"
        left, right = axes[i]
        series = [tau[:, i]]
        drive = drives.get(name)
        if drive is not None:
            series += [
                motor_torque(tau[:, i], qdd[:, i], drive),
                drive.motor.available_torque(motor_speed(qd[:, i], drive)),
            ]
            if drive.linear:
                series.append(available_effort(qd[:, i], drive))
        tt, *reduced = envelope(t, *series)
        left.plot(tt, reduced[0], color="C0", lw=1, label=f"link-side {what}")
        if math.isfinite(effort_limit[i]):
            for sign in (1, -1):
                left.axhline(
                    sign * effort_limit[i],
                    color="C3",
                    ls="--",
                    lw=1,
                    label="URDF effort limit" if sign > 0 else None,
                )
        if drive is not None and drive.linear:
            left.plot(tt, reduced[3], color="C2", ls=":", lw=1, label="drive thrust at speed")
            left.plot(tt, -reduced[3], color="C2", ls=":", lw=1)
        left.set_ylabel(f"{name} {what} [{unit}]")
        left.legend(loc="upper right", fontsize="small")
        left.grid(alpha=0.3)
        if drive is None:
            right.text(
                0.5,
                0.5,
                "no motor in the motors file",
                ha="center",
                va="center",
                transform=right.transAxes,
            )
        else:
            right.plot(tt, reduced[1], color="C1", lw=1, label="motor torque (with rotor)")
            right.plot(tt, reduced[2], color="C3", ls="--", lw=1, label="pull-out at speed")
            right.plot(tt, -reduced[2], color="C3", ls="--", lw=1)
            right.set_ylabel(f"{drive.motor.name} [N·m]")
            right.legend(loc="upper right", fontsize="small")
        right.grid(alpha=0.3)
    axes[-1][0].set_xlabel("t [s]")
    axes[-1][1].set_xlabel("t [s]")
    axes[0][0].set_title("link side (joint effort)")
    axes[0][1].set_title("motor side")
    if title:
        figure.suptitle(title)
    with atomic_path(path) as temporary:
        figure.savefig(temporary, format=path.suffix.lower()[1:], dpi=110)
