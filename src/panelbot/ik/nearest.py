"""The solution of a redundant IK target nearest a reference configuration.

A position plus an approach direction (5 constraints on 6 joints) leaves the rotation about
the approach axis free: the solutions form curves in joint space, one per branch. Plain
damped least squares stops wherever its iterate first meets the tolerance near such a curve,
so that point moves with rounding (3e-11 rad in the wiring example for 1e-15 relative noise on
FK and the Jacobian, a bound set by the tolerance, not by the problem). The rule here picks
one point per curve:
the one **nearest the reference** q_ref, min ½‖q − q_ref‖² (Euclidean in joint space, metres
and radians, the metric :mod:`panelbot.ik.solver` sorts solutions by). It is a root of a smooth
function with a non-zero slope, so rounding δ in the data moves it by about δ, not √δ.

* Closed form (:func:`nearest_branches`): each branch is an explicit curve q_b(φ) in the yaw
  φ = q2 + q3 + q4 (:meth:`~panelbot.ik.closed_form.Geometry.solve_approach`), with the
  analytic tangent q_b'(φ) (:func:`branch_tangents`). The global minimum of d_b(φ) over a 1°
  grid brackets the root of d_b'(φ) = (q_b − q_ref)·q_b', polished by the Illinois method.
* Numeric (:func:`project_nearest`), for any arm with more joints than task rows: from a
  solution, ``q ← q + J⁺e + N(q_ref − q)`` with ``N = I − J⁺J`` the null-space projector,
  to the first-order optimum ``N(q − q_ref) = 0, e = 0`` (a local minimum of the distance).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from panelbot.ik.task import (
    DIVISION_GUARD,
    error_norms,
    task_residual,
    within_limits,
    within_tolerance,
)

if TYPE_CHECKING:
    from panelbot.ik.closed_form import Geometry
    from panelbot.model.robot import Robot

#: Convergence of the null-space projection: largest remaining tangential step [m or rad].
NULL_TOLERANCE = 1e-13
#: Largest tangential step per projection iteration [m or rad].
NULL_MAX_STEP = 0.2
#: Iteration cap of the null-space projection.
NULL_MAX_ITER = 100
#: Yaw grid of the closed-form search (points over a full turn).
YAW_GRID = 360
#: The Illinois iteration stops when the bracket or its last step is below this relative
#: width [1], two ulps of 1: the root of d_b' is then as exact as the slope's rounding allows.
ROOT_TOLERANCE = 4e-16


def branch_tangents(
    geo: Geometry, position: np.ndarray, approach: np.ndarray, phi: ArrayLike
) -> tuple[np.ndarray, np.ndarray]:
    """Branches q_b(φ) and their tangents dq_b/dφ for a 5-DoF target.

    Args:
        geo: the robot's :class:`~panelbot.ik.closed_form.Geometry`.
        position: target tool origin in base_link [m], (3,).
        approach: target unit approach direction (tool x), (3,).
        phi: yaws φ = q2 + q3 + q4 [rad], (...).

    Returns:
        ``(q, dq)``, each (..., 4, 6) [m or rad], [m/rad or 1], in the branch order of
        ``solve_approach`` (wrist ± × elbow ±); NaN where out of reach.
    """
    with np.errstate(divide="ignore", invalid="ignore"):  # singular branches give inf/NaN
        return _branch_tangents(geo, position, approach, np.asarray(phi, dtype=float))


def _branch_tangents(
    geo: Geometry, position: np.ndarray, approach: np.ndarray, phi: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    q = geo.solve_approach(position, approach, phi)
    c, s = np.cos(phi), np.sin(phi)
    ax, ay, az = approach
    bx, by = c * ax + s * ay, -s * ax + c * ay  # approach in Rz(φ) axes; b' = (by, -bx, 0)
    cos6 = np.maximum(bx**2 + az**2, DIVISION_GUARD)
    r = np.stack([position[0] - geo.tool * ax, position[1] - geo.tool * ay], -1) - geo.base_xy
    r = r - geo.a4 * np.stack([c, s], -1)
    dr = geo.a4 * np.stack([s, -c], -1)
    r2 = np.sum(r**2, -1)
    dc3 = np.sum(r * dr, -1) / (geo.a2 * geo.a3)
    dq = np.zeros_like(q)
    dq[..., 4] = (-az * by / cos6)[..., None]
    for wrist, sign in ((0, 1.0), (1, -1.0)):
        dq[..., 2 * wrist : 2 * wrist + 2, 5] = (-sign * bx / np.sqrt(cos6))[..., None]
    q3 = q[..., 2]
    d3 = -dc3[..., None] / np.sin(q3)
    d2 = (r[..., 0] * dr[..., 1] - r[..., 1] * dr[..., 0]) / r2
    d2 = d2[..., None] - geo.a3 * (geo.a2 * np.cos(q3) + geo.a3) * d3 / r2[..., None]
    dq[..., 1], dq[..., 2], dq[..., 3] = d2, d3, 1.0 - d2 - d3
    return q, dq


def _slope(
    geo: Geometry,
    position: np.ndarray,
    approach: np.ndarray,
    q_ref: np.ndarray,
    phi: np.ndarray,
    branch: np.ndarray,
) -> np.ndarray:
    """d_b'(φ) of each branch b at its own yaw: (k,) from φ (k,) and branch indices (k,)."""
    q, dq = branch_tangents(geo, position, approach, phi)
    rows = np.arange(len(phi))
    return np.sum((q[rows, branch] - q_ref) * dq[rows, branch], -1)


def nearest_branches(
    geo: Geometry,
    position: np.ndarray,
    approach: np.ndarray,
    q_ref: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    grid: int = YAW_GRID,
) -> np.ndarray:
    """Per branch, the joint set nearest q_ref among the solutions within the limits.

    Args:
        geo: the robot's :class:`~panelbot.ik.closed_form.Geometry`.
        position: target tool origin in base_link [m], (3,).
        approach: target unit approach direction (tool x), (3,).
        q_ref: reference joints [m or rad], (6,).
        lower: lower joint limits [m or rad], (6,).
        upper: upper joint limits [m or rad], (6,).
        grid: yaw grid points over a full turn.

    Returns:
        Joint sets (k, 6) [m or rad], k ≤ 4 (branches with a solution within the limits).
    """
    phi = np.linspace(-np.pi, np.pi, grid, endpoint=False)
    q, dq = branch_tangents(geo, position, approach, phi)  # (G, 4, 6)
    ok = ~np.isnan(q).any(-1) & within_limits(q, lower, upper)
    distance = np.where(ok, np.sum((q - q_ref) ** 2, -1), np.inf)
    slope = np.sum((q - q_ref) * dq, -1)
    best = np.argmin(distance, axis=0)  # (4,)
    branches = np.flatnonzero(np.isfinite(distance[best, np.arange(4)]))
    if not len(branches):
        return np.empty((0, 6))
    j = best[branches]
    side = np.where(slope[j, branches] < 0, 1, -1)  # the root lies on the downhill side
    k = (j + side) % grid
    bracket = ok[k, branches] & (slope[k, branches] * slope[j, branches] <= 0)
    far = phi[j] + np.where(bracket & (slope[j, branches] != 0), side * 2 * np.pi / grid, 0.0)
    x = _illinois(lambda t: _slope(geo, position, approach, q_ref, t, branches), far, phi[j])
    out = branch_tangents(geo, position, approach, x)[0][np.arange(len(x)), branches]
    inside = ~np.isnan(out).any(-1) & within_limits(out, lower, upper)
    fallback = q[best[branches], branches]  # a grid point when the polished one is not valid
    return np.where(inside[:, None], out, fallback)


def _illinois(
    f: Callable[[np.ndarray], np.ndarray], a: np.ndarray, b: np.ndarray, max_iter: int = 60
) -> np.ndarray:
    """Roots of f between a and b with f(a)·f(b) ≤ 0, vectorised; where a = b, a itself.

    Stops when the bracket or the last step is within :data:`ROOT_TOLERANCE` of the root.
    """
    fa, fb = f(a), f(b)
    step = np.abs(b - a)
    for _ in range(max_iter):
        tiny = ROOT_TOLERANCE * np.maximum(1.0, np.abs(b))
        live = (np.abs(b - a) > tiny) & (step > tiny) & (fb != 0)
        if not np.any(live):
            break
        x = np.where(live, b - fb * (b - a) / np.where(live, fb - fa, 1.0), b)
        fx = np.where(live, f(x), fb)
        swap = live & (fx * fb < 0)  # the root lies between x and b: b becomes the far end
        a, fa = np.where(swap, b, a), np.where(swap, fb, np.where(live, 0.5 * fa, fa))
        step, b, fb = np.abs(x - b), x, fx  # a far end kept twice is halved (Illinois)
    return b


def project_nearest(
    robot: Robot,
    q: np.ndarray,
    target: np.ndarray,
    position: np.ndarray,
    rotation: np.ndarray | None = None,
    approach: np.ndarray | None = None,
    frame: str = "tool0",
) -> tuple[np.ndarray, np.ndarray]:
    """Slide solutions along their solution set to the point nearest ``target``, locally.

    Rows whose task has no null space, or that do not converge in ``NULL_MAX_ITER``
    iterations (seeds far from their curve, or whose nearest point lies beyond a joint
    limit), keep their input value; on a 6-joint arm only approach targets (5 rows) move.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot`.
        q: converged solutions [m or rad], (N, nq).
        target: configurations to approach [m or rad], (N, nq): each seed, or q_ref.
        position: target tool origins in base_link [m], (N, 3).
        rotation: target ``world_R_tool`` (N, 3, 3), or None with ``approach``.
        approach: target unit approach directions (tool x), (N, 3), or None.
        frame: the tool frame.

    Returns:
        ``(q, converged)``: the projected solutions (N, nq) and a boolean mask (N,).
    """
    q, start = np.array(q, dtype=float), np.array(q, dtype=float)
    converged = np.zeros(len(q), bool)
    active = np.arange(len(q))
    gain, last = np.ones(len(q)), np.full(len(q), np.inf)  # tangential gain, last step size
    for _ in range(NULL_MAX_ITER):
        rot = None if rotation is None else rotation[active]
        app = None if approach is None else approach[active]
        e, jac = task_residual(robot, q[active], position[active], rot, app, frame)
        if jac.shape[1] >= jac.shape[2]:
            break
        jjt = jac @ np.swapaxes(jac, -1, -2)
        pull = target[active] - q[active]
        rhs = np.stack([e, np.einsum("nij,nj->ni", jac, pull)], axis=-1)
        y = np.einsum("nji,njk->nik", jac, np.linalg.solve(jjt, rhs))  # J⁺e, J⁺J·pull
        null = pull - y[..., 1]
        size = np.abs(null).max(axis=1)
        done = (size <= NULL_TOLERANCE) & within_tolerance(*error_norms(e))
        converged[active[done]] = True
        keep = ~done
        active, y, null, size = active[keep], y[keep], null[keep], size[keep]
        if not len(active):
            break
        # overshooting (the pull grew) halves the gain, progress restores it: far from the
        # target the curve bends away within one full step
        gain[active] = np.where(size > last[active], 0.5, 2.0) * gain[active]
        gain[active] = np.minimum(gain[active], 1.0)
        last[active] = size
        scale = np.minimum(gain[active], NULL_MAX_STEP / size)
        step = y[..., 0] + null * scale[:, None]
        q[active] = np.clip(q[active] + step, robot.lower, robot.upper)
    q[~converged] = start[~converged]
    return q, converged
