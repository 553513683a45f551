"""The compiler (:mod:`panelbot.core._compiler`): its passes, its output, its worked example."""

import doctest

import numpy as np
import pytest

from panelbot.core import _compiler as compiler
from panelbot.core._tape import Op, Tape, Var
from robots_oracle import direct_evaluation

#: Compiled programs against a direct evaluation of the tape: a few roundings (the compiler
#: may fold a factor into a different op than the recording did).
ALGEBRA_TOL = 1e-14


def _execute(prog: compiler.Program, inputs: np.ndarray) -> np.ndarray:
    """The program's output rows on input rows (n_inputs, n), one chunk."""
    n = inputs.shape[1]
    rows = np.full((prog.n_out, n), np.nan)
    prog.fill_constants(rows)
    prog.execute(prog.bind(np.full((prog.n_scratch, n), np.nan), rows, inputs))
    return rows


def test_worked_example_of_the_docstring_is_what_the_compiler_produces():
    result = doctest.testmod(compiler)  # exact output: the printed steps cannot drift
    assert result.attempted >= 15 and result.failed == 0


@pytest.mark.parametrize("seed", range(20))
def test_program_matches_direct_evaluation_of_the_tape(seed):
    rng = np.random.default_rng(seed)
    tape = Tape(3)
    pool = [Var(1.0, 0), Var(1.0, 1), Var(1.0, 2), 0.0, 1.0, -1.0, 0.25]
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
    prog = compiler.Program(tape, outputs)
    inputs = rng.uniform(-2.0, 2.0, size=(3, 5))
    expected = direct_evaluation(tape, inputs, outputs)
    np.testing.assert_allclose(
        _execute(prog, inputs), expected, rtol=ALGEBRA_TOL, atol=ALGEBRA_TOL
    )


def test_output_placement_absorbs_a_negation_or_appends_one_multiply():
    inputs = np.array([[3.0, -1.0], [0.5, 4.0]])
    for factor, n_steps in ((-1.0, 1), (2.0, 2)):  # b − a in place; (a − b) then times 2
        tape = Tape(2)
        diff = tape.sub(Var(1.0, 0), Var(1.0, 1))
        prog = compiler.Program(tape, [tape.scale(factor, diff), 1.5])
        assert len(prog.steps) == n_steps
        np.testing.assert_array_equal(
            _execute(prog, inputs), [factor * (inputs[0] - inputs[1]), [1.5, 1.5]]
        )
    tape = Tape(2)  # an input, or a value two outputs share, is copied by a multiply by 1
    total = tape.add(Var(1.0, 0), Var(1.0, 1))
    prog = compiler.Program(tape, [Var(1.0, 0), total, total])
    assert str(prog).splitlines() == [
        "out1 = add(in0, in1)",
        "out0 = multiply(in0, 1.0)",
        "out2 = multiply(out1, 1.0)",
    ]
    np.testing.assert_array_equal(_execute(prog, inputs), [inputs[0], *[inputs.sum(0)] * 2])


def test_passes_drop_dead_ops_and_reuse_scratch_rows():
    ops = [
        Op(np.multiply, 0, 1),  # value 2: x·y
        Op(np.subtract, 0, 1),  # value 3: x − y, read by nothing
        Op(np.add, 2, 0),  # value 4: x·y + x
        Op(np.multiply, 4, 2),  # value 5: (x·y + x)·(x·y)
        Op(np.add, 5, 0.5),  # value 6
    ]
    placed, dest = compiler._place_outputs(ops, [Var(1.0, 6)], 2)
    assert placed == ops and dest == {6: 0}  # straight into output row 0
    live = compiler._eliminate_dead_code(placed, dest, 2)
    assert [v for v, _ in live] == [2, 4, 5, 6]
    slot, n_scratch = compiler._allocate_rows(live, dest)
    assert n_scratch == 2 and slot == {2: 0, 4: 1, 5: 1}  # 5 overwrites 4, its own operand
    steps, consts = compiler._bind_rows(live, dest, slot, 2, n_scratch, 1)
    rows = "s0 s1 out0 in0 in1 0.5".split()
    assert consts == [0.5]
    assert [f"{rows[s.out]}={s.ufunc.__name__}({rows[s.a]},{rows[s.b]})" for s in steps] == [
        "s0=multiply(in0,in1)",
        "s1=add(s0,in0)",
        "s1=multiply(s1,s0)",
        "out0=add(s1,0.5)",
    ]


def test_outputs_of_any_real_type_are_float_constants():
    tape = Tape(1)
    prog = compiler.Program(tape, [0, np.float64(1.5), np.int64(-2), True, Var(2, np.int64(0))])
    assert prog.constants == [(0, 0.0), (1, 1.5), (2, -2.0), (3, 1.0)]
    assert all(type(value) is float for _, value in prog.constants)
    assert all(type(value) is float for value in prog.const_values)
    np.testing.assert_array_equal(
        _execute(prog, np.array([[3.0]])), [[0.0], [1.5], [-2.0], [1.0], [6.0]]
    )
    assert str(prog) == "out4 = multiply(in0, 2.0)"
