"""Values that flow between frameplan's stages: frozen, typed, free of spaCy objects."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass

Span = tuple[int, int]  # character offsets, end exclusive


@dataclass(frozen=True)
class Target:
    """A frame-evoking word or phrase: its character span, syntactic head and lexical unit."""

    span: Span
    head: int  # token index of the syntactic head in the parsed sentence
    lemma: str  # "pick up" for a phrasal verb
    pos: str  # FrameNet POS letter: v, n, a, ...

    @property
    def lu(self) -> str:
        return f"{self.lemma}.{self.pos}"


@dataclass(frozen=True)
class FramePrediction:
    """The frame chosen for a target, its probability and the ranked alternatives."""

    target: Target
    frame: str | None  # None when no candidate frame exists
    lu: str | None  # the lexical unit (the target's own, or a related word's)
    score: float
    candidates: tuple[tuple[str, float], ...]
    source: str = ""  # how the winning candidate was proposed (lex, dom, syn, ...)


@dataclass(frozen=True)
class Origin:
    """Where a recovered role or a pronoun's antecedent was found in the instruction flow."""

    clause: int
    span: Span
    item: int | None = None  # the flow item, for a flow of several texts


@dataclass(frozen=True)
class RoleFiller:
    """One frame element filled for a frame instance, and how it was filled."""

    name: str
    span: Span  # in the text of ``item`` (or the instruction); the pronoun itself if one
    head: Span
    text: str
    synset: str | None
    cls: str | None  # the taxonomy class that made it fit (or its most specific class)
    rule: str  # the role rule, "recovered" or "pronoun"
    recovered_from: Origin | None = None
    refers_to: Origin | None = None  # a pronoun's antecedent
    item: int | None = None


@dataclass(frozen=True)
class FrameInstance:
    """A frame with its roles: the logical form of one clause (a meta-task instance)."""

    frame: str
    meta_task: str
    lu: str
    target: Span
    clause: int
    score: float
    elements: tuple[RoleFiller, ...]
    unspecified: tuple[str, ...] = ()  # recoverable roles that nothing in context fits
    item: int | None = None
    negated: bool = False  # the clause says not to do it ("don't open the fridge")

    def role(self, name: str) -> RoleFiller | None:
        return next((e for e in self.elements if e.name == name), None)


@dataclass(frozen=True)
class Clause:
    """One step of a command after splitting; ``text`` has politeness stripped."""

    index: int
    span: Span
    text: str
    item: int | None = None


@dataclass(frozen=True)
class ParsedInstruction:
    """A whole instruction (one text or a flow of texts) after semantic matching and recovery."""

    kind: str  # "task" or "desire"
    frames: tuple[FrameInstance, ...]
    clauses: tuple[Clause, ...]
    texts: tuple[str, ...]  # one text, or the items of a flow


def parsed_to_json(parsed: ParsedInstruction) -> str:
    """A parse as compact JSON (for the knowledge store's index of parsed texts)."""
    return json.dumps(asdict(parsed), separators=(",", ":"))


def parsed_from_json(text: str | None) -> ParsedInstruction:
    """The parse ``parsed_to_json`` wrote; ValueError when ``text`` is not one (or None)."""
    try:
        d = json.loads(text)
        return ParsedInstruction(
            d["kind"], tuple(_frame(f) for f in d["frames"]),
            tuple(Clause(c["index"], _span(c["span"]), c["text"], c["item"])
                  for c in d["clauses"]), tuple(d["texts"]))
    except (KeyError, TypeError, IndexError, json.JSONDecodeError) as exc:
        raise ValueError(f"not a stored parse: {exc}") from exc


def _span(value) -> Span:
    a, b = value
    return (int(a), int(b))


def _origin(d) -> Origin | None:
    return None if d is None else Origin(d["clause"], _span(d["span"]), d["item"])


def _frame(d) -> FrameInstance:
    elements = tuple(RoleFiller(e["name"], _span(e["span"]), _span(e["head"]), e["text"],
                                e["synset"], e["cls"], e["rule"], _origin(e["recovered_from"]),
                                _origin(e["refers_to"]), e["item"]) for e in d["elements"])
    return FrameInstance(d["frame"], d["meta_task"], d["lu"], _span(d["target"]), d["clause"],
                         d["score"], elements, tuple(d["unspecified"]), d["item"],
                         bool(d.get("negated", False)))
