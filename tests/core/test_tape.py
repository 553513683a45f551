"""The recording tape (:mod:`panelbot.core._tape`): terms, folding, sharing, constants."""

import numpy as np
import pytest

from panelbot.core._tape import Op, Tape, Var, as_term, snapped
from robots_oracle import direct_evaluation

#: Tape helpers against numpy on the same numbers: a few roundings.
ALGEBRA_TOL = 1e-14


def test_tape_folds_constants_and_shares_products():
    tape = Tape(2)
    x, y = Var(1.0, 0), Var(1.0, 1)
    assert tape.mul(0.0, x) == 0.0 and tape.add(0.0, 0.5) == 0.5
    assert tape.scale(-0.4, x) == Var(-0.4, 0) and tape.mul(2.0, tape.scale(3.0, y)) == Var(6.0, 1)
    assert tape.sub(tape.mul(x, y), tape.mul(y, x)) == 0.0  # one product, cancelled exactly
    assert tape.add(tape.scale(0.3, x), tape.scale(-0.3, x)) == 0.0
    assert tape.ops == [Op(np.multiply, 0, 1)]
    z = tape.cross((x, 0.0, 0.0), (tape.scale(2.0, x), 0.0, 0.0))  # x ∥ 2x
    assert z == (0.0, 0.0, 0.0) and len(tape.ops) == 1


#: The constants of :func:`_record` as Python floats, and the same values as other reals.
FLOATS = [2.0, 0.5, -1.0, 3.0, 0.0, 1.0, (1.0, 0.0, 2.0)]
OTHER_REALS = {
    "np.float64": [np.float64(c) for c in FLOATS[:6]] + [tuple(np.float64(v) for v in FLOATS[6])],
    "int": [2, 0.5, -1, 3, 0, 1, (1, 0, 2)],
    "np.int64": [*np.array([2]), 0.5, *np.array([-1, 3, 0, 1]), np.array([1, 0, 2])],
    "array rows": [*np.array(FLOATS[:6]), np.array(FLOATS[6])],
}


def _record(tape: Tape, constants: list) -> list:
    """A recording that reads every constant of ``constants`` (ordered as :data:`FLOATS`)."""
    two, half, minus_one, three, zero, one, vector = constants
    x, y = Var(1.0, 0), Var(1.0, 1)
    return [
        tape.scale(two, x),
        tape.add(x, half),
        tape.mul(minus_one, tape.add(x, tape.scale(three, y))),
        tape.add(tape.mul(x, zero), tape.mul(one, y)),
        *tape.cross(vector, (x, y, half)),
        *tape.v_rot_z(x, y, vector),
        tape.dot(vector, (x, y, x)),
        *tape.apply(np.diag(vector), (x, y, one)),
        *tape.mat_vec(((x, y, zero), (zero, x, y), (one, zero, two)), vector),
    ]


@pytest.mark.parametrize("kind", OTHER_REALS)
def test_numpy_and_int_constants_record_exactly_what_floats_do(kind, rng):
    reference, tape = Tape(2), Tape(2)
    expected, terms = _record(reference, FLOATS), _record(tape, OTHER_REALS[kind])
    assert terms == expected and tape.ops == reference.ops
    for term in terms:  # constants and coefficients are Python floats, values ints
        assert type(term) is float or (type(term.k) is float and type(term.v) is int)
    assert [(type(op.a), type(op.b)) for op in tape.ops] == [
        (type(op.a), type(op.b)) for op in reference.ops
    ]
    rows = rng.uniform(-2.0, 2.0, size=(2, 7))
    np.testing.assert_array_equal(
        direct_evaluation(tape, rows, terms), direct_evaluation(reference, rows, expected)
    )


def test_as_term_normalises_reals_and_refuses_anything_else():
    assert as_term(3) == 3.0 and type(as_term(3)) is float
    assert type(as_term(np.float64(0.5))) is float and type(as_term(np.int64(-2))) is float
    var = as_term(Var(np.float64(2.0), np.int64(4)))
    assert var == Var(2.0, 4) and type(var.k) is float and type(var.v) is int
    plain = Var(1.5, 2)
    assert as_term(plain) is plain
    for bad in ((1.0, 0), "1.0", None, 1j, np.zeros(3)):  # a plain tuple is not a Var
        with pytest.raises(TypeError, match="a term is a Var or a real number"):
            as_term(bad)


def test_vector_helpers_match_numpy(rng):
    tape = Tape(7)
    a = (Var(1.0, 0), Var(2.0, 1), 0.0)  # a zero component folds away
    b = (Var(1.0, 2), Var(1.0, 3), Var(-0.5, 4))
    c, s = Var(1.0, 5), Var(1.0, 6)
    m = rng.normal(size=(3, 3))
    m[1, 2] = 0.0
    cols = ((c, s, 0.0), (tape.scale(-1.0, s), c, 0.0), (0.0, 0.0, 1.0))  # Rz by columns
    rows = rng.uniform(-2.0, 2.0, size=(7, 9))
    va, vb = np.array([rows[0], 2 * rows[1], 0 * rows[0]]), rows[2:5] * [[1], [1], [-0.5]]
    rz = np.array([[rows[5], -rows[6], 0 * rows[5]], [rows[6], rows[5], 0 * rows[5]]])
    rz = np.concatenate((rz, [[0 * rows[5], 0 * rows[5], 1 + 0 * rows[5]]]))  # (3, 3, n)
    p = np.array([0.3, 0.0, -1.2])
    rz_m = np.einsum("ijn,jk->ikn", rz, m)  # Rz @ M, (3, 3, n)
    checks = [
        (tape.v_add(a, b), va + vb),
        (tape.v_sub(a, b), va - vb),
        (tape.v_scale(c, b), rows[5] * vb),
        (tape.apply(m, b), m @ vb),
        (tape.v_rot_z(c, s, b), np.einsum("ijn,jn->in", rz, vb)),
        (tape.v_rot_z_t(c, s, b), np.einsum("jin,jn->in", rz, vb)),
        (tape.cross(a, b), np.cross(va.T, vb.T).T),
        ((tape.dot(a, b),), [np.einsum("in,in->n", va, vb)]),
        (tape.mat_vec(cols, p), np.einsum("ijn,j->in", rz, p)),
        (sum(tape.mat_mat(cols, m), ()), rz_m.transpose(1, 0, 2).reshape(9, -1)),
        (sum(tape.rot_z(cols, c, s), ()), np.einsum("ijn,jkn->kin", rz, rz).reshape(9, -1)),
    ]
    for terms, expected in checks:
        np.testing.assert_allclose(
            direct_evaluation(tape, rows, list(terms)), expected, rtol=0, atol=ALGEBRA_TOL
        )


def test_snapped_folds_rounding_residue_only():
    x = np.array([1e-17, -1e-16, 2e-15, 0.5])
    np.testing.assert_array_equal(snapped(x), [0.0, 0.0, 2e-15, 0.5])
    assert all(type(v) is float for v in snapped(x).tolist())
