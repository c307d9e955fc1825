"""The project's error contract.

Every error a user can cause (a bad file, a bad argument, a task the
features cannot constrain) is a :class:`VgnavError`. It carries the
*source* (a file path or an argument name) and a one-line *message*; its
``str`` is ``"source: message"``. The command line prints that one line on
stderr and exits with status 2; library callers catch ``VgnavError``.
"""

from __future__ import annotations

import reprlib
from typing import Any

__all__ = [
    "VgnavError",
    "ConfigError",
    "MapError",
    "ArgumentError",
    "UnderconstrainedTaskError",
    "brief",
    "clip",
]

_brief = reprlib.Repr()
_brief.maxstring, _brief.maxother, _brief.maxlist, _brief.maxdict, _brief.maxlevel = 60, 60, 6, 6, 3
_brief.maxtuple = _brief.maxset = 6


def brief(value: Any) -> str:
    """``repr(value)`` cut short (about 60 characters a string, 6 items a list, 3 levels deep), for error
    messages that quote what a file holds: a message stays one short line whatever the file held."""
    return _brief.repr(value)


def clip(text: str, n: int = 80) -> str:
    """``text`` cut to ``n`` characters (``...`` at the end when cut)."""
    text = str(text)
    return text if len(text) <= n else text[: n - 3] + "..."


class VgnavError(Exception):
    """Base class of every error vgnav raises on purpose.

    Parameters
    ----------
    message:
        What is wrong, in one line.
    source:
        The file or argument at fault (``None`` when there is none, as for
        a task built in Python).
    """

    def __init__(self, message: str, source: str | None = None):
        message = clip(" ".join(str(message).split()), 400)  # always one line, and a short one
        super().__init__(message)
        self.message = message
        self.source = None if source is None else str(source)

    def __str__(self) -> str:
        return f"{self.source}: {self.message}" if self.source else self.message


class ConfigError(VgnavError):
    """A robot configuration file (or value) that is missing, unreadable or invalid."""


class MapError(VgnavError):
    """A floor plan that is unreadable or geometrically invalid."""


class ArgumentError(VgnavError):
    """A command-line argument that is malformed or out of range."""


class UnderconstrainedTaskError(VgnavError):
    """A servo task whose features cannot constrain the requested degrees of freedom."""
