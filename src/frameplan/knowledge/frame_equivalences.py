"""Curated frame equivalences (``data/frame_equivalences.tsv``): pairs of frames whose
instances mean the same task, with how their elements correspond.

FrameNet relates Getting and Taking by inheritance, but not Giving and Bringing, although
"give Lucas the cup" and "take the cup to Lucas" ask for the same thing; such pairs are
data here. The planner's semantic equivalence combines them with FrameNet's relations.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from frameplan.knowledge.importers._lines import fail, tsv_rows
from frameplan.knowledge.lexicon import Lexicon

_SHAPE = "frame<TAB>equivalent frame<TAB>Element=Element ...[<TAB>Element:Class ...]"


@dataclass(frozen=True)
class FrameEquivalence:
    """``frame`` ≡ ``other``; ``element_map`` pairs (element of frame, element of other);
    ``conditions`` (element of other, taxonomy class) must hold of the other's fillers."""

    frame: str
    other: str
    element_map: tuple[tuple[str, str], ...]
    conditions: tuple[tuple[str, str], ...] = ()
    source: str = ""


def frame_equivalences_path() -> Path:
    return Path(str(resources.files("frameplan.knowledge.data")
                    .joinpath("frame_equivalences.tsv")))


def load_frame_equivalences(path: str | os.PathLike[str] | None = None,
                            lexicon: Lexicon | None = None) -> tuple[FrameEquivalence, ...]:
    """The curated pairs; with ``lexicon`` every frame and element name is checked."""
    path = Path(path) if path is not None else frame_equivalences_path()
    out = []
    for number, row in tsv_rows(path, (3, 4), _SHAPE):
        frame, other, mapping = row[:3]
        pairs = [_pair(item, "=", path, number) for item in mapping.split()]
        conditions = [_pair(item, ":", path, number) for item in row[3].split()] \
            if len(row) == 4 else []
        if lexicon is not None:
            for name in (frame, other):
                if name not in lexicon.frames:
                    fail(path, number, f"unknown FrameNet frame {name!r}")
            mine = {fe.name for fe in lexicon.frames[frame].elements}
            theirs = {fe.name for fe in lexicon.frames[other].elements}
            for a, b in pairs:
                if a not in mine or b not in theirs:
                    fail(path, number, f"{a}={b}: {a} must be an element of {frame} and "
                                       f"{b} of {other}")
            for element, _ in conditions:
                if element not in theirs:
                    fail(path, number, f"condition on {element}, not an element of {other}")
        out.append(FrameEquivalence(frame, other, tuple(pairs), tuple(conditions),
                                    f"{path.name}:{number}"))
    return tuple(out)


def _pair(item: str, sep: str, path: Path, line: int) -> tuple[str, str]:
    a, found, b = item.partition(sep)
    if not (found and a and b):
        fail(path, line, f"{item!r} is not Name{sep}Name")
    return a, b
