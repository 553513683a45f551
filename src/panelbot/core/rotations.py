"""Rotation helpers shared by the whole library (SO(3), radians, right-handed frames)."""

from __future__ import annotations

import numpy as np

#: Tolerance under which a joint axis is taken as already aligned with ±z.
AXIS_ALIGNED_TOL = 1e-12


def skew(v: np.ndarray) -> np.ndarray:
    """Return the 3×3 matrix ``[v]×`` such that ``[v]× @ u == cross(v, u)``.

    Args:
        v: a 3-vector.

    Returns:
        The skew-symmetric matrix, shape (3, 3).
    """
    x, y, z = np.asarray(v, dtype=float)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rotation_z_to(axis: np.ndarray) -> np.ndarray:
    """Return a rotation ``R`` with ``R @ [0, 0, 1] == axis`` (axis normalised first).

    Used to express every joint in a frame whose z axis is the joint axis, so the recursions
    only ever rotate or slide about local z (the Denavit–Hartenberg habit, kept general).

    Args:
        axis: joint axis, any non-zero 3-vector.

    Returns:
        A proper rotation matrix, shape (3, 3).
    """
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    z = np.array([0.0, 0.0, 1.0])
    c = float(a @ z)
    if c > 1.0 - AXIS_ALIGNED_TOL:
        return np.eye(3)
    if c < -1.0 + AXIS_ALIGNED_TOL:
        return np.diag([1.0, -1.0, -1.0])  # half turn about x
    k = np.cross(z, a)
    s = np.linalg.norm(k)
    k = k / s
    kx = skew(k)
    return np.eye(3) + s * kx + (1.0 - c) * (kx @ kx)  # Rodrigues
