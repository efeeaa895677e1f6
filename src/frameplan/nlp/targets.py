"""Target identification: which words of a parsed command evoke frames.

Rules over spaCy's parse, kept here in one place (see the in-domain corpus README for the
annotation conventions they follow): content verbs, including coordinated ones and verbs
mis-tagged as nouns at the start of an imperative; phrasal verbs as one LU when the LU is
known ("pick up", "turn on", "look for"); the state word of a desire ("thirsty", "a
headache"); never modals, auxiliaries, the copula or politeness wrappers ("could you",
"I want you to", "would you mind").
"""

from __future__ import annotations

from frameplan.nlp.candidates import CandidateIndex
from frameplan.types import Target

_SKIP_VERBS = frozenset({"be", "please", "do"})
_WRAPPERS = frozenset({"want", "like", "need", "love", "wish", "ask"})
_STATE_VERBS = frozenset({"be", "feel", "get", "become", "seem", "look", "go"})
_HAVE = frozenset({"have", "get", "got"})
_PREP_LUS = frozenset({"for", "at", "after", "around", "into", "over"})


def _is_wrapper(tok) -> bool:
    """'want/like/need you to VERB', 'would you mind VERBing', 'let me know'-style shells."""
    lemma = tok.lemma_.lower()
    if lemma in _WRAPPERS:
        for child in tok.children:
            if child.dep_ in ("ccomp", "xcomp") and child.pos_ in ("VERB", "AUX"):
                subj = [c for c in child.children if c.dep_ in ("nsubj", "dobj")]
                if any(s.lower_ in ("you", "u") for s in subj):
                    return True
        objs = [c for c in tok.children if c.dep_ == "dobj" and c.lower_ in ("you", "u")]
        if objs and any(c.dep_ in ("xcomp", "ccomp") for c in tok.children):
            return True
    if lemma == "mind":
        return any(c.dep_ in ("xcomp", "ccomp") and c.tag_ == "VBG" for c in tok.children)
    return False


def _imperative_verb(tok, index: CandidateIndex) -> str | None:
    """A sentence- or clause-initial word mis-tagged as NOUN/ADJ that is a known verb."""
    if tok.pos_ not in ("NOUN", "PROPN", "ADJ", "INTJ") or tok.dep_ not in ("ROOT", "conj"):
        return None
    prev = tok.nbor(-1) if tok.i > 0 else None
    if prev is not None and not (prev.is_punct or prev.lower_ in ("and", "then", "please")):
        return None
    word = tok.lower_
    if index.known(word, "v") and any(c.dep_ in ("dobj", "prep", "prt", "npadvmod", "compound",
                                                 "amod", "advmod") for c in tok.children):
        return word
    return None


def _phrasal(tok, index: CandidateIndex) -> tuple[str, object | None]:
    """(lemma, particle token) for a verb: 'pick up' when that LU is known, else the verb."""
    base = tok.lemma_.lower()
    for child in tok.children:
        if child.dep_ == "prt" or (child.dep_ == "prep" and child.lower_ in _PREP_LUS
                                   and child.i == tok.i + 1):
            lemma = f"{base} {child.lower_}"
            if index.known(lemma, "v") or (child.dep_ == "prt" and index.related(lemma, "v")):
                return lemma, child
    return base, None


def identify_targets(doc, index: CandidateIndex) -> list[Target]:
    """Targets of a parsed sentence in text order."""
    targets: list[Target] = []
    for tok in doc:
        if tok.pos_ == "VERB" or (tok.pos_ == "AUX" and tok.dep_ == "ROOT"
                                  and tok.lemma_.lower() not in _SKIP_VERBS | {"have"}):
            lemma = tok.lemma_.lower()
            if tok.tag_ == "MD" or lemma in _SKIP_VERBS or _is_wrapper(tok):
                continue
            if lemma in _HAVE and _state_object(tok, index) is not None:
                continue  # "I have a headache": the noun is the target
            lemma, particle = _phrasal(tok, index)
            if not index.candidates(lemma, "v"):
                continue
            end = tok.idx + len(tok.text)
            if particle is not None and particle.i == tok.i + 1:
                end = particle.idx + len(particle.text)
            targets.append(Target((tok.idx, end), tok.i, lemma, "v"))
        elif (word := _imperative_verb(tok, index)) is not None:
            lemma, particle = _phrasal(tok, index)
            lemma = word if particle is None else lemma.replace(tok.lemma_.lower(), word, 1)
            end = tok.idx + len(tok.text)
            if particle is not None and particle.i == tok.i + 1:
                end = particle.idx + len(particle.text)
            targets.append(Target((tok.idx, end), tok.i, lemma, "v"))
        elif tok.pos_ == "ADJ" and tok.dep_ in ("acomp", "ROOT", "conj", "oprd") and (
                tok.head.lemma_.lower() in _STATE_VERBS or tok.dep_ == "ROOT"):
            lemma = tok.lemma_.lower()
            if index.known(lemma, "a"):
                targets.append(Target((tok.idx, tok.idx + len(tok.text)), tok.i, lemma, "a"))
        elif tok.pos_ == "NOUN" and tok.head.lemma_.lower() in _HAVE and tok.dep_ == "dobj":
            lemma = tok.lemma_.lower()
            if _state_noun(lemma, index):
                targets.append(Target((tok.idx, tok.idx + len(tok.text)), tok.i, lemma, "n"))
    return targets


_STATE_FRAMES = frozenset({"Medical_conditions", "Perception_body", "Biological_urge",
                           "Desiring", "Emotion_directed", "Subjective_temperature"})


def _state_noun(lemma: str, index: CandidateIndex) -> bool:
    return any(c.frame in _STATE_FRAMES for c in index.known(lemma, "n"))


def _state_object(tok, index: CandidateIndex):
    for child in tok.children:
        if child.dep_ == "dobj" and child.pos_ == "NOUN" and _state_noun(child.lemma_.lower(),
                                                                         index):
            return child
    return None
