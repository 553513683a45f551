"""The motion a robot loses at a singular configuration, found and put in words.

At a singular configuration the transposed Jacobian has a null vector w = (f, m): a wrench
at the task frame that the joints hold with zero effort. Every feasible twist (v, ω) then
satisfies f·v + m·ω = 0, so with ω = 0 the frame cannot move along f and with v = 0 it
cannot rotate about m. Directions are named in the first frame of the robot in which they
stay constant over the set's configurations.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING

import numpy as np

from panelbot.singularity.measures import ROWS, select_rows

if TYPE_CHECKING:
    from panelbot.model.robot import Robot

#: A direction counts as constant in a frame (or as an axis) within this [1].
DIRECTION_TOL = 1e-6
#: Step of the fixed joints to a regular neighbour of the singular set [rad or m].
NEIGHBOUR_STEP = 1e-4


def _direction_words(robot: Robot, q: np.ndarray, vectors: np.ndarray) -> str:
    """Name world directions (M, 3) at configurations q (M, n) in a frame where they are constant.

    Frames are tried in the robot's order (the root link first); the sign is free.
    """
    vectors = vectors / np.linalg.norm(vectors, axis=1, keepdims=True)
    for name in robot.frame_names:
        rot = robot.fk(q, frame=name)[:, :3, :3]
        local = np.einsum("mji,mj->mi", rot, vectors)
        local *= np.sign(local @ local[0])[:, None]
        if np.max(np.linalg.norm(local - local[0], axis=1)) < DIRECTION_TOL:
            axis = int(np.argmax(np.abs(local[0])))
            if abs(local[0, axis]) > 1 - DIRECTION_TOL:
                return f"the {name} {'xyz'[axis]} axis"
            x, y, z = local[0] * np.sign(local[0, axis])
            return f"the direction ({x:.3f}, {y:.3f}, {z:.3f}) of {name}"
    if np.all(np.abs(vectors[:, 2]) < DIRECTION_TOL):
        return "a horizontal direction that depends on the other joints"
    return "a direction that depends on the other joints"


def null_directions(
    jacobian: np.ndarray, nearby: np.ndarray, rank: int, rows: str
) -> tuple[np.ndarray, np.ndarray]:
    """The direction lost at a singularity, split into force and moment parts.

    A vector w = (f, m) with Jᵀ w = 0 is a wrench at the task frame (force f [N], moment m
    [N·m], world axes) that the joints resist with zero effort; every feasible twist (v, ω)
    satisfies f·v + m·ω = 0. Of those, the *lost* one lies in the range of J at a nearby
    regular configuration: it is the unit vector of that range closest to the null space.

    Args:
        jacobian: Jacobians at singular configurations, (M, 6, n).
        nearby: Jacobians at nearby regular configurations, (M, 6, n).
        rank: generic rank of the rows.
        rows: "full", "position" or "orientation".

    Returns:
        ``(f, m)``, each (M, 3) (zeros for the rows not selected).
    """
    basis = np.linalg.svd(select_rows(nearby, rows))[0][:, :, :rank]
    _, _, vt = np.linalg.svd(np.swapaxes(select_rows(jacobian, rows), 1, 2) @ basis)
    w = np.zeros((len(jacobian), 6))
    w[:, ROWS[rows]] = np.einsum("mij,mj->mi", basis, vt[:, -1])
    return w[:, :3], w[:, 3:]


def describe_lost_motion(
    robot: Robot,
    q: np.ndarray,
    rows: str,
    rank: int,
    fixed: Iterable[int],
    frame: str = "tool0",
) -> str:
    """The motion lost at singular configurations ``q`` of one set, in words.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot`.
        q: configurations of one singular set, (M, n) [m or rad].
        rows: "full", "position" or "orientation".
        rank: generic rank of the rows.
        fixed: the joints the set fixes (moved by 1e-4 rad or m to get a regular neighbour).
        frame: the task frame.

    Returns:
        E.g. "tool0 cannot translate along the base_link z axis".
    """
    shifted = q.copy()
    shifted[:, list(fixed)] += NEIGHBOUR_STEP
    jac = robot.jacobian(q, frame=frame, reference="world")
    near = robot.jacobian(shifted, frame=frame, reference="world")
    force, moment = null_directions(jac, near, rank, rows)
    f_size, m_size = np.linalg.norm(force, axis=1), np.linalg.norm(moment, axis=1)
    if np.all(m_size < DIRECTION_TOL):
        return f"{frame} cannot translate along {_direction_words(robot, q, force)}"
    if np.all(f_size < DIRECTION_TOL):
        return f"{frame} cannot rotate about {_direction_words(robot, q, moment)}"
    return (
        f"with its orientation held, {frame} cannot translate along "
        f"{_direction_words(robot, q, force)}; held in place, it cannot rotate about "
        f"{_direction_words(robot, q, moment)}"
    )
