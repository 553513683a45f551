"""Compile a URDF in MuJoCo and evaluate its rigid-body dynamics there.

MuJoCo reads URDF natively; what it needs is a ``<mujoco><compiler .../></mujoco>`` element
inside ``<robot>`` (:data:`URDF_COMPILER`), added here to the text in memory, never to the file:

* ``fusestatic="false"``: keep ``base_link`` and ``tool0`` as bodies (frames), as in the URDF;
* ``discardvisual="true"``: visual geoms carry no physics;
* ``inertiafromgeom="false"``: only ``<inertial>`` elements give mass (a link without one,
  like the static ``base_link``, stays massless instead of getting its box's 1000 kg/m³);
* ``strippath="true"``: mesh file names are looked up by their base name;
* ``balanceinertia`` only when asked: MuJoCo rejects a tensor that violates the triangle
  inequality (``correct_inertia=false``); balancing would change the physics silently.

The resulting :class:`MujocoArm` is a *rigid-body dynamics* model, the one the project's
``rnea`` describes: gravity set explicitly, armature copied per joint, and no damping, friction
loss, stiffness, joint limits or contacts. The full simulation model, with limits, contacts and
actuators, is :mod:`panelbot.mujoco.mjcf`'s MJCF. ``mujoco`` is an optional extra
(``pip install 'panelbot[mujoco]'``), imported through :mod:`panelbot.mujoco._compile` only
when a function here runs.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from numpy.typing import ArrayLike

from panelbot.exceptions import InputError, ModelError
from panelbot.model.urdf import parse_urdf
from panelbot.mujoco._compile import compile_xml, import_mujoco
from panelbot.physics import DEFAULT_GRAVITY

if TYPE_CHECKING:
    from panelbot.model.robot import Robot

#: Compiler attributes added to a URDF before MuJoCo imports it (see the module docstring).
URDF_COMPILER = {
    "angle": "radian",
    "fusestatic": "false",
    "discardvisual": "true",
    "inertiafromgeom": "false",
    "strippath": "true",
    "balanceinertia": "false",
}


def with_mujoco_extension(urdf_text: str, balanceinertia: bool = False) -> str:
    """Return URDF text with the ``<mujoco><compiler/></mujoco>`` element MuJoCo needs.

    An existing ``<mujoco>`` element is kept; its compiler attributes named in
    :data:`URDF_COMPILER` are overridden.

    Args:
        urdf_text: expanded URDF text.
        balanceinertia: let MuJoCo raise the principal moments of any tensor that violates the
            triangle inequality (changes the physics; off by default).

    Returns:
        URDF text (comments dropped) that ``mujoco.MjModel.from_xml_string`` compiles.
    """
    root = parse_urdf(urdf_text)
    extension = root.find("mujoco")
    if extension is None:
        extension = ET.Element("mujoco")
        root.insert(0, extension)
    compiler = extension.find("compiler")
    if compiler is None:
        compiler = ET.SubElement(extension, "compiler")
    compiler.attrib.update(URDF_COMPILER)
    compiler.set("balanceinertia", "true" if balanceinertia else "false")
    return ET.tostring(root, encoding="unicode")


def per_joint(value: ArrayLike | Mapping[str, float] | None, names: Sequence[str]) -> np.ndarray:
    """One value per joint of ``names``, e.g. an armature [kg or kg·m²].

    Args:
        value: a scalar, one value per name in ``names`` order, or a name -> value mapping
            (missing names get 0); None for zero.
        names: joint names, (n,).

    Returns:
        Shape (n,) (read-only when broadcast from a scalar).
    """
    if isinstance(value, Mapping):
        return np.array([float(value.get(name, 0.0)) for name in names])
    return np.broadcast_to(np.asarray(0.0 if value is None else value), (len(names),))


@dataclass(frozen=True)
class MujocoArm:
    """A compiled MuJoCo model with the q-column ↔ MuJoCo index map of its joints.

    Attributes:
        model: the ``mujoco.MjModel``.
        joint_names: names of the q columns, in the caller's order.
        qpos_index: MuJoCo ``qpos`` address of each column, (nv,).
        dof_index: MuJoCo dof address of each column, (nv,).
    """

    model: Any
    joint_names: tuple[str, ...]
    qpos_index: np.ndarray
    dof_index: np.ndarray

    @property
    def nv(self) -> int:
        """Number of joints (q columns)."""
        return len(self.joint_names)

    def new_data(self) -> Any:
        """Return a fresh ``mujoco.MjData`` of the model."""
        return import_mujoco().MjData(self.model)

    def set_state(self, data: Any, q: np.ndarray, qd: np.ndarray | None = None) -> None:
        """Write one state into ``data``.

        Args:
            data: a ``mujoco.MjData`` of this model.
            q: joint positions [m or rad], shape (nv,).
            qd: joint velocities [m/s or rad/s], shape (nv,); None for zero.
        """
        data.qpos[self.qpos_index] = q
        data.qvel[self.dof_index] = 0.0 if qd is None else qd

    def inverse_dynamics(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray) -> np.ndarray:
        """Joint efforts from MuJoCo's ``mj_inverse`` (``qfrc_inverse``), one state at a time.

        Args:
            q: joint positions [m or rad], shape (..., nv).
            qd: joint velocities [m/s or rad/s], shape (..., nv).
            qdd: joint accelerations [m/s² or rad/s²], shape (..., nv).

        Returns:
            Joint efforts [N or N·m], shape (..., nv), columns in :attr:`joint_names` order.
        """
        mujoco = import_mujoco()
        q, qd, qdd = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in (q, qd, qdd)))
        if q.shape[-1:] != (self.nv,):
            raise InputError(f"states must have {self.nv} columns, got shape {q.shape}")
        flat = [a.reshape(-1, self.nv) for a in (q, qd, qdd)]
        tau = np.empty_like(flat[0])
        data = self.new_data()
        for k in range(tau.shape[0]):  # MuJoCo evaluates one state per call
            self.set_state(data, flat[0][k], flat[1][k])
            data.qacc[self.dof_index] = flat[2][k]
            mujoco.mj_inverse(self.model, data)
            tau[k] = data.qfrc_inverse[self.dof_index]
        return tau.reshape(q.shape)


def arm_from_model(model: Any, joint_names: Sequence[str] | None = None) -> MujocoArm:
    """Index a compiled model's hinge and slide joints by name.

    Args:
        model: a ``mujoco.MjModel`` whose joints are all hinges or slides.
        joint_names: q-column order; None for MuJoCo's own joint order.

    Returns:
        The :class:`MujocoArm`.
    """
    mujoco = import_mujoco()
    allowed = (int(mujoco.mjtJoint.mjJNT_HINGE), int(mujoco.mjtJoint.mjJNT_SLIDE))
    names = [model.joint(j).name for j in range(model.njnt)]
    for j, name in enumerate(names):
        if int(model.jnt_type[j]) not in allowed:
            raise ModelError(f"joint {name!r}: only hinge and slide joints are supported")
    order = list(names) if joint_names is None else list(joint_names)
    if sorted(order) != sorted(names):
        raise ModelError(f"joint names {order} do not match MuJoCo's joints {names}")
    ids = [names.index(name) for name in order]
    return MujocoArm(
        model=model,
        joint_names=tuple(order),
        qpos_index=np.array([model.jnt_qposadr[j] for j in ids]),
        dof_index=np.array([model.jnt_dofadr[j] for j in ids]),
    )


def rigid_body_arm(
    model: Any,
    joint_names: Sequence[str] | None = None,
    armature: ArrayLike | Mapping[str, float] | None = None,
    gravity: Sequence[float] = DEFAULT_GRAVITY,
) -> MujocoArm:
    """Reduce a compiled model to rigid-body dynamics, in place, and index it.

    Args:
        model: a ``mujoco.MjModel`` (modified: passive terms and constraints removed).
        joint_names: q-column order; None for MuJoCo's joint order.
        armature: reflected rotor inertia [kg for slides, kg·m² for hinges]: a scalar, nv
            values in ``joint_names`` order or a name -> value mapping; None for zero.
        gravity: gravity in world axes [m/s²].

    Returns:
        The :class:`MujocoArm`.
    """
    mujoco = import_mujoco()
    arm = arm_from_model(model, joint_names)
    model.dof_armature[arm.dof_index] = per_joint(armature, arm.joint_names)
    model.dof_damping[:] = 0.0
    model.dof_frictionloss[:] = 0.0
    model.jnt_stiffness[:] = 0.0
    model.opt.gravity[:] = np.asarray(gravity, dtype=float)
    model.opt.disableflags |= int(mujoco.mjtDisableBit.mjDSBL_CONSTRAINT)
    return arm


def mujoco_arm(
    urdf_text: str,
    joint_names: Sequence[str] | None = None,
    armature: ArrayLike | Mapping[str, float] | None = None,
    gravity: Sequence[float] = DEFAULT_GRAVITY,
    balanceinertia: bool = False,
    source: str = "<string>",
) -> MujocoArm:
    """Compile URDF text with MuJoCo's own URDF importer into a rigid-body dynamics model.

    Args:
        urdf_text: expanded URDF text (e.g. ``robot.urdf_text``).
        joint_names: q-column order (e.g. ``robot.joint_names``); None for MuJoCo's order.
        armature: reflected rotor inertia [kg or kg·m²], see :func:`rigid_body_arm`.
        gravity: gravity in world axes [m/s²].
        balanceinertia: let MuJoCo repair triangle-inequality violations (changes physics).
        source: name used in messages.

    Returns:
        The :class:`MujocoArm`.

    Raises:
        ModelError: MuJoCo is missing, rejects the model or warns while compiling it.
    """
    model = compile_xml(with_mujoco_extension(urdf_text, balanceinertia), source=source)
    return rigid_body_arm(model, joint_names, armature, gravity)


def arm_for_robot(robot: Robot, gravity: Sequence[float] = DEFAULT_GRAVITY) -> MujocoArm:
    """Build the MuJoCo twin of a :class:`~panelbot.model.robot.Robot`.

    Same URDF text, joint order and armature.

    Args:
        robot: the project's robot.
        gravity: gravity in world axes [m/s²].

    Returns:
        The :class:`MujocoArm`, columns in ``robot.joint_names`` order.
    """
    return mujoco_arm(
        robot.urdf_text, robot.joint_names, robot.armature, gravity, source=robot.source
    )
