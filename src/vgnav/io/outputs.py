"""Output files that appear whole or not at all.

The error contract says nothing is written on failure: every output goes
to a temporary file beside its destination and is renamed into place only
when the block that writes it finishes without an exception.
"""

from __future__ import annotations

import os
import tempfile
from contextlib import contextmanager
from pathlib import Path

from vgnav.errors import ArgumentError

__all__ = ["atomic_output"]


@contextmanager
def atomic_output(path: str | Path, argument: str | None = None):
    """Yield a temporary path to write; on success it replaces ``path`` atomically.

    On any exception the temporary file is removed and ``path`` is left as
    it was. A directory that does not exist is an :class:`ArgumentError`
    naming ``argument`` (or the path).
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ArgumentError(f"folder {str(folder)!r} does not exist", argument or str(path))
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=folder)
    os.close(fd)
    try:
        yield Path(tmp)
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
