"""The standard FrameNet 1.7 dev/test split in its 5-column CoNLL form (open-sesame's files).

Columns: token index, word, lexical unit (``put.v`` on target tokens, else ``_``), frame,
frame-element BIO tag. One annotation set (one target) per blank-line separated block.
"""

from __future__ import annotations

import os
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from frameplan.errors import Errors, ImportFormatError


@dataclass(frozen=True)
class ConllTarget:
    words: tuple[str, ...]
    tokens: tuple[int, ...]  # token indices of the target
    lu: str
    frame: str
    line: int
    #: Frame elements from the BIO column: (name, first token, end token exclusive).
    elements: tuple[tuple[str, int, int], ...] = ()

    @property
    def pos(self) -> str:
        return self.lu.rpartition(".")[2]

    @property
    def lemma(self) -> str:
        return self.lu.rpartition(".")[0]


def read_conll(path: str | os.PathLike[str]) -> Iterator[ConllTarget]:
    path = Path(path)
    words: list[str] = []
    target: list[int] = []
    tags: list[str] = []
    lu = frame = None
    start = 1

    def block():
        if not words:
            return None
        if lu is None or frame is None or not target:
            raise ImportFormatError(Errors.E302.format(path=path, line=start,
                                                       reason="block without a target"),
                                    path=str(path), line=start)
        return ConllTarget(tuple(words), tuple(target), lu, frame, start, _spans(tags))

    with path.open(encoding="utf-8") as fh:
        for number, line in enumerate(fh, start=1):
            line = line.rstrip("\n")
            if not line.strip():
                if (b := block()) is not None:
                    yield b
                words, target, tags, lu, frame, start = [], [], [], None, None, number + 1
                continue
            cols = line.split("\t")
            if len(cols) != 5:
                raise ImportFormatError(Errors.E302.format(
                    path=path, line=number, reason=f"expected 5 columns, found {len(cols)}"),
                    path=str(path), line=number)
            if cols[2] != "_":
                target.append(len(words))
                lu, frame = cols[2], cols[3]
            words.append(cols[1])
            tags.append(cols[4])
    if (b := block()) is not None:
        yield b


def _spans(tags: list[str]) -> tuple[tuple[str, int, int], ...]:
    """BIO tags → (element, start, end) token spans; an I- without its B- starts a span."""
    out: list[tuple[str, int, int]] = []
    name, begin = None, 0
    for i, tag in enumerate([*tags, "O"]):
        kind, _, label = tag.partition("-")
        if name is not None and not (kind == "I" and label == name):
            out.append((name, begin, i))
            name = None
        if kind == "B" or (kind == "I" and name is None and label):
            name, begin = label, i
    return tuple(out)
