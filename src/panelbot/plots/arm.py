"""Matplotlib 3D drawing of an arm at a configuration, from the model's own kinematics.

Links are segments between successive joint origins (forward kinematics of the joint frames,
then the task frame); each joint axis is a short line through its origin along the axis given
by the world-aligned Jacobian (angular column of a revolute joint, linear column of a prismatic
one); the task frame is a red-green-blue triad. Uses the Agg backend: no display is needed.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from panelbot.model.robot import Robot

#: A matplotlib 3D Axes (``mpl_toolkits.mplot3d``, which ships no type information).
Axes3D = Any

#: Half length of a drawn joint axis [m].
AXIS_HALF_LENGTH = 0.08
#: Length of the task frame's triad [m].
TRIAD_LENGTH = 0.1
#: Smallest half width of the drawn cube [m], so a folded arm is not blown up.
MIN_HALF_WIDTH = 0.2


def frame_origins(robot: Robot, q: np.ndarray, frames: Sequence[str]) -> np.ndarray:
    """World positions of frame origins, for drawing links as segments between them.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot`.
        q: joint positions [m or rad], (..., nv).
        frames: frame (link or joint) names, in drawing order.

    Returns:
        Origins in the world (root link) frame [m], (..., len(frames), 3).
    """
    return np.stack([robot.fk(q, frame=name)[..., :3, 3] for name in frames], axis=-2)


def set_cube_limits(ax: Axes3D, points: np.ndarray, min_half: float = 0.0) -> None:
    """Give a 3D Axes equal x, y, z limits: the points' bounding box grown to a cube.

    Args:
        ax: a matplotlib 3D Axes.
        points: positions [m], (..., 3).
        min_half: smallest half width of the cube [m].
    """
    points = np.reshape(points, (-1, 3))
    high, low = points.max(axis=0), points.min(axis=0)
    centre = 0.5 * (high + low)
    half = max(0.5 * float(np.max(high - low)), min_half)
    ax.set_xlim(centre[0] - half, centre[0] + half)
    ax.set_ylim(centre[1] - half, centre[1] + half)
    ax.set_zlim(centre[2] - half, centre[2] + half)


def arm_points(robot: Robot, q: np.ndarray, frame: str = "tool0") -> tuple[np.ndarray, np.ndarray]:
    """Joint origins and axes of a serial arm at one configuration.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot`.
        q: joint positions [m or rad], (nv,).
        frame: task frame ending the chain.

    Returns:
        ``(points, axes)``: base origin, joint origins and task-frame origin, (nv + 2, 3) [m];
        unit joint axes in world axes, (nv, 3).
    """
    q = np.asarray(q, dtype=float)
    origins = frame_origins(robot, q, [*robot.joint_names, frame])
    jac = robot.jacobian(q, frame=frame, reference="world")
    prismatic = np.asarray(robot.joint_types) == "prismatic"
    axes = np.where(prismatic[:, None], jac[:3].T, jac[3:].T)
    norms = np.linalg.norm(axes, axis=1, keepdims=True)
    return np.vstack([np.zeros(3), origins]), axes / np.where(norms > 0, norms, 1.0)


def draw_arm(
    robot: Robot,
    q: np.ndarray,
    ax: Axes3D | None = None,
    frame: str = "tool0",
    title: str | None = None,
) -> Axes3D:
    """Draw the arm at ``q`` on a 3D Axes (created on a new Agg figure if None).

    Args:
        robot: a :class:`~panelbot.model.robot.Robot`.
        q: joint positions [m or rad], (nv,).
        ax: a matplotlib 3D Axes, or None.
        frame: task frame ending the chain.
        title: Axes title.

    Returns:
        The Axes.
    """
    if ax is None:
        import matplotlib

        matplotlib.use("Agg")
        from matplotlib.figure import Figure

        ax = Figure(figsize=(5, 5)).add_subplot(projection="3d")
    points, axes = arm_points(robot, q, frame)
    ax.plot(*points.T, "-o", color="0.25", lw=3, ms=4, label="links")
    for origin, axis in zip(points[1:-1], axes, strict=True):
        ends = np.array([origin - AXIS_HALF_LENGTH * axis, origin + AXIS_HALF_LENGTH * axis])
        ax.plot(*ends.T, color="tab:orange", lw=1.5)
    pose = robot.fk(np.asarray(q, dtype=float), frame=frame)
    for column, color in zip(range(3), ("tab:red", "tab:green", "tab:blue"), strict=True):
        tip = pose[:3, 3] + TRIAD_LENGTH * pose[:3, column]
        ax.plot(*np.array([pose[:3, 3], tip]).T, color=color, lw=2)
    set_cube_limits(ax, points, MIN_HALF_WIDTH)
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def save_arm_picture(
    robot: Robot,
    q: np.ndarray,
    path: str | os.PathLike[str],
    title: str | None = None,
    caption: str = "",
) -> None:
    """Draw the arm at ``q`` and write a PNG atomically.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot`.
        q: joint positions [m or rad], (nv,).
        path: output file (its folder must exist).
        title: picture title.
        caption: text written under the drawing (e.g. the lost motion).
    """
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    from panelbot.files import atomic_path

    figure = Figure(figsize=(6, 6.4))
    ax = figure.add_subplot(projection="3d")
    draw_arm(robot, q, ax=ax, title=title)
    if caption:
        figure.text(0.5, 0.02, caption, ha="center", va="bottom", fontsize=8, wrap=True)
    with atomic_path(path) as temporary:
        figure.savefig(temporary, dpi=100)
