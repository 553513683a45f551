"""Open-loop replay: torques from the project's rnea move MuJoCo's arm along the plan.

Open loop, any discrepancy between the torques and MuJoCo's dynamics makes the simulated
joints drift; a 5 % error in the torques must make them drift far more (so the test can
fail). A caveat sets the horizons: where the wrist's centre of mass is *above* joint 5's
(horizontal) axis, the wrist is an inverted pendulum whose open-loop error grows like
exp(λt) with λ ≈ sqrt(m g l / I) ≈ 10-16 1/s for its 0.09 kg, so even rounding error becomes
visible after about a second. The documented move below keeps the wrist hanging (q5 in
[-1.9, -1.2] rad, the stable side of q5 = -π/2) and is tested over its whole 2.5 s; the
example file (wrist rising, q5 from 0.4 to 1.2 rad) over its first second.
"""

from pathlib import Path

import numpy as np
import pytest

from panelbot import load_robot
from panelbot.mujoco.replay import planned_trajectory, replay, replay_robot
from panelbot.trajectory.derivatives import quintic

pytest.importorskip("mujoco")

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "quintic.csv"

#: The documented move: rest to rest in MOVE_SECONDS, then HOLD_SECONDS at rest (holding
#: against gravity open loop), sampled at RATE with the quintic's analytic rates.
Q_START = np.array([0.10, -0.80, 1.00, -0.50, -1.90, -0.60])  # [m, rad x 5]
Q_END = np.array([0.15, 0.70, -0.50, 0.80, -1.20, 0.90])
MOVE_SECONDS, HOLD_SECONDS = 2.0, 0.5
RATE = 1000.0  # [Hz]
SUBSTEPS = 5  # RK4 steps of 0.2 ms
#: Bound on |q_sim - q_plan| over the whole 2.5 s [m or rad]; measured 5.1e-7 (joint 2).
TRACKING_BOUND = 1e-5
#: With torques x 1.05 every joint's error must grow at least this much; measured ≥ 1.7e4.
PERTURBATION_GROWTH = 100.0
#: The residual is discretization: 5x the sample rate divides it by about 5² (measured 22).
CONVERGENCE_RANGE = (12.0, 40.0)
#: examples/quintic.csv (200 Hz, rates derived like panelbot-torques does): horizon [s]
#: and bound [m or rad]; measured 2.4e-4 (joint 6, wrist rising) and 5.7e-9 on joint 1.
EXAMPLE_HORIZON = 1.0
EXAMPLE_BOUND = 2e-3


def documented_move(rate=RATE):
    duration = MOVE_SECONDS + HOLD_SECONDS
    t = np.linspace(0.0, duration, int(duration * rate) + 1)
    return (t, *quintic(t, 0.0, MOVE_SECONDS, Q_START, Q_END))


@pytest.fixture(scope="module")
def robot():
    return load_robot()


@pytest.fixture(scope="module")
def nominal(robot):
    return replay_robot(robot, *documented_move(), substeps=SUBSTEPS)


def test_move_stays_inside_the_limits(robot):
    _, q, qd, _ = documented_move()
    assert (q >= robot.lower).all() and (q <= robot.upper).all()
    assert (np.abs(qd) <= robot.velocity_limit).all()


def test_simulated_joints_follow_the_plan(nominal):
    assert nominal.warnings == ()
    assert nominal.max_error().max() < TRACKING_BOUND
    assert nominal.q_simulated[0] == pytest.approx(nominal.q_planned[0], abs=0)


def test_five_percent_torque_error_is_visible(robot, nominal):
    perturbed = replay_robot(robot, *documented_move(), torque_scale=1.05, substeps=SUBSTEPS)
    growth = perturbed.max_error() / nominal.max_error()
    assert growth.min() > PERTURBATION_GROWTH, growth
    assert perturbed.max_error().max() > PERTURBATION_GROWTH * TRACKING_BOUND


def test_residual_is_discretization_error(robot, nominal):
    coarse = replay_robot(robot, *documented_move(rate=RATE / 5), substeps=SUBSTEPS * 5)
    ratio = coarse.max_error().max() / nominal.max_error().max()
    assert CONVERGENCE_RANGE[0] < ratio < CONVERGENCE_RANGE[1], ratio


def test_armature_is_matched():
    armature = np.array([2e-3, 1e-3, 1e-3, 5e-5, 5e-5, 5e-5])
    robot = load_robot(armature=armature)
    t, q, qd, qdd = documented_move()
    assert replay_robot(robot, t, q, qd, qdd, substeps=SUBSTEPS).max_error().max() < TRACKING_BOUND
    # Torques without the rotor's share do not move the same arm along the plan.
    from panelbot.mujoco.model import arm_for_robot

    tau = robot.rnea(q, qd, qdd) - armature * qdd
    missing = replay(arm_for_robot(robot), t, q, qd, tau, substeps=SUBSTEPS)
    assert missing.max_error().max() > PERTURBATION_GROWTH * TRACKING_BOUND


@pytest.mark.skipif(not EXAMPLE.exists(), reason="examples/quintic.csv not present")
def test_example_trajectory_through_the_cli_path(robot):
    t, q, qd, qdd = planned_trajectory(robot, EXAMPLE)
    nominal = replay_robot(robot, t, q, qd, qdd)
    perturbed = replay_robot(robot, t, q, qd, qdd, torque_scale=1.05)
    assert nominal.warnings == ()
    error, drift = nominal.max_error(EXAMPLE_HORIZON), perturbed.max_error(EXAMPLE_HORIZON)
    assert error.max() < EXAMPLE_BOUND, error
    assert (drift > PERTURBATION_GROWTH * error).all(), drift / error
