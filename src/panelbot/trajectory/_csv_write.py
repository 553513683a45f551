"""Write columns of numbers as CSV, fast: ``%``-formatting on blocks of rows, in processes.

Formatting floats is the cost (≈ 0.2 µs per number at ``%.12g`` in CPython; ``np.savetxt``
takes about twice as long), and it holds the GIL, so threads do not help. Large tables are
therefore split by rows over up to :data:`MAX_WORKERS` processes where ``os.fork`` exists
(Linux, macOS) and no other Python thread runs (a forked child would inherit any lock such a
thread holds): each forked helper formats its rows into a temporary file while this process
formats the first rows and writes them, then appends the helpers' files in order. The bytes
written are the same for any number of workers (tested); a helper that fails makes the write
raise :class:`OSError`, and every helper is waited for (no zombies) whatever fails.
"""

from __future__ import annotations

import os
import shutil
import sys
import tempfile
import threading
import warnings
from collections.abc import Iterator, Sequence
from pathlib import Path
from typing import IO

import numpy as np

#: Significant digits written: relative rounding 5e-13, far below any model uncertainty.
OUTPUT_FORMAT = "%.12g"
#: Rows formatted per ``%`` call (a table block of this many rows stays in cache).
BLOCK_ROWS = 8192
#: Tables with fewer rows are written by this process alone.
PARALLEL_MIN_ROWS = 200_000
#: At most this many processes format one table.
MAX_WORKERS = 4


def _can_fork() -> bool:
    """Tell whether helpers may be forked: ``os.fork`` exists and no other Python thread runs."""
    return hasattr(os, "fork") and threading.active_count() == 1


def default_workers(rows: int) -> int:
    """Processes used for a table of ``rows`` rows: 1, or up to the CPUs this process may use."""
    if rows < PARALLEL_MIN_ROWS or not _can_fork():
        return 1
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return max(1, min(MAX_WORKERS, cpus or 1))


def write_columns(
    destination: str | Path | IO[str],
    names: Sequence[str],
    columns: Sequence[np.ndarray],
    fmt: str = OUTPUT_FORMAT,
    workers: int | None = None,
) -> None:
    """Write equal-length columns as CSV with a header.

    Args:
        destination: an open text stream, or ``"-"`` for stdout.
        names: header names, one per column.
        columns: arrays of shape (n,) or (n, k) (k header names each), in SI units; any
            memory layout.
        fmt: printf format of one number.
        workers: processes that format rows; None for :func:`default_workers`. One process
            writes whenever forking is unsafe (see the module docstring).

    Raises:
        ValueError: names and columns do not match, or columns differ in length.
        OSError: writing failed, or a helper process did.
    """
    if isinstance(destination, str | Path):
        if str(destination) != "-":
            raise TypeError("write_columns takes an open stream or '-'")
        destination = sys.stdout
    arrays = [np.asarray(c, dtype=float) for c in columns]
    parts = [a.reshape(a.shape[0], int(np.prod(a.shape[1:]))) for a in arrays]
    width = sum(part.shape[1] for part in parts)
    if width != len(names):
        raise ValueError(f"{len(names)} names for {width} columns")
    n = parts[0].shape[0] if parts else 0
    if any(part.shape[0] != n for part in parts):
        raise ValueError("columns of different lengths")
    destination.write(",".join(names) + "\n")
    row_format = ",".join([fmt] * width) + "\n"
    workers = default_workers(n) if workers is None else max(1, int(workers))
    if workers == 1 or not _can_fork():
        for text in _formatted(parts, 0, n, row_format, width):
            destination.write(text)
        return
    blocks = -(-n // BLOCK_ROWS)
    bounds = [min(n, BLOCK_ROWS * (blocks * k // workers)) for k in range(workers + 1)]
    helpers = []
    try:
        for k in range(1, workers):
            helpers.append(_spawn(parts, bounds[k], bounds[k + 1], row_format, width))
        for text in _formatted(parts, 0, bounds[1], row_format, width):
            destination.write(text)
        for pid, spill in helpers:
            _wait(pid)
            spill.seek(0)
            shutil.copyfileobj(spill, destination, 1 << 22)
    finally:
        for pid, spill in helpers:
            spill.close()
            _wait(pid, check=False)


def _formatted(
    parts: Sequence[np.ndarray], start: int, stop: int, row_format: str, width: int
) -> Iterator[str]:
    """The CSV text of rows ``start:stop``, one block of rows at a time."""
    chunk = np.empty((min(BLOCK_ROWS, max(stop - start, 0)), width))  # reused: no page faults
    for begin in range(start, stop, BLOCK_ROWS):
        rows = min(BLOCK_ROWS, stop - begin)
        column = 0
        for part in parts:
            chunk[:rows, column : column + part.shape[1]] = part[begin : begin + rows]
            column += part.shape[1]
        yield (row_format * rows) % tuple(chunk[:rows].ravel().tolist())


def _spawn(
    parts: Sequence[np.ndarray], start: int, stop: int, row_format: str, width: int
) -> tuple[int, IO[str]]:
    """Fork a helper that formats rows ``start:stop`` into a temporary file; (pid, file)."""
    # Text mode without newline translation: the helper's bytes are exactly what it formats.
    spill = tempfile.TemporaryFile("w+", encoding="utf-8", newline="")
    try:
        with warnings.catch_warnings():
            # 3.12+ warns of a "multi-threaded fork" when a native library (e.g. OpenBLAS)
            # keeps a thread pool; the helper runs no such library, only copies and formats.
            warnings.simplefilter("ignore", DeprecationWarning)
            pid = os.fork()
    except BaseException:
        spill.close()
        raise
    if pid == 0:  # the helper: format, write, and leave without running any cleanup
        status = 1
        try:
            for text in _formatted(parts, start, stop, row_format, width):
                spill.write(text)
            spill.flush()
            status = 0
        finally:
            os._exit(status)
    return pid, spill


def _wait(pid: int, check: bool = True) -> None:
    """Reap helper ``pid``; with ``check``, raise :class:`OSError` if it failed."""
    try:
        _, status = os.waitpid(pid, 0)
    except ChildProcessError:  # already reaped
        return
    if check and status != 0:
        raise OSError(f"CSV writer helper process {pid} failed (status {status})")
