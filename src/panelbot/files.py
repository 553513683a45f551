"""Reading user files and writing outputs atomically: the one place every layer may use.

A user-supplied file that cannot be read is one :class:`~panelbot.exceptions.PanelbotError`
line naming it. Outputs are written to a temporary file in the destination folder and renamed
(``os.replace``), so an interrupted or failed run never leaves a half-written file; before
that, :func:`check_output_path` refuses an output that could not be written (format, folder)
or would overwrite an input, before the command does any work.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path
from typing import IO

from panelbot.exceptions import InputError, PanelbotError

#: Figure files panelbot writes (matplotlib's Agg, SVG and PDF writers), chosen by suffix.
FIGURE_FORMATS = (".png", ".svg", ".pdf")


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
    folder = destination.parent  # Path('x').parent is Path('.')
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


def check_output_path(
    path: str | os.PathLike[str],
    option: str,
    formats: Sequence[str] | None = None,
    inputs: Mapping[str, str | os.PathLike[str] | None] | None = None,
) -> None:
    """Refuse, before any work, an output that could not be written or would destroy an input.

    Commands call this for every output they were asked for before reading or computing
    anything, so a wrong name costs no time and leaves nothing behind (the writer, e.g.
    matplotlib's ``savefig``, would otherwise fail only at the end, with a traceback).

    Args:
        path: the output file as the user gave it.
        option: the option that named it (``"--plot"``), the prefix of the message.
        formats: accepted suffixes, lower case with the dot (``(".png", ".svg")``), for
            writers that choose the format from the name; None accepts any name.
        inputs: what the command reads, as description -> path (``{"trajectory": ...}``);
            None entries (inputs not given) are skipped.

    Raises:
        InputError: a suffix not in ``formats``, a missing folder, a folder in the file's
            place, or the same file as one of ``inputs``; one line naming the option.
    """
    target = Path(path)
    if formats is not None and target.suffix.lower() not in formats:
        raise InputError(f"{option} {path}: format must be one of {', '.join(formats)}")
    folder = target.parent  # Path('x').parent is Path('.')
    if not folder.is_dir():
        raise InputError(f"{option} {path}: folder {folder} does not exist")
    if target.is_dir():
        raise InputError(f"{option} {path}: is a folder, not a file")
    for what, source in (inputs or {}).items():
        if source is not None and target.resolve() == Path(source).resolve():
            raise InputError(f"{option} {path}: would overwrite the input {what}")
