"""The task residual of tool-frame IK: error vector and task Jacobian, pose or approach.

A full pose constrains 6 task coordinates (position, rotation vector); a position plus the
tool's approach direction (its x axis) constrains 5: the rotation error is expressed in a
basis (u, v) of the plane normal to the current approach axis, so the rotation about that
axis, which the target leaves free, is not a task coordinate.
"""

from __future__ import annotations

import numpy as np

#: Convergence thresholds of the numeric solvers [m] and [rad].
POSITION_TOLERANCE = 1e-11
ORIENTATION_TOLERANCE = 1e-11
#: Slack of the joint-limit test of candidate solutions [m or rad]: a closed-form solution
#: exactly at a limit may land a rounding error beyond it.
LIMIT_SLACK = 1e-12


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


def log3(rot: np.ndarray) -> np.ndarray:
    """Rotation vector of rotations (axis·angle [rad]), shape (..., 3, 3) -> (..., 3)."""
    w = 0.5 * np.stack(
        [
            rot[..., 2, 1] - rot[..., 1, 2],
            rot[..., 0, 2] - rot[..., 2, 0],
            rot[..., 1, 0] - rot[..., 0, 1],
        ],
        axis=-1,
    )
    sin = np.linalg.norm(w, axis=-1)
    cos = 0.5 * (np.trace(rot, axis1=-2, axis2=-1) - 1.0)
    angle = np.arctan2(sin, cos)
    scale = np.where(sin > 1e-300, angle / np.maximum(sin, 1e-300), 1.0)
    out = w * scale[..., None]
    # near π the axis comes from the symmetric part (R + Rᵀ)/2 + I = (1 + cos) I + (1 − cos)
    # a aᵀ, its sign from the antisymmetric part w = sin·a while that still has one
    near_pi = (cos < -0.99) & (sin < 1e-6)
    if np.any(near_pi):
        r = rot[near_pi]
        sym = 0.5 * (r + np.swapaxes(r, -1, -2)) + np.eye(3)
        column = np.argmax(np.linalg.norm(sym, axis=-2), axis=-1)
        axis = sym[np.arange(len(column)), :, column]
        axis *= np.where(np.sum(axis * w[near_pi], -1) < 0, -1.0, 1.0)[:, None]
        out[near_pi] = axis / np.linalg.norm(axis, axis=-1)[:, None] * angle[near_pi][:, None]
    return out


def task_residual(robot, q, position, rotation=None, approach=None, frame="tool0"):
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
    axis = pose[:, :3, 0]
    cross = np.cross(axis, approach)
    sin, cos = np.linalg.norm(cross, axis=-1), np.sum(axis * approach, -1)
    angle = np.arctan2(sin, cos)
    # a basis (u, v) of the plane normal to the current approach axis
    helper = np.where(np.abs(axis[:, 2:3]) < 0.9, [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
    u = np.cross(axis, helper)
    u /= np.linalg.norm(u, axis=-1)[:, None]
    v = np.cross(axis, u)
    direction = np.where(sin[:, None] > 1e-300, cross / np.maximum(sin, 1e-300)[:, None], u)
    e_w = direction * angle[:, None]
    basis = np.stack([u, v], axis=1)  # (N, 2, 3)
    jac5 = np.concatenate([jac[:, :3], basis @ jac[:, 3:]], axis=1)
    return np.concatenate([e_pos, np.einsum("nij,nj->ni", basis, e_w)], axis=1), jac5
