"""Exceptions raised by panelbot.

Every error a user can cause (a bad file, a bad argument) is a :class:`PanelbotError`,
so command-line tools can print it as one line and exit with status 2.
"""


class PanelbotError(Exception):
    """Base class of every error panelbot raises on purpose."""


class ModelError(PanelbotError):
    """A robot description cannot be read, expanded or modelled."""


class InputError(PanelbotError):
    """A user-supplied file or argument is malformed (exit status 2 in the CLIs)."""


def one_line(error: BaseException) -> str:
    """An exception's message with its white space folded to one line (its type if empty).

    For wrapping the errors of other libraries (xacro, parsers) into one-line messages.
    """
    return " ".join(str(error).split()) or type(error).__name__
