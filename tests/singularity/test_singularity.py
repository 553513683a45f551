"""Singularity measures against Pinocchio's Jacobian and linear-algebra identities."""

import numpy as np
import pinocchio as pin
import pytest

import panelbot
from panelbot.exceptions import InputError
from panelbot.singularity.along import (
    generic_rank,
    robot_jacobian_fn,
    sampling_box,
    sigma_min_along,
)
from panelbot.singularity.measures import (
    condition_number,
    det,
    manipulability,
    measures,
    near_singular,
    select_rows,
    sigma_min,
    sigma_rank,
    singular_values,
)

SEED = 20240605
SAMPLES = 200
JAC_TOL = 1e-12  # Jacobian entries [m/rad or 1]
MEASURE_TOL = 1e-10  # σ, det, manipulability (panelbot's values are O(0.1))
BOUNDARY_RTOL = 1e-6  # near_singular may differ from the SVD within |σ − tol| <= this · tol


@pytest.fixture(scope="module")
def robot():
    return panelbot.load_robot()


@pytest.fixture(scope="module")
def samples(robot):
    rng = np.random.default_rng(SEED)
    return rng.uniform(*sampling_box(robot), size=(SAMPLES, robot.nv))


def pinocchio_jacobians(robot, q):
    model = pin.buildModelFromXML(robot.urdf_text)
    data = model.createData()
    fid = model.getFrameId("tool0")
    out = []
    for qi in q:
        pin.computeJointJacobians(model, data, qi)
        pin.updateFramePlacements(model, data)
        out.append(pin.getFrameJacobian(model, data, fid, pin.LOCAL_WORLD_ALIGNED))
    return np.array(out)


def test_measures_match_numpy_svd_of_pinocchio_jacobian(robot, samples):
    reference = pinocchio_jacobians(robot, samples)
    ours = robot.jacobian(samples)
    assert np.max(np.abs(ours - reference)) < JAC_TOL
    sv = np.linalg.svd(reference, compute_uv=False)
    m = measures(ours)
    assert np.allclose(m["sigma_min"], sv[:, -1], atol=MEASURE_TOL)
    assert np.allclose(m["det"], np.linalg.det(reference), atol=MEASURE_TOL)
    assert np.allclose(
        m["manipulability"],
        np.sqrt(np.linalg.det(reference @ reference.transpose(0, 2, 1))),
        atol=MEASURE_TOL,
    )
    assert np.allclose(sigma_min(ours), sv[:, -1], atol=MEASURE_TOL)
    assert np.allclose(condition_number(ours), sv[:, 0] / sv[:, -1], rtol=1e-8)


def test_identities_between_measures(robot, samples):
    jac = robot.jacobian(samples)
    assert np.allclose(manipulability(jac), np.abs(det(jac)), rtol=1e-9)
    for rows in ("position", "orientation"):
        block = select_rows(jac, rows)
        gram = np.linalg.det(block @ block.transpose(0, 2, 1))
        assert np.allclose(manipulability(jac, rows) ** 2, gram, rtol=1e-8, atol=1e-14)
        assert np.all(condition_number(jac, rows) >= 1.0)
    assert np.allclose(sigma_rank(jac, 6), singular_values(jac)[:, -1])


def test_threaded_svd_equals_single_call(robot):
    rng = np.random.default_rng(SEED)
    q = rng.uniform(*sampling_box(robot), size=(40000, robot.nv))
    jac = robot.jacobian(q)
    assert np.array_equal(singular_values(jac), np.linalg.svd(jac, compute_uv=False))


def test_bad_rows_and_non_square_det_are_input_errors(robot):
    jac = robot.jacobian(np.zeros(robot.nv))
    with pytest.raises(InputError):
        select_rows(jac, "linear")
    with pytest.raises(InputError):
        det(jac[:, :5])
    with pytest.raises(InputError):
        select_rows(np.zeros((3, 6)), "full")


def test_generic_rank_of_bundled_arm(robot):
    box = sampling_box(robot)
    fn = robot_jacobian_fn(robot)
    assert [generic_rank(fn, *box, rows=r) for r in ("full", "position", "orientation")] == [
        6,
        3,
        3,
    ]


def test_sampling_box_uses_full_turns_unless_asked(robot):
    lo, hi = sampling_box(robot)
    assert lo[0] == robot.lower[0] and hi[0] == robot.upper[0]  # the lift: its limits
    assert np.allclose(lo[1:], -np.pi) and np.allclose(hi[1:], np.pi)
    lo, hi = sampling_box(robot, within_limits=True)
    assert np.allclose(lo, robot.lower) and np.allclose(hi, robot.upper)


def test_sigma_min_along_flags_the_straight_arm(robot):
    rng = np.random.default_rng(SEED)
    q = rng.uniform(*sampling_box(robot), size=(10, robot.nv))
    q[3, 2] = 0.0  # q3 = 0: arm stretched, det J = 0
    q[7, 4] = 0.0  # q5 = 0: joint 6 axis vertical
    sigma, flags = sigma_min_along(robot, q, tolerance=1e-9)
    assert flags.tolist() == [i in (3, 7) for i in range(10)]
    assert np.allclose(sigma, sigma_min(robot.jacobian(q)), atol=1e-15)
    sigma_o, flags_o = sigma_min_along(robot, q, tolerance=1e-9, rows="orientation")
    assert flags_o.tolist() == [i == 7 for i in range(10)]


def svd_sigma(jac, rows="full", rank=None):
    """σ_rank by numpy.linalg.svd directly: the oracle of near_singular."""
    block = jac[
        ..., {"full": slice(0, 6), "position": slice(0, 3), "orientation": slice(3, 6)}[rows], :
    ]
    sv = np.linalg.svd(block, compute_uv=False)
    return sv[..., -1 if rank is None else rank - 1]


def with_sigmas(rng, count, n, sigmas):
    """Random (count, 6, n) Jacobians U·diag(σ)·Vᵀ with the given singular values (count, k)."""
    k = min(6, n)
    u = np.linalg.qr(rng.standard_normal((count, 6, 6)))[0][..., :k]
    v = np.linalg.qr(rng.standard_normal((count, n, n)))[0][..., :k]
    return (u * sigmas[:, None, :]) @ v.transpose(0, 2, 1)


def assert_agrees(jac, tol, rows="full", rank=None):
    sigma = svd_sigma(jac, rows, rank)
    decided = np.abs(sigma - tol) > BOUNDARY_RTOL * tol
    flags = near_singular(jac, tol, rows, rank)
    assert flags.shape == sigma.shape
    assert np.array_equal(flags[decided], (sigma < tol)[decided])
    return flags


@pytest.mark.parametrize("n", [2, 4, 6, 7])
@pytest.mark.parametrize("rows", ["full", "position", "orientation"])
def test_near_singular_matches_svd_on_random_jacobians(n, rows):
    rng = np.random.default_rng(SEED + n)
    jac = rng.standard_normal((3000, 6, n)) * rng.uniform(0.01, 3.0, (3000, 1, 1))
    for tol in np.quantile(svd_sigma(jac, rows), [0.01, 0.3, 0.7]):
        flags = assert_agrees(jac, tol, rows)
        assert 0 < flags.sum() < flags.size


def test_near_singular_at_the_tolerance_boundary_and_exactly_singular():
    rng = np.random.default_rng(SEED)
    tol = 1e-3
    smallest = tol * np.array([0.0, 1e-12, 0.5, 1 - 1e-4, 1 + 1e-4, 2.0, 10.0])
    sigmas = np.column_stack([np.linspace(3.0, 0.5, 5)[None].repeat(7, 0), smallest])
    jac = with_sigmas(rng, 7, 6, sigmas)
    assert np.allclose(svd_sigma(jac), smallest, atol=1e-15, rtol=1e-9)
    assert near_singular(jac, tol).tolist() == [True] * 4 + [False] * 3
    duplicated = rng.standard_normal((5, 6, 6))
    duplicated[:, :, 3] = duplicated[:, :, 1]  # exactly rank 5
    zero_column = rng.standard_normal((5, 6, 6))
    zero_column[:, :, 0] = 0.0
    for singular in (duplicated, zero_column):
        assert near_singular(singular, 1e-9).all()
        assert not near_singular(singular, 0.0).any()  # σ < 0 never holds


def test_near_singular_tiny_tolerances_fall_back_to_the_svd():
    rng = np.random.default_rng(SEED)
    smallest = np.array([1e-9, 3e-9, 1e-12])
    sigmas = np.column_stack([np.full((3, 5), 2.0), smallest])
    jac = with_sigmas(rng, 3, 6, sigmas)
    assert near_singular(jac, 2e-9).tolist() == [True, False, True]
    assert near_singular(jac, 1e-11).tolist() == [False, False, True]


def test_near_singular_below_full_rank_uses_the_generic_rank():
    rng = np.random.default_rng(SEED)
    jac = rng.standard_normal((400, 6, 4))
    jac[:, :, 3] = jac[:, :, 0] - 2.0 * jac[:, :, 1]  # generic rank 3: σ₄ = 0 everywhere
    assert near_singular(jac, 1e-6).all()
    tol = np.median(svd_sigma(jac, rank=3))
    assert_agrees(jac, tol, rank=3)


def test_near_singular_keeps_batch_shapes_and_spans_blocks(robot, samples):
    jac = robot.jacobian(samples)
    tol = np.median(sigma_min(jac))
    flags = assert_agrees(jac, tol)
    stacked = np.concatenate([jac] * 25).reshape(5, 1000, 6, 6)  # 5000 > GRAM_BLOCK samples
    assert np.array_equal(near_singular(stacked, tol), np.tile(flags, 25).reshape(5, 1000))
    assert near_singular(jac[0], tol).shape == ()
