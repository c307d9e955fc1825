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
    source = argument or str(path)
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ArgumentError(f"folder {str(folder)!r} does not exist", source)
    if path.is_dir():
        raise ArgumentError(f"{str(path)!r} is a folder, not a file name", source)
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=path.suffix, dir=folder)
    except OSError as err:
        raise ArgumentError(f"cannot write in {str(folder)!r}: {err.strerror or err}", source) from None
    os.close(fd)
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)  # mkstemp makes it private; give it the mode a plain open() would
    try:
        yield Path(tmp)
        try:
            os.replace(tmp, path)
        except OSError as err:
            raise ArgumentError(f"cannot write {str(path)!r}: {err.strerror or err}", source) from None
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise
