"""Shared command-line plumbing: one-line errors, exit codes, model options.

Every console script follows the same contract: ``main(argv=None) -> int``; a
:class:`~panelbot.exceptions.PanelbotError` becomes one line on stderr and exit
status 2; outputs go through :mod:`panelbot.files` (atomic writes).
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable

from panelbot.exceptions import InputError, PanelbotError

EXIT_OK = 0
EXIT_CHECK_FAILED = 1
EXIT_USAGE = 2


def new_parser(prog: str, description: str | None, epilog: str) -> argparse.ArgumentParser:
    """Return an empty argument parser laid out like every panelbot CLI's.

    Args:
        prog: program name, e.g. ``"panelbot-torques"``.
        description: the CLI module's docstring.
        epilog: usage examples; it and the description are printed as written.

    Returns:
        The parser, without arguments yet.
    """
    return argparse.ArgumentParser(
        prog=prog,
        description=description,
        epilog=epilog,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )


def run_cli(prog: str, body: Callable[[], int]) -> int:
    """Run a CLI body, turning user errors into one line and exit status 2.

    Args:
        prog: program name used as the prefix of the error line.
        body: callable doing the work and returning the exit status.

    Returns:
        The body's exit status, or 2 after a :class:`PanelbotError`.
    """
    try:
        return body()
    except PanelbotError as error:
        print(f"{prog}: error: {error}", file=sys.stderr)
        return EXIT_USAGE
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130


def parse_xacro_args(pairs: list[str]) -> dict[str, str]:
    """Turn ``NAME=VALUE`` strings into a mapping, rejecting malformed ones."""
    mapping = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name:
            raise InputError(f"--arg {pair!r}: expected NAME=VALUE")
        mapping[name] = value
    return mapping


def add_model_arguments(parser, example: str = "payload=0.2") -> None:
    """Add ``--model PATH`` and repeatable ``--arg NAME=VALUE`` (xacro arguments) to a parser.

    Args:
        parser: an ``argparse.ArgumentParser``.
        example: an example xacro argument for the help text (masses in kg).
    """
    parser.add_argument("--model", help="URDF or xacro file (default: the bundled arm)")
    parser.add_argument(
        "--arg",
        action="append",
        default=[],
        metavar="NAME=VALUE",
        help=f"xacro argument, e.g. {example} (kg); repeatable",
    )
