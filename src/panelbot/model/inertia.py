"""Physical consistency of rigid-body inertias.

A rigid body's inertia about its centre of mass is physical when its mass is positive and
its tensor is symmetric with principal moments (I1, I2, I3) that are positive and satisfy
the triangle inequality I1 + I2 >= I3 (for every ordering): the moments are integrals of
y² + z², x² + z² and x² + y² over the mass, so any two add up to at least the third.
Tools differ in what they accept: Pinocchio only needs a positive-definite tensor, MuJoCo
rejects a triangle violation unless ``balanceinertia`` is set.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass, field

import numpy as np

# Relative slack on the triangle inequality and symmetry: bodies that are exactly planar
# (I1 + I2 = I3) are physical; the slack absorbs floating-point rounding only.
RELATIVE_TOLERANCE = 1e-9
#: The ``<inertia>`` attributes, in the order of :func:`inertia_matrix`'s arguments.
_KEYS = ("ixx", "iyy", "izz", "ixy", "ixz", "iyz")


@dataclass(frozen=True)
class InertiaCheck:
    """Verdict on one body's inertia.

    Attributes:
        name: body (link) name.
        mass: mass [kg].
        principal: principal moments about the centre of mass [kg·m²], ascending.
        problems: one sentence per failed condition, with the amount; empty when physical.
    """

    name: str
    mass: float
    principal: tuple[float, float, float]
    problems: tuple[str, ...] = field(default_factory=tuple)

    @property
    def ok(self) -> bool:
        """True when every condition holds."""
        return not self.problems


def inertia_matrix(ixx: float, iyy: float, izz: float, ixy: float, ixz: float, iyz: float):
    """Build the 3×3 tensor from URDF entries (``ixy`` is the tensor entry, −∫xy dm).

    Args:
        ixx: moment about x [kg·m²].
        iyy: moment about y [kg·m²].
        izz: moment about z [kg·m²].
        ixy: product entry (1, 2) [kg·m²].
        ixz: product entry (1, 3) [kg·m²].
        iyz: product entry (2, 3) [kg·m²].

    Returns:
        Symmetric array of shape (3, 3) [kg·m²].
    """
    return np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]], dtype=float)


def urdf_inertia_tensor(inertial: ET.Element) -> np.ndarray:
    """The 3×3 tensor of a URDF ``<inertial>`` (absent entries 0) [kg·m², inertial axes].

    Args:
        inertial: a URDF ``<inertial>`` element.

    Returns:
        Symmetric array of shape (3, 3) about the centre of mass, in the axes of the
        inertial's ``<origin rpy>``.
    """
    element = inertial.find("inertia")
    return inertia_matrix(
        *(0.0 if element is None else float(element.get(key, "0")) for key in _KEYS)
    )


def check_inertia(name: str, mass: float, tensor) -> InertiaCheck:
    """Check one body's mass and tensor about its centre of mass.

    Args:
        name: body name used in the messages.
        mass: mass [kg].
        tensor: inertia about the centre of mass [kg·m²], shape (3, 3), any axes.

    Returns:
        The verdict, whose ``problems`` say what fails and by how much.
    """
    tensor = np.asarray(tensor, dtype=float)
    problems: list[str] = []
    scale = max(float(np.abs(tensor).max()), np.finfo(float).tiny)
    if not mass > 0:
        problems.append(f"{name}: mass {mass:g} kg is not positive")
    asymmetry = float(np.abs(tensor - tensor.T).max())
    if asymmetry > RELATIVE_TOLERANCE * scale:
        problems.append(f"{name}: tensor is not symmetric (max |I - I^T| = {asymmetry:.3g} kg·m²)")
    principal = np.linalg.eigvalsh(0.5 * (tensor + tensor.T))
    if principal[0] <= 0:
        problems.append(
            f"{name}: tensor is not positive definite (smallest principal moment "
            f"{principal[0]:.6g} kg·m²)"
        )
    shortfall = principal[2] - (principal[0] + principal[1])
    if shortfall > RELATIVE_TOLERANCE * scale:
        problems.append(
            f"{name}: principal moments {principal[0]:.6g}, {principal[1]:.6g}, "
            f"{principal[2]:.6g} kg·m² violate the triangle inequality: I1 + I2 falls "
            f"short of I3 by {shortfall:.3g} kg·m² ({100 * shortfall / principal[2]:.1f} % of I3)"
        )
    return InertiaCheck(name, float(mass), tuple(float(p) for p in principal), tuple(problems))


def check_urdf_inertias(urdf_text: str) -> list[InertiaCheck]:
    """Check every link of a URDF that has an ``<inertial>`` with a non-zero tensor.

    A zero tensor with positive mass is a point mass (e.g. a payload) and is accepted.

    Args:
        urdf_text: URDF text.

    Returns:
        One verdict per checked link, in file order.
    """
    checks = []
    for link in ET.fromstring(urdf_text).iter("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        mass_element = inertial.find("mass")
        mass = float(mass_element.get("value", "0")) if mass_element is not None else 0.0
        tensor = urdf_inertia_tensor(inertial)
        if not tensor.any() and mass > 0:
            continue
        checks.append(check_inertia(link.get("name", "?"), mass, tensor))
    return checks


def inertia_problems(urdf_text: str) -> list[str]:
    """Return every problem sentence of :func:`check_urdf_inertias` (empty: all physical)."""
    return [problem for check in check_urdf_inertias(urdf_text) for problem in check.problems]
