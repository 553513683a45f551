"""Inverse kinematics of the tool frame: DLS for any arm, seeded by the closed form.

Targets are a full pose ``world_T_tool`` (6 constraints) or a position plus the tool's
approach direction (5 constraints; the rotation about the approach axis is free, as when a
wire end is pushed into a clamp). The approach axis is the tool frame's x axis: in the bundled
model tool0 sits 0.1 m along it from the wrist point (the report's ``T_6ee``).

Closed form (:mod:`panelbot.ik.closed_form`): every elbow and wrist branch of the panelbot
arm, used as seeds when the robot has its structure.

Numeric (:func:`dls`). Damped least squares ``Δq = Jᵀ(J Jᵀ + λ²I)⁻¹ e`` on the project's
world-aligned Jacobian, batched over targets × seeds, projected onto the joint limits; the
damping ``λ = λ0‖e‖`` fades near a solution, so convergence ends quadratic (Newton).

Redundancy (:mod:`panelbot.ik.nearest`). A 5-DoF target has curves of solutions, and where
DLS meets one depends on rounding; so every converged seed is then slid along its curve to
the point nearest the seed itself (the q_ref seed to the point nearest q_ref), and with the
closed form the point of each branch nearest q_ref is a seed too. Every returned solution is
thus a well-defined function of the target and q_ref, unmoved (to ~1e-12) by FK round-off.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from panelbot.exceptions import PanelbotError
from panelbot.ik.closed_form import closed_form_seeds, geometry_of
from panelbot.ik.nearest import project_nearest
from panelbot.ik.task import (
    ORIENTATION_TOLERANCE,
    POSITION_TOLERANCE,
    error_norms,
    log3,
    task_residual,
    within_tolerance,
)

__all__ = [
    "IKError",
    "IKResult",
    "IKSolution",
    "ORIENTATION_TOLERANCE",
    "POSITION_TOLERANCE",
    "REASONS",
    "dls",
    "log3",
    "solve",
    "solve_batch",
]
#: Smallest singular value of the task Jacobian below which a solution counts as singular.
SINGULAR_TOLERANCE = 1e-6
#: Two solutions differ when some joint differs by more than this [m or rad].
DISTINCT_TOLERANCE = 1e-6
#: Seeds whose error did not halve over this many iterations are dropped as stuck.
STALL_WINDOW = 20
REASONS = ("out of reach", "singular", "joint limits", "no convergence")


def _sigma_min(jac: np.ndarray) -> np.ndarray:
    """Smallest singular value of each task Jacobian (N, m, nq), (N,)."""
    return np.linalg.svd(jac, compute_uv=False)[:, -1]


class IKError(PanelbotError):
    """No acceptable solution; ``reason`` is one of :data:`REASONS`."""

    def __init__(self, reason: str, message: str):
        super().__init__(message)
        self.reason = reason


@dataclass(frozen=True)
class IKSolution:
    """One solution: joints [m or rad] (nq,), residuals [m], [rad], conditioning (σ_min)."""

    q: np.ndarray
    position_error: float
    orientation_error: float
    sigma_min: float


@dataclass(frozen=True)
class IKResult:
    """Every distinct accepted solution (nearest to ``q_ref`` first), or why there is none."""

    solutions: tuple[IKSolution, ...]
    reason: str | None = None
    detail: str = ""

    @property
    def ok(self) -> bool:
        """True when at least one solution was accepted."""
        return bool(self.solutions)

    def best(self) -> IKSolution:
        """Return the first solution, or raise :class:`IKError` with the failure reason."""
        if not self.solutions:
            reason = self.reason or "no convergence"
            raise IKError(reason, f"{reason}: {self.detail}")
        return self.solutions[0]


def dls(
    robot,
    q0,
    position,
    rotation=None,
    approach=None,
    frame="tool0",
    max_iter=200,
    damping=0.05,
    max_step=0.5,
):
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
        robot.upper - robot.lower >= 2 * np.pi - 1e-9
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
        sigma[active[done]] = _sigma_min(jac[done])
        keep = ~done
        if iteration % STALL_WINDOW == 0:  # drop seeds stuck (limits, local minima)
            norm = np.linalg.norm(e, axis=1)
            keep &= norm < 0.5 * history[active]
            history[active] = norm
            stuck = ~keep & ~done
            sigma[active[stuck]] = _sigma_min(jac[stuck])
        active, e, jac = active[keep], e[keep], jac[keep]
        if not len(active) or iteration == max_iter:
            break
        lam2 = (damping**2) * np.sum(e**2, axis=1) + 1e-14
        jjt = jac @ np.swapaxes(jac, -1, -2) + lam2[:, None, None] * np.eye(jac.shape[1])
        dq = np.einsum("nji,nj->ni", jac, np.linalg.solve(jjt, e[..., None])[..., 0])
        dq *= np.minimum(1.0, max_step / np.maximum(np.abs(dq).max(axis=1), 1e-300))[:, None]
        step = q[active] + dq
        step = np.where(turn, low + np.mod(step - low, 2 * np.pi), step)
        q[active] = np.clip(step, robot.lower, robot.upper)
    if len(active):
        sigma[active] = _sigma_min(jac)
    return q, err_p, err_o, sigma


def solve_batch(
    robot,
    position,
    rotation=None,
    approach=None,
    *,
    q_ref=None,
    n_random=4,
    seed=0,
    frame="tool0",
    geometry="auto",
) -> list[IKResult]:
    """Every distinct solution for each of N targets: closed-form branches and DLS from seeds.

    All seeds of all targets run in one batched :func:`dls` call.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot`.
        position: target tool origins in base_link [m], (N, 3).
        rotation: target ``world_R_tool`` (N, 3, 3) for full poses; None with ``approach``.
        approach: target approach directions (tool x) in base_link, (N, 3), any length > 0.
        q_ref: reference joints [m or rad] (N, nq) or (nq,): a seed, and solutions are sorted
            by their distance to it (the branch closest to the previous via point first).
        n_random: seeded random seeds per target within the limits, besides the branches.
        seed: seed of the random generator.
        frame: the tool frame.
        geometry: a :class:`~panelbot.ik.closed_form.Geometry`, None for numeric only, or
            "auto" (:func:`~panelbot.ik.closed_form.geometry_of`).

    Returns:
        One :class:`IKResult` per target; ``result.best()`` raises :class:`IKError`.
    """
    position = np.asarray(position, dtype=float).reshape(-1, 3)
    n_targets = len(position)
    if (rotation is None) == (approach is None):
        raise PanelbotError("give exactly one of rotation (full pose) and approach (5-DoF)")
    if approach is not None:
        approach = np.asarray(approach, dtype=float).reshape(n_targets, 3)
        norm = np.linalg.norm(approach, axis=1)
        if not np.all(norm > 0):
            raise PanelbotError("an approach direction must be a non-zero vector")
        approach = approach / norm[:, None]
    else:
        rotation = np.asarray(rotation, dtype=float).reshape(n_targets, 3, 3)
    refs = None if q_ref is None else np.broadcast_to(q_ref, (n_targets, robot.nq)).astype(float)
    geo = geometry_of(robot, frame) if isinstance(geometry, str) else geometry
    rng = np.random.default_rng(seed)
    low, high = np.maximum(robot.lower, -np.pi), np.minimum(robot.upper, np.pi)
    seeds, owner, failures = [], [], []
    for i in range(n_targets):
        ref = None if refs is None else refs[i]
        rot, app = (None, approach[i]) if rotation is None else (rotation[i], None)
        found, failure = np.empty((0, robot.nq)), None
        if geo is not None:
            found, failure = closed_form_seeds(geo, robot, position[i], rot, app, ref)
        extra = np.empty((0, robot.nq)) if ref is None else ref[None]
        rows = np.concatenate([found, extra, rng.uniform(low, high, (n_random, robot.nq))])
        seeds.append(rows)
        owner.extend([i] * len(rows))
        failures.append(failure)
    q0, owner = np.concatenate(seeds), np.array(owner)
    target_rot = None if rotation is None else rotation[owner]
    target_app = None if approach is None else approach[owner]
    q, err_p, err_o, sigma = dls(robot, q0, position[owner], target_rot, target_app, frame)
    converged = within_tolerance(err_p, err_o)
    good = np.flatnonzero(converged & (sigma >= SINGULAR_TOLERANCE))
    if approach is not None and robot.nq > 5 and len(good):
        start = np.clip(q0[good], robot.lower, robot.upper)  # the seed as dls started it
        q[good] = project_nearest(
            robot, q[good], start, position[owner[good]], None, target_app[good], frame
        )[0]
        e, jac = task_residual(
            robot, q[good], position[owner[good]], None, target_app[good], frame
        )
        err_p[good], err_o[good] = error_norms(e)
        sigma[good] = _sigma_min(jac)
        converged = within_tolerance(err_p, err_o)
    tolerance = DISTINCT_TOLERANCE if approach is None else 1e3 * DISTINCT_TOLERANCE
    results = []
    for i in range(n_targets):
        mine = np.flatnonzero(owner == i)
        good = mine[converged[mine] & (sigma[mine] >= SINGULAR_TOLERANCE)]
        if refs is not None:
            good = good[np.argsort(np.linalg.norm(q[good] - refs[i], axis=1))]
        else:
            good = good[np.argsort(-sigma[good])]
        solutions: list[IKSolution] = []
        for k in good:
            if all(np.abs(q[k] - s.q).max() > tolerance for s in solutions):
                solutions.append(IKSolution(q[k].copy(), err_p[k], err_o[k], sigma[k]))
        reason, detail = failures[i] or ("no convergence", "")
        if np.any(converged[mine]) and not solutions:
            reason = "singular"
            detail = f"every solution has sigma_min < {SINGULAR_TOLERANCE:g}"
        elif geo is None and not solutions:
            limit = np.any((q[mine] <= robot.lower + 1e-9) | (q[mine] >= robot.upper - 1e-9), 1)
            reason = (
                "singular"
                if np.all(sigma[mine] < SINGULAR_TOLERANCE)
                else ("joint limits" if np.all(limit) else "out of reach")
            )
            detail = f"best residual {err_p[mine].min():.3e} m, {err_o[mine].min():.3e} rad"
        p = position[i]
        where = f"target ({p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}) m: "
        results.append(IKResult(tuple(solutions), None if solutions else reason, where + detail))
    return results


def solve(robot, position, rotation=None, approach=None, **options) -> IKResult:
    """One target; arguments as :func:`solve_batch` with shapes (3,), (3, 3), (3,), (nq,)."""
    rot = None if rotation is None else np.asarray(rotation, dtype=float)[None]
    app = None if approach is None else np.asarray(approach, dtype=float)[None]
    return solve_batch(robot, np.asarray(position, dtype=float)[None], rot, app, **options)[0]
