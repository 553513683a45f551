"""Compiling a recorded :class:`~panelbot.core._tape.Tape` and running it on chunks of samples.

Shared by :mod:`panelbot.core.kinematics` (pose and Jacobian of a frame)
and :mod:`panelbot.core.dynamics`
(Newton–Euler). A program is a short list of ufunc calls ``ufunc(row_a, row_b, out=row_o)``
on rows of preallocated chunk buffers: [scratch rows, output rows, input rows, constants].
:func:`run` fills the input rows of one chunk, replays the steps and copies the output rows
out, so nothing is allocated per chunk and a sample's result does not depend on the chunking.

``cos qᵢ`` and ``sin qᵢ`` come from one ``t = tan(qᵢ/2)`` per sample (numpy vectorises ``tan``
but not ``sin``/``cos``): ``w = 2 / (1 + t²)``, ``cos = w − 1``, ``sin = t·w``, within a few
ulp of ``np.cos``/``np.sin`` (:func:`angles`).
"""

from __future__ import annotations

import weakref
from collections import Counter
from collections.abc import Callable

import numpy as np

from panelbot.core._tape import Tape

_ADD, _SUB, _MUL = np.add, np.subtract, np.multiply
#: Programs kept per model (by :func:`cached`); the oldest is dropped beyond this, so a sweep
#: over, say, gravity vectors recompiles (a few ms) instead of growing without bound.
MAX_PROGRAMS = 64


class Program:
    """A compiled :class:`~panelbot.core._tape.Tape`, replayed on chunks of samples.

    Each output term is computed straight into its output row where possible; values get
    scratch rows, reused once their last reader has run. Steps are ``(ufunc, a, b, out)``,
    indices into the row list [scratch rows, output rows, inputs, float constants] that
    :meth:`bind` builds.
    """

    def __init__(self, tape: Tape, outputs: list):
        n_in, ops = tape.n_inputs, list(tape.ops)
        self.n_out, self.n_inputs = len(outputs), n_in
        self.constants = [(r, t) for r, t in enumerate(outputs) if type(t) is float]
        dest: dict[int, int] = {}  # value -> the output row it is computed into
        uses = Counter(x for op in ops for x in _args(op))
        uses.update(t[1] for t in outputs if type(t) is not float)
        for r, term in enumerate(outputs):
            if type(term) is float:
                continue
            k, v = term
            op = ops[v - n_in] if v >= n_in and v not in dest else None
            if op is not None and k != 1.0 and uses[v] == 1:
                op = _absorb(op, k)  # fold the factor into the op computing v
                if op is not None:
                    ops[v - n_in], k = op, 1.0
            if op is not None and k == 1.0:
                dest[v] = r  # computed straight into its output row
            else:
                ops.append((_MUL, v, k))
                dest[n_in + len(ops) - 1] = r
        live = set(dest)
        for t in range(len(ops) - 1, -1, -1):  # dead-code elimination
            if n_in + t in live:
                live.update(_args(ops[t]))
        steps = [(n_in + t, op) for t, op in enumerate(ops) if n_in + t in live]
        last_use = {x: i for i, (_, op) in enumerate(steps) for x in _args(op)}
        slot: dict[int, int] = {}  # value -> scratch row (register allocation, rows reused)
        free: list[int] = []
        self.n_scratch = 0
        for i, (v, op) in enumerate(steps):
            free.extend(slot[x] for x in set(_args(op)) if x in slot and last_use[x] == i)
            if v not in dest:
                if not free:
                    free.append(self.n_scratch)
                    self.n_scratch += 1
                slot[v] = free.pop()
        base_out = self.n_scratch
        base_in = base_out + self.n_out
        consts: dict[float, int] = {}

        def row(x) -> int:
            if type(x) is float:
                return consts.setdefault(x, base_in + n_in + len(consts))
            if x < n_in:
                return base_in + x
            return base_out + dest[x] if x in dest else slot[x]

        self.steps = [(op[0], row(op[1]), row(op[2]), row(v)) for v, op in steps]
        self.const_values = list(consts)

    def bind(self, scratch: np.ndarray, out: np.ndarray, inputs: np.ndarray) -> list:
        """Row list for :meth:`execute`: arrays (n_scratch, n), (n_out, n), (n_inputs, n)."""
        return [*scratch, *out, *inputs, *self.const_values]

    def fill_constants(self, out: np.ndarray) -> None:
        """Write the constant output rows, once per output buffer."""
        for r, value in self.constants:
            out[r] = value

    def execute(self, rows: list) -> None:
        """Run the steps on rows from :meth:`bind`."""
        for ufunc, a, b, o in self.steps:
            ufunc(rows[a], rows[b], rows[o])


def _absorb(op: tuple, k: float) -> tuple | None:
    """An op as cheap as ``op`` computing ``k`` times its result, if there is one."""
    ufunc, a, b = op
    if ufunc is _SUB and k == -1.0:
        return (_SUB, b, a)  # −(a − b) = b − a
    return None


def _args(op: tuple) -> tuple:
    """Value operands of an op (float constants left out)."""
    return op[1:2] if type(op[2]) is float else op[1:3]


def angles(q: np.ndarray, inputs: np.ndarray, nv: int) -> None:
    """Fill input rows [cos q; sin q; q] (3·nv, n) from q [m or rad] (n, nv), by ``tan(q/2)``.

    The cos and sin rows of a prismatic joint are filled too, and simply never read.
    """
    cos, sin, q_rows = inputs[:nv], inputs[nv : 2 * nv], inputs[2 * nv : 3 * nv]
    q_rows[...] = q.T
    np.multiply(q_rows, 0.5, out=sin)
    np.tan(sin, out=sin)  # t
    np.multiply(sin, sin, out=cos)
    np.add(cos, 1.0, out=cos)
    np.divide(2.0, cos, out=cos)  # w = 2 / (1 + t²)
    np.multiply(sin, cos, out=sin)  # sin = t·w
    np.subtract(cos, 1.0, out=cos)  # cos = w − 1


def run(
    prog: Program,
    n_total: int,
    out: np.ndarray,
    chunk: int,
    fill: Callable[[np.ndarray, int, int], None],
) -> np.ndarray:
    """Run a program on ``n_total`` samples into ``out`` (n_total, n_out), chunk by chunk.

    Args:
        prog: the program.
        n_total: number of samples.
        out: result array, (n_total, n_out); sample-major, written chunk by chunk.
        chunk: samples per chunk.
        fill: ``fill(inputs, start, stop)`` writes the input rows (n_inputs, stop − start) of
            samples ``start:stop``.

    Returns:
        ``out``.
    """
    width = min(chunk, n_total)
    if width == 0:
        return out
    inputs = np.empty((prog.n_inputs, width))
    rows = np.empty((prog.n_out, width))
    scratch = np.empty((prog.n_scratch, width))
    prog.fill_constants(rows)
    bound, bound_n = None, 0
    for start in range(0, n_total, width):
        n = min(width, n_total - start)
        if n != bound_n:
            bound, bound_n = prog.bind(scratch[:, :n], rows[:, :n], inputs[:, :n]), n
        fill(inputs[:, :n], start, start + n)
        prog.execute(bound)
        out[start : start + n] = rows[:, :n].T
    return out


def run_on_angles(prog: Program, q: np.ndarray, out: np.ndarray, chunk: int) -> np.ndarray:
    """:func:`run` for a program whose inputs are exactly :func:`angles` of q.

    Args:
        prog: the program, with ``3·nv`` inputs.
        q: joint positions [m or rad], shape (N, nv).
        out: result array, (N, n_out).
        chunk: samples per chunk.

    Returns:
        ``out``.
    """
    nv = q.shape[1]

    def fill(inputs, start, stop):
        angles(q[start:stop], inputs, nv)

    return run(prog, q.shape[0], out, chunk, fill)


def cached(store: dict, model: object, key: tuple, build: Callable[[], Program]) -> Program:
    """The program ``store[model][key]``, built on first use; dropped when the model dies.

    ``store`` maps ``id(model)`` to (weak reference to the model, {key: program}); at most
    ``MAX_PROGRAMS`` are kept per model, the oldest dropped first.
    """
    entry = store.get(id(model))
    if entry is None or entry[0]() is not model:
        mid = id(model)
        entry = (weakref.ref(model, lambda _, mid=mid: store.pop(mid, None)), {})
        store[mid] = entry
    found = entry[1].get(key)
    if found is None:
        if len(entry[1]) >= MAX_PROGRAMS:
            del entry[1][next(iter(entry[1]))]
        found = entry[1][key] = build()
    return found
