"""Grammatical relations of a target, normalised so that role rules can be written as data.

spaCy gives chains (``out/prep -> of/prep -> fridge/pobj``, ``in/prep -> front/pobj ->
of/prep -> TV/pobj``); a rule wants one relation, ``prep:out_of`` with the head ``fridge``.
This module turns a target's dependents into such relations, each with the character span
of the phrase and of its head word. PPs that the parser hung on the object noun ("the coke
from the table") are offered too, marked, so that a frame that wants them can take them.
"""

from __future__ import annotations

from dataclasses import dataclass

from frameplan.types import Span

#: Nouns that make a multiword preposition with "of": in front of, on top of, ...
_OF_NOUNS = frozenset({"front", "top", "side", "middle", "back", "bottom", "inside", "outside",
                       "center", "centre", "edge", "corner", "rear", "left", "right"})
#: Adverbs that make a multiword preposition with a following "to"/"of"/"from": next to, ...
_ADV_PREPS = frozenset({"next", "close", "near", "out", "away", "inside", "outside", "up",
                        "down", "back", "off", "over", "ahead", "instead", "because", "far"})
#: Adverbs that are arguments of motion and placing ("bring it here", "go home").
_PLACE_ADVERBS = frozenset({"here", "there", "home", "upstairs", "downstairs", "inside",
                            "outside", "away", "back", "left", "right", "forward", "backward",
                            "backwards", "around", "down", "up", "in", "out", "over", "everywhere",
                            "somewhere", "nearby", "ahead", "straight"})
_TIME_ADVERBS = frozenset({"then", "now", "first", "next", "later", "afterwards", "afterward",
                           "soon", "today", "tonight", "tomorrow", "again", "immediately",
                           "finally", "lastly", "already", "yet", "still"})
_DIRECT = {"dobj": "dobj", "obj": "dobj", "dative": "dative", "nsubj": "nsubj",
           "nsubjpass": "nsubjpass", "attr": "attr", "oprd": "oprd", "xcomp": "xcomp",
           "ccomp": "ccomp", "acomp": "acomp", "advcl": "advcl", "npadvmod": "npadvmod",
           "expl": "expl"}
_EDGE_SKIP = frozenset({"punct", "cc"})


@dataclass(frozen=True)
class Dependent:
    """One argument-like dependent of a target, under a normalised relation name."""

    relation: str  # dobj, dative, nsubj, prep:in, prep:out_of, adv:here, prt:left, xcomp ...
    head: int  # token index of the phrase's head (the pobj for a PP)
    start: int  # token range of the whole phrase, end exclusive
    end: int
    on_object: int | None = None  # a PP the parser hung on this object noun (token index)

    def span(self, doc) -> Span:
        return doc[self.start].idx, doc[self.end - 1].idx + len(doc[self.end - 1])

    def head_span(self, doc) -> Span:
        tok = doc[self.head]
        return tok.idx, tok.idx + len(tok)


def _trim(doc, start: int, end: int) -> tuple[int, int]:
    while start < end and (doc[start].dep_ in _EDGE_SKIP or doc[start].is_punct):
        start += 1
    while end > start and (doc[end - 1].dep_ in _EDGE_SKIP or doc[end - 1].is_punct):
        end -= 1
    return start, end


def phrase(doc, token, exclude: frozenset[int] = frozenset()) -> tuple[int, int]:
    """Token range of ``token``'s phrase: its subtree without clause conjuncts and ``exclude``.

    Tokens in ``exclude`` (with their subtrees, at any depth) are cut from the right edge,
    which is where a reattached PP or a following clause sits.
    """
    cut = set()
    for t in token.subtree:
        if t.i in exclude:
            cut.update(x.i for x in t.subtree)
    for child in token.children:
        if child.dep_ == "conj" and child.pos_ in ("VERB", "AUX"):
            cut.update(t.i for t in child.subtree)
        if child.dep_ == "cc" and any(
                c.dep_ == "conj" and c.pos_ in ("VERB", "AUX") for c in token.children):
            cut.add(child.i)
    start = token.left_edge.i
    right = [i for i in cut if i > token.i]
    end = min(right) if right else token.right_edge.i + 1
    return _trim(doc, start, end)


def _prep_relation(prep) -> tuple[str, object] | None:
    """("prep:in_front_of", head noun) for a preposition token, following chains."""
    words = [prep.lower_]
    objs = [c for c in prep.children if c.dep_ in ("pobj", "pcomp")]
    if not objs:
        inner = [c for c in prep.children if c.dep_ == "prep"]
        if inner and prep.lower_ in _ADV_PREPS:  # out/prep -> of/prep -> fridge/pobj
            words.append(inner[0].lower_)
            objs = [c for c in inner[0].children if c.dep_ in ("pobj", "pcomp")]
        if not objs:
            return None
    obj = objs[0]
    if obj.lower_ in _OF_NOUNS:
        of = [c for c in obj.children if c.dep_ == "prep" and c.lower_ == "of"]
        inner_objs = [c for c in of[0].children if c.dep_ == "pobj"] if of else []
        if inner_objs:
            words += [obj.lower_, "of"]
            obj = inner_objs[0]
    return "prep:" + "_".join(words), obj


def dependents(doc, head: int, lu_particles: frozenset[str] = frozenset()) -> list[Dependent]:
    """Argument-like dependents of the target whose head token is ``head``, in text order."""
    verb = doc[head]
    out: list[Dependent] = []
    taken: set[int] = set()

    def add(relation: str, head_tok, phrase_tok, on_object: int | None = None) -> None:
        start, end = phrase(doc, phrase_tok)
        if start < end and phrase_tok.i not in taken:
            taken.add(phrase_tok.i)
            out.append(Dependent(relation, head_tok.i, start, end, on_object))

    for child in verb.children:
        dep = child.dep_
        if dep in ("prep", "agent") or (dep in ("advmod", "prt") and any(
                c.dep_ == "prep" for c in child.children) and child.lower_ in _ADV_PREPS):
            if dep == "agent":
                objs = [c for c in child.children if c.dep_ == "pobj"]
                if objs:
                    add("prep:by", objs[0], child)
                continue
            found = _prep_relation(child)
            if found:
                add(found[0], found[1], child)
        elif dep == "dative":
            objs = [c for c in child.children if c.dep_ == "pobj"]
            if objs:  # "to me": spaCy labels the preposition dative
                add("prep:" + child.lower_, objs[0], child)
            else:
                add("dative", child, child)
        elif dep in ("prt", "advmod") and child.lemma_.lower() in _PLACE_ADVERBS:
            if child.lemma_.lower() not in lu_particles:
                add(f"adv:{child.lemma_.lower()}", child, child)
        elif dep == "advmod" and child.pos_ == "ADV":  # carefully, so, then ...
            add("adv:time" if child.lower_ in _TIME_ADVERBS else "advmod", child, child)
        elif dep in _DIRECT:
            relation = _DIRECT[dep]
            if dep in ("dobj", "obj"):
                add(relation, child, child)
                for prep in _object_pps(child):
                    found = _prep_relation(prep)
                    if found:
                        add(found[0], found[1], prep, on_object=child.i)
            else:
                add(relation, child, child)
    # A coordinated verb without its own object shares the first verb's ("wash and dry it").
    out.sort(key=lambda d: d.start)
    return out


def _object_pps(noun) -> list:
    """PPs at the right edge of an object noun, directly or inside its relative clause."""
    pps = [c for c in noun.children if c.dep_ == "prep" and c.i > noun.i]
    conjuncts = [c for c in noun.children if c.dep_ == "conj"]
    if conjuncts:  # "the ice cream and the fish in it": the PP of the last conjunct
        pps += [c for c in conjuncts[-1].children if c.dep_ == "prep"]
    for rel in (c for c in noun.children if c.dep_ in ("relcl", "acl")):
        pps += [c for c in rel.children if c.dep_ == "prep" and c.i > rel.i][1:]
    return pps


def subject_of_state(doc, head: int) -> list[Dependent]:
    """For a state word ("thirsty" in "I am thirsty", "headache" in "I have a headache"):
    the relations of the light verb it hangs on, so that its subject can be the Experiencer."""
    tok = doc[head]
    if tok.dep_ not in ("acomp", "attr", "dobj", "oprd", "xcomp") or tok.head.i == tok.i:
        return []
    return [d for d in dependents(doc, tok.head.i) if d.relation in ("nsubj", "nsubjpass")
            or d.relation.startswith("prep:")]


def head_token(doc, span: Span):
    """The head word of a character span: the noun of a PP ("in front of the TV" → TV)."""
    tokens = [t for t in doc if t.idx >= span[0] and t.idx + len(t) <= span[1]]
    if not tokens:
        return None
    inside = {t.i for t in tokens}
    roots = [t for t in tokens if t.head.i not in inside or t.head.i == t.i]
    tok = roots[0]
    if tok.pos_ == "ADP" or tok.dep_ in ("prep", "agent", "dative"):
        found = _prep_relation(tok)
        if found is not None and found[1].i in inside:
            return found[1]
    return tok
