"""File names of the report's figures, made by railvib and never taken from an input file.

A results file names its variables; a figure used to be written to ``figures/<variable>.png``,
so a variable named ``../../x`` or an absolute path wrote outside the output folder. The stem of a
figure file is now the variable name reduced to the characters ``A-Z a-z 0-9 _ -`` (every other
run of characters becomes one ``_``), at most :data:`MAX_STEM` characters, ``figure`` where
nothing is left, and numbered (``_2``, ``_3`` ...) where two names reduce to the same stem. Such
a stem has no path separator and no dot, so it cannot leave ``figures/``; the variable name
itself appears only HTML-escaped in the page.
"""

from __future__ import annotations

import re

MAX_STEM = 64
"""The longest stem of a figure file, in characters."""
_UNSAFE = re.compile(r"[^A-Za-z0-9_-]+")


def figure_stems(names: list[str]) -> dict[str, str]:
    """A safe, distinct file stem for each of `names` (figure name -> stem)."""
    stems: dict[str, str] = {}
    taken: set[str] = set()
    for name in names:
        base = _UNSAFE.sub("_", name).strip("_-")[:MAX_STEM] or "figure"
        stem, n = base, 1
        while stem.lower() in taken:                # distinct on case-insensitive file systems
            n += 1
            stem = f"{base[:MAX_STEM - len(str(n)) - 1]}_{n}"
        taken.add(stem.lower())
        stems[name] = stem
    return stems
