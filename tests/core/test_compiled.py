"""The recording tape (:class:`panelbot.core._tape.Tape`), the compiler and the chunk runner."""

import gc

import numpy as np
import pytest

from panelbot.core import _compiler as compiled
from panelbot.core._tape import Tape, snapped
from robots_oracle import direct_evaluation

#: sin/cos from tan(q/2) against np.sin/np.cos: a few ulp of 1.
ANGLE_TOL = 1e-15
#: Tape helpers and compiled programs against numpy on the same numbers: a few roundings.
ALGEBRA_TOL = 1e-14


def test_sin_cos_from_half_angle_tangent(rng):
    special = np.pi * np.array([0.0, 0.5, -0.5, 1.0, -1.0, 1.5, 2.0, 3.0, 1e-300, 1e5])
    q = np.concatenate((special, rng.uniform(-7.0, 7.0, 10_000)))[:, None]
    inputs = np.empty((3, q.shape[0]))
    compiled.angles(q, inputs, 1)
    np.testing.assert_allclose(inputs[0], np.cos(q[:, 0]), rtol=0, atol=ANGLE_TOL)
    np.testing.assert_allclose(inputs[1], np.sin(q[:, 0]), rtol=0, atol=ANGLE_TOL)
    np.testing.assert_array_equal(inputs[2], q[:, 0])


def test_tape_folds_constants_and_shares_products():
    tape = Tape(2)
    x, y = (1.0, 0), (1.0, 1)
    assert tape.mul(0.0, x) == 0.0 and tape.add(0.0, 0.5) == 0.5
    assert tape.scale(-0.4, x) == (-0.4, 0) and tape.mul(2.0, tape.scale(3.0, y)) == (6.0, 1)
    assert tape.sub(tape.mul(x, y), tape.mul(y, x)) == 0.0  # one product, cancelled exactly
    assert tape.add(tape.scale(0.3, x), tape.scale(-0.3, x)) == 0.0
    assert len(tape.ops) == 1
    z = tape.cross((x, 0.0, 0.0), (tape.scale(2.0, x), 0.0, 0.0))  # x ∥ 2x
    assert z == (0.0, 0.0, 0.0) and len(tape.ops) == 1


@pytest.mark.parametrize("seed", range(20))
def test_program_matches_direct_evaluation_of_the_tape(seed):
    rng = np.random.default_rng(seed)
    tape = Tape(3)
    pool = [(1.0, 0), (1.0, 1), (1.0, 2), 0.0, 1.0, -1.0, 0.25]
    for _ in range(40):  # random expression DAG, many terms shared and reused
        x, y = (pool[k] for k in rng.integers(len(pool), size=2))
        op = rng.integers(4)
        if op == 0:
            pool.append(tape.add(x, y))
        elif op == 1:
            pool.append(tape.sub(x, y))
        elif op == 2:
            pool.append(tape.mul(x, y))
        else:
            pool.append(tape.scale(float(rng.choice([-1.0, 2.5, 1.0])), x))
    outputs = [pool[k] for k in rng.integers(len(pool), size=12)] + pool[-3:] + [0.5]
    prog = compiled.Program(tape, outputs)
    inputs = rng.uniform(-2.0, 2.0, size=(3, 5))
    rows = np.full((len(outputs), 5), np.nan)
    prog.fill_constants(rows)
    prog.execute(prog.bind(np.empty((prog.n_scratch, 5)), rows, inputs))
    expected = direct_evaluation(tape, inputs, outputs)
    np.testing.assert_allclose(rows, expected, rtol=ALGEBRA_TOL, atol=ALGEBRA_TOL)


def test_negated_difference_output_costs_no_extra_operation():
    inputs = np.array([[3.0, -1.0], [0.5, 4.0]])
    for factor, n_steps in ((-1.0, 1), (2.0, 2)):  # b − a in place; (a − b) then times 2
        tape = Tape(2)
        diff = tape.sub((1.0, 0), (1.0, 1))
        prog = compiled.Program(tape, [tape.scale(factor, diff), 1.5])
        assert len(prog.steps) == n_steps
        rows = np.empty((2, 2))
        prog.fill_constants(rows)
        prog.execute(prog.bind(np.empty((prog.n_scratch, 2)), rows, inputs))
        np.testing.assert_array_equal(rows, [factor * (inputs[0] - inputs[1]), [1.5, 1.5]])


def test_vector_helpers_match_numpy(rng):
    tape = Tape(7)
    a = ((1.0, 0), (2.0, 1), 0.0)  # a zero component folds away
    b = ((1.0, 2), (1.0, 3), (-0.5, 4))
    c, s = (1.0, 5), (1.0, 6)
    m = rng.normal(size=(3, 3))
    m[1, 2] = 0.0
    rows = rng.uniform(-2.0, 2.0, size=(7, 9))
    va, vb = np.array([rows[0], 2 * rows[1], 0 * rows[0]]), rows[2:5] * [[1], [1], [-0.5]]
    rz = np.array([[rows[5], -rows[6], 0 * rows[5]], [rows[6], rows[5], 0 * rows[5]]])
    rz = np.concatenate((rz, [[0 * rows[5], 0 * rows[5], 1 + 0 * rows[5]]]))  # (3, 3, n)
    checks = [
        (tape.v_sub(a, b), va - vb),
        (tape.apply(m, b), m @ vb),
        (tape.v_rot_z(c, s, b), np.einsum("ijn,jn->in", rz, vb)),
        (tape.v_rot_z_t(c, s, b), np.einsum("jin,jn->in", rz, vb)),
        (tape.cross(a, b), np.cross(va.T, vb.T).T),
        ((tape.dot(a, b),), [np.einsum("in,in->n", va, vb)]),
    ]
    for terms, expected in checks:
        np.testing.assert_allclose(
            direct_evaluation(tape, rows, list(terms)), expected, rtol=0, atol=ALGEBRA_TOL
        )


def test_snapped_folds_rounding_residue_only():
    x = np.array([1e-17, -1e-16, 2e-15, 0.5])
    np.testing.assert_array_equal(snapped(x), [0.0, 0.0, 2e-15, 0.5])
    assert all(type(v) is float for v in snapped(x).tolist())


def test_run_is_bit_identical_for_any_chunking(rng):
    tape = Tape(2)
    x, y = (1.0, 0), (1.0, 1)
    prog = compiled.Program(tape, [tape.mul(x, tape.add(y, 0.3)), tape.sub(x, y), 2.0])
    data = rng.normal(size=(23, 2))

    def fill(inputs, start, stop):
        inputs[...] = data[start:stop].T

    whole = compiled.run(prog, 23, np.empty((23, 3)), 100, fill)
    np.testing.assert_allclose(whole[:, 0], data[:, 0] * (data[:, 1] + 0.3), rtol=1e-15)
    np.testing.assert_array_equal(whole[:, 2], 2.0)
    for chunk in (1, 5, 22, 23):
        np.testing.assert_array_equal(
            compiled.run(prog, 23, np.empty((23, 3)), chunk, fill), whole
        )
    assert compiled.run(prog, 0, np.empty((0, 3)), 8, fill).shape == (0, 3)


def test_cache_builds_once_per_key_and_forgets_dead_models():
    class Model:  # any weak-referenceable object
        pass

    store, model, built = {}, Model(), []

    def build():
        built.append(1)
        return object()

    first = compiled.cached(store, model, ("a",), build)
    assert compiled.cached(store, model, ("a",), build) is first and len(built) == 1
    compiled.cached(store, model, ("b",), build)
    assert len(built) == 2 and len(store) == 1
    for k in range(compiled.MAX_PROGRAMS):  # bounded: the oldest programs are dropped
        compiled.cached(store, model, (k,), build)
    assert len(store[id(model)][1]) == compiled.MAX_PROGRAMS and ("a",) not in store[id(model)][1]
    del model
    gc.collect()
    assert store == {}
