"""Closed-form inverse kinematics of the panelbot arm: its :class:`Geometry` and branches.

Joints 1–4 have vertical axes (a lift, then three parallel revolutes) and joints 5, 6
intersect at the wrist point W, a4 = 0.45 m from joint 4's axis:
``world_R_tool = Rz(φ) Ry(−q5) Rz(q6) Rx(−90°)`` with ``φ = q2 + q3 + q4``, and
``W = p − d_tool·x_tool``. So: (φ, −q5, q6) are the z-y-z Euler angles of ``R·Rx(90°)``
(two wrist branches); q1 = W_z − h; joint 4's axis sits at ``W_xy − a4·(cos φ, sin φ)``, which
the planar 2R (a2, a3) reaches with two elbow branches. With an approach only, φ is free.

The branches seed the numeric solver of :mod:`panelbot.ik.solver`, which polishes and sorts them.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from numpy.typing import ArrayLike

from panelbot.core.rotations import rot_z
from panelbot.ik.nearest import nearest_branches
from panelbot.ik.task import LIMIT_SLACK, within_limits

if TYPE_CHECKING:
    from panelbot.model.robot import Robot

#: Largest gap [m] between the closed-form FK and ``robot.fk`` for a robot to count as having
#: this structure: 1e6 times FK round-off (≈1e-15 m), so only a real difference of structure
#: or geometry fails it (the branches it gives are only seeds, polished by DLS).
GEOMETRY_CHECK_TOL = 1e-9
#: Slack of the elbow's reach test on cos q3 [1]: a wrist point exactly at full stretch (or
#: fold) may compute |cos q3| a rounding error above 1; such points are clipped, not refused.
REACH_SLACK = 1e-12
#: Yaw seeds of an approach target: an even grid over the turn, plus a fan about the wrist's
#: bearing (±0.3 rad), where the only yaws reaching near the outer boundary lie.
YAW_GRID_SEEDS = 8
BEARING_FAN = 0.3
BEARING_FAN_SEEDS = 5

_RX90 = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])


def _wrap(angle: np.ndarray) -> np.ndarray:
    return np.arctan2(np.sin(angle), np.cos(angle))


@dataclass(frozen=True)
class Geometry:
    """The panelbot chain's closed-form parameters, measured from a robot's own FK.

    Attributes:
        a2, a3, a4: horizontal distances joint 2→3, 3→4 axes and joint 4 axis→wrist [m].
        height: wrist height above the lift position q1 [m].
        tool: wrist point → tool origin along the approach axis (tool x) [m].
        base_xy: joint 2's axis in base_link, (2,) [m].
    """

    a2: float
    a3: float
    a4: float
    height: float
    tool: float
    base_xy: np.ndarray

    @classmethod
    def from_robot(
        cls, robot: Robot, frame: str = "tool0", check_samples: int = 16
    ) -> Geometry | None:
        """Measure the parameters, then check the closed-form FK against ``robot.fk``.

        Args:
            robot: a :class:`~panelbot.model.robot.Robot` with links ``link2``–``link5``.
            frame: the tool frame.
            check_samples: seeded random configurations compared with ``robot.fk``.

        Returns:
            The geometry, or None when the robot does not have this structure.
        """
        names = ("link2", "link3", "link4", "link5")
        kinds = ["prismatic"] + ["revolute"] * 5
        if list(robot.joint_types) != kinds or not set(names) <= set(robot.frame_names):
            return None
        zero = np.zeros(robot.nq)
        p2, p3, p4, p5 = (robot.fk(zero, name)[:3, 3] for name in names)
        tool = robot.fk(zero, frame)[:3, 3]
        geometry = cls(
            float(np.linalg.norm(p3[:2] - p2[:2])),
            float(np.linalg.norm(p4[:2] - p3[:2])),
            float(np.linalg.norm(p5[:2] - p4[:2])),
            float(p5[2]),
            float(np.linalg.norm(tool - p5)),
            p2[:2].copy(),
        )
        rng = np.random.default_rng(0)
        q = rng.uniform(
            np.maximum(robot.lower, -3), np.minimum(robot.upper, 3), (check_samples, robot.nq)
        )
        if not np.allclose(geometry.fk(q), robot.fk(q, frame), atol=GEOMETRY_CHECK_TOL):
            return None
        return geometry

    def wrist_rotation(self, phi: ArrayLike, q5: ArrayLike, q6: ArrayLike) -> np.ndarray:
        """``world_R_tool`` from φ = q2 + q3 + q4, q5 and q6 [rad], shape (..., 3, 3)."""
        return rot_z(phi) @ _RX90 @ rot_z(q5) @ _RX90.T @ rot_z(q6) @ _RX90.T

    def fk(self, q: ArrayLike) -> np.ndarray:
        """Tool pose ``world_T_tool`` (..., 4, 4) [m] from joints q [m, rad] (..., 6)."""
        q = np.asarray(q, dtype=float)
        phi2, phi3, phi = q[..., 1], q[..., 1] + q[..., 2], q[..., 1] + q[..., 2] + q[..., 3]
        out = np.zeros((*q.shape[:-1], 4, 4))
        out[..., 3, 3] = 1.0
        out[..., :3, :3] = rot = self.wrist_rotation(phi, q[..., 4], q[..., 5])
        for length, angle in ((self.a2, phi2), (self.a3, phi3), (self.a4, phi)):
            out[..., 0, 3] += length * np.cos(angle)
            out[..., 1, 3] += length * np.sin(angle)
        out[..., :2, 3] += self.base_xy
        out[..., 2, 3] = q[..., 0] + self.height
        out[..., :3, 3] += self.tool * rot[..., :, 0]
        return out

    def _arm(
        self, wrist: np.ndarray, phi: np.ndarray, wrist_q: tuple[np.ndarray, np.ndarray]
    ) -> np.ndarray:
        """Joint sets (..., 2, 6) (elbow ±) placing the wrist at ``wrist`` [m] with yaw φ."""
        r = wrist[..., :2] - self.base_xy - self.a4 * np.stack([np.cos(phi), np.sin(phi)], -1)
        c3 = (np.sum(r**2, -1) - self.a2**2 - self.a3**2) / (2 * self.a2 * self.a3)
        c3 = np.where(np.abs(c3) <= 1 + REACH_SLACK, np.clip(c3, -1, 1), np.nan)  # nan: no reach
        out = np.empty((*phi.shape, 2, 6))
        for k, sign in enumerate((1.0, -1.0)):
            q3 = sign * np.arccos(c3)
            q2 = np.arctan2(r[..., 1], r[..., 0]) - np.arctan2(
                self.a3 * np.sin(q3), self.a2 + self.a3 * np.cos(q3)
            )
            out[..., k, 0] = wrist[..., 2] - self.height
            out[..., k, 1], out[..., k, 2] = _wrap(q2), q3
            out[..., k, 3] = _wrap(phi - q2 - q3)
            out[..., k, 4], out[..., k, 5] = wrist_q
        return out

    def solve_pose(self, world_T_tool: ArrayLike) -> np.ndarray:
        """Every branch for full poses (..., 4, 4) [m]: (..., 4, 6), NaN rows out of reach."""
        world_T_tool = np.asarray(world_T_tool, dtype=float)
        rot = world_T_tool[..., :3, :3] @ _RX90
        wrist = world_T_tool[..., :3, 3] - self.tool * world_T_tool[..., :3, 0]
        sin_beta = np.sqrt(np.clip(1.0 - rot[..., 2, 2] ** 2, 0.0, None))
        out = []
        for sign in (1.0, -1.0):  # the two wrist branches, β = ±|β|
            phi = np.arctan2(sign * rot[..., 1, 2], sign * rot[..., 0, 2])
            q6 = np.arctan2(sign * rot[..., 2, 1], -sign * rot[..., 2, 0])
            q5 = -np.arctan2(sign * sin_beta, rot[..., 2, 2])
            out.append(self._arm(wrist, phi, (q5, q6)))
        return np.concatenate(out, axis=-2)

    def solve_approach(
        self, position: ArrayLike, approach: ArrayLike, phi: ArrayLike
    ) -> np.ndarray:
        """Branches for a position [m] (..., 3), unit approach (..., 3) and yaw φ [rad] (...).

        Returns:
            Joint sets (..., 4, 6) (elbow ± × wrist ±), NaN rows out of reach.
        """
        approach = np.asarray(approach, dtype=float)
        wrist = np.asarray(position, dtype=float) - self.tool * approach
        phi = np.asarray(phi, dtype=float)
        b = np.einsum("...ji,...j->...i", rot_z(phi), approach)  # approach in Rz(φ) axes
        q6a = np.arcsin(np.clip(b[..., 1], -1.0, 1.0))
        out = []
        for q6, sign in ((q6a, 1.0), (_wrap(np.pi - q6a), -1.0)):
            q5 = np.arctan2(sign * b[..., 2], sign * b[..., 0])
            out.append(self._arm(wrist, phi, (q5, q6)))
        return np.concatenate(out, axis=-2)


def _reach_detail(geo: Geometry, robot: Robot, wrist: np.ndarray, approach_only: bool) -> str:
    lift = (robot.lower[0] + geo.height, robot.upper[0] + geo.height)
    if not lift[0] - LIMIT_SLACK <= wrist[2] <= lift[1] + LIMIT_SLACK:
        return f"wrist height {wrist[2]:.4f} m outside the lift's [{lift[0]:.3f}, {lift[1]:.3f}] m"
    radius = float(np.linalg.norm(wrist[:2] - geo.base_xy))
    if approach_only:
        return (
            f"wrist point {radius:.4f} m from joint 2's axis, reach {geo.a2 + geo.a3 + geo.a4} m"
        )
    return f"wrist point {radius:.4f} m from joint 2's axis: no elbow reaches it at this yaw"


def _limits_detail(robot: Robot, candidates: np.ndarray) -> str:
    over = np.maximum(robot.lower - candidates, candidates - robot.upper)  # > 0: violated
    k = np.argmin(np.max(over, axis=1))
    names, q, lo, hi = robot.joint_names, candidates[k], robot.lower, robot.upper
    bad = [
        f"{names[j]}={q[j]:.4f} outside [{lo[j]:.4f}, {hi[j]:.4f}]"
        for j in np.flatnonzero(over[k] > 0)
    ]
    return "every branch violates a joint limit; nearest: " + ", ".join(bad)


_GEOMETRY_CACHE: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def geometry_of(robot: Robot, frame: str = "tool0") -> Geometry | None:
    """Return the robot's closed-form :class:`Geometry` (cached), or None if it has none."""
    cache = _GEOMETRY_CACHE.setdefault(robot, {})
    if frame not in cache:
        cache[frame] = Geometry.from_robot(robot, frame)
    return cache[frame]


def closed_form_seeds(
    geo: Geometry,
    robot: Robot,
    position: np.ndarray,
    rotation: np.ndarray | None,
    approach: np.ndarray | None,
    q_ref: np.ndarray | None,
) -> tuple[np.ndarray, tuple[str, str] | None]:
    """Closed-form branches of one target that lie within the joint limits.

    Args:
        geo: the robot's :class:`Geometry`.
        robot: a :class:`~panelbot.model.robot.Robot` (``lower``, ``upper``, ``nq``).
        position: target tool origin in base_link [m], (3,).
        rotation: target ``world_R_tool`` (3, 3) for a full pose; or None.
        approach: target unit approach direction (tool x), (3,), when ``rotation`` is None.
        q_ref: reference joints [m or rad] (nq,), or None; for an approach target, its yaw
            is tried and so is each branch's solution nearest it.

    Returns:
        ``(branches, failure)``: joint sets (k, nq) [m or rad], and None or, when k = 0,
        ``(reason, detail)`` with a reason of :data:`panelbot.ik.solver.REASONS`.
    """
    if rotation is not None:
        pose = np.eye(4)
        pose[:3, :3], pose[:3, 3] = rotation, position
        branches, wrist = geo.solve_pose(pose), position - geo.tool * rotation[:, 0]
    elif approach is None:
        raise ValueError("closed_form_seeds needs a rotation or an approach")
    else:
        wrist = position - geo.tool * approach
        # an even grid of yaws, plus yaws about the wrist's bearing (the only ones that reach
        # near the outer boundary) and the reference's yaw
        bearing = np.arctan2(*(wrist[:2] - geo.base_xy)[::-1])
        phis = np.concatenate(
            [
                np.linspace(-np.pi, np.pi, YAW_GRID_SEEDS, endpoint=False),
                bearing + np.linspace(-BEARING_FAN, BEARING_FAN, BEARING_FAN_SEEDS),
            ]
        )
        if q_ref is not None:
            phis = np.append(phis, np.sum(q_ref[1:4]))
        branches = geo.solve_approach(position, approach, phis).reshape(-1, robot.nq)
        if q_ref is not None:  # each branch's solution nearest q_ref (panelbot.ik.nearest)
            near = nearest_branches(geo, position, approach, q_ref, robot.lower, robot.upper)
            branches = np.concatenate([near, branches])
    lift = wrist[2] - geo.height
    lift_ok = robot.lower[0] - LIMIT_SLACK <= lift <= robot.upper[0] + LIMIT_SLACK
    reachable = branches[~np.isnan(branches).any(axis=1)] if lift_ok else branches[:0]
    inside = within_limits(reachable, robot.lower, robot.upper)
    if not len(reachable):
        return reachable, ("out of reach", _reach_detail(geo, robot, wrist, approach is not None))
    if not np.any(inside):
        return reachable[:0], ("joint limits", _limits_detail(robot, reachable))
    return reachable[inside], None
