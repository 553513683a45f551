"""Joint drives: motors and transmissions, the motor check, and the torque job.

* :mod:`~panelbot.drives.motors`: motors, transmissions and pull-out curves from a TOML file;
* :mod:`~panelbot.drives.motor_check`: link-side efforts to motor torque and speed, margins
  against the pull-out curves, the smallest gear ratio that fits;
* :mod:`~panelbot.drives.torque_job`: the library path of ``panelbot-torques`` (joint rates,
  inverse dynamics, link efforts, the joint checks, near-singular samples).
"""

from panelbot.drives.motor_check import (
    JointResult,
    available_effort,
    check_joint,
    format_table,
    motor_speed,
    motor_torque,
    smallest_ratio,
)
from panelbot.drives.motors import (
    RPM,
    Drive,
    Motor,
    bundled_motors_path,
    load_motors,
    parse_motors,
)
from panelbot.drives.torque_job import (
    DEFAULT_SINGULAR_TOL,
    check_joints,
    inverse_dynamics,
    joint_rates,
    link_efforts,
    singular_samples,
)

__all__ = [
    "DEFAULT_SINGULAR_TOL",
    "RPM",
    "Drive",
    "JointResult",
    "Motor",
    "available_effort",
    "bundled_motors_path",
    "check_joint",
    "check_joints",
    "format_table",
    "inverse_dynamics",
    "joint_rates",
    "link_efforts",
    "load_motors",
    "motor_speed",
    "motor_torque",
    "parse_motors",
    "singular_samples",
    "smallest_ratio",
]
