"""The motor table of a screw axis whose Drive holds only its ratio r = 2π/lead."""

import math

import numpy as np

from panelbot.drives.motor_check import check_joint, format_table
from panelbot.drives.motors import RPM, Drive, Motor

MOTOR = Motor(
    name="m",
    holding_torque=6.0,
    rotor_inertia=2e-4,
    curve_speed=np.array([0.0, 600.0]) * RPM,
    curve_torque=np.array([6.0, 3.0]),
)


def test_screw_without_lead_shows_the_lead_of_its_ratio():
    lead = 0.01  # [m/rev]
    with_lead = Drive("z", MOTOR, "screw", ratio=2 * math.pi / lead, efficiency=0.9, lead=lead)
    ratio_only = Drive("z", MOTOR, "screw", ratio=2 * math.pi / lead, efficiency=0.9)
    tau, qd, qdd = np.array([50.0, -20.0]), np.array([0.1, 0.2]), np.zeros(2)  # N, m/s, m/s²
    tables = [
        format_table([check_joint("z", tau, qd, qdd, drive, linear=True)])
        for drive in (with_lead, ratio_only)
    ]
    assert tables[0] == tables[1]  # it raised a TypeError on lead = None
    assert " 10mm " in tables[0]
