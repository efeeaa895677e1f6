"""Target identification: which words of a parsed command evoke frames.

Rules over spaCy's parse, kept here in one place; they follow the annotation conventions
of the in-domain corpus (its README):

- content verbs, coordinated or not, and verbs that spaCy mis-tags at the start of an
  imperative ("Dice the carrots", "Ring Aunt Clara");
- phrasal verbs as one lexical unit when that unit is known ("switch on", "come back",
  "pick up"); the span covers the particle only when it is adjacent; a preposition away
  from the verb is a PP, not a particle ("search the attic for coats"); "would like" is
  one unit when the corpus has it;
- existential "there is/are" as the lexical unit "there be";
- in a statement about a person's state, the state word ("I am thirsty", "I have a
  headache", "I have a sore throat"), not the copular or light verb;
- never modals, auxiliaries, the copula, politeness shells ("could you", "I want you to",
  "would you mind"), "know" in "let me know", or participles inside noun compounds
  ("the changing table").
"""

from __future__ import annotations

from frameplan.nlp.candidates import CandidateIndex
from frameplan.types import Target

_LIGHT = frozenset({"be", "please", "do"})
_WRAPPERS = frozenset({"want", "like", "need", "love", "wish"})
_COPULAR = frozenset({"be", "feel", "get", "become", "seem", "look", "go", "grow"})
_HAVE = frozenset({"have", "get", "got"})
_PARTICLES = frozenset({"on", "off", "up", "down", "out", "back", "away", "in", "over",
                        "around", "for", "with", "at", "after", "into"})
_SERIAL = frozenset({"go", "come"})
_PERSON_PRONOUNS = frozenset({"i", "we", "you", "he", "she", "they", "it", "me"})
_STATE_FRAMES = frozenset({"Medical_conditions", "Perception_body", "Biological_urge",
                           "Desiring", "Emotion_directed", "Subjective_temperature", "Fear",
                           "Ambient_temperature", "Being_wet"})
_CLAUSE_START = frozenset({"and", "then", "please", ",", ";", "now", "also"})


def _is_wrapper(tok) -> bool:
    """'want/like/need you to VERB' and 'would you mind VERBing' are politeness, not tasks."""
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
        return any(c.lower_ in ("you", "u") for c in tok.children if c.dep_ == "nsubj")
    return False


def _state_participle(tok) -> bool:
    """'the door is locked', 'check whether the tap is closed': a state, not an action."""
    return tok.tag_ == "VBN" and (tok.dep_ == "acomp" or any(
        c.dep_ == "auxpass" for c in tok.children)) and not any(
        c.dep_ == "agent" for c in tok.children)


def _direction_word(tok) -> bool:
    """'left' in 'turn left' is a direction, not the verb leave."""
    after_turn = tok.i > 0 and tok.nbor(-1).lemma_.lower() in ("turn", "go", "keep", "look",
                                                               "move", "to", "the", "on")
    return tok.lower_ in ("left", "right") and (
        after_turn or tok.dep_ in ("advmod", "npadvmod", "amod", "dobj", "oprd"))


def _particle(tok, base: str, index: CandidateIndex):
    """The particle of a phrasal verb whose LU is known, or None.

    The corpus's own phrasal LUs always count; a FrameNet-only phrasal LU counts when spaCy
    calls the word a particle and no directional phrase follows ("go up to the attic" is go).
    """
    if tok.i + 1 < len(tok.doc):
        nxt = tok.nbor(1)  # "make sure", "come back here", "feel like": the corpus's own LUs
        if f"{base} {nxt.lower_}.v" in index.in_domain:
            return f"{base} {nxt.lower_}", nxt
    for child in tok.children:
        word = child.lower_
        if child.i + 1 < len(child.doc) and child.nbor(1).lower_ == "of":
            continue  # "take the beer out of the fridge": "out of" heads the Source
        # a "preposition" with no object is the particle ("... and turn it on")
        dep = "prt" if child.dep_ == "prep" and child.tag_ == "RP" and not any(
            c.dep_ in ("pobj", "pcomp") for c in child.children) else child.dep_
        if dep in ("prep", "dative") and child.i != tok.i + 1:
            continue  # "search the attic for coats": a PP, not the particle of "search for"
        if child.i > tok.i and f"{base} {child.lemma_.lower()}.v" in index.in_domain:
            return f"{base} {child.lemma_.lower()}", child  # "let me know": let know.v
        if word not in _PARTICLES:
            continue
        if dep not in ("prt", "prep", "advmod") or (dep != "prt" and child.i != tok.i + 1):
            continue
        lemma = f"{base} {word}"
        if f"{lemma}.v" in index.in_domain:
            return lemma, child
        if dep == "prt" and child.i == tok.i + 1 and (
                index.lexicon.units(lemma, "v") or f"{lemma}.v" in index.backoff):
            after = child.nbor(1) if child.i + 1 < len(child.doc) else None
            if after is None or after.pos_ != "ADP":
                return lemma, child
    return None


def _clause_initial(tok) -> bool:
    if tok.i == 0:
        return True
    prev = tok.nbor(-1)
    return prev.lower_ in _CLAUSE_START or prev.is_punct


def _mis_tagged_verb(tok, index: CandidateIndex) -> bool:
    """An imperative verb that spaCy tagged NOUN/PROPN/ADJ/ADV ("Dice the carrots")."""
    if tok.pos_ not in ("NOUN", "PROPN", "ADJ", "ADV", "INTJ") or not _clause_initial(tok):
        return False
    if all(t.is_punct for t in tok.doc[tok.i + 1:]) and all(
            t.is_punct for t in tok.doc[:tok.i]):
        # a step of one word ("Slice.", "Close.", "Serve."): a verb if FrameNet has one
        return bool(index.known(tok.lower_, "v"))
    if tok.dep_ in ("nsubj", "nsubjpass") or tok.i + 1 >= len(tok.doc):
        return False
    after = tok.nbor(1)
    return bool(index.known(tok.lower_, "v")) and after.pos_ in (
        "DET", "PRON", "PROPN", "ADP", "NOUN", "ADJ", "NUM", "PART")


_BODY = frozenset({"head", "back", "stomach", "tooth", "teeth", "throat", "foot", "feet",
                   "hand", "hands", "leg", "legs", "arm", "arms", "knee", "knees", "eye", "eyes",
                   "ear", "ears", "neck", "shoulder", "shoulders", "belly", "tummy", "chest"})


def _person_subject(head) -> bool:
    """Whether the subject of a copular verb is a person (or a body part: 'my feet are');
    remembered per verb in the doc (a verb with thousands of dependents is asked by each)."""
    memo = head.doc.user_data.setdefault(_PERSON_SUBJECT, {})
    if head.i not in memo:
        memo[head.i] = _find_person_subject(head)
    return memo[head.i]


_PERSON_SUBJECT = ("frameplan", "person_subject")


def _find_person_subject(head) -> bool:
    for child in head.children:
        if child.dep_ in ("nsubj", "nsubjpass", "expl"):
            return (child.lower_ in _PERSON_PRONOUNS or child.ent_type_ == "PERSON"
                    or child.pos_ == "PROPN" or child.lemma_.lower() in _BODY)
    return head.dep_ in ("ROOT",) and head.lemma_.lower() == "feel"


def _state_word(tok, index: CandidateIndex) -> str | None:
    """'a' or 'n' when ``tok`` names a person's state in a desire statement."""
    lemma = tok.lemma_.lower()
    if (tok.dep_ in ("acomp", "attr", "oprd") and tok.head.lemma_.lower() in _COPULAR
            and any(c.frame in _STATE_FRAMES for c in index.known(_adjective(tok), "a"))
            and _person_subject(tok.head)):
        return "a"
    if (tok.dep_ == "dobj" and tok.head.lemma_.lower() in _HAVE and tok.pos_ == "NOUN"
            and any(c.frame in _STATE_FRAMES for c in index.known(lemma, "n"))
            and _person_subject(tok.head)):
        return "n"
    if (tok.dep_ == "amod" and tok.head.dep_ == "dobj" and tok.head.head.lemma_.lower()
            == "have" and any(c.frame in _STATE_FRAMES for c in index.known(lemma, "a"))
            and _person_subject(tok.head.head)):
        return "a"
    return None


def _adjective(tok) -> str:
    """The adjective lemma: spaCy lemmatises 'exhausted' to the verb 'exhaust'."""
    return tok.lower_ if tok.tag_ in ("VBN", "VBD") else tok.lemma_.lower()


def _states_of(verb, index: CandidateIndex) -> bool:
    """The copular or light verb of a state statement ('feel' in 'I feel sick')."""
    for child in verb.children:
        if _state_word(child, index) is not None:
            return True
        if child.dep_ == "dobj" and any(_state_word(c, index) for c in child.children):
            return True
    return False


def _verb_target(tok, index: CandidateIndex, lemma: str) -> Target | None:
    modal = next((c for c in tok.children if c.dep_ == "aux" and c.lower_ in ("would", "'d")),
                 None)
    if modal is not None and f"would {lemma}.v" in index.in_domain:
        return Target((tok.idx, tok.idx + len(tok.text)), tok.i, f"would {lemma}", "v")
    found = _particle(tok, lemma, index)
    if found is not None:
        lemma, particle = found
    else:
        particle = None
        if lemma in _LIGHT:
            return None
    if not index.candidates(lemma, "v"):
        return None
    end = tok.idx + len(tok.text)
    if particle is not None and particle.i == tok.i + 1:
        end = particle.idx + len(particle.text)
    return Target((tok.idx, end), tok.i, lemma, "v")


def identify_targets(doc, index: CandidateIndex) -> list[Target]:
    """Targets of a parsed sentence in text order."""
    targets: list[Target] = []
    for tok in doc:
        lemma = tok.lemma_.lower()
        target = None
        if (state := _state_word(tok, index)) is not None:
            word = _adjective(tok) if state == "a" else lemma
            target = Target((tok.idx, tok.idx + len(tok.text)), tok.i, word, state)
        elif tok.pos_ == "VERB" or (tok.pos_ == "AUX" and lemma in _SERIAL
                                    and tok.tag_ in ("VB", "VBP")):
            if tok.tag_ == "MD" or _is_wrapper(tok) or _states_of(tok, index):
                continue
            if tok.dep_ in ("amod", "compound") and tok.tag_ in ("VBG", "VBN"):
                continue  # "the changing table", "the frying pan"
            if _state_participle(tok) or _direction_word(tok):
                continue
            if lemma == "know" and tok.head.lemma_.lower() == "let":
                continue
            target = _verb_target(tok, index, lemma)
        elif lemma == "be" and any(c.dep_ == "expl" and c.lower_ == "there"
                                   for c in tok.children):
            if index.candidates("there be", "v"):  # existential: "is there any fruit?"
                target = Target((tok.idx, tok.idx + len(tok.text)), tok.i, "there be", "v")
        elif tok.pos_ == "AUX" and tok.dep_ == "ROOT" and lemma not in _LIGHT | {"have"}:
            target = _verb_target(tok, index, lemma)
        elif _mis_tagged_verb(tok, index):
            target = _verb_target(tok, index, tok.lower_)
        if target is not None:
            targets.append(target)
    return targets
