"""Normalised text for knowledge lookups: the same task written differently finds itself.

"Serve a drink.", "serve the  drink" and "Serve drink" all normalise to "serve drink".
Normalisation is deliberately shallow (case, punctuation, articles, politeness): deeper
equivalence (synonyms, frames) is the planners' semantic-equivalence search. Text that
is no valid Unicode is refused before it reaches spaCy or the store (``check_text``).
"""

from __future__ import annotations

import re
import unicodedata
from functools import lru_cache

from frameplan.errors import FrameplanInputError, error

_DROP = frozenset({"a", "an", "the", "please", "some"})
_NON_WORD = re.compile(r"[^\w\s'-]+")
_SPACE = re.compile(r"\s+")


@lru_cache(maxsize=1 << 16)
def normalize(text: str) -> str:
    """Lower-case, NFKC, underscores to spaces, punctuation and articles dropped
    (remembered: the semantic-equivalence search normalises the same titles again and
    again)."""
    text = unicodedata.normalize("NFKC", text).lower().replace("_", " ")
    text = _NON_WORD.sub(" ", text)
    words = [w.strip("'-") for w in _SPACE.split(text)]
    return " ".join(w for w in words if w and w not in _DROP)


def check_text(text: str) -> str:
    """``text``, if spaCy and SQLite can take it: a lone surrogate (JSON's "\\ud800" decodes
    to one) is no character and cannot be encoded, so it is refused with a typed error."""
    try:
        text.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise error(FrameplanInputError, "E404", char=f"U+{ord(text[exc.start]):04X}",
                    position=exc.start) from None
    return text
