"""Compiling a recorded :class:`~panelbot.core._tape.Tape` into a straight-line :class:`Program`.

Shared by :mod:`panelbot.core.kinematics` (pose and Jacobian of a frame) and
:mod:`panelbot.core.dynamics` (Newton–Euler). A program is a short list of ufunc calls
``ufunc(rows[a], rows[b], out=rows[o])`` on rows of preallocated chunk buffers, laid out as
[scratch rows, output rows, input rows, float constants]; :mod:`panelbot.core._runner` replays
it on chunks of samples. :class:`Program` compiles in four passes, in order:

1. :func:`_place_outputs`: each output term ``k·v`` is computed straight into its output row,
   its factor folded into the op computing ``v`` where that is free (``−(a − b) = b − a``), or
   else one ``multiply`` by ``k`` is appended;
2. :func:`_eliminate_dead_code`: ops no output depends on are dropped;
3. :func:`_allocate_rows`: the other values get scratch rows, each reused once its last reader
   has run;
4. :func:`_bind_rows`: every operand becomes an index into the row list, constants included.

Worked example: a pendulum
--------------------------
A point mass m = 2 kg at l = 0.5 m along the body x axis of one revolute joint about z, gravity
g = 9.81 m/s² along −y: τ = m l² q̈ + m g l cos q. The inputs are the rows [cos q, sin q, q̇, q̈]
(values 0–3). Recording Newton–Euler in body axes, as :mod:`panelbot.core.dynamics` does:

>>> from panelbot.core._tape import Tape, Var
>>> tape = Tape(4)
>>> cos, sin, qd, qdd = (Var(1.0, v) for v in range(4))
>>> com = (0.5, 0, 0)  # centre of mass, body axes [m]; any real number is a constant
>>> a = tape.v_rot_z_t(cos, sin, (0.0, 9.81, 0.0))  # −g in body axes [m/s²]
>>> a
(Var(k=9.81, v=1), Var(k=9.81, v=0), 0.0)

That rotation cost no operation: its terms are coefficients on input rows. Then
``a_c = a + ω̇ × c + ω × (ω × c)``, ``F = m a_c`` and ``τ = (c × F)·z``:

>>> w, wd = (0, 0, qd), (0, 0, qdd)  # ω [rad/s], ω̇ [rad/s²]
>>> a_c = tape.v_add(a, tape.v_add(tape.cross(wd, com), tape.cross(w, tape.cross(w, com))))
>>> force = tape.v_scale(2.0, a_c)
>>> tau = tape.cross(com, force)[2]
>>> tau
Var(k=9.81, v=8)
>>> for value, op in enumerate(tape.ops, start=tape.n_inputs):
...     print(value, op)
4 Op(multiply, 2, 2)
5 Op(multiply, 4, -0.0509683995922528)
6 Op(add, 1, 5)
7 Op(multiply, 3, 0.0509683995922528)
8 Op(add, 0, 7)

Every zero component folded away, and each term keeps its factor outside: ``a_c,x = 9.81·v6``
with ``v6 = sin q − (l/g) q̇²`` (the centripetal part), ``a_c,y = 9.81·v8`` with
``v8 = cos q + (l/g) q̈``, and ``τ = c_x F_y = 0.5·2·9.81·v8``. The compiler places τ's factor
in an appended ``multiply``, drops values 4–6 (the centripetal force passes through the joint,
so τ never reads q̇) and reuses one scratch row ``s0``:

>>> prog = Program(tape, [tau])
>>> print(prog)
s0 = multiply(in3, 0.0509683995922528)
s0 = add(in0, s0)
out0 = multiply(s0, 9.81)
>>> prog.steps  # indices into the rows [s0, out0, in0, in1, in2, in3, 0.0509…, 9.81]
[Step(multiply, 5, 6, 0), Step(add, 2, 0, 0), Step(multiply, 0, 7, 1)]

Run on one sample, q = 0.3 rad, q̇ = 5 rad/s, q̈ = 2 rad/s²:

>>> import numpy as np
>>> inputs = np.array([[np.cos(0.3)], [np.sin(0.3)], [5.0], [2.0]])
>>> out = np.empty((1, 1))
>>> prog.execute(prog.bind(np.empty((prog.n_scratch, 1)), out, inputs))
>>> bool(np.isclose(out[0, 0], 2.0 * 0.5**2 * 2.0 + 2.0 * 9.81 * 0.5 * np.cos(0.3)))
True
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from panelbot.core._tape import Op, Tape, Term, TermLike, Var, as_term

_SUB, _MUL = np.subtract, np.multiply


class Step(NamedTuple):
    """One call ``ufunc(rows[a], rows[b], out=rows[out])`` of a :class:`Program`."""

    ufunc: np.ufunc
    a: int
    b: int
    out: int

    def __repr__(self) -> str:
        return f"Step({self.ufunc.__name__}, {self.a}, {self.b}, {self.out})"


class Program:
    """A compiled :class:`~panelbot.core._tape.Tape`, replayed on chunks of samples.

    Attributes:
        n_inputs, n_out, n_scratch: numbers of input, output and scratch rows.
        steps: the ufunc calls, on indices into the row list that :meth:`bind` builds.
        const_values: the float constants at the end of that row list.
        constants: ``(output row, value)`` of the outputs that are constants.
    """

    def __init__(self, tape: Tape, outputs: Sequence[TermLike]):
        terms = [as_term(t) for t in outputs]
        n_in = self.n_inputs = tape.n_inputs
        self.n_out = len(terms)
        self.constants = [(r, t) for r, t in enumerate(terms) if type(t) is float]
        ops, dest = _place_outputs(tape.ops, terms, n_in)
        live = _eliminate_dead_code(ops, dest, n_in)
        slot, self.n_scratch = _allocate_rows(live, dest)
        self.steps, self.const_values = _bind_rows(
            live, dest, slot, n_in, self.n_scratch, self.n_out
        )
        # Replayed as plain tuples: unpacking a tuple subclass takes CPython's slow path, 30 ns
        # more a step (measured), 2 % of a step's 1.35 µs on a 4096-sample chunk.
        self._calls: list[tuple[np.ufunc, int, int, int]] = [(*step,) for step in self.steps]

    def bind(self, scratch: np.ndarray, out: np.ndarray, inputs: np.ndarray) -> list:
        """Row list for :meth:`execute`: arrays (n_scratch, n), (n_out, n), (n_inputs, n)."""
        return [*scratch, *out, *inputs, *self.const_values]

    def fill_constants(self, out: np.ndarray) -> None:
        """Write the constant output rows, once per output buffer."""
        for r, value in self.constants:
            out[r] = value

    def execute(self, rows: list) -> None:
        """Run the steps on rows from :meth:`bind`."""
        for ufunc, a, b, o in self._calls:
            ufunc(rows[a], rows[b], rows[o])

    def __str__(self) -> str:
        """The steps, one per line, on named rows: ``s`` scratch, ``out`` output, ``in`` input."""
        names = [f"s{r}" for r in range(self.n_scratch)] + [f"out{r}" for r in range(self.n_out)]
        names += [f"in{r}" for r in range(self.n_inputs)] + [repr(c) for c in self.const_values]
        return "\n".join(
            f"{names[s.out]} = {s.ufunc.__name__}({names[s.a]}, {names[s.b]})" for s in self.steps
        )


def _args(op: Op) -> tuple[int, ...]:
    """Value operands of an op (float constants left out)."""
    return (op.a,) if type(op.b) is float else (op.a, int(op.b))


def _absorb(op: Op, k: float) -> Op | None:
    """An op as cheap as ``op`` computing ``k`` times its result, if there is one."""
    if op.ufunc is _SUB and k == -1.0:
        return Op(_SUB, int(op.b), op.a)  # −(a − b) = b − a
    return None


def _place_outputs(
    recorded: list[Op], outputs: list[Term], n_in: int
) -> tuple[list[Op], dict[int, int]]:
    """Output placement: the ops with factors absorbed or appended, and value -> output row."""
    ops = list(recorded)
    dest: dict[int, int] = {}  # value -> the output row it is computed into
    uses = Counter(x for op in ops for x in _args(op))
    uses.update(t.v for t in outputs if isinstance(t, Var))
    for r, term in enumerate(outputs):
        if not isinstance(term, Var):
            continue  # a constant row, written once by Program.fill_constants
        k, v = term
        op = ops[v - n_in] if v >= n_in and v not in dest else None
        if op is not None and k != 1.0 and uses[v] == 1:
            op = _absorb(op, k)  # fold the factor into the op computing v, its only reader
            if op is not None:
                ops[v - n_in], k = op, 1.0
        if op is not None and k == 1.0:
            dest[v] = r  # computed straight into its output row
        else:  # an input, another output's row, or a factor to apply: one multiply more
            ops.append(Op(_MUL, v, k))
            dest[n_in + len(ops) - 1] = r
    return ops, dest


def _eliminate_dead_code(ops: list[Op], dest: dict[int, int], n_in: int) -> list[tuple[int, Op]]:
    """Dead-code elimination: ``(value, op)`` of the ops some output reads, in recorded order."""
    live = set(dest)
    for t in range(len(ops) - 1, -1, -1):  # readers come after what they read
        if n_in + t in live:
            live.update(_args(ops[t]))
    return [(n_in + t, op) for t, op in enumerate(ops) if n_in + t in live]


def _allocate_rows(
    steps: list[tuple[int, Op]], dest: dict[int, int]
) -> tuple[dict[int, int], int]:
    """Register allocation: value -> scratch row, rows reused after their last read; row count."""
    last_use = {x: i for i, (_, op) in enumerate(steps) for x in _args(op)}
    slot: dict[int, int] = {}
    free: list[int] = []
    n_scratch = 0
    for i, (v, op) in enumerate(steps):
        # Freed before v is placed: an op may write over its own operand (ufuncs allow it).
        free.extend(slot[x] for x in set(_args(op)) if x in slot and last_use[x] == i)
        if v not in dest:
            if not free:
                free.append(n_scratch)
                n_scratch += 1
            slot[v] = free.pop()
    return slot, n_scratch


def _bind_rows(
    steps: list[tuple[int, Op]],
    dest: dict[int, int],
    slot: dict[int, int],
    n_in: int,
    n_scratch: int,
    n_out: int,
) -> tuple[list[Step], list[float]]:
    """Row binding: steps on indices into [scratch, outputs, inputs, constants]; the constants."""
    base_out = n_scratch
    base_in = base_out + n_out
    consts: dict[float, int] = {}  # constant -> its row, in order of first use

    def row(x: int | float) -> int:
        if type(x) is float:
            return consts.setdefault(x, base_in + n_in + len(consts))
        x = int(x)
        if x < n_in:
            return base_in + x
        return base_out + dest[x] if x in dest else slot[x]

    bound = [Step(op.ufunc, row(op.a), row(op.b), row(v)) for v, op in steps]
    return bound, list(consts)
