"""Frame-annotated sentences: the gold format shared by training, evaluation and tests.

One JSON object per line::

    {"id": "cmd-0001", "text": "Put the cup on the table.", "type": "task",
     "frames": [{"frame": "Placing", "lu": "put.v", "target": [0, 3],
                 "elements": [{"name": "Theme", "span": [4, 11]},
                              {"name": "Goal", "span": [12, 24]}]}]}

Offsets are characters into ``text``, end exclusive. ``lu``, ``type`` and ``category`` are
optional; ``frames`` lists targets in text order.
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from frameplan.errors import Errors, ImportFormatError
from frameplan.knowledge.lexicon import Lexicon

Span = tuple[int, int]


@dataclass(frozen=True)
class ElementSpan:
    name: str
    span: Span


@dataclass(frozen=True)
class FrameAnnotation:
    frame: str
    target: Span
    elements: tuple[ElementSpan, ...] = ()
    lu: str | None = None


@dataclass(frozen=True)
class AnnotatedSentence:
    id: str
    text: str
    frames: tuple[FrameAnnotation, ...]
    type: str | None = None
    category: str | None = None
    extra: dict = field(default_factory=dict, compare=False)

    def to_json(self) -> dict:
        out: dict = {"id": self.id, "text": self.text}
        if self.type is not None:
            out["type"] = self.type
        if self.category is not None:
            out["category"] = self.category
        out["frames"] = [
            {"frame": f.frame, **({"lu": f.lu} if f.lu else {}), "target": list(f.target),
             "elements": [{"name": e.name, "span": list(e.span)} for e in f.elements]}
            for f in self.frames]
        return out


def locate_text(text: str, ref: str) -> Span:
    """The span of ``ref`` in ``text``; "the cup@2" is its second occurrence.

    Authoring files name spans by their text so that nobody counts characters by hand.
    """
    needle, _, nth = ref.rpartition("@") if "@" in ref and ref.rsplit("@", 1)[1].isdigit() \
        else (ref, "", "1")
    n = int(nth)
    start = -1
    for _ in range(n):
        start = text.find(needle, start + 1)
        if start < 0:
            raise ValueError(f"{ref!r} does not occur {n} time(s) in {text!r}")
    return start, start + len(needle)


def parse_span(value, text: str, where: str) -> Span:
    """``[start, end]`` character offsets inside ``text``; ValueError names ``where``."""
    if (not isinstance(value, list) or len(value) != 2
            or not all(isinstance(v, int) and not isinstance(v, bool) for v in value)):
        raise ValueError(f"{where} must be [start, end]")
    start, end = value
    if not 0 <= start < end <= len(text):
        raise ValueError(f"{where} {value} is outside the text (length {len(text)})")
    return start, end


def parse_sentence(obj: dict) -> AnnotatedSentence:
    """One gold object to an AnnotatedSentence; ValueError says what is wrong."""
    if not isinstance(obj, dict):
        raise ValueError("expected a JSON object")
    text = obj.get("text")
    if not isinstance(text, str) or not text.strip():
        raise ValueError("'text' must be a non-empty string")
    frames = []
    for i, f in enumerate(obj.get("frames") or []):
        if not isinstance(f, dict) or not isinstance(f.get("frame"), str):
            raise ValueError(f"frames[{i}] needs a 'frame' name")
        elements = tuple(
            ElementSpan(str(e["name"]),
                        parse_span(e.get("span"), text, f"frames[{i}] element span"))
            for e in f.get("elements") or [])
        frames.append(FrameAnnotation(f["frame"], parse_span(f.get("target"), text,
                                                        f"frames[{i}] target"),
                                      elements, f.get("lu")))
    return AnnotatedSentence(str(obj.get("id", "")), text, tuple(frames), obj.get("type"),
                             obj.get("category"))


def read_gold(path: str | os.PathLike[str]) -> Iterator[AnnotatedSentence]:
    """Sentences of a gold JSONL file; a bad line raises ImportFormatError naming it."""
    path = Path(path)
    with path.open(encoding="utf-8") as fh:
        for number, line in enumerate(fh, start=1):
            if not line.strip():
                continue
            try:
                yield parse_sentence(json.loads(line))
            except (ValueError, KeyError, TypeError) as exc:
                raise ImportFormatError(Errors.E302.format(path=path, line=number, reason=exc),
                                        path=str(path), line=number) from exc


def write_gold(path: str | os.PathLike[str], sentences: Iterable[AnnotatedSentence]) -> None:
    with Path(path).open("w", encoding="utf-8") as fh:
        for s in sentences:
            fh.write(json.dumps(s.to_json(), ensure_ascii=False) + "\n")


def validate(sentence: AnnotatedSentence, lexicon: Lexicon) -> list[str]:
    """Problems with a sentence against FrameNet: unknown frames, FEs not in the frame."""
    problems = []
    for f in sentence.frames:
        frame = lexicon.frames.get(f.frame)
        if frame is None:
            problems.append(f"unknown frame {f.frame!r}")
            continue
        names = {fe.name for fe in frame.elements}
        problems += [f"{f.frame} has no element {e.name!r}" for e in f.elements
                     if e.name not in names]
        if f.lu is not None and (not f.lu.rsplit(".", 1)[-1] or "." not in f.lu):
            problems.append(f"lexical unit {f.lu!r} is not lemma.pos")
    return problems
