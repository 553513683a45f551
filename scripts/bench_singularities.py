# /// script
# requires-python = ">=3.11"
# dependencies = ["panelbot"]
# ///
"""Time det J and σmin on 1e6 random configurations against a Pinocchio + numpy.svd loop.

The Pinocchio loop (computeFrameJacobian + numpy.linalg.svd per sample) is timed on a
subsample and extrapolated per sample to the full count; the output says so.
"""

import argparse
import datetime
import platform
import time

import numpy as np
import pinocchio as pin

import panelbot
from panelbot.singularity.along import measures_along, sampling_box
from panelbot.singularity.measures import det, sigma_min


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--loop-samples", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    robot = panelbot.load_robot()
    q = np.random.default_rng(args.seed).uniform(
        *sampling_box(robot), size=(args.samples, robot.nv)
    )
    start = time.perf_counter()
    jac = robot.jacobian(q)
    t_jac = time.perf_counter() - start
    start = time.perf_counter()
    d, s = det(jac), sigma_min(jac)
    t_measures = time.perf_counter() - start
    del jac  # the blocked path below never holds all Jacobians at once
    start = time.perf_counter()
    d_blocked, s_blocked = measures_along(robot, q)
    t_blocked = time.perf_counter() - start
    assert np.array_equal(d_blocked, d) and np.allclose(s_blocked, s, atol=1e-13)
    model = pin.buildModelFromXML(robot.urdf_text)
    data, fid = model.createData(), model.getFrameId("tool0")
    sub = q[: args.loop_samples]
    start = time.perf_counter()
    loop_sigma = np.empty(len(sub))
    for i, qi in enumerate(sub):
        j = pin.computeFrameJacobian(model, data, qi, fid, pin.LOCAL_WORLD_ALIGNED)
        loop_sigma[i] = np.linalg.svd(j, compute_uv=False)[-1]
    t_loop = (time.perf_counter() - start) / len(sub) * args.samples
    assert np.allclose(loop_sigma, s[: len(sub)], atol=1e-10)
    n = f"{args.samples:.0e}"
    print(
        f"{datetime.date.today()} {platform.processor() or platform.machine()}, "
        f"Python {platform.python_version()}"
    )
    print(f"panelbot batched Jacobian, {n} samples: {t_jac:.2f} s")
    print(
        f"det J + σmin on those Jacobians: {t_measures:.2f} s "
        f"(|det| range {np.abs(d).min():.2g}..{np.abs(d).max():.2g} m²)"
    )
    print(f"Jacobian + det + σmin: {t_jac + t_measures:.2f} s")
    print(f"the same in blocks (singularity_along.measures_along): {t_blocked:.2f} s")
    print(
        f"Pinocchio computeFrameJacobian + numpy.linalg.svd loop: {t_loop:.1f} s for {n} "
        f"(timed on {len(sub)} samples, extrapolated per sample)"
    )
    print(f"ratio loop / batched (Jacobian + measures): {t_loop / (t_jac + t_measures):.1f}x")
    print(f"ratio loop / blocked: {t_loop / t_blocked:.1f}x")


if __name__ == "__main__":
    main()
