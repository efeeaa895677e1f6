"""The named-entity recognizer, run only on texts where the parser could read its labels.

The parser reads two things from it: PERSON, to tell a name from a common noun ("give it
to Rose", "give lucas a cup"), and DATE or TIME, to tell "in the morning" from a place.
In ``en_core_web_sm`` the recognizer has a token-to-vector layer of its own and takes about
half of the pipeline's time, yet most household commands ("bring me the coke") have no
word it could label so that the parser reads otherwise: a capital letter, a number, a time
word, or a noun WordNet does not know. On the other texts it is skipped; its labels on
them would be the model's errors ("the mug" as a PERSON), which the parser ignores for a
noun WordNet knows.

Running it afterwards gives the labels of the full pipeline: it is the last component and
reads only the tokens.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Iterator
from itertools import islice

NER = "ner"

#: Words of times and dates a recognizer labels, besides numbers and capitalised names,
#: that are not in ``dependencies.TIME_NOUNS`` (which the parser reads as times anyway).
TIME_WORDS = frozenset({
    "daytime", "midday", "overnight", "lunchtime", "bedtime", "dinnertime", "pm", "o'clock",
    "season", "winter", "summer", "spring", "autumn", "holiday", "holidays", "christmas",
    "thanksgiving", "easter", "birthday", "monday", "tuesday", "wednesday", "thursday",
    "friday", "saturday", "sunday", "january", "february", "april", "june", "july",
    "august", "september", "october", "november", "december"})
#: Parts of speech a name can be tagged with (a name the tagger calls a verb is a verb to
#: the parser too).
_NAME_TAGS = frozenset({"NOUN", "PROPN", "X", "INTJ", "ADJ", "ADV", "SYM"})


def may_label(doc, is_noun: Callable[[str], bool]) -> bool:
    """Whether the recognizer could label a word of ``doc`` so that the parser reads it
    otherwise; ``is_noun``: whether WordNet knows a word as a noun."""
    for tok in doc:
        if tok.text[:1].isupper() or tok.like_num or tok.pos_ == "PROPN":
            return True
        low = tok.lower_
        if low in TIME_WORDS:
            return True
        if tok.is_alpha and not tok.is_stop and tok.pos_ in _NAME_TAGS and not is_noun(low):
            return True
    return False


class Annotator:
    """A spaCy pipeline whose recognizer runs only where ``may_label`` says. A pipeline
    without one, or with components after it, runs whole."""

    def __init__(self, nlp, is_noun: Callable[[str], bool]) -> None:
        self.nlp = nlp
        self.is_noun = is_noun
        names = list(getattr(nlp, "pipe_names", ()))
        self._lazy = bool(names) and names[-1] == NER

    def __call__(self, text: str):
        if not self._lazy:
            return self.nlp(text)
        doc = self.nlp(text, disable=[NER])
        if may_label(doc, self.is_noun):
            self.nlp.get_pipe(NER)(doc)
        return doc

    def pipe(self, texts: Iterable[str], batch_size: int | None = None) -> Iterator:
        """The docs of ``texts`` in order, a batch at a time (as ``nlp.pipe``)."""
        if not self._lazy:
            yield from self.nlp.pipe(texts, batch_size=batch_size)
            return
        size = batch_size or 128
        ner = self.nlp.get_pipe(NER)
        texts = iter(texts)
        while batch := list(islice(texts, size)):
            docs = list(self.nlp.pipe(batch, batch_size=size, disable=[NER]))
            todo = [doc for doc in docs if may_label(doc, self.is_noun)]
            for _ in ner.pipe(todo, batch_size=size):
                pass  # the labels are set on each doc in place
            yield from docs
