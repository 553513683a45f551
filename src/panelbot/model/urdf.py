"""Read the parts of a URDF that exports need: origins, transmissions and the link tree.

Plain :mod:`xml.etree.ElementTree` on expanded URDF text (xacro already run); every malformed
construct is a :class:`~panelbot.exceptions.ModelError` naming it. The MJCF writer
(:mod:`panelbot.mujoco.mjcf`) builds its bodies, joints and motors from these.

Why not :func:`panelbot.model.build.parse_urdf`, which reads the same text for the dynamics:
its model merges fixed links into their parent body and keeps neither geometry, dynamics
(damping, friction) nor transmissions, while the MJCF needs every link as its own body
(``base_link`` and ``tool0`` stay frames), its visual and collision geoms and the gears. And
:mod:`panelbot.model.build` imports yourdfpy (about 0.8 s), which ``panelbot-export`` never
needs; hence :data:`MOVING_JOINT_TYPES` here, equal to ``multibody.MOVING_TYPES``
(``tests/test_urdf_read.py`` checks that). Inertia tensors are built with
:func:`panelbot.model.inertia.inertia_matrix`, as the inertia checks build them.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET
from collections.abc import Sequence

import numpy as np

from panelbot.exceptions import ModelError

#: Transmission types whose reduction maps to a MuJoCo ``gear``.
SIMPLE_TRANSMISSIONS = ("SimpleTransmission", "transmission_interface/SimpleTransmission")
#: URDF joint types that move (one degree of freedom each); ``fixed`` joints join links.
MOVING_JOINT_TYPES = ("revolute", "continuous", "prismatic")


def parse_urdf(urdf_text: str) -> ET.Element:
    """Parse URDF text into its ``<robot>`` element.

    Raises:
        ModelError: the text is not well-formed XML.
    """
    try:
        return ET.fromstring(urdf_text)
    except ET.ParseError as error:
        raise ModelError(f"malformed URDF: {error}") from None


def floats(text: str | None, count: int, default: float = 0.0) -> np.ndarray:
    """Parse a URDF number list such as ``xyz="0 0 0.1"``.

    Args:
        text: the attribute's text, or None when it is absent.
        count: how many numbers it must hold.
        default: the value of every entry when ``text`` is None.

    Returns:
        The numbers, shape (count,).

    Raises:
        ModelError: the text holds another number of values.
    """
    if text is None:
        return np.full(count, default)
    try:
        values = np.array([float(v) for v in text.split()])
    except ValueError:
        raise ModelError(f"expected {count} numbers, got {text!r}") from None
    if values.shape != (count,):
        raise ModelError(f"expected {count} numbers, got {text!r}")
    return values


def read_origin(origin: ET.Element | None) -> tuple[np.ndarray, np.ndarray]:
    """Position ``xyz`` [m] and roll-pitch-yaw ``rpy`` [rad] of an ``<origin>``, (3,) each.

    A missing element or attribute is zero, as in the URDF specification.
    """
    xyz = floats(None if origin is None else origin.get("xyz"), 3)
    rpy = floats(None if origin is None else origin.get("rpy"), 3)
    return xyz, rpy


def rpy_quaternion(rpy: Sequence[float]) -> np.ndarray:
    """URDF roll-pitch-yaw [rad] to MuJoCo's unit quaternion ``(w, x, y, z)``."""
    half = [0.5 * a for a in rpy]
    cr, sr = math.cos(half[0]), math.sin(half[0])
    cp, sp = math.cos(half[1]), math.sin(half[1])
    cy, sy = math.cos(half[2]), math.sin(half[2])
    return np.array(
        [
            cr * cp * cy + sr * sp * sy,
            sr * cp * cy - cr * sp * sy,
            cr * sp * cy + sr * cp * sy,
            cr * cp * sy - sr * sp * cy,
        ]
    )


def transmission_reductions(root: ET.Element) -> dict[str, float]:
    """Map joint name to the ``mechanicalReduction`` of its ``SimpleTransmission``.

    Args:
        root: the URDF ``<robot>`` element.

    Returns:
        Reduction per transmitted joint [motor rad per joint rad, or rad/m for a slide].

    Raises:
        ModelError: a transmission that is not simple, names no joint or has a reduction
            that is not > 0.
    """
    reductions: dict[str, float] = {}
    for transmission in root.findall("transmission"):
        kind = (transmission.findtext("type") or "").strip()
        name = transmission.get("name", "?")
        if kind not in SIMPLE_TRANSMISSIONS:
            raise ModelError(f"transmission {name!r}: type {kind!r} is not a SimpleTransmission")
        joint = transmission.find("joint")
        text = transmission.findtext("actuator/mechanicalReduction")
        if text is None and joint is not None:
            text = joint.findtext("mechanicalReduction")  # ROS 2 style
        if joint is None or joint.get("name") is None:
            raise ModelError(f"transmission {name!r} names no joint")
        reduction = float(text) if text is not None else 1.0
        if not reduction > 0:
            raise ModelError(f"transmission {name!r}: mechanicalReduction must be > 0")
        reductions[joint.get("name")] = reduction
    return reductions


def kinematic_tree(
    root: ET.Element,
) -> tuple[str, dict[str, ET.Element], dict[str, list[ET.Element]]]:
    """The link tree of a URDF.

    Args:
        root: the URDF ``<robot>`` element.

    Returns:
        ``(root link name, link name -> <link>, link name -> its child <joint> elements)``.

    Raises:
        ModelError: a joint connects unknown links or has a type other than ``fixed`` and
            :data:`MOVING_JOINT_TYPES`, or the tree has no single root link.
    """
    links = {link.get("name"): link for link in root.findall("link")}
    children: dict[str, list[ET.Element]] = {name: [] for name in links}
    child_links = set()
    for joint in root.findall("joint"):
        parent, child = (_linked(joint, tag) for tag in ("parent", "child"))
        if parent not in links or child not in links:
            raise ModelError(f"joint {joint.get('name')!r} connects unknown links")
        kind = joint.get("type")
        if kind != "fixed" and kind not in MOVING_JOINT_TYPES:
            raise ModelError(f"joint {joint.get('name')!r}: type {kind!r} cannot be exported")
        children[parent].append(joint)
        child_links.add(child)
    roots = sorted(set(links) - child_links)
    if len(roots) != 1:
        raise ModelError(f"URDF must have exactly one root link, found {roots}")
    return roots[0], links, children


def _linked(joint: ET.Element, tag: str) -> str:
    """The ``link`` attribute of a joint's ``<parent>`` or ``<child>``, or a ModelError."""
    element = joint.find(tag)
    if element is None or not element.get("link"):
        raise ModelError(f"joint {joint.get('name')!r} has no <{tag} link=...>")
    return element.get("link")


def link_mass(link: ET.Element) -> float:
    """Mass of a link's ``<inertial>`` [kg]; a ModelError when it is missing or malformed.

    Args:
        link: a URDF ``<link>`` element with an ``<inertial>``.
    """
    element = link.find("inertial/mass")
    if element is None:
        raise ModelError(f"link {link.get('name')!r}: <inertial> has no <mass value=...>")
    (mass,) = floats(element.get("value"), 1, default=np.nan)
    if not np.isfinite(mass):
        raise ModelError(f"link {link.get('name')!r}: <mass> has no numeric value")
    return float(mass)
