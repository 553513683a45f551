"""Rigid multibody model built from URDF text (parsed with yourdfpy, not by Pinocchio).

One *body* per moving joint (revolute, continuous or prismatic). Links attached by fixed joints
are merged into the body of their parent, the way Pinocchio merges them, and each keeps a
*frame*. Every body frame sits at its joint origin with its **z axis along the joint axis**:
the URDF axis is normalised (as Pinocchio does) and a constant rotation is folded into the
joint placement, so the recursions only rotate or slide about local z.

Bodies are numbered in depth-first pre-order from the root link, visiting the child joints of
a link sorted by joint name. That is the order urdfdom hands to Pinocchio, so
``model.joint_names == list(pin.buildModelFromXML(text).names[1:])`` (checked in the tests).
"""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET

import numpy as np
import yourdfpy

from panelbot.core.multibody import MOVING_TYPES, Frame, MultibodyModel
from panelbot.core.rotations import rotation_z_to
from panelbot.exceptions import ModelError

#: What to do with ``<mimic>`` joints: refuse them, or model them as independent joints
#: (what ``pin.buildModelFromXML`` does by default).
MIMIC_POLICIES = ("refuse", "independent")


class _Accumulator:
    """Spatial inertia of one body about its origin: mass, first and second moments."""

    def __init__(self) -> None:
        self.mass = 0.0
        self.first = np.zeros(3)  # m·c [kg·m]
        self.second = np.zeros((3, 3))  # inertia about the body origin [kg·m²]

    def add(self, mass: float, com: np.ndarray, inertia_com: np.ndarray) -> None:
        self.mass += mass
        self.first += mass * com
        self.second += inertia_com + mass * _parallel_axis(com)

    def com_and_inertia(self) -> tuple[np.ndarray, np.ndarray]:
        if self.mass <= 0.0:
            return np.zeros(3), self.second.copy()
        com = self.first / self.mass
        return com, self.second - self.mass * _parallel_axis(com)


def _parallel_axis(offset: np.ndarray) -> np.ndarray:
    """Steiner term per unit mass, ``|c|²·1 − c cᵀ`` [m²], for an offset ``c`` [m]."""
    return offset @ offset * np.eye(3) - np.outer(offset, offset)


def _origin(matrix: np.ndarray | None) -> np.ndarray:
    return np.eye(4) if matrix is None else np.asarray(matrix, dtype=float)


def _limit(joint, attr: str, default: float) -> float:
    value = None if joint.limit is None else getattr(joint.limit, attr)
    return default if value is None else float(value)


def parse_urdf(urdf_text: str, source: str = "<string>", mimic: str = "refuse") -> MultibodyModel:
    """Build a :class:`MultibodyModel` from URDF text; mesh files are never opened.

    Args:
        urdf_text: the URDF XML (xacro already expanded).
        source: where the text came from, for error messages.
        mimic: "refuse" (default) raises on ``<mimic>``; "independent" models mimic joints as
            ordinary independent joints, like ``pin.buildModelFromXML`` without ``mimic=True``.

    Returns:
        The model.

    Raises:
        ModelError: malformed URDF, floating/planar/mimic joints, several roots or a link
            with two parent joints (a closed loop), each naming the joint or link.
    """
    if mimic not in MIMIC_POLICIES:
        raise ModelError(f"mimic must be one of {MIMIC_POLICIES}, got {mimic!r}")
    try:  # yourdfpy silently "recovers" truncated XML, so check well-formedness first
        ET.fromstring(urdf_text.encode("utf-8"))
    except ET.ParseError as exc:
        raise ModelError(f"{source}: cannot parse URDF: {exc}") from exc
    try:
        urdf = yourdfpy.URDF.load(
            io.BytesIO(urdf_text.encode("utf-8")),
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_meshes=False,
            load_collision_meshes=False,
        )
    except Exception as exc:  # yourdfpy raises many types; report them all the same way
        raise ModelError(f"{source}: cannot parse URDF: {exc}") from exc
    robot = urdf.robot
    links = {link.name: link for link in robot.links}
    parent_joint: dict[str, object] = {}
    children: dict[str, list] = {name: [] for name in links}
    for joint in robot.joints:
        if joint.type not in (*MOVING_TYPES, "fixed"):
            raise ModelError(f"{source}: joint {joint.name!r} has unsupported type {joint.type!r}")
        if joint.mimic is not None and mimic == "refuse":
            raise ModelError(
                f"{source}: joint {joint.name!r} mimics {joint.mimic.joint!r}; "
                "mimic joints are not supported (pass mimic='independent' to model them "
                "as independent joints)"
            )
        for end in (joint.parent, joint.child):
            if end not in links:
                raise ModelError(f"{source}: joint {joint.name!r} refers to unknown link {end!r}")
        if joint.child in parent_joint:
            raise ModelError(
                f"{source}: joint {joint.name!r} gives link {joint.child!r} a second parent "
                f"(first: {parent_joint[joint.child].name!r}); closed loops are not supported"
            )
        parent_joint[joint.child] = joint
        children[joint.parent].append(joint)
    roots = [name for name in links if name not in parent_joint]
    if len(roots) != 1:
        raise ModelError(f"{source}: expected one root link, found {roots or 'none (a loop)'}")
    root = roots[0]

    names, types, parents, rotations, positions = [], [], [], [], []
    lower, upper, velocity, effort = [], [], [], []
    accumulators: list[_Accumulator] = []
    frames: dict[str, Frame] = {}
    joint_frames: dict[str, Frame] = {}

    def visit(link_name: str, body: int, body_T_link: np.ndarray) -> None:
        frames[link_name] = Frame(body, body_T_link)
        inertial = links[link_name].inertial
        if body >= 0 and inertial is not None and inertial.mass is not None:
            body_T_inertial = body_T_link @ _origin(inertial.origin)
            rot = body_T_inertial[:3, :3]
            inertia = np.zeros((3, 3)) if inertial.inertia is None else inertial.inertia
            accumulators[body].add(
                float(inertial.mass), body_T_inertial[:3, 3], rot @ inertia @ rot.T
            )
        for joint in sorted(children[link_name], key=lambda j: j.name):
            body_T_joint = body_T_link @ _origin(joint.origin)
            if joint.type == "fixed":
                joint_frames[joint.name] = Frame(body, body_T_joint)
                visit(joint.child, body, body_T_joint)
                continue
            axis = np.array([1.0, 0.0, 0.0] if joint.axis is None else joint.axis, dtype=float)
            if not np.linalg.norm(axis) > 0.0:
                raise ModelError(f"{source}: joint {joint.name!r} has a zero axis")
            align = rotation_z_to(axis)  # joint frame -> body frame (z along the axis)
            index = len(names)
            names.append(joint.name)
            types.append(joint.type)
            parents.append(body)
            rotations.append(body_T_joint[:3, :3] @ align)
            positions.append(body_T_joint[:3, 3].copy())
            bounded = joint.type != "continuous" and joint.limit is not None
            lower.append(_limit(joint, "lower", -np.inf) if bounded else -np.inf)
            upper.append(_limit(joint, "upper", np.inf) if bounded else np.inf)
            velocity.append(_limit(joint, "velocity", np.inf))
            effort.append(_limit(joint, "effort", np.inf))
            accumulators.append(_Accumulator())
            body_T_child = np.eye(4)
            body_T_child[:3, :3] = align.T
            joint_frames[joint.name] = Frame(index, body_T_child)
            visit(joint.child, index, body_T_child)

    visit(root, -1, np.eye(4))
    for name, frame in joint_frames.items():
        frames.setdefault(name, frame)  # a link and a joint may share a name: the link wins
    if not names:
        raise ModelError(f"{source}: no revolute, continuous or prismatic joint to model")
    coms, inertias = zip(*(acc.com_and_inertia() for acc in accumulators), strict=True)
    nv = len(names)
    return MultibodyModel(
        name=robot.name,
        root_link=root,
        joint_names=tuple(names),
        joint_types=tuple(types),
        parent=np.array(parents, dtype=int),
        parent_R_body=np.array(rotations).reshape(nv, 3, 3),
        parent_p_body=np.array(positions).reshape(nv, 3),
        mass=np.array([acc.mass for acc in accumulators]),
        com=np.array(coms).reshape(nv, 3),
        inertia=np.array(inertias).reshape(nv, 3, 3),
        lower=np.array(lower),
        upper=np.array(upper),
        velocity_limit=np.array(velocity),
        effort_limit=np.array(effort),
        frames=frames,
    )
