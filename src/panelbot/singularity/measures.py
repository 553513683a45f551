"""Singularity measures of stacks of geometric Jacobians.

Every function takes Jacobians of shape ``(..., 6, n)`` with rows ``[linear; angular]``
(panelbot's and Pinocchio's order) and a row selection: ``"full"`` (all six rows),
``"position"`` (the three linear rows, for positioning tasks) or ``"orientation"`` (the three
angular rows). Linear rows are in [m/rad] for revolute and [1] for prismatic columns, angular
rows in [1] and [0]; measures of the full rows mix those units, so a tolerance on them is a
tolerance in those mixed units.

"Singular" means that the rank of the selected rows falls below their *generic rank*, the rank
at almost every configuration (six for a 6-DoF arm's full Jacobian, but three for a planar 2R
arm's full Jacobian). :func:`sigma_rank` is the singular value that vanishes there, and
:func:`near_singular` tells ``σ_rank < tolerance`` without an SVD. Functions of a robot (its
generic rank, sampling box, and σ or flags along a trajectory) are in
:mod:`panelbot.singularity.along`; :mod:`panelbot.singularity` exports both.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from panelbot.exceptions import InputError

#: Row subsets of a ``[linear; angular]`` Jacobian.
ROWS = {"full": slice(0, 6), "position": slice(0, 3), "orientation": slice(3, 6)}
#: Relative threshold on singular values used to count the generic rank.
RANK_RTOL = 1e-9
#: Random configurations used to estimate the generic rank.
RANK_SAMPLES = 16
#: Stacks larger than this are split over threads (LAPACK releases the GIL).
THREAD_CHUNK = 16384
#: Samples per block of :func:`near_singular` (its Gram matrices stay in cache).
GRAM_BLOCK = 4096
#: :func:`near_singular` leaves to the SVD samples with tol² <= this · ‖J‖²_F [1].
GRAM_RESOLUTION = 1e6 * np.finfo(float).eps


def row_slice(rows: str) -> slice:
    """The slice of :data:`ROWS` named ``rows``; the one check of a rows name.

    Raises:
        InputError: ``rows`` is not "full", "position" or "orientation".
    """
    try:
        return ROWS[rows]
    except KeyError:
        raise InputError(f"rows must be one of {', '.join(ROWS)}, not {rows!r}") from None


def select_rows(jacobian: np.ndarray, rows: str = "full") -> np.ndarray:
    """Rows of a Jacobian stack.

    Args:
        jacobian: Jacobians, shape (..., 6, n).
        rows: "full", "position" or "orientation".

    Returns:
        The selected rows, shape (..., 6 or 3, n) (a view).
    """
    part = row_slice(rows)
    jacobian = np.asarray(jacobian, dtype=float)
    if jacobian.ndim < 2 or jacobian.shape[-2] != 6:
        raise InputError(f"expected Jacobians of shape (..., 6, n), got {jacobian.shape}")
    return jacobian[..., part, :]


def _svdvals(block: np.ndarray) -> np.ndarray:
    """Batched singular values, split over threads for big stacks."""
    flat = block.reshape(-1, *block.shape[-2:])
    workers = os.cpu_count() or 1
    if len(flat) <= THREAD_CHUNK or workers == 1:
        out = np.linalg.svd(flat, compute_uv=False)
    else:
        chunks = np.array_split(flat, max(workers, len(flat) // THREAD_CHUNK))
        with ThreadPoolExecutor(workers) as pool:
            out = np.concatenate(
                list(pool.map(lambda c: np.linalg.svd(c, compute_uv=False), chunks))
            )
    return out.reshape(*block.shape[:-2], out.shape[-1])


def singular_values(jacobian: np.ndarray, rows: str = "full") -> np.ndarray:
    """Singular values of the selected rows, largest first.

    Args:
        jacobian: Jacobians, shape (..., 6, n).
        rows: "full", "position" or "orientation".

    Returns:
        Shape (..., min(m, n)) with m the number of selected rows.
    """
    return _svdvals(select_rows(jacobian, rows))


def det(jacobian: np.ndarray, rows: str = "full") -> np.ndarray:
    """Determinant of square selected rows (six rows and six joints, or three and three).

    Args:
        jacobian: Jacobians, shape (..., 6, n).
        rows: "full", "position" or "orientation".

    Returns:
        Shape (...) [m² for the full rows of an arm with one prismatic and five revolute
        joints: each revolute column met by a linear row contributes a metre; in general
        m^(3 − number of prismatic joints) for six joints].

    Raises:
        InputError: the selected rows are not square.
    """
    block = select_rows(jacobian, rows)
    if block.shape[-1] != block.shape[-2]:
        raise InputError(f"det needs square rows; {rows!r} rows are {block.shape[-2:]}")
    return np.linalg.det(block)


def sigma_rank(jacobian: np.ndarray, rank: int, rows: str = "full") -> np.ndarray:
    """The ``rank``-th largest singular value: zero exactly where the rank drops below ``rank``.

    Args:
        jacobian: Jacobians, shape (..., 6, n).
        rank: generic rank of the selected rows (see :func:`generic_rank`).
        rows: "full", "position" or "orientation".

    Returns:
        Shape (...), in the rows' units.
    """
    if rank <= 0:
        return np.zeros(np.shape(jacobian)[:-2])
    return singular_values(jacobian, rows)[..., rank - 1]


def sigma_min(jacobian: np.ndarray, rows: str = "full") -> np.ndarray:
    """Smallest singular value σmin of the selected rows (zero if m > n).

    Args:
        jacobian: Jacobians, shape (..., 6, n).
        rows: "full", "position" or "orientation".

    Returns:
        Shape (...), in the rows' units.
    """
    block = select_rows(jacobian, rows)
    if block.shape[-2] > block.shape[-1]:
        return np.zeros(block.shape[:-2])
    return _svdvals(block)[..., -1]


def manipulability(jacobian: np.ndarray, rows: str = "full") -> np.ndarray:
    """Yoshikawa's manipulability √det(J Jᵀ) of the selected rows (zero if m > n).

    Args:
        jacobian: Jacobians, shape (..., 6, n).
        rows: "full", "position" or "orientation".

    Returns:
        Shape (...); the product of the singular values.
    """
    block = select_rows(jacobian, rows)
    if block.shape[-2] > block.shape[-1]:
        return np.zeros(block.shape[:-2])
    return np.prod(_svdvals(block), axis=-1)


def condition_number(
    jacobian: np.ndarray, rows: str = "full", rank: int | None = None
) -> np.ndarray:
    """Condition number σmax/σ_rank of the selected rows (inf where σ_rank is zero).

    Args:
        jacobian: Jacobians, shape (..., 6, n).
        rows: "full", "position" or "orientation".
        rank: singular value in the denominator; None for min(m, n).

    Returns:
        Shape (...), dimensionless for position or orientation rows.
    """
    sv = singular_values(jacobian, rows)
    rank = sv.shape[-1] if rank is None else rank
    if rank <= 0:
        return np.ones(sv.shape[:-1])
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(sv[..., rank - 1] > 0, sv[..., 0] / sv[..., rank - 1], np.inf)


def measures(
    jacobian: np.ndarray, rows: str = "full", rank: int | None = None
) -> dict[str, np.ndarray]:
    """All measures from one SVD: ``sigma_min`` (σ_rank), ``manipulability``, ``condition``.

    Args:
        jacobian: Jacobians, shape (..., 6, n).
        rows: "full", "position" or "orientation".
        rank: generic rank; None for min(m, n).

    Returns:
        Dict of arrays of shape (...); ``det`` is included when the rows are square.
    """
    block = select_rows(jacobian, rows)
    sv = _svdvals(block)
    rank = sv.shape[-1] if rank is None else rank
    sig = sv[..., rank - 1] if rank > 0 else np.zeros(sv.shape[:-1])
    with np.errstate(divide="ignore", invalid="ignore"):
        cond = np.where(sig > 0, sv[..., 0] / sig, np.inf)
    full_row = block.shape[-2] <= block.shape[-1]
    out = {
        "sigma_min": sig,
        "manipulability": np.prod(sv, axis=-1) if full_row else np.zeros(sv.shape[:-1]),
        "condition": cond,
    }
    if block.shape[-1] == block.shape[-2]:
        out["det"] = np.linalg.det(block)
    return out


def numeric_rank(jacobian: np.ndarray, rows: str = "full", rtol: float = RANK_RTOL) -> np.ndarray:
    """Rank of each selected-rows block, counting singular values above ``rtol``·σmax.

    Args:
        jacobian: Jacobians, shape (..., 6, n).
        rows: "full", "position" or "orientation".
        rtol: relative threshold.

    Returns:
        Integer array of shape (...).
    """
    sv = singular_values(jacobian, rows)
    return np.sum(sv > rtol * np.maximum(sv[..., :1], np.finfo(float).tiny), axis=-1)


def near_singular(
    jacobian: np.ndarray, tolerance: float, rows: str = "full", rank: int | None = None
) -> np.ndarray:
    """Flag Jacobians within ``tolerance`` of a singularity, σ_rank < tolerance, without an SVD.

    With ``s = min(m, n)`` for m selected rows and n columns, and ``G`` the s×s Gram matrix of
    the smaller side (JᵀJ if n ≤ m, else JJᵀ; its eigenvalues are σ₁² … σ_s²): σ_s < tol ⇔
    G − tol²·I is not positive definite ⇔ one of its LDLᵀ pivots is ≤ 0 (Sylvester's law of
    inertia). That costs a few dozen vector operations per block of samples, not an SVD.

    Accuracy: the SVD's answer (``sigma_rank(J, rank, rows) < tolerance``) except, from the
    rounding of G, within a relative band ``|σ − tol| / tol ≲ 50·ε·‖J‖²_F / tol²`` of the
    boundary. Where that band would exceed 5e-5 (tol² ≤ :data:`GRAM_RESOLUTION`·‖J‖²_F, a
    tolerance below ≈1.5e-5·‖J‖_F), and for a generic rank below ``s`` (e.g. a planar arm's
    full rows; no definite Gram test), the SVD decides.

    Args:
        jacobian: Jacobians, shape (..., 6, n), rows [linear; angular].
        tolerance: flag σ_rank below this [rows' units, see the module docstring]; <= 0 flags
            nothing.
        rows: "full", "position" or "orientation".
        rank: generic rank of the selected rows (:func:`generic_rank`); None for min(m, n),
            which is σmin for a full-rank arm (six joints, full rows).

    Returns:
        Booleans of shape (...).
    """
    block = select_rows(jacobian, rows)
    m, n = block.shape[-2:]
    size = min(m, n)
    rank, tol = size if rank is None else int(rank), float(tolerance)
    if not tol > 0:
        return np.zeros(block.shape[:-2], dtype=bool)
    if rank != size:
        return sigma_rank(jacobian, rank, rows) < tol
    flat = block.reshape(-1, m, n)
    flags = np.empty(flat.shape[0], dtype=bool)
    width = min(GRAM_BLOCK, flat.shape[0])
    work = [np.empty(shape + (width,)) for shape in ((size, m + n), (size, size), (size + 2,))]
    for start in range(0, flat.shape[0], GRAM_BLOCK):  # reused: fresh arrays cost page faults
        part = flat[start : start + GRAM_BLOCK]
        found, unsure = _gram_not_above(part if n <= m else part.transpose(0, 2, 1), tol, work)
        if unsure.any():
            found[unsure] = _svdvals(part[unsure])[:, -1] < tol
        flags[start : start + part.shape[0]] = found
    return flags.reshape(block.shape[:-2])


def _gram_not_above(
    a: np.ndarray, tol: float, work: Sequence[np.ndarray]
) -> tuple[np.ndarray, np.ndarray]:
    """For a (b, p, s) stack: (λmin(aᵀa) <= tol², samples the Gram test cannot resolve)."""
    b, p, s = a.shape
    cols, gram, scratch = (w[..., :b] for w in work)  # (s, p, b), (s, s, b): long inner loops
    cols[:, :p] = a.transpose(2, 1, 0)
    for i in range(s):  # the upper triangle of aᵀa
        np.einsum("kn,jkn->jn", cols[i, :p], cols[i:, :p], out=gram[i, i:])
    unsure = tol * tol <= GRAM_RESOLUTION * np.einsum("iin->n", gram)  # trace = ‖a‖²_F
    np.einsum("iin->in", gram)[...] -= tol * tol
    flags = np.zeros(b, dtype=bool)
    inverse, factor, product = scratch[0], scratch[1], scratch[2:]
    for k in range(s - 1):
        flags |= gram[k, k] <= 0
        inverse.fill(0.0)  # a sample with a pivot <= 0 is decided: stop updating it
        np.divide(1.0, gram[k, k], out=inverse, where=gram[k, k] > 0)
        for i in range(k + 1, s):
            np.multiply(gram[k, i], inverse, out=factor)
            np.multiply(factor, gram[k, i:], out=product[: s - i])
            gram[i, i:] -= product[: s - i]
    flags |= gram[s - 1, s - 1] <= 0
    return flags, unsure
