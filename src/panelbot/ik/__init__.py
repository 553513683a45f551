"""Inverse kinematics of the tool frame: closed-form branches polished by damped least squares.

* :mod:`~panelbot.ik.solver`: :func:`solve` / :func:`solve_batch`, every distinct solution of
  a full pose or a position plus approach direction, nearest a reference first;
* :mod:`~panelbot.ik.numeric`: damped least squares (:func:`dls`), for any arm;
* :mod:`~panelbot.ik.closed_form`: the panelbot arm's closed form (:class:`Geometry`), whose
  elbow and wrist branches seed the solver;
* :mod:`~panelbot.ik.nearest`: on the curves of solutions of a 5-DoF target, the point nearest
  the reference;
* :mod:`~panelbot.ik.task`: the task residual and Jacobian, the convergence tolerances.

The rotation helpers (``log3``, ``exp3``, …) live in :mod:`panelbot.core.rotations`.
"""

from panelbot.ik.closed_form import Geometry, geometry_of
from panelbot.ik.nearest import nearest_branches, project_nearest
from panelbot.ik.numeric import dls
from panelbot.ik.solver import REASONS, IKError, IKResult, IKSolution, solve, solve_batch
from panelbot.ik.task import ORIENTATION_TOLERANCE, POSITION_TOLERANCE, task_residual

__all__ = [
    "ORIENTATION_TOLERANCE",
    "POSITION_TOLERANCE",
    "REASONS",
    "Geometry",
    "IKError",
    "IKResult",
    "IKSolution",
    "dls",
    "geometry_of",
    "nearest_branches",
    "project_nearest",
    "solve",
    "solve_batch",
    "task_residual",
]
