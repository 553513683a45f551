"""The numeric IK solver: damped least squares from many seeds at once, for any arm.

``Δq = Jᵀ(J Jᵀ + λ²I)⁻¹ e`` on the project's world-aligned task Jacobian
(:func:`panelbot.ik.task.task_residual`), batched over targets × seeds, each step clipped to
the joint limits (a revolute joint spanning a full turn wraps instead). The damping
``λ = λ0‖e‖`` fades near a solution, so convergence ends quadratic (Newton); seeds that stop
making progress are dropped. :mod:`panelbot.ik.solver` seeds it and sorts what it finds.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from panelbot.ik.task import (
    DIVISION_GUARD,
    error_norms,
    sigma_min,
    task_residual,
    within_tolerance,
)

if TYPE_CHECKING:
    from panelbot.model.robot import Robot

__all__ = ["DAMPING_FLOOR", "FULL_TURN_SLACK", "STALL_RATIO", "STALL_WINDOW", "dls"]

#: Seeds whose error did not shrink by :data:`STALL_RATIO` over this many iterations are
#: dropped as stuck (on a limit, in a local minimum); a converging seed gains far more, as
#: its last iterations are quadratic.
STALL_WINDOW = 20
STALL_RATIO = 0.5
#: Floor of the squared damping λ² [m² or rad²]: keeps ``J Jᵀ + λ²I`` invertible at a
#: singular J once ‖e‖ is tiny; λ = 1e-7 shortens the Newton step by λ²/σ² ≤ 1 % along
#: directions with σ ≥ :data:`panelbot.ik.solver.SINGULAR_TOLERANCE`, the only solutions
#: accepted.
DAMPING_FLOOR = 1e-14
#: Slack of the full-turn test [rad]: a revolute joint whose range is 2π up to rounding wraps
#: (±180° converted to radians is off by ulps, π written with 10 decimals by ≤ 5e-11 at each
#: end); no range is set short of a full turn by so little on purpose.
FULL_TURN_SLACK = 1e-9


def dls(
    robot: Robot,
    q0: ArrayLike,
    position: np.ndarray,
    rotation: np.ndarray | None = None,
    approach: np.ndarray | None = None,
    frame: str = "tool0",
    max_iter: int = 200,
    damping: float = 0.05,
    max_step: float = 0.5,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Damped least squares from many seeds at once, within the joint limits.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot` (``fk``, ``jacobian``, ``lower``, ``upper``).
        q0: seeds [m or rad], shape (N, nq).
        position: target tool positions in base_link [m], shape (N, 3).
        rotation: target ``world_R_tool``, shape (N, 3, 3), for full poses; or None.
        approach: target unit approach directions (tool x) in base_link, (N, 3); or None.
        frame: the tool frame.
        max_iter: iteration cap.
        damping: λ0 of ``λ = λ0‖e‖`` [1].
        max_step: largest joint change per iteration [m or rad].

    Returns:
        ``(q, position_error [m], orientation_error [rad], sigma_min)``, shapes (N, nq), (N,).
    """
    q = np.clip(np.array(q0, dtype=float), robot.lower, robot.upper)
    # a revolute joint spanning a full turn wraps instead of stalling on its limit
    turn = np.array([t != "prismatic" for t in robot.joint_types]) & (
        robot.upper - robot.lower >= 2 * np.pi - FULL_TURN_SLACK
    )
    low = np.where(turn, robot.lower, 0.0)
    n = len(q)
    err_p, err_o, sigma = np.full(n, np.inf), np.full(n, np.inf), np.zeros(n)
    active = np.arange(n)
    history = np.full(n, np.inf)  # error norm STALL_WINDOW iterations ago
    for iteration in range(max_iter + 1):
        rot = None if rotation is None else rotation[active]
        app = None if approach is None else approach[active]
        e, jac = task_residual(robot, q[active], position[active], rot, app, frame)
        err_p[active], err_o[active] = error_norms(e)
        done = within_tolerance(err_p[active], err_o[active])
        sigma[active[done]] = sigma_min(jac[done])
        keep = ~done
        if iteration % STALL_WINDOW == 0:  # drop seeds stuck (limits, local minima)
            norm = np.linalg.norm(e, axis=1)
            keep &= norm < STALL_RATIO * history[active]
            history[active] = norm
            stuck = ~keep & ~done
            sigma[active[stuck]] = sigma_min(jac[stuck])
        active, e, jac = active[keep], e[keep], jac[keep]
        if not len(active) or iteration == max_iter:
            break
        lam2 = (damping**2) * np.sum(e**2, axis=1) + DAMPING_FLOOR
        jjt = jac @ np.swapaxes(jac, -1, -2) + lam2[:, None, None] * np.eye(jac.shape[1])
        dq = np.einsum("nji,nj->ni", jac, np.linalg.solve(jjt, e[..., None])[..., 0])
        largest = np.maximum(np.abs(dq).max(axis=1), DIVISION_GUARD)
        dq *= np.minimum(1.0, max_step / largest)[:, None]
        step = q[active] + dq
        step = np.where(turn, low + np.mod(step - low, 2 * np.pi), step)
        q[active] = np.clip(step, robot.lower, robot.upper)
    if len(active):
        sigma[active] = sigma_min(jac)
    return q, err_p, err_o, sigma
