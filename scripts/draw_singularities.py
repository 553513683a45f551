# /// script
# requires-python = ">=3.11"
# dependencies = ["panelbot"]
# ///
"""Draw the bundled arm at each of its singular sets into docs/img/singular-*.png.

Runs the sweep (full rows), then draws one configuration per set value: the set's joint at
its value, the other joints at a fixed, readable pose, with the lost motion as the caption.
"""

import argparse
from pathlib import Path

import numpy as np

import panelbot
from panelbot.plots.arm import save_arm_picture
from panelbot.singularity.sets import sweep

#: Readable pose of the other joints [m, rad, rad, rad, rad, rad].
POSE = np.array([0.3, 0.5, 0.9, -0.6, 0.8, 0.3])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--out", default="docs/img", help="output folder")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    robot = panelbot.load_robot()
    result = sweep(robot, rows="full", samples=500, seed=args.seed)
    for s in result.sets:
        q = POSE.copy()
        for k, v in s.joints.items():
            q[k] = v
        label = "_".join(
            f"q{k + 1}-{'pi' if np.isclose(v, np.pi) else f'{v:g}'}" for k, v in s.joints.items()
        )
        title = ", ".join(f"q{k + 1} = {v:.4g} rad" for k, v in s.joints.items())
        limits = "" if s.within_limits else " (outside the joint limits)"
        path = Path(args.out) / f"singular-{label}.png"
        save_arm_picture(robot, q, path, title=f"singular: {title}{limits}", caption=s.lost_motion)
        print(path)


if __name__ == "__main__":
    main()
