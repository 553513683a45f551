"""Sweep joint space for singular configurations and classify them into singular sets.

1. **Samples**: seeded uniform configurations over the sampling box (revolute joints over a
   full turn, prismatic joints within their limits) give the distribution of the measures.
2. **Line scans** ("the grid"): from a few of those samples, each chosen joint is swept over a
   grid of its range with the others held. Sign changes of det J (square rows) and local
   minima of σ_rank are refined (bisection on det J, golden-section search on σ_rank) and kept
   when σ_rank falls below the tolerance.
3. **Classification**: for each singular configuration not yet explained, joints are freed one
   at a time while resampling the freed joints keeps σ_rank below the tolerance. What stays
   fixed is the set ("q3 = 0 for all values of the others"), verified once more on fresh
   samples. The lost motion is the null direction of Jᵀ there, put in words by
   :func:`panelbot.singularity.lost_motion.describe_lost_motion`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from panelbot.singularity.along import generic_rank, robot_jacobian_fn, sampling_box
from panelbot.singularity.lost_motion import describe_lost_motion
from panelbot.singularity.measures import row_slice, select_rows, sigma_rank, singular_values

if TYPE_CHECKING:
    from panelbot.model.robot import Robot

#: A sampling box: ``(lower, upper)`` [m or rad], (n,) each.
Box = tuple[np.ndarray, np.ndarray]

#: Starting samples of the line scans.
SCAN_STARTS = 6
#: Fresh random configurations that verify a singular set.
VERIFY_SAMPLES = 64
#: Iterations of bisection / golden-section refinement (interval shrinks below 1e-12 rad).
REFINE_ITERATIONS = 60
#: Two values of one joint closer than this [rad or m] belong to the same set.
VALUE_TOL = 1e-6
#: Values closer than this to 0 or ±π are printed as 0 or π [rad] (display only).
SNAP_TOL = 1e-9
_GOLDEN = (np.sqrt(5.0) - 1.0) / 2.0


def wrap_angle(angle: ArrayLike) -> np.ndarray:
    """Wrap angles [rad] to (−π, π]."""
    wrapped = np.pi - np.mod(np.pi - np.asarray(angle, dtype=float), 2 * np.pi)
    wrapped = np.where(np.abs(np.abs(wrapped) - np.pi) < SNAP_TOL, np.pi, wrapped)
    return np.where(np.abs(wrapped) < SNAP_TOL, 0.0, wrapped)


@dataclass(frozen=True)
class SingularSet:
    """Joint values at which the rows are singular whatever the other joints are.

    Attributes:
        joints: joint index (0-based) -> value [m or rad, wrapped to (−π, π]].
        lost_motion: the lost motion in words.
        verified_samples: fresh configurations of the other joints that all stayed singular.
        within_limits: every value lies within the joint's position limits.
        example: one singular configuration [m or rad], (n,).
    """

    joints: dict[int, float]
    lost_motion: str
    verified_samples: int
    within_limits: bool
    example: np.ndarray = field(repr=False)


@dataclass
class Sweep:
    """Result of :func:`sweep` (arrays over the random samples)."""

    rows: str
    tolerance: float
    generic_rank: int
    q: np.ndarray
    sigma: np.ndarray
    manipulability: np.ndarray
    condition: np.ndarray
    singular_points: np.ndarray
    sets: list[SingularSet]
    unexplained: int
    box: Box


class _Objective:
    """q (..., n) -> (σ_rank, det J or None) of the selected rows."""

    def __init__(
        self,
        fn: Callable[[np.ndarray], np.ndarray],
        rank: int,
        rows: str,
        square: bool,
        tolerance: float,
    ) -> None:
        self.fn, self.rank, self.rows, self.square = fn, rank, rows, square
        self.tolerance = tolerance

    def __call__(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        jac = self.fn(q)
        sigma = sigma_rank(jac, self.rank, self.rows)
        return sigma, (np.linalg.det(select_rows(jac, self.rows)) if self.square else None)


def _refine(
    evaluate: _Objective,
    base: np.ndarray,
    joint: int,
    a: np.ndarray,
    b: np.ndarray,
    use_det: bool,
) -> tuple[np.ndarray, np.ndarray]:
    """Refine brackets [a, b] of ``joint`` at configurations ``base`` (K, n), vectorised."""
    base = base.copy()
    a, b = a.copy(), b.copy()
    rows = np.arange(len(base))

    def at(x: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        base[rows, joint] = x
        return evaluate(base)

    if use_det:
        _, da = at(a)
        for _ in range(REFINE_ITERATIONS):
            mid = 0.5 * (a + b)
            _, dm = at(mid)
            assert da is not None and dm is not None  # use_det only for square rows
            left = np.sign(dm) == np.sign(da)
            a, da = np.where(left, mid, a), np.where(left, dm, da)
            b = np.where(left, b, mid)
    else:
        for _ in range(REFINE_ITERATIONS):
            c, d = b - _GOLDEN * (b - a), a + _GOLDEN * (b - a)
            sc, _ = at(c)
            sd, _ = at(d)
            lower = sc < sd
            a, b = np.where(lower, a, c), np.where(lower, d, b)
    x = 0.5 * (a + b)
    sigma, _ = at(x)
    return base, sigma  # ``base`` is this call's own copy, now at the refined values


def _line_scans(
    evaluate: _Objective,
    starts: np.ndarray,
    joints: list[int],
    box: Box,
    grid_points: int,
    square: bool,
    rng: np.random.Generator,
    progress: Callable[[int, int], None] | None,
) -> np.ndarray:
    """Singular configurations found along coordinate lines through ``starts``."""
    lo, hi = box
    found = []
    for count, k in enumerate(joints):
        full_turn = hi[k] - lo[k] >= 2 * np.pi - 1e-12
        if full_turn:  # a random phase keeps grid points off special angles
            grid = lo[k] + (np.arange(grid_points) + rng.uniform()) * (hi[k] - lo[k]) / grid_points
        else:
            grid = np.linspace(lo[k], hi[k], grid_points)
        q = np.repeat(starts[:, None, :], grid_points, axis=1)
        q[:, :, k] = grid
        sigma, d = evaluate(q)
        nxt = np.roll(np.arange(grid_points), -1)
        stop = grid_points if full_turn else grid_points - 1
        step = grid[1] - grid[0]
        brackets = []  # (start index, a, b, use_det)
        if square:
            assert d is not None  # evaluate gives det J for square rows
            s, g = np.nonzero(np.sign(d[:, :stop]) != np.sign(d[:, nxt[:stop]]))
            brackets.append((s, grid[g], grid[g] + step, True))
        prv = np.roll(np.arange(grid_points), 1)
        interior = (
            np.ones(grid_points, bool)
            if full_turn
            else np.r_[False, [True] * (grid_points - 2), False]
        )
        is_min = (sigma <= sigma[:, prv]) & (sigma <= sigma[:, nxt]) & interior
        s, g = np.nonzero(is_min)
        brackets.append((s, grid[g] - step, grid[g] + step, False))
        for s, a, b, use_det in brackets:
            if len(s):
                points, sig = _refine(evaluate, starts[s], k, a, b, use_det)
                found.append(points[sig < evaluate.tolerance])
        if progress:
            progress(count + 1, len(joints))
    return np.concatenate(found) if found else np.empty((0, starts.shape[1]))


def _resample(fixed: dict[int, float], box: Box, rng: np.random.Generator, m: int) -> np.ndarray:
    lo, hi = box
    q = rng.uniform(lo, hi, size=(m, len(lo)))
    for k, v in fixed.items():
        q[:, k] = v
    return q


def _classify(
    point: np.ndarray,
    evaluate: _Objective,
    box: Box,
    rng: np.random.Generator,
    order: list[int],
) -> dict[int, float]:
    """Greedily free joints of a singular ``point`` while it stays singular; keep the rest."""
    fixed = {k: float(point[k]) for k in range(len(point))}
    for j in order:
        trial = {k: v for k, v in fixed.items() if k != j}
        sigma, _ = evaluate(_resample(trial, box, rng, VERIFY_SAMPLES))
        if np.all(sigma < evaluate.tolerance):
            fixed = trial
    return fixed


def sweep(
    robot: Robot,
    rows: str = "full",
    grid_joints: list[int] | None = None,
    grid_points: int = 73,
    samples: int = 2000,
    seed: int = 0,
    tolerance: float = 1e-6,
    within_limits: bool = False,
    frame: str = "tool0",
    progress: Callable[[int, int], None] | None = None,
) -> Sweep:
    """Find and classify the singular configurations of a robot's task Jacobian.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot` (or any object with its API).
        rows: "full", "position" or "orientation".
        grid_joints: 0-based joints scanned along their range; None for all.
        grid_points: grid points along each scanned joint's range.
        samples: random configurations for the measures' statistics (≥ 1).
        seed: seed of every random draw.
        tolerance: σ_rank below which a configuration is singular [rows' units].
        within_limits: sample revolute joints within their limits, not a full turn.
        frame: task frame whose Jacobian is analysed.
        progress: called as ``progress(done, total)`` after each scanned joint.

    Returns:
        The :class:`Sweep`.
    """
    row_slice(rows)  # an unknown rows name fails before any sampling
    rng = np.random.default_rng(seed)
    fn = robot_jacobian_fn(robot, frame)
    box = sampling_box(robot, within_limits)
    n = len(box[0])
    rank = generic_rank(fn, *box, rows=rows, seed=seed)
    square = rank == n == (6 if rows == "full" else 3)
    evaluate = _Objective(fn, rank, rows, square, tolerance)
    q = rng.uniform(*box, size=(max(samples, 1), n))
    sv = singular_values(fn(q), rows)
    sigma = sv[:, rank - 1] if rank else np.zeros(len(q))
    manip = np.prod(sv[:, :rank], axis=1)
    with np.errstate(divide="ignore"):
        cond = np.where(sigma > 0, sv[:, 0] / np.where(sigma > 0, sigma, 1), np.inf)
    joints = list(range(n)) if grid_joints is None else list(grid_joints)
    starts = q[: min(SCAN_STARTS, len(q))]
    points = _line_scans(evaluate, starts, joints, box, grid_points, square, rng, progress)
    points = np.concatenate([points, q[sigma < tolerance]])
    sets: list[SingularSet] = []
    unexplained = 0
    revolute = np.asarray(robot.joint_types) != "prismatic"
    for point in points:
        if any(_explains(s.joints, point, revolute) for s in sets):
            continue
        fixed = _classify(point, evaluate, box, rng, order=list(range(n)))
        if len(fixed) == n:
            unexplained += 1
            continue
        fixed = {k: float(wrap_angle(v)) if revolute[k] else v for k, v in fixed.items()}
        check = _resample(fixed, box, rng, VERIFY_SAMPLES)
        if not np.all(evaluate(check)[0] < tolerance):
            unexplained += 1
            continue
        inside = all(robot.lower[k] <= v <= robot.upper[k] for k, v in fixed.items())
        lost = describe_lost_motion(robot, check, rows, rank, fixed, frame)
        sets.append(
            SingularSet(dict(sorted(fixed.items())), lost, VERIFY_SAMPLES, inside, check[0])
        )
    sets.sort(key=lambda s: (sorted(s.joints), list(s.joints.values())))
    return Sweep(rows, tolerance, rank, q, sigma, manip, cond, points, sets, unexplained, box)


def _explains(fixed: dict[int, float], point: np.ndarray, revolute: np.ndarray) -> bool:
    for k, v in fixed.items():
        gap = point[k] - v
        if revolute[k]:
            gap = wrap_angle(gap)  # its snapping (SNAP_TOL) is far inside VALUE_TOL
        if abs(gap) > VALUE_TOL:
            return False
    return True
