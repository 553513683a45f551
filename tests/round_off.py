"""Seeded relative round-off on the robot's FK and Jacobian, for determinism tests."""

import numpy as np

from panelbot.model.robot import Robot

#: Relative noise on every FK and Jacobian entry: a few ulps, what another BLAS or a
#: reordered sum produces.
NOISE = 1e-15


def perturb_kinematics(monkeypatch, seed: int, scale: float = NOISE) -> None:
    """Multiply every ``Robot.fk`` and ``Robot.jacobian`` entry by 1 + U(−scale, scale)."""
    fk, jacobian, rng = Robot.fk, Robot.jacobian, np.random.default_rng(seed)

    def noisy_fk(self, q, frame="tool0"):
        out = fk(self, q, frame)
        return out * (1 + scale * rng.uniform(-1, 1, out.shape))

    def noisy_jacobian(self, q, frame="tool0", reference="world"):
        out = jacobian(self, q, frame, reference)
        return out * (1 + scale * rng.uniform(-1, 1, out.shape))

    monkeypatch.setattr(Robot, "fk", noisy_fk)
    monkeypatch.setattr(Robot, "jacobian", noisy_jacobian)
