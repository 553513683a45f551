"""Closed-form Jacobian determinants from the model's own URDF (optional extra ``symbolic``).

The chain from the root link to the task frame is read from the URDF joint origins
(``xyz`` [m], ``rpy`` [rad]) and axes, with every number turned into an exact sympy number
(0.065 -> 13/200, 1.5707963267948966 -> pi/2). The geometric Jacobian at the frame, world
axes, rows ``[linear; angular]``, is built column by column (revolute ``[z × (p − o); z]``,
prismatic ``[z; 0]``), each entry is rewritten as a polynomial in ``c_i = cos q_i`` and
``s_i = sin q_i`` reduced modulo ``c_i² + s_i² − 1``, and determinants are factored there.
Units are SI: with one prismatic and five revolute joints each column of det J carries
[1] (prismatic) or [m] per linear entry, so panelbot's det J is in [m²] (two lever arms).

sympy is imported lazily, so panelbot works without it.
"""

from __future__ import annotations

import itertools
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from typing import Any

from panelbot.exceptions import InputError, ModelError
from panelbot.model.urdf import joint_end

#: Largest relative error accepted when an URDF number is replaced by an exact one.
EXACT_TOL = 1e-12

#: A sympy object (expression, symbol or Matrix); sympy ships no type information.
Sym = Any


def _sympy() -> Any:
    try:
        import sympy
    except ImportError:  # pragma: no cover - exercised only without the extra
        raise InputError("symbolic results need sympy: pip install 'panelbot[symbolic]'") from None
    return sympy


def _exact(text: str | None, default: str) -> list[Sym]:
    sp = _sympy()
    values = []
    for word in (text or default).split():
        x = float(word)
        guess = sp.nsimplify(x, [sp.pi], tolerance=EXACT_TOL * max(1.0, abs(x)))
        values.append(
            guess if abs(float(guess) - x) <= EXACT_TOL * max(1.0, abs(x)) else sp.Rational(word)
        )
    return values


def chain(urdf_text: str, frame: str = "tool0") -> list[ET.Element]:
    """URDF ``<joint>`` elements from the root link to link ``frame``, root first."""
    try:
        root = ET.fromstring(urdf_text)
    except ET.ParseError as error:
        raise ModelError(f"malformed URDF: {error}") from None
    by_child = {joint_end(j, "child"): j for j in root.findall("joint")}
    if frame not in by_child and frame not in {link.get("name") for link in root.findall("link")}:
        raise ModelError(f"no link named {frame!r} in the URDF")
    joints, link = [], frame
    while link in by_child:
        joints.append(by_child[link])
        link = joint_end(joints[-1], "parent")
    return joints[::-1]


def _rpy(r: Sym, p: Sym, y: Sym) -> Sym:
    # The exact twin of panelbot.core.rotations.rpy_matrix (Rz·Ry·Rx, the URDF convention),
    # kept here: that helper computes in floats, where cos(pi/2) is 6e-17 instead of 0, and
    # the polynomials would no longer reduce and factor exactly.
    # tests/core/test_rotations.py checks that the two agree.
    sp = _sympy()
    rx = sp.Matrix([[1, 0, 0], [0, sp.cos(r), -sp.sin(r)], [0, sp.sin(r), sp.cos(r)]])
    ry = sp.Matrix([[sp.cos(p), 0, sp.sin(p)], [0, 1, 0], [-sp.sin(p), 0, sp.cos(p)]])
    rz = sp.Matrix([[sp.cos(y), -sp.sin(y), 0], [sp.sin(y), sp.cos(y), 0], [0, 0, 1]])
    return rz * ry * rx


def symbolic_jacobian(
    urdf_text: str, frame: str = "tool0", joint_names: Sequence[str] | None = None
) -> tuple[Sym, tuple[Sym, ...], tuple[Sym, ...], tuple[Sym, ...]]:
    """Geometric Jacobian of ``frame`` (world axes, origin at the frame) as polynomials.

    Args:
        urdf_text: URDF text.
        frame: task link.
        joint_names: names giving the symbol numbers (``q1`` is ``joint_names[0]``); None for
            the chain order. Joints off the chain get zero columns.

    Returns:
        ``(J, q, c, s)``: the 6×n sympy Matrix in ``c_i``, ``s_i`` (reduced), the joint symbols
        q1..qn [m or rad] and the cosine / sine symbols.
    """
    sp = _sympy()
    joints = chain(urdf_text, frame)
    moving = [j.get("name", "") for j in joints if j.get("type") != "fixed"]
    names = list(joint_names) if joint_names is not None else moving
    n = len(names)
    q = sp.symbols(f"q1:{n + 1}", real=True)
    c, s = sp.symbols(f"c1:{n + 1}"), sp.symbols(f"s1:{n + 1}")
    pose_r, pose_p, columns = sp.eye(3), sp.zeros(3, 1), {}
    for joint in joints:
        origin = joint.find("origin")
        xyz = _exact(None if origin is None else origin.get("xyz"), "0 0 0")
        rpy = _exact(None if origin is None else origin.get("rpy"), "0 0 0")
        pose_p = pose_p + pose_r * sp.Matrix(xyz)
        pose_r = pose_r * _rpy(*rpy)
        kind = joint.get("type")
        if kind == "fixed":
            continue
        if kind not in ("revolute", "continuous", "prismatic"):
            raise ModelError(f"joint {joint.get('name')}: type {kind} has no symbolic model")
        axis_el = joint.find("axis")
        axis = sp.Matrix(_exact(None if axis_el is None else axis_el.get("xyz"), "1 0 0"))
        axis = axis / sp.sqrt(axis.dot(axis))
        if joint.get("name") not in names:
            raise ModelError(f"joint {joint.get('name')!r} of the chain is not in joint_names")
        i = names.index(joint.get("name", ""))
        columns[i] = (kind, pose_r * axis, pose_p)
        if kind == "prismatic":
            pose_p = pose_p + pose_r * axis * q[i]
        else:
            k = sp.Matrix([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
            pose_r = pose_r * (sp.eye(3) + s[i] * k + (1 - c[i]) * k * k)
    jac = sp.zeros(6, n)
    for i, (kind, z, o) in columns.items():
        if kind == "prismatic":
            jac[:3, i] = z
        else:
            jac[:3, i] = z.cross(pose_p - o)
            jac[3:, i] = z
    return jac.applyfunc(lambda e: _reduce(e, c, s)), q, c, s


def _reduce(expr: Sym, c: Sequence[Sym], s: Sequence[Sym]) -> Sym:
    """Expand and reduce modulo c_i² + s_i² − 1 (degree ≤ 1 in every c_i)."""
    sp = _sympy()
    expr = sp.expand(expr)
    for ci, si in zip(c, s, strict=True):
        if expr.has(ci):
            expr = sp.rem(expr, ci**2 + si**2 - 1, ci)
    return sp.expand(expr)


def _det(block: Sym, c: Sequence[Sym], s: Sequence[Sym]) -> Sym:
    """Division-free det of a square block: Laplace expansion over column subsets, reduced."""
    n = block.shape[0]
    minors: dict[tuple[int, ...], Sym] = {(): 1}
    for row in range(n):
        minors = {
            cols: _reduce(
                sum(
                    (-1) ** (row + pos) * block[row, j] * minors[cols[:pos] + cols[pos + 1 :]]
                    for pos, j in enumerate(cols)
                    if block[row, j] != 0
                ),
                c,
                s,
            )
            for cols in itertools.combinations(range(block.shape[1]), row + 1)
        }
    return minors[tuple(range(n))]


def _to_trig(expr: Sym, q: Sequence[Sym], c: Sequence[Sym], s: Sequence[Sym]) -> Sym:
    sp = _sympy()
    return expr.subs(
        {
            **{ci: sp.cos(qi) for ci, qi in zip(c, q, strict=True)},
            **{si: sp.sin(qi) for si, qi in zip(s, q, strict=True)},
        }
    )


def _selected_rows(
    urdf_text: str, rows: str, frame: str, joint_names: Sequence[str] | None
) -> tuple[Sym, tuple[Sym, ...], tuple[Sym, ...], tuple[Sym, ...]]:
    """``(rows of J, q, c, s)``; ``rows`` is checked before the (slow) symbolic Jacobian."""
    from panelbot.singularity.measures import row_slice

    part = row_slice(rows)
    jac, q, c, s = symbolic_jacobian(urdf_text, frame, joint_names)
    return jac[part.start : part.stop, :], q, c, s


def jacobian_determinant(
    urdf_text: str,
    rows: str = "full",
    frame: str = "tool0",
    joint_names: Sequence[str] | None = None,
) -> Sym:
    """Factored determinant of the selected rows, in terms of ``sin(q_i)``, ``cos(q_i)``.

    Square rows give det J. Other shapes give the Gram determinant det(J Jᵀ) (more rows
    than columns: det(Jᵀ J)), computed by Cauchy–Binet as the sum of the squared maximal minors;
    it vanishes exactly where the rank drops below the number of rows (columns).

    Args:
        urdf_text: URDF text.
        rows: "full", "position" or "orientation".
        frame: task link.
        joint_names: symbol numbering, see :func:`symbolic_jacobian`.

    Returns:
        A sympy expression in q1..qn [m or rad], SI units (e.g. [m²] for panelbot's det J).
    """
    sp = _sympy()
    block, q, c, s = _selected_rows(urdf_text, rows, frame, joint_names)
    m, n = block.shape
    if m == n:
        return _to_trig(sp.factor(_det(block, c, s)), q, c, s)
    total = sum(mi**2 for mi in _minors(block, min(m, n), c, s).values())
    return _to_trig(sp.factor(_reduce(total, c, s)), q, c, s)


def _minors(
    block: Sym, size: int, c: Sequence[Sym], s: Sequence[Sym]
) -> dict[tuple[tuple[int, ...], tuple[int, ...]], Sym]:
    m, n = block.shape
    out = {}
    for rows_ in itertools.combinations(range(m), size):
        for cols in itertools.combinations(range(n), size):
            out[rows_, cols] = _det(block.extract(list(rows_), list(cols)), c, s)
    return out


def maximal_minors(
    urdf_text: str,
    rows: str = "position",
    frame: str = "tool0",
    joint_names: Sequence[str] | None = None,
) -> dict[tuple[int, ...], Sym]:
    """Factored maximal minors of the selected rows: the rank drops where all of them vanish.

    Args:
        urdf_text: URDF text.
        rows: "full", "position" or "orientation".
        frame: task link.
        joint_names: symbol numbering, see :func:`symbolic_jacobian`.

    Returns:
        Dict mapping the 1-based column (joint) tuple to the factored minor, for the rows
        of a wide block (all rows); for a tall block the keys are row tuples.
    """
    sp = _sympy()
    block, q, c, s = _selected_rows(urdf_text, rows, frame, joint_names)
    size = min(block.shape)
    out = {}
    for (rows_, cols), minor in _minors(block, size, c, s).items():
        key = tuple(k + 1 for k in (cols if block.shape[0] <= block.shape[1] else rows_))
        out[key] = _to_trig(sp.factor(minor), q, c, s)
    return out


def formula_string(expr: Sym) -> str:
    """The sympy string of an expression (``str``, stable across runs)."""
    return str(expr)
