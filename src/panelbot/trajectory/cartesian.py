"""Via points in tool space: Cartesian targets and straight tool lines become joint vias.

A :class:`Via` is either joint values or a tool target in base_link (a position with an
approach direction, or a full pose). Tool targets become joint vias through
:mod:`panelbot.ik.solver`, choosing the branch closest to the previous via; a straight tool line
between two vias is subdivided into extra vias every ``line_step`` metres, each solved by IK
from the previous one (the orientation is interpolated along the geodesic, the approach
linearly). The joint vias are then joined by :func:`panelbot.trajectory.quintic.quintic_path`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from panelbot.core.rotations import exp3, log3
from panelbot.exceptions import PanelbotError
from panelbot.ik import solver as ik
from panelbot.ik.closed_form import geometry_of

if TYPE_CHECKING:
    from panelbot.model.robot import Robot

#: Slack [steps] of the step count of a line: ceil(length / line_step − slack).
LINE_COUNT_SLACK = 1e-6


@dataclass(frozen=True)
class Via:
    """A via point: joint values, or a tool target in base_link, reached after ``duration``.

    Attributes:
        duration: time from the previous via [s] (ignored for the first).
        q: joint values [m or rad], (n,); or None for a tool target.
        position: tool origin [m], (3,), with ``approach`` (5-DoF) or ``rotation`` (pose).
        approach: tool approach direction (its x axis), (3,).
        rotation: ``world_R_tool``, (3, 3).
        stop: come to rest here (q̇ = q̈ = 0).
        line: move the tool along a straight line from the previous via.
        label: name used in error messages.
    """

    duration: float = 0.0
    q: np.ndarray | None = None
    position: np.ndarray | None = None
    approach: np.ndarray | None = None
    rotation: np.ndarray | None = None
    stop: bool = False
    line: bool = False
    label: str = ""


def _solve_via(
    robot: Robot,
    via: Via,
    position: np.ndarray,
    rotation: np.ndarray | None,
    approach: np.ndarray | None,
    previous: np.ndarray | None,
    frame: str,
) -> np.ndarray:
    n_random = 0 if geometry_of(robot, frame) is not None else 8  # branches suffice
    result = ik.solve(
        robot, position, rotation, approach, q_ref=previous, frame=frame, n_random=n_random
    )
    try:
        return result.best().q
    except ik.IKError as error:
        raise ik.IKError(error.reason, f"via {via.label}: {error}") from None


def resolve_vias(
    robot: Robot, vias: list[Via], frame: str = "tool0", line_step: float = 0.002
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Turn via points into joint vias, adding the intermediate vias of straight lines.

    Args:
        robot: a :class:`~panelbot.model.robot.Robot`.
        vias: the via points, the first one without a ``line``.
        frame: the tool frame.
        line_step: largest tool step between the vias of a straight line [m].

    Returns:
        ``(q, durations, stops)``: joints (M, n) [m or rad], durations (M−1,) [s], stops (M,).

    Raises:
        IKError: a via point has no solution (its label and the reason in the message).
        PanelbotError: a via has neither joint values nor a tool position.
    """
    qs: list[np.ndarray] = []
    durations: list[float] = []
    stops: list[bool] = []
    for via in vias:
        previous = qs[-1] if qs else None
        if via.q is not None:
            steps = [np.asarray(via.q, dtype=float)]
        elif via.position is None:
            raise PanelbotError(f"via {via.label}: give joint values q or a tool position")
        elif via.line and previous is not None:
            start = robot.fk(previous, frame)
            # a length that is a whole number of steps must not gain one from FK round-off
            length = np.linalg.norm(via.position - start[:3, 3])
            count = max(1, int(np.ceil(length / line_step - LINE_COUNT_SLACK)))
            steps, turn = [], None
            if via.rotation is not None:
                turn = log3(start[:3, :3].T @ via.rotation)
            for f in np.arange(1, count + 1) / count:
                position = start[:3, 3] + f * (via.position - start[:3, 3])
                rot = None if turn is None else start[:3, :3] @ exp3(f * turn)
                app = None if via.approach is None else (1 - f) * start[:3, 0] + f * via.approach
                steps.append(
                    _solve_via(
                        robot, via, position, rot, app, steps[-1] if steps else previous, frame
                    )
                )
        else:
            steps = [
                _solve_via(robot, via, via.position, via.rotation, via.approach, previous, frame)
            ]
        for k, q in enumerate(steps):
            qs.append(q)
            stops.append(via.stop and k == len(steps) - 1)
            if len(qs) > 1:
                durations.append(via.duration / len(steps))
    return np.array(qs), np.array(durations), np.array(stops)
