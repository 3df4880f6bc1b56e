"""The output folder, checked before any computation and cleared of stale temporaries.

A run into a folder that cannot be written, or onto an existing file, used to fail after the
whole computation, at the first write. :func:`prepare_output_folder` fails at once instead, in
one line (a :class:`~railvib.errors.FileError`): the folder must be a folder, and writable
where it exists (proved by creating and removing a hidden probe file), or its nearest existing
parent a writable folder where it does not (the folder itself is created only when the first
result is written, so that a run that fails writes nothing).

A killed run leaves hidden temporaries ``.<name>.<random>.tmp`` (:mod:`railvib.io.atomic`).
They are removed from the folder and its ``figures/`` at the next run, once not modified for
:data:`STALE_AFTER_S`: a temporary lives only while one file is written (a second or so), so an
older one is a killed run's, and a run writing into the same folder meanwhile keeps its own.
"""

from __future__ import annotations

import os
import re
import tempfile
import time
from pathlib import Path

from railvib.errors import FileError

STALE_AFTER_S = 60.0
"""Age (since last modified) beyond which a temporary in the output folder is stale [s]."""
SUBFOLDERS = ("figures",)
"""Subfolders of the output folder that railvib writes into (and cleans)."""
_TEMPORARY = re.compile(r"^\..+\.[A-Za-z0-9_]{8}\.tmp$")


def prepare_output_folder(directory: str | Path, *, now: float | None = None) -> list[Path]:
    """Check that results can be written into `directory` (see the module docstring) and remove
    its stale temporaries; returns the temporaries removed."""
    directory = Path(directory)
    if directory.exists() and not directory.is_dir():
        raise FileError(f"{directory}: is a file, not a folder (the output must be a folder)")
    if not directory.exists():
        parent = next(p for p in directory.absolute().parents if p.exists())
        if not parent.is_dir():
            raise FileError(f"{directory}: cannot be created: {parent} is a file, not a folder")
        if not os.access(parent, os.W_OK | os.X_OK):
            raise FileError(f"{directory}: cannot be created: {parent} is not writable")
        return []
    try:
        handle, probe = tempfile.mkstemp(prefix=".railvib-write-check.", suffix=".tmp",
                                         dir=directory)
    except OSError as error:
        raise FileError(f"{directory}: output folder not writable ({error.strerror or error})") \
            from None
    os.close(handle)
    os.unlink(probe)
    return remove_stale_temporaries(directory, now=now)


def remove_stale_temporaries(directory: str | Path, *, now: float | None = None) -> list[Path]:
    """Remove the hidden temporaries of `directory` and its :data:`SUBFOLDERS` not modified for
    :data:`STALE_AFTER_S` (regular files only; links are left alone); returns those removed."""
    now = time.time() if now is None else now
    removed = []
    for folder in (Path(directory), *(Path(directory) / s for s in SUBFOLDERS)):
        if not folder.is_dir() or folder.is_symlink():
            continue
        for entry in os.scandir(folder):
            if not _TEMPORARY.match(entry.name) or not entry.is_file(follow_symlinks=False):
                continue
            if now - entry.stat(follow_symlinks=False).st_mtime > STALE_AFTER_S:
                Path(entry.path).unlink(missing_ok=True)
                removed.append(Path(entry.path))
    return removed
