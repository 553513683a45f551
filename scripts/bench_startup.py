# /// script
# requires-python = ">=3.11"
# dependencies = ["panelbot"]
# ///
"""Small-job latency of ``panelbot-torques`` against yardsticks (issue 10).

Times whole processes, start-up included, in pairs: the job (A) and its yardstick (B) run in
turn, A B A B ..., and each pair gives one ratio A/B, so a drift of the machine's speed
during the run moves both sides of a pair alike. Cases:

* ``--out``: ``panelbot-torques TRAJECTORY --out x.csv`` against ``python -c "import numpy"``;
  target ratio at most 3;
* ``--plot``: the same with ``--plot x.png`` against a one-axes matplotlib figure saved to
  PNG (:data:`ONE_AXES`); target ratio at most 2.

Both sides use the same Python (this one, or ``--python``); outputs go to a temporary
folder. Compiled bytecode is cached as in a normal install, in a private folder
(``PYTHONPYCACHEPREFIX``, filled by the warm-up; the repository is not written);
``--no-bytecode-cache`` makes every run compile panelbot's sources instead
(``PYTHONDONTWRITEBYTECODE=1``, as on a read-only checkout). It prints the machine, the load
average before and after, and one table of medians (wall seconds) and of the median pair
ratio with its spread.

Usage: ``python scripts/bench_startup.py [--runs N] [--warmup W] [--trajectory CSV]
[--no-bytecode-cache]``.
"""

from __future__ import annotations

import argparse
import datetime
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from _machine import cpu_model  # scripts/ is on sys.path when a script runs

ROOT = Path(__file__).resolve().parent.parent
#: The ``--plot`` yardstick: one axes, three points, saved to PNG (no pyplot, Agg).
ONE_AXES = """\
import sys
import matplotlib
matplotlib.use("Agg")
from matplotlib.figure import Figure
fig = Figure()
ax = fig.subplots()
ax.plot([0, 1, 2], [0, 1, 0])
fig.savefig(sys.argv[1])
"""
TARGETS = {"--out": 3.0, "--plot": 2.0}  # largest median ratio A/B, from the issue


def torques_command(python: str) -> list[str]:
    """The console script next to ``python``, or ``python -m panelbot.cli.torques``."""
    script = Path(python).parent / "panelbot-torques"
    return [str(script)] if script.exists() else [python, "-m", "panelbot.cli.torques"]


def wall(command: list[str], env: dict[str, str]) -> float:
    """Run ``command`` to its end; return its wall time [s]. Exit on a failure."""
    start = time.perf_counter()
    done = subprocess.run(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        error = done.stderr.decode()
        raise SystemExit(f"failed ({done.returncode}): {' '.join(command)}\n{error}")
    return elapsed


def paired(job: list[str], yardstick: list[str], runs: int, warmup: int, env: dict[str, str]):
    """Wall times of A and B run in turn; return ``(a_times, b_times, ratios)``."""
    for _ in range(warmup):  # fills the OS file cache and the bytecode cache
        wall(job, env), wall(yardstick, env)
    a_times, b_times = [], []
    for _ in range(runs):
        a_times.append(wall(job, env))
        b_times.append(wall(yardstick, env))
    return a_times, b_times, [a / b for a, b in zip(a_times, b_times, strict=True)]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--runs", type=int, default=7, help="pairs per case (default 7)")
    parser.add_argument("--warmup", type=int, default=1, help="untimed pairs first (default 1)")
    parser.add_argument(
        "--trajectory",
        default=str(ROOT / "examples" / "wiring.csv"),
        help="trajectory CSV (default: examples/wiring.csv, 1,586 samples)",
    )
    parser.add_argument("--python", default=sys.executable, help="interpreter of both sides")
    parser.add_argument("--case", choices=sorted(TARGETS), action="append", help="default: all")
    parser.add_argument(
        "--no-bytecode-cache",
        action="store_true",
        help="compile the sources on every run (PYTHONDONTWRITEBYTECODE=1)",
    )
    args = parser.parse_args()
    job = torques_command(args.python)
    print(
        f"{datetime.datetime.now(datetime.UTC):%Y-%m-%d %H:%M} UTC; {cpu_model()}, "
        f"{os.cpu_count()} CPUs; Python {platform.python_version()}; {' '.join(job)}"
    )
    print(f"load average before: {os.getloadavg()[0]:.2f}")
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        env = dict(os.environ)
        if args.no_bytecode_cache:
            env["PYTHONDONTWRITEBYTECODE"] = "1"
            env.pop("PYTHONPYCACHEPREFIX", None)
        else:
            env.pop("PYTHONDONTWRITEBYTECODE", None)
            env["PYTHONPYCACHEPREFIX"] = str(Path(folder) / "pycache")
        one_axes = Path(folder) / "one_axes.py"
        one_axes.write_text(ONE_AXES)
        yardsticks = {
            "--out": [args.python, "-c", "import numpy"],
            "--plot": [args.python, str(one_axes), str(Path(folder) / "one.png")],
        }
        for case in args.case or list(TARGETS):
            options = ["--out", str(Path(folder) / "x.csv")]
            if case == "--plot":
                options += ["--plot", str(Path(folder) / "x.png")]
            a, b, ratios = paired(
                [*job, args.trajectory, *options], yardsticks[case], args.runs, args.warmup, env
            )
            rows.append((case, a, b, ratios))
    cache = "none" if args.no_bytecode_cache else "cached (private prefix)"
    print(f"load average after: {os.getloadavg()[0]:.2f}; bytecode {cache}")
    print(f"medians of {args.runs} pairs after {args.warmup} warm-up pair(s)\n")
    print("| case | job [s] | yardstick [s] | ratio (min–max) | target | met |")
    print("|---|---:|---:|---:|---:|---|")
    for case, a, b, ratios in rows:
        ratio = statistics.median(ratios)
        print(
            f"| {case} | {statistics.median(a):.3f} | {statistics.median(b):.3f} | "
            f"{ratio:.2f} ({min(ratios):.2f}–{max(ratios):.2f}) | ≤ {TARGETS[case]:g} | "
            f"{'yes' if ratio <= TARGETS[case] else 'NO'} |"
        )


if __name__ == "__main__":
    main()
