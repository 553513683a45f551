"""Joint trajectories: planning through via points, rates from samples, and CSV files.

* :mod:`~panelbot.trajectory.quintic`: quintic segments through joint vias (min-jerk or
  heuristic via rates), stretched to the velocity limits;
* :mod:`~panelbot.trajectory.cartesian`: tool targets and straight tool lines become joint
  vias through IK;
* :mod:`~panelbot.trajectory.task_file`: the TOML task format of ``panelbot-trajectory``;
* :mod:`~panelbot.trajectory.derivatives`: q̇ and q̈ from sampled positions on any time grid;
* :mod:`~panelbot.trajectory.csv_io`: the validated, fast trajectory CSV reader and writer.

The rest-to-rest oracle :func:`panelbot.trajectory.derivatives.quintic` is not re-exported:
its name is the name of the :mod:`~panelbot.trajectory.quintic` module.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # what a type checker sees; at run time __getattr__ imports on use
    from panelbot.trajectory.cartesian import Via, resolve_vias
    from panelbot.trajectory.csv_io import (
        OUTPUT_FORMAT,
        Trajectory,
        parse_header,
        read_trajectory,
        write_columns,
    )
    from panelbot.trajectory.derivatives import STENCIL, derive, stencil_weights
    from panelbot.trajectory.quintic import (
        RULES,
        JointPath,
        quintic_path,
        scale_to_limits,
        velocity_ratio,
        via_derivatives,
    )
    from panelbot.trajectory.task_file import Task, load_task, parse_task

__all__ = [
    "OUTPUT_FORMAT",
    "RULES",
    "STENCIL",
    "JointPath",
    "Task",
    "Trajectory",
    "Via",
    "derive",
    "load_task",
    "parse_header",
    "parse_task",
    "quintic_path",
    "read_trajectory",
    "resolve_vias",
    "scale_to_limits",
    "stencil_weights",
    "velocity_ratio",
    "via_derivatives",
    "write_columns",
]


def __getattr__(name: str) -> object:
    # Imported on first use: importing one submodule runs this __init__ first, and eager
    # imports here would load IK and the task file with it (the torque job needs neither).
    if name not in __all__:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    from panelbot.trajectory import cartesian, csv_io, derivatives, quintic, task_file

    for module in (cartesian, csv_io, derivatives, quintic, task_file):
        if hasattr(module, name):
            value = getattr(module, name)
            globals()[name] = value  # found once
            return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")  # pragma: no cover
