# /// script
# requires-python = ">=3.11"
# dependencies = ["panelbot[mujoco]"]
# ///
"""Replay a trajectory's inverse-dynamics torques open loop in MuJoCo; plot plan vs simulation.

The torques come from robot.rnea, as in panelbot-torques (issue 7); see panelbot.mujoco.replay.

Example:
    python scripts/replay_mujoco.py examples/quintic.csv --out out/replay.png
    python scripts/replay_mujoco.py examples/quintic.csv --torque-scale 1.05 --out out/bad.png
"""

from __future__ import annotations

import argparse
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from panelbot import load_robot  # noqa: E402
from panelbot.cli._common import run_cli
from panelbot.files import atomic_path  # noqa: E402
from panelbot.mujoco.replay import DEFAULT_SUBSTEPS, planned_trajectory, replay_robot  # noqa: E402


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument("trajectory", help="CSV: t [s], q1..qN [m or rad] (qd, qdd optional)")
    parser.add_argument("--out", default="replay.png", help="plot file (default replay.png)")
    parser.add_argument("--payload", type=float, default=0.0, help="mass at tool0 [kg]")
    parser.add_argument("--torque-scale", type=float, default=1.0, help="factor on the torques")
    parser.add_argument("--substeps", type=int, default=DEFAULT_SUBSTEPS, help="steps/sample")
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)

    def body() -> int:
        robot = load_robot(payload=args.payload)
        t, q, qd, qdd = planned_trajectory(robot, args.trajectory)
        result = replay_robot(
            robot, t, q, qd, qdd, torque_scale=args.torque_scale, substeps=args.substeps
        )
        figure, axes = plt.subplots(robot.nv, 2, figsize=(11, 2.0 * robot.nv), sharex=True)
        for i, name in enumerate(robot.joint_names):
            unit = "m" if robot.joint_types[i] == "prismatic" else "rad"
            axes[i, 0].plot(t, result.q_planned[:, i], label="planned")
            axes[i, 0].plot(t, result.q_simulated[:, i], "--", label="MuJoCo, open loop")
            axes[i, 0].set_ylabel(f"{name} [{unit}]")
            axes[i, 1].semilogy(t, abs(result.error[:, i]) + 1e-16)
            axes[i, 1].set_ylabel(f"|error| [{unit}]")
        axes[0, 0].legend(loc="best")
        axes[-1, 0].set_xlabel("t [s]")
        axes[-1, 1].set_xlabel("t [s]")
        figure.suptitle(f"{args.trajectory}: torques x {args.torque_scale:g}")
        figure.tight_layout()
        with atomic_path(args.out) as temporary:
            figure.savefig(temporary)
        for name, error in zip(robot.joint_names, result.max_error(), strict=True):
            print(f"{name}: max |q_sim - q_plan| = {error:.3g}")
        print(f"wrote {args.out}")
        return 0

    return run_cli("replay_mujoco", body)


if __name__ == "__main__":
    sys.exit(main())
