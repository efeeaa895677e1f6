"""Candidate (frame, lexical unit) pairs for a target lemma.

FrameNet's lexicon is the first source. It misses many household senses, so the candidate
set also grows from the in-domain annotations the model was trained with, from the base verb
of an unknown phrasal verb ("hand over" → "hand"), and, for a lemma known to neither, from
the LUs of its WordNet synonyms and hypernyms (as SEMAFOR did). Each pair records which
source proposed it; the model learns how far to trust each.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

from frameplan.knowledge.lexicon import Lexicon


@dataclass(frozen=True)
class Candidate:
    frame: str
    lu: str  # the LU whose frame this is: the target's own, or a related word's
    relation: str  # lex | lex+dom | dom | base | syn | hyper


class CandidateIndex:
    """Candidates from FrameNet, in-domain LUs and a WordNet back-off table."""

    def __init__(self, lexicon: Lexicon, in_domain: Mapping[str, Sequence[str]],
                 backoff: Mapping[str, Sequence[tuple[str, str]]]) -> None:
        self.lexicon = lexicon
        self.in_domain = {lu: tuple(frames) for lu, frames in in_domain.items()}
        self.backoff = {lu: tuple(tuple(p) for p in pairs) for lu, pairs in backoff.items()}

    def known(self, lemma: str, pos: str) -> tuple[Candidate, ...]:
        """Pairs from FrameNet and the in-domain LUs only."""
        name = f"{lemma}.{pos}"
        dom = self.in_domain.get(name, ())
        out = [Candidate(lu.frame, lu.name, "lex+dom" if lu.frame in dom else "lex")
               for lu in self.lexicon.units(lemma, pos)]
        have = {c.frame for c in out}
        out += [Candidate(f, name, "dom") for f in dom if f not in have]
        return tuple(out)

    def candidates(self, lemma: str, pos: str) -> tuple[Candidate, ...]:
        """All candidate pairs, backing off only when the lemma itself is unknown."""
        lemma = lemma.lower()
        found = self.known(lemma, pos)
        if found:
            return found
        related = list(self.related(lemma, pos))
        if " " in lemma:
            have = {(c.frame, c.lu) for c in related}
            related += [Candidate(c.frame, c.lu, "base")
                        for c in self.known(lemma.split(" ", 1)[0], pos)
                        if (c.frame, c.lu) not in have]
        return tuple(related)

    def related(self, lemma: str, pos: str) -> tuple[Candidate, ...]:
        """Pairs from the LUs of WordNet relatives (synonyms, hypernyms) of the lemma."""
        out: list[Candidate] = []
        seen: set[tuple[str, str]] = set()
        for other, relation in self.backoff.get(f"{lemma}.{pos}", ()):
            other_lemma, _, other_pos = other.rpartition(".")
            for c in self.known(other_lemma, other_pos):
                if (c.frame, c.lu) not in seen:
                    seen.add((c.frame, c.lu))
                    out.append(Candidate(c.frame, c.lu, relation))
        return tuple(out)


def frames_of(candidates: Sequence[Candidate]) -> tuple[str, ...]:
    return tuple(dict.fromkeys(c.frame for c in candidates))


def wordnet_backoff(wn, lexicon: Lexicon, *, pos: str = "v", senses: int = 3,
                    limit: int = 12, lemmas: Sequence[str] | None = None
                    ) -> dict[str, list[tuple[str, str]]]:
    """For WordNet lemmas of ``pos``: relatives that FrameNet has LUs for, nearest first.

    Synonyms come from the lemma's first ``senses`` synsets, then their direct hypernyms,
    then the hypernyms' hypernyms. Only relatives with a FrameNet LU of the same POS count.
    """
    table: dict[str, list[tuple[str, str]]] = {}
    names = lemmas if lemmas is not None else sorted(wn.all_lemma_names(pos=pos))
    for name in names:
        lemma = name.replace("_", " ")
        synsets = wn.synsets(name, pos=pos)[:senses]
        layers = [("syn", synsets),
                  ("hyper", [h for s in synsets for h in s.hypernyms()])]
        layers.append(("hyper", [h for s in layers[1][1] for h in s.hypernyms()]))
        related: list[tuple[str, str]] = []
        seen = {lemma}
        for relation, group in layers:
            for synset in group:
                for other in synset.lemma_names():
                    other = other.replace("_", " ").lower()
                    if other not in seen and lexicon.units(other, pos):
                        seen.add(other)
                        related.append((f"{other}.{pos}", relation))
        if related:
            table[f"{lemma}.{pos}"] = related[:limit]
    return table
