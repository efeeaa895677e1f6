"""Tab-separated knowledge files: the line reading and checking their loaders share.

Blank lines and lines starting with ``#`` are skipped, trailing tabs are ignored, and a line
with too few or too many fields (or an empty one between others) is an E302 error naming the
file and the line, as for the importers' files.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from frameplan.knowledge.importers._lines import fail, numbered_lines

__all__ = ["fail", "tsv_rows"]


def tsv_rows(path: Path, fields: tuple[int, int], shape: str) -> Iterator[tuple[int, list[str]]]:
    """(line number, stripped fields) of each row with ``fields[0]``..``fields[1]`` fields;
    ``shape`` (e.g. ``frame<TAB>element<TAB>default``) is named in errors."""
    low, high = fields
    for number, text in numbered_lines(path):
        if not text.strip() or text.lstrip().startswith("#"):
            continue
        row = [f.strip() for f in text.split("\t")]
        while row and not row[-1]:
            row.pop()
        if "" in row:
            fail(path, number, f"field {row.index('') + 1} is empty; expected {shape}")
        if not low <= len(row) <= high:
            fail(path, number, f"expected {shape}, found {len(row)} field"
                               f"{'s' if len(row) != 1 else ''} (is the separator a tab?)")
        yield number, row

