"""Values that flow between frameplan's stages: frozen, typed, free of spaCy objects."""

from __future__ import annotations

from dataclasses import dataclass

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
