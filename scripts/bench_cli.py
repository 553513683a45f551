# /// script
# requires-python = ">=3.11"
# dependencies = ["panelbot"]
# ///
"""Benchmark ``panelbot-torques`` against a numpy-only read + write of the same data.

One run: writes an N-sample position-only CSV of the bundled arm (default 1,000,000
samples, a smooth move inside the joint limits), then times, each in a fresh process
(wall time and peak RSS):

* baseline A: ``np.loadtxt`` + ``np.savetxt`` (``%.12g``) of t and six columns;
* baseline B: ``np.loadtxt`` + panelbot's block writer
  (:mod:`panelbot.trajectory._csv_write`), in one
  process (B1) and as the CLI runs it (rows split over the CPUs, B);
* the CLI: read, validate, derive q̇/q̈, RNEA, motor check, table, write ``t,tau1..tau6``;
  with and without the singular-configuration count.

It prints the CPU model, the load average before and after, and one table.

Usage: ``python scripts/bench_cli.py [--samples N] [--repeat R]``.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from _machine import cpu_model  # scripts/ is on sys.path when a script runs
from panelbot.trajectory._csv_write import write_columns

BASELINE_A = """
import sys, numpy as np
data = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
np.savetxt(sys.argv[2], data, delimiter=",", fmt="%.12g", header="t,tau1,tau2,tau3,tau4,tau5,tau6",
           comments="")
"""
BASELINE_B = """
import sys, numpy as np
from panelbot.trajectory._csv_write import write_columns
data = np.loadtxt(sys.argv[1], delimiter=",", skiprows=1)
with open(sys.argv[2], "w") as stream:
    write_columns(stream, ["t"] + [f"tau{i}" for i in range(1, 7)], [data], workers=WORKERS)
"""


def make_input(path: Path, samples: int) -> None:
    duration = samples / 1000.0  # 1 kHz
    t = np.linspace(0.0, duration, samples)
    phase = 2 * np.pi * t / 20.0  # a 20 s period: rates well inside the limits
    centre = np.array([0.3, 0.0, 1.0, 0.0, 1.0, 0.0])
    amplitude = np.array([0.05, 0.8, 0.5, 1.0, 0.5, 1.0])
    q = centre + amplitude * np.sin(phase[:, None] * np.arange(1, 7) / 3)
    with path.open("w") as stream:
        write_columns(stream, ["t"] + [f"q{i}" for i in range(1, 7)], [t, q])


def timed(command: list[str]) -> tuple[float, float]:
    start = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    _, status, usage = os.wait4(process.pid, 0)
    elapsed = time.perf_counter() - start
    if status != 0:
        raise SystemExit(f"failed: {' '.join(command)}\n{process.stderr.read().decode()}")
    return elapsed, usage.ru_maxrss / 1024.0  # Linux: kB -> MB


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3, help="best of R runs")
    args = parser.parse_args(argv)
    python = sys.executable
    with tempfile.TemporaryDirectory() as folder:
        source = Path(folder) / "traj.csv"
        out = Path(folder) / "tau.csv"
        make_input(source, args.samples)
        size = source.stat().st_size / 1e6
        one, auto = BASELINE_B.replace("WORKERS", "1"), BASELINE_B.replace("WORKERS", "None")
        cases = {
            "baseline A: loadtxt + savetxt": [python, "-c", BASELINE_A, source, out],
            "baseline B1: loadtxt + block writer, 1 process": [python, "-c", one, source, out],
            "baseline B: loadtxt + block writer": [python, "-c", auto, source, out],
            "panelbot-torques": [python, "-m", "panelbot.cli.torques", source, "--out", out],
            "panelbot-torques --singular-tol 0": [
                python, "-m", "panelbot.cli.torques", source, "--out", out, "--singular-tol", "0"
            ],
        }  # fmt: skip
        load_before = os.getloadavg()
        results = {}
        for name, command in cases.items():
            runs = [timed([str(part) for part in command]) for _ in range(args.repeat)]
            results[name] = (min(r[0] for r in runs), max(r[1] for r in runs))
    print(
        f"{cpu_model()}, {os.cpu_count()} CPUs, Python {platform.python_version()}, "
        f"numpy {np.__version__}, {time.strftime('%Y-%m-%d %H:%M')}; load average "
        f"{load_before[0]:.2f} before, {os.getloadavg()[0]:.2f} after"
    )
    print(f"input: {args.samples} samples x 7 columns, {size:.0f} MB; best of {args.repeat}")
    a = results["baseline A: loadtxt + savetxt"][0]
    b = results["baseline B: loadtxt + block writer"][0]
    print("| case | wall [s] | peak RSS [MB] | / baseline A | / baseline B |")
    print("|---|---:|---:|---:|---:|")
    for name, (seconds, rss) in results.items():
        print(f"| {name} | {seconds:.2f} | {rss:.0f} | {seconds / a:.2f} | {seconds / b:.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
