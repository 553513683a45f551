import numpy as np
import pytest

from panelbot.exceptions import InputError
from panelbot.trajectory.derivatives import STENCIL, derive, quintic

DURATION = 2.0  # [s]
DENSE = 2001  # samples over DURATION: h = 1 ms
# Tolerances for the dense (h = 1 ms) cases, from the error terms in the module docstring
# (O(h⁴) for q̇, O(h³)–O(h⁴) for q̈ plus rounding ε·|q|/h²), with a safety factor of ~10.
INTERIOR_QD_TOL = 1e-9  # [rad/s]
INTERIOR_QDD_TOL = 1e-6  # [rad/s²]
END_QD_TOL = 1e-8  # [rad/s]
END_QDD_TOL = 1e-4  # [rad/s²]
ROUNDING_TOL = 1e-7  # polynomials of degree <= 4 (rounding only)


def jittered(n, rng, amount=0.3):
    t = np.linspace(0.0, DURATION, n)
    h = t[1] - t[0]
    t[1:-1] += rng.uniform(-amount, amount, n - 2) * h
    return t


def errors(t, q, qd_true, qdd_true):
    qd, qdd = derive(t, q)
    e1 = np.abs(qd - qd_true)
    e2 = np.abs(qdd - qdd_true)
    inner = slice(2, -2)
    return e1[inner].max(), e2[inner].max(), e1.max(), e2.max()


@pytest.mark.parametrize("grid", ["uniform", "jittered"])
def test_dense_quintic_recovers_rates(grid, rng):
    t = np.linspace(0.0, DURATION, DENSE) if grid == "uniform" else jittered(DENSE, rng)
    q0, q1 = np.array([0.1, -1.0, 2.0]), np.array([0.3, 1.5, -0.5])
    q, qd, qdd = quintic(t, 0.0, DURATION, q0, q1)
    in1, in2, all1, all2 = errors(t, q, qd, qdd)
    assert in1 < INTERIOR_QD_TOL and in2 < INTERIOR_QDD_TOL
    assert all1 < END_QD_TOL and all2 < END_QDD_TOL


@pytest.mark.parametrize("grid", ["uniform", "jittered"])
def test_dense_sine_recovers_rates(grid, rng):
    omega = 3.0  # [rad/s]
    t = np.linspace(0.0, DURATION, DENSE) if grid == "uniform" else jittered(DENSE, rng)
    q = np.sin(omega * t)
    in1, in2, all1, all2 = errors(t, q, omega * np.cos(omega * t), -(omega**2) * q)
    # |q⁽⁵⁾| = 243, |q⁽⁶⁾| = 729: bounds h⁴/30·243 = 8e-12 and (5/6)h³·243 = 2e-7 at the ends.
    assert in1 < INTERIOR_QD_TOL and in2 < 10 * INTERIOR_QDD_TOL
    assert all1 < END_QD_TOL and all2 < 10 * END_QDD_TOL


def test_quartic_is_exact_on_any_grid(rng):
    t = np.sort(rng.uniform(0.0, 1.0, 40))
    coefficients = rng.normal(size=5)
    q = np.polyval(coefficients, t)
    qd, qdd = derive(t, q)
    assert np.allclose(qd, np.polyval(np.polyder(coefficients), t), atol=ROUNDING_TOL)
    assert np.allclose(qdd, np.polyval(np.polyder(coefficients, 2), t), atol=1e3 * ROUNDING_TOL)


def test_interior_error_is_fourth_order():
    omega = 3.0
    errs = []
    for n in (201, 401):
        t = np.linspace(0.0, DURATION, n)
        qd, _ = derive(t, np.sin(omega * t))
        errs.append(np.abs(qd - omega * np.cos(omega * t))[2:-2].max())
    assert 12 < errs[0] / errs[1] < 20  # 2⁴ = 16


def test_minimum_samples_and_shapes(rng):
    t = np.sort(rng.uniform(0, 1, STENCIL))
    qd, qdd = derive(t, t**2)
    assert qd.shape == (STENCIL,) and np.allclose(qd, 2 * t) and np.allclose(qdd, 2.0)
    with pytest.raises(InputError, match="at least 5"):
        derive(t[:-1], t[:-1])
    with pytest.raises(InputError, match="increasing"):
        derive(t[::-1], t)


def test_block_boundaries_do_not_matter(rng):
    n = 40000  # > two blocks
    t = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, n))
    q = np.column_stack([np.sin(t), np.cos(2 * t)])
    qd, qdd = derive(t, q)
    assert np.abs(qd - np.column_stack([np.cos(t), -2 * np.sin(2 * t)])).max() < END_QD_TOL
    assert np.abs(qdd + np.column_stack([np.sin(t), 4 * np.cos(2 * t)])).max() < 10 * END_QDD_TOL


def test_quintic_boundary_conditions():
    t = np.array([-1.0, 0.0, 1.0, 3.0, 4.0])
    q, qd, qdd = quintic(t, 0.0, 3.0, np.array([1.0]), np.array([2.0]))
    assert q[:, 0].tolist() == [1.0, 1.0, q[2, 0], 2.0, 2.0]
    assert np.allclose(qd[[0, 1, 3, 4]], 0) and np.allclose(qdd[[0, 1, 3, 4]], 0)
    mid = quintic(np.array([1.5]), 0.0, 3.0, np.zeros(1), np.ones(1))
    assert np.isclose(mid[0][0, 0], 0.5) and np.isclose(mid[1][0, 0], 1.875 / 3.0)


def test_shapes_and_joint_major_layout(rng):
    t = np.cumsum(rng.uniform(0.5e-3, 1.5e-3, 50))
    q = rng.standard_normal((50, 2, 3))
    qd, qdd = derive(t, q)
    assert qd.shape == qdd.shape == q.shape
    flat_qd, flat_qdd = derive(t, q.reshape(50, 6))
    assert flat_qd[:, 4].flags.c_contiguous  # each joint's column is one memory row
    np.testing.assert_array_equal(flat_qd.reshape(q.shape), qd)
    np.testing.assert_array_equal(flat_qdd.reshape(q.shape), qdd)
    column_qd, _ = derive(t, q.reshape(50, 6)[:, 4])
    np.testing.assert_array_equal(column_qd, flat_qd[:, 4])
