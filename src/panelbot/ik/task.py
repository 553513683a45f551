"""The task residual of tool-frame IK: error vector and task Jacobian, pose or approach.

A full pose constrains 6 task coordinates (position, rotation vector); a position plus the
tool's approach direction (its x axis) constrains 5: the rotation error is expressed in a
basis (u, v) of the plane normal to the current approach axis, so the rotation about that
axis, which the target leaves free, is not a task coordinate.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from panelbot.core.rotations import log3

if TYPE_CHECKING:
    from panelbot.model.robot import Robot

#: Convergence thresholds of the numeric solvers [m] and [rad]: 1e4 times the round-off
#: floor of the residual (≤ 1e-15 after polishing 300 random pose solutions to tolerance 0),
#: so each is met in one quadratic step from 1e-6, and 100 times below the 1e-9 the IK
#: tests and callers ask for.
POSITION_TOLERANCE = 1e-11
ORIENTATION_TOLERANCE = 1e-11
#: Slack of the joint-limit test of candidate solutions [m or rad]: a closed-form solution
#: exactly at a limit may land a rounding error beyond it.
LIMIT_SLACK = 1e-12
#: Guard of divisions by a norm that may be exactly 0 (a sine, a step size): such a quotient
#: is then discarded or clamped, so any value far below every meaningful norm serves.
DIVISION_GUARD = 1e-300
#: The plane basis (u, v) is built from z × axis while the unit approach axis has |z| below
#: this (so |z × axis| > 0.43), else from x × axis (then |x × axis| ≥ 0.9): either way far
#: from the 0/0 of a helper parallel to the axis.
HELPER_AXIS_SWITCH = 0.9


def within_limits(q: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """Tell which joint sets lie within the limits, up to :data:`LIMIT_SLACK`.

    Args:
        q: joint sets [m or rad], (..., nq); NaN entries are outside.
        lower: lower joint limits [m or rad], (nq,).
        upper: upper joint limits [m or rad], (nq,).

    Returns:
        A boolean mask, (...).
    """
    return np.all((q >= lower - LIMIT_SLACK) & (q <= upper + LIMIT_SLACK), -1)


def error_norms(e: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Position [m] and orientation [rad] norms of task errors ``e`` (N, m), (N,) each."""
    return np.linalg.norm(e[:, :3], axis=1), np.linalg.norm(e[:, 3:], axis=1)


def within_tolerance(err_p: np.ndarray, err_o: np.ndarray) -> np.ndarray:
    """Tell which error norms (:func:`error_norms`) meet the convergence thresholds."""
    return (err_p <= POSITION_TOLERANCE) & (err_o <= ORIENTATION_TOLERANCE)


def sigma_min(jac: np.ndarray) -> np.ndarray:
    """Smallest singular value of each task Jacobian (N, m, nq), (N,)."""
    return np.linalg.svd(jac, compute_uv=False)[:, -1]


def task_residual(
    robot: Robot,
    q: np.ndarray,
    position: np.ndarray,
    rotation: np.ndarray | None = None,
    approach: np.ndarray | None = None,
    frame: str = "tool0",
) -> tuple[np.ndarray, np.ndarray]:
    """Task error and Jacobian of N configurations against N targets.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot` (``fk``, ``jacobian``).
        q: joints [m or rad], (N, nq).
        position: target tool origins in base_link [m], (N, 3).
        rotation: target ``world_R_tool`` (N, 3, 3), or None with ``approach``.
        approach: target unit approach directions (tool x) in base_link, (N, 3), or None.
        frame: the tool frame.

    Returns:
        ``(e, jac)``: the error ``[position [m]; rotation [rad]]`` (N, m), target minus
        current, and the task Jacobian (N, m, nq), m = 6 (pose) or 5 (approach): near a
        solution ``e(q + Δq) ≈ e(q) − jac @ Δq``, so ``jac Δq = e`` is the Newton step.
    """
    pose, jac = robot.fk(q, frame), robot.jacobian(q, frame, "world")
    e_pos = position - pose[:, :3, 3]
    if rotation is not None:
        e_rot = log3(rotation @ np.swapaxes(pose[:, :3, :3], -1, -2))
        return np.concatenate([e_pos, e_rot], axis=1), jac
    if approach is None:
        raise ValueError("task_residual needs a rotation or an approach")
    axis = pose[:, :3, 0]
    cross = np.cross(axis, approach)
    sin, cos = np.linalg.norm(cross, axis=-1), np.sum(axis * approach, -1)
    angle = np.arctan2(sin, cos)
    # a basis (u, v) of the plane normal to the current approach axis
    helper = np.where(np.abs(axis[:, 2:3]) < HELPER_AXIS_SWITCH, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u, axis=-1)[:, None]
    v = np.cross(axis, u)
    guard = DIVISION_GUARD
    direction = np.where(sin[:, None] > guard, cross / np.maximum(sin, guard)[:, None], u)
    e_w = direction * angle[:, None]
    basis = np.stack([u, v], axis=1)  # (N, 2, 3)
    jac5 = np.concatenate([jac[:, :3], basis @ jac[:, 3:]], axis=1)
    return np.concatenate([e_pos, np.einsum("nij,nj->ni", basis, e_w)], axis=1), jac5
