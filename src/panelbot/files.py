"""Reading user files and writing outputs atomically: the one place every layer may use.

A user-supplied file that cannot be read is one :class:`~panelbot.exceptions.PanelbotError`
line naming it. Outputs are written to a temporary file in the destination folder and renamed
(``os.replace``), so an interrupted or failed run never leaves a half-written file.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import IO

from panelbot.exceptions import InputError, PanelbotError


def read_text_file(path: str | os.PathLike[str], error: type[PanelbotError] = InputError) -> str:
    """Read a user-supplied text file, turning every failure into one line naming it.

    Args:
        path: the file.
        error: the exception class to raise (``InputError`` for data, ``ModelError`` for
            robot descriptions).

    Returns:
        The file's text (UTF-8).
    """
    path = Path(path)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise error(f"{path}: no such file") from None
    except IsADirectoryError:
        raise error(f"{path}: is a folder, not a file") from None
    except (OSError, UnicodeDecodeError) as problem:
        raise error(f"{path}: cannot read: {problem}") from None


def _give_default_permissions(path: str) -> None:
    # mkstemp creates files readable by their owner only; an output file should get the
    # permissions a plain open() would give it (0666 less the umask).
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(path, 0o666 & ~umask)


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike[str], mode: str = "w") -> Iterator[IO]:
    """Open a temporary file beside ``path`` and rename it onto ``path`` on success.

    Args:
        path: final destination; its folder must exist.
        mode: ``"w"`` for text or ``"wb"`` for bytes.

    Yields:
        The open temporary file. On an exception it is deleted and ``path`` is untouched.
    """
    with _atomic_path(Path(path)) as temporary, open(temporary, mode) as stream:
        yield stream


def atomic_path(path: str | os.PathLike[str]) -> contextlib.AbstractContextManager[Path]:
    """Give a temporary path beside ``path`` (same suffix) for writers that need a name.

    Matplotlib's ``savefig`` picks the format from the file name, so it gets a
    temporary *path* with the same suffix; the file is renamed onto ``path`` on success.

    Args:
        path: final destination; its folder must exist.

    Returns:
        A context manager yielding the temporary path.
    """
    return _atomic_path(Path(path))


@contextlib.contextmanager
def _atomic_path(destination: Path) -> Iterator[Path]:
    folder = destination.parent if str(destination.parent) else Path(".")
    if not folder.is_dir():
        raise PanelbotError(f"{destination}: output folder {folder} does not exist")
    handle, temporary = tempfile.mkstemp(
        prefix=f".{destination.stem}.", suffix=destination.suffix, dir=folder
    )
    os.close(handle)
    try:
        yield Path(temporary)
        _give_default_permissions(temporary)
        os.replace(temporary, destination)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(temporary)
        raise
