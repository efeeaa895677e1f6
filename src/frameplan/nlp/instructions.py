"""An instruction's shape: its clauses, with politeness stripped, and whether it is a desire.

A command of several clauses ("go to the kitchen, take the coke and bring it to me") becomes
an ordered flow, one clause per frame target, so that roles can be recovered by sentential
distance. A desire ("I am thirsty", "my head hurts") states the user's condition instead of
asking for an action; the planner answers it with a help task rather than a plan of its own.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from frameplan.nlp.dependencies import imperative_compound, phrase

_POLITE = frozenset({"please", "kindly", "could", "can", "would", "will", "you", "u", "just",
                     "then", "now", "also", "and", "after", "that", "first", "next", "finally",
                     "to", "mind", "maybe", "perhaps", "lastly", "afterwards", "afterward",
                     "ok", "okay", "robot", "hey", "so", "too"})
_POLITE_DEPS = frozenset({"aux", "nsubj", "intj", "punct", "cc", "advmod", "mark", "discourse",
                          "npadvmod", "prep", "pcomp", "dep", "pobj"})
_WRAPPER_HEADS = frozenset({"want", "like", "need", "love", "wish", "mind"})
_YOU = frozenset({"you", "u", "ya"})


#: A line break, with the blanks around it.
_LINE_BREAK = re.compile(r"[ \t]*[\n\r\v\f\x85\u2028\u2029]\s*")
#: Marks that end a sentence or a clause already: a line break after one needs no period.
_ENDED = frozenset(".!?;:,")


def lines_as_sentences(text: str) -> str:
    """The text with each line ended as a sentence: a command typed one instruction per
    line ("bring me the coke" / "open the fridge") is two commands, as if a period stood
    between them (spaCy reads across a bare line break: "the coke" as the one who opens).
    A break becomes a space after a period (or another mark), else a period and a space;
    breaks at the start and the end are dropped."""
    if not _LINE_BREAK.search(text):
        return text

    def ended(match: re.Match) -> str:
        # the match takes the blanks before it: what precedes it is the line's last mark
        if match.start() == 0 or match.end() == len(text):
            return ""
        return " " if text[match.start() - 1] in _ENDED else ". "

    return _LINE_BREAK.sub(ended, text) or text  # nothing but blanks stays as it was


@dataclass(frozen=True)
class ClauseRange:
    """Token range of one clause in a parsed text, around the head of its frame target."""

    head: int
    start: int
    end: int


def clause_range(doc, head: int) -> ClauseRange:
    """The target's clause: its phrase without coordinated clauses, politeness stripped."""
    start, end = phrase(doc, doc[head])
    if imperative_compound(doc[head]):  # "boil water": the clause ends with the noun's
        end = max(end, phrase(doc, doc[head].head)[1])
    while start < head and doc[start].lower_ in _POLITE and doc[start].dep_ in _POLITE_DEPS:
        start += 1
    return ClauseRange(head, start, end)


def is_desire(doc) -> bool:
    """True when the first sentence states the speaker's (or someone's) state or wish.

    "I am thirsty", "my back hurts", "lucas wants a coke", "it's cold in here" are desires;
    imperatives, questions addressed to the robot and "I want you to ..." are tasks.
    """
    sents = list(doc.sents)
    if not sents:
        return False
    root = sents[0].root
    if sents[0][0].lower_ in ("my", "our"):
        return True  # "My feet ache" (even when the parser misses the verb): a statement
    if any(_is_state_statement(c) for c in root.children
           if c.dep_ in ("ccomp", "parataxis", "advcl", "conj") and c.i < root.i
           and c.left_edge.i == sents[0].start):
        return True  # "I'm cold, bring me a sweater": the request answers the stated need
    subjects = [c for c in root.children if c.dep_ in ("nsubj", "nsubjpass", "expl")]
    if not subjects or any(s.lower_ in _YOU for s in subjects):
        return False
    if root.lemma_.lower() in _WRAPPER_HEADS and _addresses_robot(root):
        return False
    first = sents[0][0]
    return not (first.dep_ == "aux" and first.i < root.i and any(
        s.lower_ in _YOU for s in subjects))


_STATE_VERBS = frozenset({"hurt", "ache", "itch", "burn", "sting", "want", "need", "starve",
                          "freeze", "shiver", "sweat"})
_COPULAS = frozenset({"be", "feel", "get", "become", "grow"})


def _is_state_statement(head) -> bool:
    """A clause that states someone's condition ("I'm cold", "my wrist hurts"); a time or
    condition clause ("once the guests leave", "if I am late") is not one."""
    if any(c.dep_ == "mark" for c in head.children):
        return False
    subjects = [c for c in head.children if c.dep_ in ("nsubj", "nsubjpass")]
    if not subjects or any(s.lower_ in _YOU for s in subjects):
        return False
    lemma = head.lemma_.lower()
    if lemma in _STATE_VERBS:
        return True
    return lemma in _COPULAS and any(c.dep_ in ("acomp", "attr", "xcomp") or (
        c.dep_ == "ccomp" and c.pos_ == "ADJ") for c in head.children)


def _addresses_robot(root) -> bool:
    """'I want you to ...', 'I'd like you to ...': the robot is the one asked to act."""
    heads = [root, *(c for c in root.children if c.dep_ in ("xcomp", "ccomp"))]
    return any(c.lower_ in _YOU and c.dep_ in ("nsubj", "dobj")
               for h in heads for c in h.children if h is not root or c.dep_ == "dobj")
