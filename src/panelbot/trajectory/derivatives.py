"""Joint velocities and accelerations from sampled positions on a non-uniform time grid.

Method: at every sample, the positions of a five-sample stencil are interpolated by their
degree-4 Lagrange polynomial, whose first and second derivatives at that sample are q̇ and
q̈. Interior samples use the centred stencil (i-2 … i+2); the first two and last two samples
use the five samples at that end (a one-sided stencil), so every output is defined and
there is no padding or extrapolation beyond the data.

Accuracy (h the local sample spacing):

* exact, up to rounding, for polynomials of degree ≤ 4 on any grid;
* interior: q̇ error O(h⁴) (≈ h⁴/30 · |q⁽⁵⁾| on a uniform grid), q̈ error O(h⁴) on a uniform
  grid (≈ h⁴/90 · |q⁽⁶⁾|) and O(h³) on a non-uniform one;
* the two samples at each end: q̇ O(h⁴) and q̈ O(h³) with constants up to ~10x larger
  (at the very first sample q̈ ≈ (5/6) h³ |q⁽⁵⁾|);
* rounding: about ε·|q|/h in q̇ and ε·|q|/h² in q̈ (ε = 2.2e-16), negligible for h > 1e-5 s.

Tests (tests/trajectory/test_derivatives.py) hold a densely sampled rest-to-rest quintic and
a sine, on uniform and jittered grids, to the tolerances stated there. The method does not
smooth: measured (noisy) positions should be filtered first, since noise of size σ becomes
≈ σ/h in q̇ and ≈ σ/h² in q̈.
"""

from __future__ import annotations

import numpy as np

from panelbot.exceptions import InputError

#: Samples per stencil; also the fewest samples a trajectory needs.
STENCIL = 5


def stencil_weights(t: np.ndarray, start: np.ndarray, at: np.ndarray) -> tuple[np.ndarray, ...]:
    """Weights of the first and second derivative of the Lagrange interpolant.

    Args:
        t: sample times [s], shape (n,), strictly increasing.
        start: first stencil index per evaluation point, shape (m,).
        at: index of the evaluation point per evaluation point, shape (m,).

    Returns:
        ``(w1, w2)``, each shape (STENCIL, m) [1/s] and [1/s²]: q̇[at] = Σⱼ w1[j]·q[start+j].
    """
    nodes = [t[start + k] for k in range(STENCIL)]
    offsets = [t[at] - node for node in nodes]  # x - x_k, zero at the evaluation node
    w1 = np.empty((STENCIL, len(start)))
    w2 = np.empty((STENCIL, len(start)))
    for j in range(STENCIL):
        others = [k for k in range(STENCIL) if k != j]
        denominator = np.ones(len(start))
        for k in others:
            denominator *= nodes[j] - nodes[k]
        # Elementary symmetric polynomials e_r of the offsets (x - x_k), k != j: the
        # numerator Π(x - x_k) has first derivative e_{S-2} and second 2·e_{S-3} at x.
        e1, e2, e3 = (np.zeros(len(start)) for _ in range(3))
        for k in others:
            e3 += offsets[k] * e2
            e2 += offsets[k] * e1
            e1 += offsets[k]
        w1[j] = e3 / denominator
        w2[j] = 2.0 * e2 / denominator
    return w1, w2


#: Samples per block in :func:`derive`: small enough to stay in cache.
_BLOCK = 16384


def derive(t: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Velocities and accelerations from positions sampled at (non-uniform) times.

    Args:
        t: sample times [s], shape (n,), strictly increasing, n >= 5.
        q: positions [m or rad], shape (n,) or (n, nq).

    Returns:
        ``(qd, qdd)`` [m/s or rad/s] and [m/s² or rad/s²], each the shape of ``q`` (for a 2-D
        ``q``, transposed views of joint-major arrays: each joint's column is contiguous).

    Raises:
        InputError: fewer than five samples, or ``t`` not strictly increasing.
    """
    t = np.asarray(t, dtype=float)
    q = np.asarray(q, dtype=float)
    n = t.shape[0]
    if n < STENCIL:
        raise InputError(f"{n} samples; deriving q̇ and q̈ needs at least {STENCIL}")
    if q.shape[0] != n:
        raise ValueError(f"t has {n} samples but q has {q.shape[0]}")
    if not (np.diff(t) > 0).all():
        raise InputError("t must be strictly increasing to derive q̇ and q̈")
    # Joint-major layout (nq, n): the inner loops then run over long rows of samples.
    rows = np.ascontiguousarray(q.reshape(n, -1).T)
    qd = np.zeros_like(rows)
    qdd = np.zeros_like(rows)
    product = np.empty((rows.shape[0], min(_BLOCK, n)))  # reused: no page faults per block
    half = STENCIL // 2
    for begin in range(0, n, _BLOCK):
        end = min(begin + _BLOCK, n)
        at = np.arange(begin, end)
        start = np.clip(at - half, 0, n - STENCIL)
        w1, w2 = stencil_weights(t, start, at)
        first = start[0]  # stencils in a block start at consecutive indices, except at ends
        contiguous = start[-1] - first == len(at) - 1
        for j in range(STENCIL):
            window = rows[:, first + j : first + j + len(at)] if contiguous else rows[:, start + j]
            part = product[:, : len(at)]
            qd[:, begin:end] += np.multiply(w1[j], window, out=part)
            qdd[:, begin:end] += np.multiply(w2[j], window, out=part)
    # Views of the joint-major rows (no copy for 1-D or 2-D q), contiguous per joint.
    return qd.T.reshape(q.shape), qdd.T.reshape(q.shape)


def quintic(
    t: np.ndarray, t0: float, t1: float, q0: np.ndarray, q1: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rest-to-rest quintic move with its analytic derivatives (oracle and example).

    The blend s(τ) = 10τ³ − 15τ⁴ + 6τ⁵, τ = (t − t0)/(t1 − t0) clipped to [0, 1], has zero
    velocity and acceleration at both ends; peak |ṡ| = 1.875/T, peak |s̈| = 5.774/T².

    Args:
        t: times [s], shape (n,).
        t0: start time [s].
        t1: end time [s], > t0.
        q0: start positions [m or rad], shape (nq,).
        q1: end positions [m or rad], shape (nq,).

    Returns:
        ``(q, qd, qdd)``, each shape (n, nq), in the units of ``q0`` per s⁰, s⁻¹, s⁻².
    """
    duration = t1 - t0
    tau = np.clip((np.asarray(t, dtype=float) - t0) / duration, 0.0, 1.0)[:, None]
    delta = np.asarray(q1, dtype=float) - np.asarray(q0, dtype=float)
    s = tau**3 * (10 - 15 * tau + 6 * tau**2)
    sd = 30 * tau**2 * (1 - tau) ** 2 / duration
    sdd = 60 * tau * (1 - tau) * (1 - 2 * tau) / duration**2
    return q0 + s * delta, sd * delta, sdd * delta
