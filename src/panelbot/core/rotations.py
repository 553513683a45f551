"""Rotation helpers of the whole library: SO(3) in numpy, radians, right-handed frames.

Every function is batched over leading axes: vectors are ``(..., 3)``, rotation matrices
``(..., 3, 3)``, angles ``(...)``. Names follow the convention of the rest of panelbot:

* :func:`skew` ``[v]×`` and its inverse pair :func:`exp3` (rotation vector -> matrix,
  Rodrigues) and :func:`log3` (matrix -> rotation vector), as Pinocchio's ``exp3``/``log3``;
* :func:`rot_z`, the elementary rotation the joint recursions are built on;
* :func:`rpy_matrix` and :func:`rpy_quaternion`, the URDF ``rpy`` convention
  ``R = Rz(yaw) Ry(pitch) Rx(roll)`` as a matrix and as a unit quaternion ``(w, x, y, z)``;
* :func:`rotation_z_to`, a rotation taking z onto a joint axis.

The sympy twin of :func:`rpy_matrix` in :mod:`panelbot.singularity.symbolic` stays there: it
multiplies exact sympy numbers, which these float helpers would round.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "AXIS_ALIGNED_TOL",
    "exp3",
    "log3",
    "rot_z",
    "rotation_z_to",
    "rpy_matrix",
    "rpy_quaternion",
    "skew",
]

Array = NDArray[np.float64]

#: Sine of the angle between a joint axis and ±z [1] below which the axis is taken as ±z: a
#: tilt of 1e-12 rad moves nothing beyond FK round-off, and snapping it avoids the 0/0 of an
#: axis exactly along ±z.
AXIS_ALIGNED_TOL = 1e-12
#: Guard of the division by sin θ in :func:`log3` (a rotation this close to I is I).
_TINY = 1e-300


def skew(v: ArrayLike) -> Array:
    """Return the matrices ``[v]×`` such that ``[v]× @ u == cross(v, u)``.

    Args:
        v: vectors, shape (..., 3), any unit (the result has the same).

    Returns:
        The skew-symmetric matrices, shape (..., 3, 3).
    """
    v = np.asarray(v, dtype=float)
    x, y, z = v[..., 0], v[..., 1], v[..., 2]
    out = np.zeros((*v.shape[:-1], 3, 3))
    out[..., 0, 1], out[..., 0, 2] = -z, y
    out[..., 1, 0], out[..., 1, 2] = z, -x
    out[..., 2, 0], out[..., 2, 1] = -y, x
    return out


def exp3(w: ArrayLike) -> Array:
    """Rotation matrices of rotation vectors, by Rodrigues' formula.

    ``exp3(θ·a) = I + sin θ [a]× + (1 − cos θ) [a]×²`` for a unit axis ``a``, written with
    ``1 − cos θ = 2 sin²(θ/2)`` so that no digit is lost to cancellation at small angles.

    Args:
        w: rotation vectors, axis times angle [rad], shape (..., 3).

    Returns:
        Proper rotation matrices, shape (..., 3, 3).
    """
    w = np.asarray(w, dtype=float)
    angle = np.linalg.norm(w, axis=-1)
    zero = angle == 0.0
    theta = np.where(zero, 1.0, angle)  # no 0/0 in the branch np.where discards
    sinc = np.where(zero, 1.0, np.sin(theta) / theta)  # sin θ / θ
    half = np.where(zero, 1.0, np.sin(0.5 * theta) / (0.5 * theta))
    cosc = 0.5 * half**2  # (1 − cos θ) / θ², no θ² to underflow
    k = skew(w)
    return np.eye(3) + sinc[..., None, None] * k + cosc[..., None, None] * (k @ k)


def log3(rot: ArrayLike) -> Array:
    """Rotation vectors of rotation matrices, the inverse of :func:`exp3` for angles in [0, π].

    The angle comes from ``atan2(sin θ, cos θ)`` (well conditioned everywhere). Its axis from
    the antisymmetric part ``(R − Rᵀ)/2 = sin θ [a]×`` while θ < π/2, and beyond it from the
    symmetric part ``(R + Rᵀ)/2 − cos θ I = (1 − cos θ) a aᵀ``, whose largest column holds
    the axis to rounding even at θ = π, where the antisymmetric part vanishes; the sign of
    that column comes from the antisymmetric part. At exactly π, ±a·π are the same rotation.

    Args:
        rot: rotation matrices, shape (..., 3, 3).

    Returns:
        Rotation vectors, axis times angle [rad] with angle in [0, π], shape (..., 3).
    """
    rot = np.asarray(rot, dtype=float)
    flat = rot.reshape(-1, 3, 3)
    w = 0.5 * np.stack(
        [
            flat[:, 2, 1] - flat[:, 1, 2],
            flat[:, 0, 2] - flat[:, 2, 0],
            flat[:, 1, 0] - flat[:, 0, 1],
        ],
        axis=-1,
    )
    sin = np.linalg.norm(w, axis=-1)
    cos = 0.5 * (np.trace(flat, axis1=-2, axis2=-1) - 1.0)
    angle = np.arctan2(sin, cos)
    out = w * np.where(sin > _TINY, angle / np.maximum(sin, _TINY), 1.0)[:, None]
    obtuse = np.flatnonzero(cos < 0.0)
    if len(obtuse):
        r = flat[obtuse]
        outer = 0.5 * (r + np.swapaxes(r, -1, -2)) - cos[obtuse, None, None] * np.eye(3)
        column = np.argmax(np.diagonal(outer, axis1=-2, axis2=-1), axis=-1)
        axis = outer[np.arange(len(obtuse)), :, column]  # (1 − cos θ)·a_j·a, a_j² ≥ 1/3
        axis *= np.where(np.sum(axis * w[obtuse], -1) < 0, -1.0, 1.0)[:, None]
        out[obtuse] = axis / np.linalg.norm(axis, axis=-1)[:, None] * angle[obtuse, None]
    return out.reshape(rot.shape[:-1])


def rot_z(angle: ArrayLike) -> Array:
    """Rotations about z by ``angle``.

    Args:
        angle: angles [rad], shape (...).

    Returns:
        ``Rz(angle)``, shape (..., 3, 3).
    """
    angle = np.asarray(angle, dtype=float)
    c, s = np.cos(angle), np.sin(angle)
    out = np.zeros((*angle.shape, 3, 3))
    out[..., 0, 0], out[..., 0, 1], out[..., 1, 0], out[..., 1, 1] = c, -s, s, c
    out[..., 2, 2] = 1.0
    return out


def rpy_matrix(rpy: ArrayLike) -> Array:
    """Rotation of URDF roll-pitch-yaw angles: ``Rz(yaw) Ry(pitch) Rx(roll)``.

    Args:
        rpy: ``(roll, pitch, yaw)`` [rad], fixed axes x, y, z in that order, shape (..., 3).

    Returns:
        Rotation matrices, shape (..., 3, 3).
    """
    rpy = np.asarray(rpy, dtype=float)
    r, p, y = rpy[..., 0], rpy[..., 1], rpy[..., 2]
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    rows = [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def rpy_quaternion(rpy: ArrayLike) -> Array:
    """Unit quaternion ``(w, x, y, z)`` of URDF roll-pitch-yaw angles (MuJoCo's order).

    The quaternion of :func:`rpy_matrix`, the product ``qz(yaw) qy(pitch) qx(roll)`` of the
    half-angle quaternions (``q`` and ``−q`` are the same rotation; this is that product).

    Args:
        rpy: ``(roll, pitch, yaw)`` [rad], shape (..., 3).

    Returns:
        Quaternions, scalar first, shape (..., 4).
    """
    half = 0.5 * np.asarray(rpy, dtype=float)
    cr, sr = np.cos(half[..., 0]), np.sin(half[..., 0])
    cp, sp = np.cos(half[..., 1]), np.sin(half[..., 1])
    cy, sy = np.cos(half[..., 2]), np.sin(half[..., 2])
    return np.stack(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ],
        axis=-1,
    )


def rotation_z_to(axis: ArrayLike) -> Array:
    """Return a rotation ``R`` with ``R @ [0, 0, 1] == axis`` (axis normalised first).

    Used to express every joint in a frame whose z axis is the joint axis, so the recursions
    only ever rotate or slide about local z (the Denavit–Hartenberg habit, kept general).

    Args:
        axis: joint axis, any non-zero 3-vector, shape (3,).

    Returns:
        A proper rotation matrix, shape (3, 3).
    """
    a = np.asarray(axis, dtype=float)
    a = a / np.linalg.norm(a)
    sin = float(np.hypot(a[0], a[1]))  # |z × a|, exact to rounding at any angle
    cos = float(a[2])
    if sin <= AXIS_ALIGNED_TOL:
        return np.eye(3) if cos > 0 else np.diag([1.0, -1.0, -1.0])  # I or half turn about x
    kx = skew(np.array([-a[1], a[0], 0.0]) / sin)  # [k]×, k = z × a / |z × a|
    versine = sin * sin / (1.0 + cos) if cos > 0 else 1.0 - cos  # 1 − cos, no cancellation
    return np.eye(3) + sin * kx + versine * (kx @ kx)  # Rodrigues
