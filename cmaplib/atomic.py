"""Files written all or nothing: through a temporary file beside the target and a rename.

Every file cmaplib writes (streams, maps, result tables, figures, the report,
sweep caches) goes through here, so that an interrupted run leaves each file
either whole and new or as it was.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

__all__ = ["atomic_write_text", "atomic_file"]


def atomic_write_text(path, text: str | bytes) -> None:
    """Write ``text`` (or bytes) to ``path`` through a temporary file and a rename: all or nothing."""
    with atomic_file(path, binary=isinstance(text, bytes)) as out:
        out.write(text)


class atomic_file:
    """A file written through a temporary one beside it, renamed to ``path`` only when the block ends well.

    An exception (Ctrl-C included) removes the temporary file: ``path`` is
    either the whole new file or what it was before.
    """

    def __init__(self, path, binary: bool = False):
        self.path, self.binary = Path(path), binary

    def __enter__(self):
        self.path.parent.mkdir(parents=True, exist_ok=True)
        handle, self.temporary = tempfile.mkstemp(dir=self.path.parent, prefix=f".{self.path.name}.", suffix=".tmp")
        self.out = os.fdopen(handle, "wb") if self.binary else os.fdopen(handle, "w", newline="")
        return self.out

    def __exit__(self, kind, error, trace):
        try:
            self.out.close()
            if kind is None:
                os.replace(self.temporary, self.path)
        finally:
            if Path(self.temporary).exists():  # (the block failed, or the rename did)
                Path(self.temporary).unlink()
        return False
