"""Inline inputs shared by several test modules: bad CSVs, a two-joint lift arm, its motors."""

#: (file text, expected message part, expected location) of malformed trajectory CSVs.
BAD_TRAJECTORY_CSV = [
    ("", "the file is empty", None),
    ("\n0,1,2\n", "first line is blank", "line 1"),
    ("0,0.1,0.2\n1,0.2,0.3\n", "no header", "line 1"),
    ("t,q1,q1\n0,1,2\n", "duplicate column 'q1'", "column 3"),
    ("t,q1,q2,x\n0,1,2,3\n", "unknown column 'x'", "column 4"),
    ("t,q1,q2,q3\n0,1,2,3\n", "3 position columns (q1..q3) but the model has 2", "line 1"),
    ("t,q1,q2,q4\n0,1,2,3\n", "unknown column 'q4': the model has 2 joints", "column 4"),
    ("t,q1\n0,1\n", "1 position columns (q1..q1) but the model has 2", "line 1"),
    ("t,q2\n0,1\n", "missing column(s) q1", "line 1"),
    ("t,q1,q2,q3,q4\n0,1,2,3,4\n", "4 position columns (q1..q4) but the model has 2", "line 1"),
    ("t,q1,q2,qd1,qd2\n0,1,2,3,4\n", "partial velocity/acceleration", "line 1"),
    ("t,q1,q2,qd1,qdd1\n0,1,2,3,4\n", "partial velocity/acceleration", "line 1"),
    ("t,q1,q2\n", "no data rows", None),
    ("t,q1,q2\n0,1,2\n1,abc,2\n", "'abc' is not a number", "line 3, column 2 (q1)"),
    ("t,q1,q2\n0,1,2\n1,,2\n", "'' is not a number", "line 3, column 2 (q1)"),
    ("t,q1,q2\n0,1,2\n1,2\n", "2 cells but the header has 3", "line 3"),
    ("t,q1,q2\n0,1,2\n1,2,3,4\n", "4 cells but the header has 3", "line 3"),
    ("t,q1,q2\n0,1,2\n\n1,2,3\n", "blank line inside the data", "line 3"),
    ("t,q1,q2\n0,1,2\n1,nan,3\n", "nan is not finite", "line 3, column 2 (q1)"),
    ("t,q1,q2\n0,1,2\n1,1,-inf\n", "-inf is not finite", "line 3, column 3 (q2)"),
    ("t,q1,q2\n0,1,2\n1,1,2\n1,1,2\n", "repeated", "line 4, column 1 (t)"),
    ("t,q1,q2\n0,1,2\n1,1,2\n0.5,1,2\n", "decreasing", "line 4, column 1 (t)"),
]

#: A prismatic lift with one revolute joint: small enough to reason about by hand.
ARM = """<robot name="lift_arm">
  <link name="base_link"/>
  <link name="link1"><inertial><origin xyz="0 0 0.05"/><mass value="3.0"/>
    <inertia ixx="0.02" iyy="0.02" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="link2"><inertial><origin xyz="0.2 0 0"/><mass value="1.5"/>
    <inertia ixx="0.002" iyy="0.02" izz="0.02" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <link name="tool0"/>
  <joint name="joint1" type="prismatic"><parent link="base_link"/><child link="link1"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.5" effort="500" velocity="0.5"/></joint>
  <joint name="joint2" type="revolute"><parent link="link1"/><child link="link2"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="20" velocity="5"/></joint>
  <joint name="tool0_joint" type="fixed"><parent link="link2"/><child link="tool0"/>
    <origin xyz="0.4 0 0"/></joint>
</robot>
"""

MOTORS = """
[motors.big]
holding_torque_Nm = 2.0
rotor_inertia_kgm2 = {inertia}
speed_rpm = [0, 300, 1200]
pullout_torque_Nm = [1.8, 1.5, 0.5]

[joints.joint1]
motor = "big"
transmission = "screw"
lead_m = 0.01
efficiency = 0.9

[joints.joint2]
motor = "big"
ratio = {ratio}
efficiency = 0.9
"""


#: A two-via joint-space task of the bundled arm [m, rad]; format it with the second via's
#: duration [s].
TWO_VIA_TASK = """
[task]
dt = 0.05
[[via]]
q = [0.2, 0.5, 1.2, -1.7, -1.5, 0.0]
[[via]]
q = [0.3, 0.9, 0.9, -1.2, -1.4, 0.4]
duration = {duration}
"""
