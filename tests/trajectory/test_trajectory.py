import numpy as np
import pytest

from panelbot.exceptions import InputError
from panelbot.trajectory import quintic as tr

CONTINUITY_TOL = 1e-12


def _vias(seed=0, count=7, joints=3):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(count, joints)), rng.uniform(0.4, 2.0, count - 1)


@pytest.mark.parametrize("rule", tr.RULES)
@pytest.mark.parametrize("stops", [None, [0, 0, 1, 0, 0, 0, 0]])
def test_continuity_at_vias(rule, stops):
    q, durations = _vias()
    path = tr.quintic_path(q, durations, rule, stops)
    k = np.arange(len(durations))
    left = path.segment_values(k[:-1], np.ones(len(k) - 1))
    right = path.segment_values(k[1:], np.zeros(len(k) - 1))
    for a, b in zip(left, right, strict=True):
        assert np.abs(a - b).max() <= CONTINUITY_TOL * max(1.0, np.abs(a).max())
    np.testing.assert_array_equal(left[0], q[1:-1])
    assert np.any(np.abs(path.qd[1:-1]) > 0.1)  # "match VA": not stopped at the vias


@pytest.mark.parametrize("rule", tr.RULES)
def test_endpoints_exact(rule):
    q, durations = _vias(1)
    t, qq, qd, qdd = tr.quintic_path(q, durations, rule).sample(dt=0.013)
    assert t[0] == 0.0 and t[-1] == durations.sum()
    np.testing.assert_array_equal(qq[[0, -1]], q[[0, -1]])
    np.testing.assert_array_equal(qd[[0, -1]], 0.0)
    np.testing.assert_array_equal(qdd[[0, -1]], 0.0)


def test_min_jerk_is_c4_at_free_vias():
    q, durations = _vias(2)
    path = tr.quintic_path(q, durations, "min-jerk", [0, 0, 0, 1, 0, 0, 0])
    j0, s0, j1, s1 = tr._end_jets(path.q, path.qd, path.qdd, path.durations)
    free = np.array([0, 1, 3, 4])  # segment ends at the free interior vias 1, 2, 4, 5
    assert np.abs(j1[free] - j0[free + 1]).max() < 1e-9 * np.abs(j0).max()
    assert np.abs(s1[free] - s0[free + 1]).max() < 1e-9 * np.abs(s0).max()


def test_sampled_derivatives_match_finite_differences():
    q, durations = _vias(3)
    t, qq, qd, qdd = tr.quintic_path(q, durations).sample(count=20001)
    assert np.abs(np.gradient(qq, t, axis=0) - qd)[2:-2].max() < 1e-5
    assert np.abs(np.gradient(qd, t, axis=0) - qdd)[2:-2].max() < 1e-3


def test_peak_velocity_bounds_dense_sampling():
    q, durations = _vias(4)
    path = tr.quintic_path(q, durations)
    s = np.linspace(0.0, 1.0, 20001)
    dense = np.array(
        [
            np.abs(path.segment_values(np.full(s.size, k), s)[1]).max(0)
            for k in range(len(durations))
        ]
    )
    peak = path.peak_velocity()
    assert np.all(peak >= dense - 1e-12) and np.abs(peak - dense).max() < 1e-7


def test_scale_to_limits_holds_and_only_stretches():
    q, durations = _vias(5)
    limit = np.array([0.3, 0.5, 0.4])
    path = tr.quintic_path(q, durations)
    assert tr.velocity_ratio(path, limit).max() > 1
    scaled = tr.scale_to_limits(path, limit)
    assert tr.velocity_ratio(scaled, limit).max() <= 1.0
    assert np.all(scaled.durations >= durations)
    np.testing.assert_array_equal(scaled.q, q)


def test_uniform_time_scaling_scales_velocities():
    q, durations = _vias(6)
    a, b = tr.quintic_path(q, durations), tr.quintic_path(q, 2 * durations)
    np.testing.assert_allclose(b.qd, a.qd / 2, atol=1e-12)


def test_bad_durations():
    with pytest.raises(InputError, match="durations"):
        tr.quintic_path(np.zeros((3, 2)), [1.0, 0.0])
