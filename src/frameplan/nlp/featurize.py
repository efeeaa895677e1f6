"""Parse sentences with spaCy and compute the hashed context features of their targets.

Used for training (FrameNet exemplars, full text, in-domain sentences) and for evaluation
on pre-tokenised data. Work is split over processes; each loads spaCy once.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from frameplan.nlp.frame_features import context_features, dense_features, encode
from frameplan.nlp.pipeline import load_spacy

Span = tuple[int, int]


@dataclass(frozen=True)
class TargetRef:
    """A target: character span (``text`` jobs) or token span (``words`` jobs), and its LU."""

    span: Span
    lemma: str
    pos: str


@dataclass(frozen=True)
class Job:
    targets: tuple[TargetRef, ...]
    text: str | None = None
    words: tuple[str, ...] | None = None


def head_of(tokens: Sequence) -> int:
    """The syntactic head among ``tokens`` (the one whose head lies outside them)."""
    ids = {t.i for t in tokens}
    for t in tokens:
        if t.head.i == t.i or t.head.i not in ids:
            return t.i
    return tokens[0].i


def tokens_in(doc, span: Span) -> list:
    """The tokens that overlap the character span (found by bisection: texts may be long)."""
    start, end = span
    lo, hi = 0, len(doc)
    while lo < hi:  # the first token that ends after ``start`` (token ends only grow)
        mid = (lo + hi) // 2
        if doc[mid].idx + len(doc[mid].text) > start:
            hi = mid
        else:
            lo = mid + 1
    out = []
    while lo < len(doc) and doc[lo].idx < end:
        out.append(doc[lo])
        lo += 1
    return out


Encoded = tuple[np.ndarray, np.ndarray]  # feature hashes, their values


def features_for(doc, ref: TargetRef, table: Mapping[str, str], *, by_chars: bool) -> Encoded:
    """The encoded context features of one target of a parsed sentence."""
    tokens = tokens_in(doc, ref.span) if by_chars else list(doc[ref.span[0]:ref.span[1]])
    if not tokens:
        raise ValueError(f"target {ref.span} covers no token")
    head = head_of(tokens)
    return encode(context_features(doc, head, ref.lemma, ref.pos, table),
                  dense_features(doc, head))


_TABLE: Mapping[str, str] = {}


def _init(table: Mapping[str, str]) -> None:
    global _TABLE
    _TABLE = table


def _run(jobs: Sequence[Job]) -> list[list[Encoded]]:
    from spacy.tokens import Doc

    nlp = load_spacy()
    texts = [job.text if job.text is not None else Doc(nlp.vocab, words=list(job.words))
             for job in jobs]
    out = []
    for job, doc in zip(jobs, nlp.pipe(texts, batch_size=256), strict=True):
        by_chars = job.text is not None
        out.append([features_for(doc, ref, _TABLE, by_chars=by_chars) for ref in job.targets])
    return out


def featurize(jobs: Sequence[Job], table: Mapping[str, str], *, processes: int | None = None,
              chunk: int = 2000, progress: Callable[[int], None] | None = None
              ) -> list[list[Encoded]]:
    """Encoded context features for every target of every job, in order."""
    processes = processes or min(2, os.cpu_count() or 1)
    chunks = [jobs[i:i + chunk] for i in range(0, len(jobs), chunk)]
    results: list[list[Encoded]] = []
    if processes <= 1 or len(chunks) <= 1:
        _init(table)
        for part in chunks:
            results.extend(_run(part))
            if progress:
                progress(len(part))
        return results
    with ProcessPoolExecutor(processes, initializer=_init, initargs=(dict(table),)) as pool:
        for part, done in zip(chunks, pool.map(_run, chunks), strict=True):
            results.extend(done)
            if progress:
                progress(len(part))
    return results
