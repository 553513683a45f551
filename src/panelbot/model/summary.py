"""A plain-text summary of a robot description: joints, limits, masses, consistency."""

from __future__ import annotations

import math
import xml.etree.ElementTree as ET

from panelbot.model.inertia import check_urdf_inertias
from panelbot.model.urdf import number, parse_urdf

__all__ = ["model_summary"]


def _limit(joint: ET.Element, key: str) -> float:
    value = number(joint.find("limit"), key, f"joint {joint.get('name')!r}")
    return math.nan if value is None else value


def model_summary(urdf: str | ET.Element, source: str = "") -> str:
    """Describe a URDF for a person: joint table, link masses, total mass, inertia verdict.

    Args:
        urdf: URDF text (xacro already expanded), or its parsed ``<robot>`` element.
        source: file name for the heading.

    Returns:
        Multi-line text; lengths in m, angles in degrees (display only), masses in kg.

    Raises:
        ModelError: malformed XML, or a limit or mass that is not a number, naming it.
    """
    root = parse_urdf(urdf) if isinstance(urdf, str) else urdf
    lines = [f"robot {root.get('name', '?')}" + (f" ({source})" if source else "")]
    lines.append(
        f"{'joint':<10}{'type':<11}{'lower':>12}{'upper':>12}{'velocity':>14}{'effort':>13}"
    )
    for joint in root.findall("joint"):
        kind = joint.get("type", "?")
        if kind == "fixed":
            continue
        angular = kind in ("revolute", "continuous")
        scale, unit = (180 / math.pi, "deg") if angular else (1.0, "m")
        rate, force = ("rad/s", "N·m") if angular else ("m/s", "N")
        lines.append(
            f"{joint.get('name', '?'):<10}{kind:<11}"
            f"{_limit(joint, 'lower') * scale:>8.1f} {unit:<3}"
            f"{_limit(joint, 'upper') * scale:>8.1f} {unit:<3}"
            f"{_limit(joint, 'velocity'):>8.3f} {rate:<5}"
            f"{_limit(joint, 'effort'):>9.3f} {force}"
        )
    checks = check_urdf_inertias(root)
    total = 0.0
    lines.append("link masses [kg] and inertia consistency:")
    for link in root.findall("link"):
        mass_element = link.find("inertial/mass")
        if mass_element is None:
            continue
        mass = number(mass_element, "value", f"link {link.get('name')!r}") or 0.0
        total += mass
        verdict = next((c for c in checks if c.name == link.get("name")), None)
        state = "point mass" if verdict is None else ("ok" if verdict.ok else "INVALID")
        lines.append(f"  {link.get('name', '?'):<12}{mass:>8.3f}  {state}")
    lines.append(f"  {'total':<12}{total:>8.3f}")
    problems = [p for c in checks for p in c.problems]
    if problems:
        lines.append("consistency: FAILS")
        lines.extend(f"  {problem}" for problem in problems)
    else:
        lines.append("consistency: every inertia is physical (mass > 0, SPD, triangle inequality)")
    return "\n".join(lines)
