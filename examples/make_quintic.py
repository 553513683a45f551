"""Write examples/quintic.csv: an interim rest-to-rest quintic move of the bundled arm.

Every joint moves from ``Q_START`` to ``Q_END`` along the blend 10τ³ − 15τ⁴ + 6τ⁵ in
``DURATION`` seconds, sampled at ``RATE`` Hz, positions only (the CLI derives q̇ and q̈).
The targets stay inside the URDF position limits and the peak rates (1.875·Δq/T) inside
its velocity limits; see examples/README.md. Run: ``python examples/make_quintic.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

from panelbot.trajectory.derivatives import quintic

DURATION = 3.0  # [s]
RATE = 200.0  # [Hz]
# joint1 [m], joints 2-6 [rad]: lift 7 cm, swing the arm and turn the wrist.
Q_START = np.array([0.20, -0.60, 1.20, 0.0, 0.40, 0.0])
Q_END = np.array([0.27, 0.60, 0.40, 1.20, 1.20, 1.50])


def quintic_example() -> tuple[np.ndarray, np.ndarray]:
    """Return ``(t [s], q [m or rad] (n, 6))`` of the example move."""
    t = np.linspace(0.0, DURATION, int(round(DURATION * RATE)) + 1)
    q, _, _ = quintic(t, 0.0, DURATION, Q_START, Q_END)
    return t, q


def main(argv: list[str] | None = None) -> int:
    """Write the CSV to the path given (default examples/quintic.csv)."""
    args = sys.argv[1:] if argv is None else argv
    path = Path(args[0]) if args else Path(__file__).with_name("quintic.csv")
    t, q = quintic_example()
    header = "t," + ",".join(f"q{i + 1}" for i in range(q.shape[1]))
    np.savetxt(
        path, np.column_stack([t, q]), delimiter=",", header=header, comments="", fmt="%.10g"
    )
    print(f"wrote {path} ({t.size} samples, {DURATION:g} s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
