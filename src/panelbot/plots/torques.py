"""Plot joint efforts along a trajectory: the report's Figures 10–14, for every joint.

One row per joint, two panels: the link-side effort with its URDF limit (and, for a
screw-driven joint, the drive's speed-dependent thrust: its force–speed curve), and the
motor-side torque with the pull-out torque available at the motor's speed. Long
trajectories are reduced to a min/max envelope per pixel column, so peaks survive.

Drawn for a short run time (issue 10): fixed margins instead of a layout engine, one legend
above each column instead of one per panel (the entries are the same on every row), and
only the ticks in view (:class:`~panelbot.plots._ticks.InViewLocator`). matplotlib is
imported on the first plot, without pyplot.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from panelbot.drives.motor_check import available_effort, motor_speed, motor_torque
from panelbot.drives.motors import Drive
from panelbot.exceptions import InputError
from panelbot.files import FIGURE_FORMATS, atomic_path

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.ticker import Locator

_ENVELOPE_BINS = 2000
# Fixed page geometry [in]: the figure width, each joint row's height, the margins that
# hold the y labels (left, and between the columns), the x label (bottom) and the title,
# the column legends and the column titles (top).
_WIDTH, _ROW_HEIGHT, _DPI = 12.0, 2.1, 110
_LEFT, _RIGHT, _BOTTOM, _TOP = 0.85, 0.15, 0.55, 0.85
_TITLE_DROP = 0.08  # the figure title's top, below the figure's top edge [in]
_TITLE_PAD = 24.0  # column title above its panel [pt]: room for the legend row
_LEGEND_GAP = 0.2  # legend row above its column's top panel [font size]
_WSPACE, _HSPACE = 0.16, 0.08  # fractions of a panel's width / height
# At most this many tick intervals on the time axis and an effort axis: every tick is a
# few matplotlib artists per panel, made and drawn on all 12 panels.
_XTICKS, _YTICKS = 5, 5
_XSTEPS = (1, 2, 2.5, 5, 10)  # round seconds
# zlib level of the PNG file: level 1 encodes the 1320 x 1540 px wiring figure in 0.5-0.8x
# the time of the default 6 (measured: 20-60 ms less), for 14 % more bytes
_PNG_COMPRESSION = 1
_PLAIN_POWERS = (-2, 3)  # efforts in [1e-2, 1e3) are written plainly, others as k·10^p
_GRID_ALPHA = 0.3
_GRID_ZORDER = 1.5  # where matplotlib draws an axis' grid lines: below the data (zorder 2)


def envelope(
    t: np.ndarray, *series: np.ndarray, bins: int = _ENVELOPE_BINS
) -> tuple[np.ndarray, ...]:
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
    if path.suffix.lower() not in FIGURE_FORMATS:
        raise InputError(f"{path}: plot format must be one of {', '.join(FIGURE_FORMATS)}")
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from panelbot.plots._ticks import InViewLocator

    rows = len(joint_names)
    height = _ROW_HEIGHT * rows + _TOP + _BOTTOM
    # No layout engine: constrained layout measured every tick label of the 12 panels in a
    # pass of its own before drawing them (1.1 s of the plot's 3.2 s under cProfile); these
    # fixed margins [in] hold the labels drawn here (tests/plots checks them at any scale).
    figure = Figure(figsize=(_WIDTH, height), dpi=_DPI)
    figure.subplots_adjust(
        left=_LEFT / _WIDTH,
        right=1 - _RIGHT / _WIDTH,
        bottom=_BOTTOM / height,
        top=1 - _TOP / height,
        wspace=_WSPACE,
        hspace=_HSPACE,
    )
    axes = figure.subplots(rows, 2, squeeze=False)
    # label -> first line drawn with it, for the left and the right column
    legends: tuple[dict[str, Artist], dict[str, Artist]] = ({}, {})
    for i, name in enumerate(joint_names):
        _draw_joint(
            axes[i],
            legends,
            t,
            tau[:, i],
            qd[:, i],
            qdd[:, i],
            name,
            linear[i],
            effort_limit[i],
            drives.get(name),
        )
        for ax in axes[i]:
            ax.grid(axis="y", alpha=_GRID_ALPHA)
            if ax.get_ylabel():  # an empty panel (no motor) keeps no ticks
                ax.yaxis.set_major_locator(InViewLocator(_YTICKS))
                # short tick labels, whatever the scale (a power of ten goes above the
                # axis): the fixed margins hold them
                ax.ticklabel_format(axis="y", scilimits=_PLAIN_POWERS)
    _time_axes(axes, InViewLocator(_XTICKS, steps=_XSTEPS))
    for column, heading in enumerate(("link side (joint effort)", "motor side")):
        top = axes[0][column]
        # y given: a fixed place, not one searched among the tick labels' boxes
        top.set_title(heading, y=1.0, pad=_TITLE_PAD)
        entries = legends[column]
        if entries:  # between the column's title and its top panel, over no data
            box = top.get_position()
            figure.legend(
                list(entries.values()),
                list(entries),
                loc="lower center",
                bbox_to_anchor=(0.5 * (box.x0 + box.x1), box.y1),
                ncols=len(entries),
                fontsize="small",
                frameon=False,
                borderaxespad=_LEGEND_GAP,
            )
    if title:
        figure.suptitle(title, y=1 - _TITLE_DROP / height, va="top")
    with atomic_path(path) as temporary:
        suffix = path.suffix.lower()
        if suffix == ".png":
            pil = {"compress_level": _PNG_COMPRESSION}
            figure.savefig(temporary, format="png", pil_kwargs=pil)
        else:
            figure.savefig(temporary, format=suffix[1:])


def _time_axes(axes: np.ndarray, locator: Locator) -> None:
    """Give every panel the bottom-left panel's time view, ticks only on the bottom row.

    Only the bottom row shows time tick labels, so only it gets matplotlib ticks (a Tick is
    five artists, made and drawn per location and panel); the rows above get the same
    vertical grid lines as one line collection each, drawn where the grid would be.

    Args:
        axes: the panels (matplotlib Axes), shape (joints, 2): one row per joint.
        locator: the time-tick locator of the bottom-left panel [s].
    """
    from matplotlib import rcParams
    from matplotlib.ticker import FixedLocator, NullLocator

    bottom = axes[-1][0]
    low, high = bottom.get_xlim()  # autoscaled to the time samples, as every panel's
    bottom.xaxis.set_major_locator(locator)
    ticks = [float(x) for x in locator()]
    for row, panels in enumerate(axes):
        for ax in panels:
            ax.set_xlim(low, high)
            if row == len(axes) - 1:
                ax.xaxis.set_major_locator(FixedLocator(ticks))
                ax.grid(axis="x", alpha=_GRID_ALPHA)
                ax.set_xlabel("t [s]")
                continue
            ax.xaxis.set_major_locator(NullLocator())
            ax.vlines(
                ticks,
                0.0,
                1.0,
                transform=ax.get_xaxis_transform(),
                colors=rcParams["grid.color"],
                linestyles=rcParams["grid.linestyle"],
                linewidths=rcParams["grid.linewidth"],
                alpha=_GRID_ALPHA,
                zorder=_GRID_ZORDER,
            )


def _draw_joint(
    panels: Sequence[Axes],
    legends: tuple[dict[str, Artist], dict[str, Artist]],
    t: np.ndarray,
    tau: np.ndarray,
    qd: np.ndarray,
    qdd: np.ndarray,
    name: str,
    linear: bool,
    effort_limit: float,
    drive: Drive | None,
) -> None:
    """Draw one joint's row: link-side effort and limits, motor torque and pull-out.

    Args:
        panels: the row's two matplotlib Axes (link side, motor side).
        legends: label -> first line drawn with it, for each column; filled here.
        t: times [s], shape (n,).
        tau: link-side effort [N·m or N], shape (n,).
        qd: joint rate [rad/s or m/s], shape (n,).
        qdd: joint acceleration [rad/s² or m/s²], shape (n,).
        name: joint name.
        linear: a prismatic joint (effort in N).
        effort_limit: URDF effort limit [N·m or N]; not drawn when infinite.
        drive: the joint's drive, or None (the motor panel says so).
    """
    left, right = panels
    series = [tau]
    if drive is not None:
        series += [
            motor_torque(tau, qdd, drive),
            drive.motor.available_torque(motor_speed(qd, drive)),
        ]
        if drive.linear:
            series.append(available_effort(qd, drive))
    tt, *reduced = envelope(t, *series)
    (line,) = left.plot(tt, reduced[0], color="C0", lw=1)
    legends[0].setdefault("link-side effort", line)
    if math.isfinite(effort_limit):
        for sign in (1, -1):
            line = left.axhline(sign * effort_limit, color="C3", ls="--", lw=1)
        legends[0].setdefault("URDF effort limit", line)
    if drive is not None and drive.linear:
        (line,) = left.plot(tt, reduced[3], color="C2", ls=":", lw=1)
        left.plot(tt, -reduced[3], color="C2", ls=":", lw=1)
        legends[0].setdefault("drive thrust at speed", line)
    left.set_ylabel(f"{name} {'force' if linear else 'torque'} [{'N' if linear else 'N·m'}]")
    if drive is None:
        right.text(
            0.5,
            0.5,
            "no motor in the motors file",
            ha="center",
            va="center",
            transform=right.transAxes,
        )
        right.set_yticks([])
        return
    (line,) = right.plot(tt, reduced[1], color="C1", lw=1)
    legends[1].setdefault("motor torque (with rotor)", line)
    (line,) = right.plot(tt, reduced[2], color="C3", ls="--", lw=1)
    right.plot(tt, -reduced[2], color="C3", ls="--", lw=1)
    legends[1].setdefault("pull-out at speed", line)
    right.set_ylabel(f"{drive.motor.name} [N·m]")
