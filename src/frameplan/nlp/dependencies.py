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
_DEGREE_ADVERBS = frozenset({"really", "very", "so", "too", "extremely", "quite", "badly",
                             "terribly", "awfully", "completely", "totally", "a_bit"})
_TIME_ADVERBS = frozenset({"then", "now", "first", "next", "later", "afterwards", "afterward",
                           "soon", "today", "tonight", "tomorrow", "again", "immediately",
                           "finally", "lastly", "already", "yet", "still"})
_DIRECT = {"dobj": "dobj", "obj": "dobj", "dative": "dative", "nsubj": "nsubj",
           "nsubjpass": "nsubjpass", "attr": "attr", "oprd": "oprd", "xcomp": "xcomp",
           "ccomp": "ccomp", "acomp": "acomp", "advcl": "advcl", "npadvmod": "npadvmod",
           "expl": "expl", "amod": "amod"}
#: Adverbs of politeness, not of manner ("kindly guide Mr. Patel").
_POLITE_ADVERBS = frozenset({"please", "kindly", "just", "maybe", "perhaps"})
_EDGE_SKIP = frozenset({"punct", "cc"})
#: Nouns that an ``npadvmod`` may be without being the verb's object ("come back tonight").
TIME_NOUNS = frozenset({"today", "tonight", "tomorrow", "yesterday", "morning", "evening",
                         "afternoon", "night", "week", "weekend", "minute", "hour", "second",
                         "moment", "time", "day", "month", "year", "noon", "midnight"})
#: Subordinators of a time clause ("when the bus arrives", "once the guests leave").
_TIME_MARKS = frozenset({"when", "once", "after", "before", "until", "till", "while",
                         "whenever", "as"})
#: Adverbs that belong to the path PP they precede ("over to the pantry", "up to the attic").
_PATH_LEADS = frozenset({"over", "up", "out", "down", "around", "across", "along"})
#: Prepositions of a direction: where a thing goes, never where it is.
TO_PREPS = frozenset({"to", "into", "onto", "toward", "towards"})
#: Adverbs left out of the PP they lead ("back to her", "down next to the bowl").
_DROPPED_LEADS = frozenset({"down", "back"})
#: Prepositions spaCy sometimes reads as a particle before the noun ("keep *in* the fridge").
_PREP_PARTICLES = frozenset({"in", "into", "on", "onto", "under", "inside", "behind"})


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
    cuts = [doc[i] for i in exclude
            if i == token.i or (0 <= i < len(doc) and token.is_ancestor(doc[i]))]
    children = list(token.children)
    verb_conjuncts = [c for c in children if c.dep_ == "conj" and c.pos_ in ("VERB", "AUX")]
    cuts += verb_conjuncts
    right = [_first_after(c, token.i) for c in cuts]
    if verb_conjuncts:
        right += [c.i for c in children if c.dep_ == "cc" and c.i > token.i]
    right = [i for i in right if i is not None]
    start = token.left_edge.i
    end = min(right) if right else token.right_edge.i + 1
    start, end = _trim(doc, start, end)
    if start >= end:  # all punctuation to the parser ("get" in "... before get")
        return token.i, token.i + 1
    return start, end


def _first_after(token, i: int) -> int | None:
    """The first index after ``i`` in ``token``'s subtree (its left edge when that is past
    ``i``: long texts chain clause after clause, so subtrees are not walked needlessly)."""
    if token.left_edge.i > i:
        return token.left_edge.i
    return next((t.i for t in token.subtree if t.i > i), None)


def _prep_relation(prep) -> tuple[str, object] | None:
    """("prep:in_front_of", head noun) for a preposition token, following chains."""
    words = [prep.lower_]
    objs = [c for c in prep.children if c.dep_ in ("pobj", "pcomp")]
    if not objs:
        inner = [c for c in prep.children if c.dep_ == "prep"]
        if inner and prep.lower_ in _ADV_PREPS:  # out/prep -> of/prep -> fridge/pobj
            if prep.lower_ in _DROPPED_LEADS:  # "back to her" is "to her"
                words = []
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
    """Argument-like dependents of the target whose head token is ``head``, in text order.

    Besides spaCy's labels: the object of a particle that belongs to the lexical unit
    ("look *for* the keys", "switch *on* the light") is the direct object; a small clause
    after the verb ("make me a cocoa", parsed as ``ccomp``) is a dative and an object; a bare
    noun phrase parsed as ``npadvmod`` ("phone my brother") is the object unless it names a
    time; a time clause is ``advcl:time``; an xcomp verb without a subject takes its
    controller's ("tell Ann to wait": Ann; "I want to go out": I) as ``nsubj``.
    """
    verb = doc[head]
    out: list[Dependent] = []
    taken: set[int] = set()

    def add(relation: str, head_tok, phrase_tok, on_object: int | None = None,
            span: tuple[int, int] | None = None) -> None:
        start, end = span or phrase(doc, phrase_tok)
        if start < end and phrase_tok.i not in taken:
            taken.add(phrase_tok.i)
            out.append(Dependent(relation, head_tok.i, start, end, on_object))

    def add_object(noun, span: tuple[int, int] | None = None) -> None:
        add("dobj", noun, noun, span=span)
        for prep in _object_pps(noun):
            found = _prep_relation(prep)
            if found:
                add(found[0], found[1], prep, on_object=noun.i)

    if imperative_compound(verb):  # "boil water" parsed as the noun compound boil-water
        add_object(verb.head, span=(verb.i + 1, phrase(doc, verb.head)[1]))
    leads = {c.i + 1: c for c in verb.children
             if c.dep_ in ("advmod", "prt") and c.lower_ in _PATH_LEADS
             and c.lower_ not in lu_particles}
    objects = [c for c in verb.children if c.dep_ in ("dobj", "obj") and c.i > head]
    # two objects ("bring grandpa a glass of juice", both labelled dobj): the first is
    # the dative of the double-object construction when the second begins a noun phrase
    # of its own ("a glass"), not when the two are one compound ("pull clothes pants")
    first_of_two = objects[0].i if len(objects) == 2 and (
        objects[0].pos_ in ("PRON", "PROPN")
        or doc[objects[1].left_edge.i].pos_ in ("DET", "NUM", "PRON")) else None
    for child in verb.children:
        dep = child.dep_
        if child.i == first_of_two:
            add("dative", child, child)
            continue
        if child.lower_ in lu_particles and dep in ("prep", "prt", "advmod", "dative"):
            objs = [c for c in child.children if c.dep_ == "pobj"]
            if objs:
                add_object(objs[0])
            for prep in (c for c in child.children if c.dep_ == "prep"):
                found = _prep_relation(prep)  # "bring it back *to her*"
                if found:
                    add(found[0], found[1], prep)
            continue
        if dep == "prt" and child.lower_ in _PREP_PARTICLES and not lu_particles and (
                obj := next((c for c in verb.children if c.dep_ in ("dobj", "obj")
                             and c.left_edge.i == child.i + 1), None)) is not None:
            # a verb without a particle in its lexical unit: "in the fridge" is a PP
            add("prep:" + child.lower_, obj, child, span=(child.i, phrase(doc, obj)[1]))
            taken.add(obj.i)
            continue
        if getattr(leads.get(child.i + 1), "i", None) == child.i and child.i + 1 in {
                c.i for c in verb.children if c.dep_ in ("prep", "dative")
                and c.lower_ in TO_PREPS}:
            continue  # "over" of "over to the pantry": part of the PP below
        if dep in ("prep", "agent") or (dep in ("advmod", "prt") and any(
                c.dep_ == "prep" for c in child.children) and child.lower_ in _ADV_PREPS):
            if dep == "agent":
                objs = [c for c in child.children if c.dep_ == "pobj"]
                if objs:
                    add("prep:by", objs[0], child)
                continue
            found = _prep_relation(child)
            if found:
                span = phrase(doc, child)
                lead = leads.get(child.i)
                if lead is not None and child.lower_ in TO_PREPS:
                    span = (lead.i, span[1])
                elif doc[span[0]].lower_ in _DROPPED_LEADS and span[1] - span[0] > 2:
                    span = (span[0] + 1, span[1])  # "down next to the bowl": the PP only
                add(found[0], found[1], child, span=span)
        elif dep == "dative":
            objs = [c for c in child.children if c.dep_ == "pobj"]
            if objs:  # "to me": spaCy labels the preposition dative
                span = phrase(doc, child)
                lead = leads.get(child.i)
                add("prep:" + child.lower_, objs[0], child,
                    span=(lead.i, span[1]) if lead is not None else span)
            else:
                add("dative", child, child)
        elif dep in ("prt", "advmod") and child.lemma_.lower() in _PLACE_ADVERBS:
            if child.lemma_.lower() not in lu_particles:
                add(f"adv:{child.lemma_.lower()}", child, child)
        elif dep == "advmod" and child.lower_ in _POLITE_ADVERBS:
            continue
        elif dep == "ccomp" and verb.lemma_ == "let" and child.lemma_ == "know":
            # "let him know (that) I'm on my way": him is told, the clause is the message
            for grand in child.children:
                if grand.dep_ in ("nsubj", "dobj"):
                    add("dative", grand, grand)
                elif grand.dep_ in ("ccomp", "dobj", "prep"):
                    add("ccomp" if grand.dep_ == "ccomp" else grand.dep_, grand, grand)
        elif dep == "advmod" and child.pos_ == "ADV":  # carefully, so, then ...
            add("adv:time" if child.lower_ in _TIME_ADVERBS else
                "adv:degree" if child.lower_ in _DEGREE_ADVERBS else "advmod", child, child)
        elif dep == "ccomp" and child.i > head and child.pos_ in ("NOUN", "PROPN") and (
                subj := [c for c in child.children if c.dep_ == "nsubj" and c.i < child.i
                         and c.pos_ == "PRON"]):
            add("dative", subj[0], subj[0], span=(subj[0].i, subj[0].i + 1))
            add_object(child, span=(subj[0].i + 1, phrase(doc, child)[1]))
        elif dep == "npadvmod" and child.pos_ in ("NOUN", "PROPN") and child.i > head and (
                child.lemma_.lower() not in TIME_NOUNS
                and child.ent_type_ not in ("DATE", "TIME")):
            add_object(child)
        elif dep == "advcl" and _is_time_clause(child):
            add("advcl:time", child, child)
        elif dep in _DIRECT:
            relation = _DIRECT[dep]
            if dep in ("dobj", "obj"):
                add_object(child)
            else:
                add(relation, child, child)
    controller = _controller(verb)
    if controller is not None and not any(d.relation in ("nsubj", "nsubjpass") for d in out):
        start, end = phrase(doc, controller, frozenset({verb.i}))
        out.append(Dependent("nsubj", controller.i, start, end))
    out.sort(key=lambda d: d.start)
    return out


def imperative_compound(target) -> bool:
    """A command's verb that spaCy took for the first word of a noun compound: the target
    opens its sentence (after "please" at most) and modifies the noun that ends it."""
    if target.dep_ != "compound" or target.head.i <= target.i:
        return False
    noun = target.head
    if noun.dep_ != "ROOT" or any(t.pos_ == "VERB" for t in noun.sent):
        return False
    return all(t.lower_ in _POLITE_ADVERBS or t.is_punct for t in target.sent
               if t.i < target.i)


def _is_time_clause(verb) -> bool:
    return any((c.dep_ == "mark" or (c.dep_ == "advmod" and c.i < verb.i))
               and c.lower_ in _TIME_MARKS for c in verb.children)


def _controller(verb):
    """Who does an xcomp verb's action: the controlling verb's object, else its subject;
    for a participle on a noun ("the man leaning on the wall"), the noun."""
    if verb.dep_ == "acl" and verb.tag_ in ("VBG", "VBN") and verb.head.i < verb.i:
        return verb.head
    if verb.dep_ != "xcomp" or verb.head.i == verb.i:
        return None
    if any(c.dep_ in ("nsubj", "nsubjpass") for c in verb.children):
        return None
    ctrl = verb.head
    objects = [c for c in ctrl.children if c.dep_ in ("dobj", "dative") and c.i < verb.i]
    if objects:
        return objects[-1]
    return next((c for c in ctrl.children if c.dep_ in ("nsubj", "nsubjpass")), None)


def _object_pps(noun) -> list:
    """PPs at the right edge of an object noun, directly or inside its relative clause."""
    pps = [c for c in noun.children if c.dep_ == "prep" and c.i > noun.i]
    conjuncts = [c for c in noun.children if c.dep_ == "conj"]
    if conjuncts:  # "the ice cream and the fish in it": the PP of the last conjunct
        pps += [c for c in conjuncts[-1].children if c.dep_ == "prep"]
    for rel in (c for c in noun.children if c.dep_ in ("relcl", "acl")):
        pps += [c for c in rel.children if c.dep_ == "prep" and c.i > rel.i][1:]
    return pps


_SPLIT_NOUN_DEPS = frozenset({"acl", "conj", "npadvmod", "appos", "dobj", "ccomp", "advcl",
                              "xcomp", "relcl", "ROOT"})
_VERB_ARGS = frozenset({"dobj", "nsubj", "nsubjpass", "dative", "prt", "ccomp", "xcomp",
                        "aux", "neg"})


#: Dependents that continue the sentence after a word rather than belong to it.
_CLAUSAL = frozenset({"conj", "cc", "punct", "advcl", "parataxis"})


def repair_noun_compounds(doc, is_noun) -> int:
    """Join noun compounds spaCy's small model splits after a determiner ("on the kids
    bed", "the coat rack", "the bathroom light"): there the second noun hangs on the verb
    as a conjunct, clause or adverbial of its own, or even heads the sentence. A word that
    ``is_noun`` says is one, right after a determiner's noun that has nothing on its right,
    with no argument of its own and ending the phrase, becomes that phrase's head and the
    first noun its compound. Returns how many were joined."""
    joined = 0
    for n2 in doc[1:]:
        n1 = doc[n2.i - 1]
        after = doc[n2.i + 1] if n2.i + 1 < len(doc) else None
        # "the trash can", "the watering can": a modal with no verb after it is the noun
        can = n2.tag_ == "MD" and n2.lower_ == "can" and (
            after is None or after.pos_ not in ("VERB", "AUX", "PART", "ADV", "PRON"))
        if (can and n1.dep_ == "dobj" and n2.dep_ == "ROOT" and n1.head.i != n2.i
                and n1.head.head.i == n2.i):
            # "Empty the trash can": the modal heads the sentence and the verb hangs on it
            verb = n1.head
            for c in list(n2.children):
                if c.i != verb.i:
                    c.head = verb
            verb.head, verb.dep_ = verb, "ROOT"
            n2.head, n2.dep_ = verb, "dep"
        if not (n1.pos_ in ("NOUN", "PROPN") and n1.dep_ in ("pobj", "dobj", "dative")
                and (n2.dep_ in _SPLIT_NOUN_DEPS or can)
                and n2.head.i != n1.i and n1.head.i != n2.i
                and any(c.dep_ == "det" for c in n1.children)
                and not any(c.i > n1.i for c in n1.children)
                and not any(c.i < n2.i or c.dep_ in _VERB_ARGS for c in n2.children)
                and (n2.tag_ in ("NN", "NNS") or after is None or after.is_punct
                     or after.dep_ in ("cc", "prep", "dative"))  # "to" labelled a dative
                and (can or not n2.is_stop) and n2.is_alpha and is_noun(n2.lower_)):
            continue
        if n2.dep_ == "ROOT" or n2.head.i == n2.i or n2.is_ancestor(n1.head):
            continue  # a noun heading the sentence: the parse is too far off
        old_head = n2.head
        lefts = [c for c in n1.children if c.i < n1.i]
        clausal = [c for c in n2.children if c.dep_ in _CLAUSAL]
        n2.head, n2.dep_ = n1.head, n1.dep_
        n1.head, n1.dep_ = n2, "compound"
        for c in lefts:
            c.head = n2
        for c in clausal:  # "... the coat rack and open the door": the verb's again
            c.head = old_head
        n2.pos_, n2.tag_ = "NOUN", "NNS" if n2.lower_.endswith("s") else "NN"
        joined += 1
    return joined


def repair_to_nouns(doc, is_thing) -> int:
    """Read "to" + a bare noun as a goal PP ("walk to toaster", "go to bedroom"): without a
    determiner spaCy's small model takes the noun for an infinitive ("to" an auxiliary,
    the noun a clause of the verb). A word after such a "to", with nothing of its own and
    ending the clause or followed by a PP of its own ("to grandpa in the living room"),
    that ``is_thing`` says names a thing or a place, becomes the object of the preposition
    "to" on the verb. Returns how many were repaired."""
    repaired = 0
    for noun in doc[1:]:
        to = doc[noun.i - 1]
        after = doc[noun.i + 1] if noun.i + 1 < len(doc) else None
        if not (to.lower_ == "to" and to.dep_ == "aux" and to.head.i == noun.i
                and noun.dep_ in ("xcomp", "advcl") and noun.head.pos_ == "VERB"
                and noun.head.i < to.i
                and all(c.i == to.i or (c.i > noun.i and c.dep_ in (*_CLAUSAL, "prep"))
                        for c in noun.children)
                and (after is None or after.is_punct or after.lower_ in ("and", "then")
                     or (after.dep_ == "prep" and after.head.i == noun.i))  # "in the hall"
                and noun.is_alpha and is_thing(noun.lower_)):
            continue
        verb = noun.head
        for c in noun.children:  # "... to toaster and open it": the verb's again
            if c.i > noun.i:
                c.head = verb
        to.head, to.dep_, to.pos_, to.tag_ = verb, "prep", "ADP", "IN"
        noun.head, noun.dep_ = to, "pobj"
        noun.pos_, noun.tag_ = "NOUN", "NNS" if noun.lower_.endswith("s") else "NN"
        repaired += 1
    return repaired


def repair_misread_imperatives(doc, is_verb, is_thing) -> int:
    """Read a command's first word as its verb when spaCy's small model took the noun after
    it for the verb ("get grandpa a blanket": "get" an auxiliary of the verb "grandpa";
    "fetch grandpa a blanket": "fetch" its subject). The first word (after "please" at
    most) must be a verb FrameNet knows (``is_verb``), the sentence's root right after it a
    word no verb of FrameNet is and ``is_thing`` says names a thing or a person. The root
    becomes the verb's object, or its dative when an object follows. So does a root noun
    the verb was hung on as a modifier before the noun's determiner ("close every
    window"). Returns 1 when repaired, else 0."""
    words = [t for t in doc if not (t.lower_ in _POLITE_ADVERBS or t.is_punct)]
    if len(words) < 2:
        return 0
    verb, noun = words[0], words[1]
    if _modifies_determined_root(verb) and is_verb(verb.lower_):
        # "close every window": "close" an adjective before the determiner of the root
        noun = verb.head
        verb.head, verb.dep_, verb.pos_, verb.tag_ = verb, "ROOT", "VERB", "VB"
        noun.head, noun.dep_ = verb, "dobj"
        return 1
    # "hand grandma the remote": "hand" a compound of the root "grandma", "the remote"
    # its apposition; a compound with no noun phrase after it stays one ("boil water")
    second = next((c for c in noun.children if c.dep_ in ("appos", "dobj", "npadvmod")
                   and c.i > noun.i and any(d.dep_ == "det" for d in c.children)), None)
    if not (noun.i == verb.i + 1 and noun.dep_ == "ROOT"
            and (noun.pos_ == "VERB" or (verb.dep_ == "compound" and second is not None))
            and verb.head.i == noun.i and verb.dep_ in ("aux", "auxpass", "nsubj", "compound")
            and verb.is_alpha and noun.is_alpha and is_verb(verb.lower_)
            and is_thing(noun.lower_)):
        return 0
    if second is not None and second.dep_ != "dobj":
        second.dep_, second.pos_, second.tag_ = "dobj", "NOUN", "NN"
    objects = [c for c in noun.children if c.dep_ == "dobj" and c.i > noun.i]
    for c in noun.children:
        if c.i != verb.i:
            c.head = verb
    verb.head, verb.dep_, verb.pos_, verb.tag_ = verb, "ROOT", "VERB", "VB"
    noun.head, noun.dep_ = verb, "dative" if objects else "dobj"
    noun.pos_, noun.tag_ = "NOUN", "NNS" if noun.lower_.endswith("s") else "NN"
    return 1


#: Base forms of verbs that are also another verb's past tense, which spaCy's small model
#: reads so at the start of a command ("lay the towel on the bed": "lie").
_BASE_OR_PAST = frozenset({"lay"})


def repair_imperative_lemmas(doc) -> int:
    """Read a command's first verb in its base form when spaCy took it for the past tense
    of another verb ("lay the towel on the bed" is laying, not lying): the first word (or
    the one after "please"), the root, with no subject. Returns how many were repaired."""
    words = [t for t in doc if not t.is_punct]
    if words and words[0].lower_ == "please":
        words = words[1:]
    if not words:
        return 0
    verb = words[0]
    if not (verb.lower_ in _BASE_OR_PAST and verb.dep_ == "ROOT" and verb.tag_ in ("VBD", "VBN")
            and not any(c.dep_ in ("nsubj", "nsubjpass") for c in verb.children)):
        return 0
    verb.lemma_, verb.tag_, verb.pos_ = verb.lower_, "VB", "VERB"
    return 1


def ungapped_text(doc) -> str | None:
    """The command with a gapped verb said again, or None: "put the cup on the table and
    the plate in the sink" is two placings, "put the cup on the table and put the plate
    in the sink". Gapping is read where the verb's object has a complement of its own
    before "and" (a PP or a dative), and the noun after "and" (a conjunct of the verb, of
    the object or of the noun in that complement) has one after it; "put the cup and the
    plate in the sink" and "bring me the cup and the plate" stay one command."""
    root = next((t for t in doc if t.dep_ == "ROOT"), None)
    if root is None or root.pos_ != "VERB":
        return None
    first = next((c for c in root.children if c.dep_ == "dobj"), None)
    if first is None:
        return None
    for noun in doc[first.i + 1:]:
        if noun.dep_ != "conj" or noun.pos_ not in ("NOUN", "PROPN"):
            continue
        cc = next((c for c in noun.head.children if c.dep_ == "cc" and c.i < noun.i), None)
        if cc is None:
            continue
        said = [c for c in root.children if c.dep_ in ("prep", "dative") and first.i < c.i < cc.i]
        head = noun.head
        if not said or not (head.i in (root.i, first.i)
                            or (head.dep_ == "pobj" and head.head in said)):
            continue
        if not any(c.dep_ in ("prep", "dative") and c.i > noun.i
                   for c in (*noun.children, *root.children)):
            continue
        text = doc.text
        return f"{text[:cc.idx]}{cc.text} {root.text} {text[noun.left_edge.idx:]}"
    return None


def _modifies_determined_root(word) -> bool:
    """A word spaCy hangs as a modifier on the sentence's root noun, with the noun's
    determiner between them ("close every window"): no adjective stands there."""
    noun = word.head
    return (word.dep_ in ("amod", "advmod") and noun.dep_ == "ROOT"
            and noun.pos_ in ("NOUN", "PROPN") and noun.i > word.i and word.is_alpha
            and not any(t.pos_ in ("VERB", "AUX") for t in word.sent)
            and any(c.dep_ in ("det", "predet") and word.i < c.i < noun.i
                    for c in noun.children))


_PERSONAL_PRONOUNS = frozenset({"it", "them", "him", "her", "me", "you", "us"})


def repair_pronoun_pps(doc) -> int:
    """Hang a PP whose object is a personal pronoun on the verb, not on the verb's object
    noun ("dry the plates with it"): a pronoun names something already known, so it does
    not pick out which plates are meant; spaCy's small model sometimes attaches it there.
    Returns how many were moved."""
    moved = 0
    for prep in doc:
        noun = prep.head
        if not (prep.dep_ == "prep" and noun.dep_ in ("dobj", "obj") and prep.i > noun.i
                and noun.head.pos_ == "VERB"
                and len(kids := list(prep.children)) == 1
                and kids[0].lower_ in _PERSONAL_PRONOUNS
                and not any(c.i > prep.i for c in noun.children)):
            continue
        prep.head = noun.head
        moved += 1
    return moved


#: Nouns a "to" PP completes rather than sends somewhere ("the key to the car", "the way to
#: the kitchen", "the door to the garden").
_TO_COMPLEMENT_NOUNS = frozenset({"key", "keys", "way", "road", "path", "route", "door",
                                  "entrance", "exit", "gate", "access", "answer", "solution",
                                  "directions", "stairs", "staircase", "passage", "reply"})


def repair_conjoined_goal_pps(doc) -> int:
    """Hang a "to" PP that ends a verb's objects on the verb ("take the newspaper and the
    remote to the kitchen", "take the cookbook to the kitchen table"): spaCy's small model
    attaches it to the last conjunct, or to the object, which hides the goal from the verb
    (read as Taking, not Bringing). Only a PP with nothing after it in its clause, whose
    noun is the verb's object or a conjunct of it, and no noun a "to" PP completes ("the
    key to the car"), when the verb has no "to" PP nor a dative of its own.
    Returns how many were moved."""
    moved = 0
    for prep in doc:
        noun = prep.head
        if not (prep.dep_ == "prep" and prep.lower_ in TO_PREPS
                and noun.dep_ in ("conj", "dobj", "obj") and prep.i > noun.i
                and noun.pos_ in ("NOUN", "PROPN")
                and noun.lower_ not in _TO_COMPLEMENT_NOUNS):
            continue
        first = noun
        while first.dep_ in ("conj", "appos") and first.head.i != first.i:
            first = first.head  # "the ball, the doll and the teddy": appos, then conj
        verb = first.head
        if not (first.dep_ in ("dobj", "obj") and verb.pos_ == "VERB"
                and all(c.i <= prep.i or c.dep_ in _CLAUSAL for c in noun.children)
                and not any((c.dep_ == "prep" and c.lower_ in TO_PREPS)
                            or c.dep_ == "dative" for c in verb.children)):
            continue
        prep.head = verb
        moved += 1
    return moved


_SUBJECTS = frozenset({"nsubj", "nsubjpass", "expl", "csubj", "csubjpass"})


def repair_reported_subjects(doc) -> int:
    """Read "tell her dinner is ready" as telling her that dinner is ready: spaCy's small
    model makes "her dinner" (or "Rose dinner") the verb's object, and leaves the reported
    clause right after it without a subject. The object becomes that clause's subject and
    the pronoun "her" (or a name compounded before it) the verb's dative, the person
    told; "tell Lucas his dinner is ready" is parsed right already and is left alone.
    Returns how many were repaired."""
    repaired = 0
    for verb in doc:
        if verb.pos_ != "VERB":
            continue
        noun = next((c for c in verb.children if c.dep_ in ("dobj", "obj")
                     and c.pos_ in ("NOUN", "PROPN") and c.i > verb.i), None)
        clause = next((c for c in verb.children if c.dep_ == "ccomp"), None)
        if noun is None or clause is None or clause.left_edge.i != noun.right_edge.i + 1 \
                or any(c.dep_ in _SUBJECTS for c in clause.children) \
                or any(c.dep_ == "dative" for c in verb.children):
            continue
        first = noun.left_edge
        person = first if first.i < noun.i and (
            (first.lower_ == "her" and first.dep_ == "poss")
            or (first.pos_ == "PROPN" and first.dep_ == "compound"
                and first.i == noun.i - 1)) else None
        if person is None:
            continue
        noun.head, noun.dep_ = clause, "nsubj"
        person.head, person.dep_ = verb, "dative"
        if person.lower_ == "her":
            person.tag_, person.pos_ = "PRP", "PRON"
        repaired += 1
    return repaired


#: General words a purpose infinitive narrows ("something cold to drink").
_GENERAL_OBJECTS = frozenset({"something", "anything", "stuff", "thing", "things"})


def repair_purpose_infinitives(doc) -> int:
    """Hang a purpose infinitive right after a general object on that object, with the
    preposition it strands ("get me something cold to drink", "... to drink from"):
    spaCy's small model makes the verb a clause of "get" once an adjective stands between,
    and the bare preposition a dependent of "get"; without the adjective both belong to
    the object's relative clause. The object's phrase then says what it is for. Returns
    how many were moved."""
    moved = 0
    for verb in doc:
        if not (verb.pos_ == "VERB" and verb.i > 0 and doc[verb.i - 1].lower_ == "to"
                and doc[verb.i - 1].head.i == verb.i):
            continue
        noun = verb.head if verb.dep_ == "relcl" else next(
            (c for c in verb.head.children if c.dep_ in ("dobj", "obj") and c.i < verb.i),
            None) if verb.dep_ in ("advcl", "xcomp") else None
        if noun is None or noun.lower_ not in _GENERAL_OBJECTS:
            continue
        if verb.head.i != noun.i:
            if doc[verb.i - 1].i != noun.right_edge.i + 1:
                continue
            main = verb.head
            verb.head, verb.dep_ = noun, "relcl"
            moved += 1
        else:
            main = noun.head
        after = doc[verb.i + 1] if verb.i + 1 < len(doc) else None
        if after is not None and after.dep_ == "prep" and after.head.i == main.i \
                and not list(after.children):
            after.head = verb
            moved += 1
    return moved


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
    # "over to the pantry": the adverb and the PP both hang on the verb; the PP heads
    tok = next((t for t in roots if t.dep_ in ("prep", "dative")),
               roots[0]) if len(roots) > 1 and roots[0].dep_ in ("advmod", "prt") else roots[0]
    if tok.pos_ == "ADP" or tok.dep_ in ("prep", "agent", "dative") or (
            tok.lower_ in _ADV_PREPS and any(c.dep_ == "prep" for c in tok.children)):
        found = _prep_relation(tok)
        if found is not None and found[1].i in inside:
            return found[1]
    return tok
