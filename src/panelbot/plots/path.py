"""A picture of the arm along a joint path: link segments from FK and the tool's path."""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from panelbot.plots.arm import frame_origins, set_cube_limits

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from panelbot.model.robot import Robot

#: Frames whose origins are joined by the drawn link segments, base to tool.
CHAIN = ("base_link", "link1", "link2", "link3", "link4", "link5", "tool0")


def draw_path(
    robot: Robot,
    q: np.ndarray,
    path: str | os.PathLike[str],
    poses: int = 8,
    title: str = "",
    frames: Sequence[str] = CHAIN,
) -> None:
    """Draw the arm at ``poses`` instants along ``q`` and the whole tool path, and save it.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot`.
        q: joint samples [m or rad], (m, nq), in time order.
        path: image file; the suffix picks the format (.png, .pdf, .svg).
        poses: number of arm poses drawn, evenly spread over the samples.
        title: figure title.
        frames: frame names joined by link segments (those the robot lacks are skipped).
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure  # not pyplot: no figure manager, a shorter import

    q = np.atleast_2d(np.asarray(q, dtype=float))
    names = [f for f in frames if f in robot.frame_names]
    points = frame_origins(robot, q, names)  # (m, frames, 3) [m]
    tool = points[:, -1]  # the last frame's origins: no second FK
    figure = Figure(figsize=(13, 6.5))
    axes = figure.add_subplot(1, 2, 1, projection="3d")
    picks = np.unique(np.linspace(0, len(q) - 1, max(poses, 1)).round().astype(int))
    colors = matplotlib.colormaps["viridis"](np.linspace(0.0, 0.9, len(picks)))
    for k, color in zip(picks, colors, strict=True):
        axes.plot(*points[k].T, "-o", color=color, lw=2, ms=3, alpha=0.8)
    axes.plot(*tool.T, color="crimson", lw=1.2, label=f"{names[-1]} path")
    axes.scatter(*tool[[0, -1]].T, color="crimson", s=20)
    set_cube_limits(axes, points)
    axes.set_box_aspect((1, 1, 1))
    axes.set_xlabel("x [m]")
    axes.set_ylabel("y [m]")
    axes.set_zlabel("z [m]")
    axes.set_title(title or f"{len(picks)} poses along the path (dark = early)")
    axes.legend(loc="upper left")
    _draw_tool_detail(figure.add_subplot(1, 2, 2), tool, names[-1])
    figure.tight_layout()
    figure.savefig(path, dpi=110)


def _draw_tool_detail(axes: Axes, tool: np.ndarray, name: str) -> None:
    """Side view (base y, z) of the tool path in mm: the insert strokes the 3D view hides.

    Args:
        axes: a 2D matplotlib axes.
        tool: tool positions [m], (m, 3), in time order.
        name: the tool frame's name.
    """
    low = tool[:, 2] <= tool[:, 2].min() + 0.05  # the part of the path near the work
    detail = tool[low] if low.sum() > 1 else tool
    axes.plot(1e3 * detail[:, 1], 1e3 * detail[:, 2], color="crimson", lw=1)
    axes.set_xlabel("y [mm] (base_link)")
    axes.set_ylabel("z [mm] (base_link)")
    axes.set_title(f"{name} path near the work, side view")
    axes.set_aspect("equal", adjustable="datalim")
    axes.grid(alpha=0.3)
