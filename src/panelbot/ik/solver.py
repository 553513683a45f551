"""Inverse kinematics of the tool frame: DLS for any arm, seeded by the closed form.

Targets are a full pose ``world_T_tool`` (6 constraints) or a position plus the tool's
approach direction (5 constraints; the rotation about the approach axis is free, as when a
wire end is pushed into a clamp). The approach axis is the tool frame's x axis: in the bundled
model tool0 sits 0.1 m along it from the wrist point (the report's ``T_6ee``).

Closed form (:mod:`panelbot.ik.closed_form`): every elbow and wrist branch of the panelbot
arm, used as seeds when the robot has its structure.

Numeric (:func:`panelbot.ik.numeric.dls`). Damped least squares on the project's
world-aligned Jacobian, batched over targets × seeds, within the joint limits; it converges
quadratically at the end, and serves any arm.

Redundancy (:mod:`panelbot.ik.nearest`). A 5-DoF target has curves of solutions, and where
DLS meets one depends on rounding; so every converged seed is then slid along its curve to
the point nearest the seed itself (the q_ref seed to the point nearest q_ref), and with the
closed form the point of each branch nearest q_ref is a seed too. Every returned solution is
thus a well-defined function of the target and q_ref, unmoved (to ~1e-12) by FK round-off.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from panelbot.exceptions import PanelbotError
from panelbot.ik.closed_form import Geometry, closed_form_seeds, geometry_of
from panelbot.ik.nearest import project_nearest
from panelbot.ik.numeric import dls
from panelbot.ik.task import (
    ORIENTATION_TOLERANCE,
    POSITION_TOLERANCE,
    error_norms,
    sigma_min,
    task_residual,
    within_tolerance,
)

if TYPE_CHECKING:
    from panelbot.model.robot import Robot

__all__ = [
    "IKError",
    "IKResult",
    "IKSolution",
    "ORIENTATION_TOLERANCE",
    "POSITION_TOLERANCE",
    "REASONS",
    "solve",
    "solve_batch",
]

#: Smallest singular value of the task Jacobian below which a solution counts as singular:
#: above it, a residual within the tolerances (1e-11) leaves q uncertain by ≤ 1e-5.
SINGULAR_TOLERANCE = 1e-6
#: Two solutions differ when some joint differs by more than this [m or rad]. In 1000 random
#: pose targets one solution reached from two seeds differed by ≤ 1.5e-8 and two distinct
#: solutions by ≥ 2.4e-3: 1e-6 lies well inside the gap.
DISTINCT_TOLERANCE = 1e-6
#: The same for approach targets [m or rad]. Their solutions form curves, and each converged
#: seed is slid to the point nearest itself, so two seeds a little apart give two points a
#: little apart on one curve (down to 1e-5 rad in 300 random targets): one solution for the
#: caller, hence 1e3 × :data:`DISTINCT_TOLERANCE`.
APPROACH_DISTINCT_TOLERANCE = 1e3 * DISTINCT_TOLERANCE
#: A failed seed closer than this to a limit [m or rad] stopped on it (np.clip puts it there
#: exactly, the wrap of a full-turn joint within ulps): "joint limits" is then the reason.
AT_LIMIT_SLACK = 1e-9
#: Why a target has no solution, most specific first (:attr:`IKError.reason`).
REASONS = ("out of reach", "singular", "joint limits", "no convergence")


class IKError(PanelbotError):
    """No acceptable solution; ``reason`` is one of :data:`REASONS`."""

    def __init__(self, reason: str, message: str) -> None:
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


def solve_batch(
    robot: Robot,
    position: ArrayLike,
    rotation: ArrayLike | None = None,
    approach: ArrayLike | None = None,
    *,
    q_ref: ArrayLike | None = None,
    n_random: int = 4,
    seed: int = 0,
    frame: str = "tool0",
    geometry: Geometry | str | None = "auto",
) -> list[IKResult]:
    """Every distinct solution for each of N targets: closed-form branches and DLS from seeds.

    All seeds of all targets run in one batched :func:`~panelbot.ik.numeric.dls` call.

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
    pos = np.asarray(position, dtype=float).reshape(-1, 3)
    n_targets = len(pos)
    if (rotation is None) == (approach is None):
        raise PanelbotError("give exactly one of rotation (full pose) and approach (5-DoF)")
    rot_all: np.ndarray | None = None
    app_all: np.ndarray | None = None
    if approach is not None:
        app_all = np.asarray(approach, dtype=float).reshape(n_targets, 3)
        norm = np.linalg.norm(app_all, axis=1)
        if not np.all(norm > 0):
            raise PanelbotError("an approach direction must be a non-zero vector")
        app_all = app_all / norm[:, None]
    else:
        rot_all = np.asarray(rotation, dtype=float).reshape(n_targets, 3, 3)
    refs = None if q_ref is None else np.broadcast_to(q_ref, (n_targets, robot.nq)).astype(float)
    geo = geometry_of(robot, frame) if isinstance(geometry, str) else geometry
    rng = np.random.default_rng(seed)
    low, high = np.maximum(robot.lower, -np.pi), np.minimum(robot.upper, np.pi)
    seeds: list[np.ndarray] = []
    owners: list[int] = []
    failures: list[tuple[str, str] | None] = []
    for i in range(n_targets):
        ref = None if refs is None else refs[i]
        rot = None if rot_all is None else rot_all[i]
        app = None if app_all is None else app_all[i]
        found: np.ndarray = np.empty((0, robot.nq))
        failure: tuple[str, str] | None = None
        if geo is not None:
            found, failure = closed_form_seeds(geo, robot, pos[i], rot, app, ref)
        extra = np.empty((0, robot.nq)) if ref is None else ref[None]
        rows = np.concatenate([found, extra, rng.uniform(low, high, (n_random, robot.nq))])
        seeds.append(rows)
        owners.extend([i] * len(rows))
        failures.append(failure)
    q0, owner = np.concatenate(seeds), np.array(owners)
    target_rot = None if rot_all is None else rot_all[owner]
    target_app = None if app_all is None else app_all[owner]
    q, err_p, err_o, sigma = dls(robot, q0, pos[owner], target_rot, target_app, frame)
    converged = within_tolerance(err_p, err_o)
    good = np.flatnonzero(converged & (sigma >= SINGULAR_TOLERANCE))
    if target_app is not None and robot.nq > 5 and len(good):
        start = np.clip(q0[good], robot.lower, robot.upper)  # the seed as dls started it
        q[good] = project_nearest(
            robot, q[good], start, pos[owner[good]], None, target_app[good], frame
        )[0]
        e, jac = task_residual(robot, q[good], pos[owner[good]], None, target_app[good], frame)
        err_p[good], err_o[good] = error_norms(e)
        sigma[good] = sigma_min(jac)
        converged = within_tolerance(err_p, err_o)
    tolerance = DISTINCT_TOLERANCE if app_all is None else APPROACH_DISTINCT_TOLERANCE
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
            low_end, high_end = robot.lower + AT_LIMIT_SLACK, robot.upper - AT_LIMIT_SLACK
            limit = np.any((q[mine] <= low_end) | (q[mine] >= high_end), 1)
            reason = (
                "singular"
                if np.all(sigma[mine] < SINGULAR_TOLERANCE)
                else ("joint limits" if np.all(limit) else "out of reach")
            )
            detail = f"best residual {err_p[mine].min():.3e} m, {err_o[mine].min():.3e} rad"
        p = pos[i]
        where = f"target ({p[0]:.4f}, {p[1]:.4f}, {p[2]:.4f}) m: "
        results.append(IKResult(tuple(solutions), None if solutions else reason, where + detail))
    return results


def solve(
    robot: Robot,
    position: ArrayLike,
    rotation: ArrayLike | None = None,
    approach: ArrayLike | None = None,
    **options: Any,
) -> IKResult:
    """One target; arguments as :func:`solve_batch` with shapes (3,), (3, 3), (3,), (nq,)."""
    rot = None if rotation is None else np.asarray(rotation, dtype=float)[None]
    app = None if approach is None else np.asarray(approach, dtype=float)[None]
    return solve_batch(robot, np.asarray(position, dtype=float)[None], rot, app, **options)[0]
