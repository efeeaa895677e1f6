"""Normalised text for knowledge lookups: the same task written differently finds itself.

"Serve a drink.", "serve the  drink" and "Serve drink" all normalise to "serve drink".
Normalisation is deliberately shallow (case, punctuation, articles, politeness): deeper
equivalence (synonyms, frames) is the planners' semantic-equivalence search.
"""

from __future__ import annotations

import re
import unicodedata

_DROP = frozenset({"a", "an", "the", "please", "some"})
_NON_WORD = re.compile(r"[^\w\s'-]+")
_SPACE = re.compile(r"\s+")


def normalize(text: str) -> str:
    """Lower-case, NFKC, underscores to spaces, punctuation and articles dropped."""
    text = unicodedata.normalize("NFKC", text).lower().replace("_", " ")
    text = _NON_WORD.sub(" ", text)
    words = [w.strip("'-") for w in _SPACE.split(text)]
    return " ".join(w for w in words if w and w not in _DROP)
