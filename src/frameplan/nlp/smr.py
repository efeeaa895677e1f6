"""Semantic matching and recovering: frames with their roles, for one text or a flow of texts.

Three steps, after frame identification:
1. *match* — each dependent of a target fills the frame element a role rule gives it;
2. *resolve* — a pronoun element takes the nearest earlier mention whose class fits the role;
3. *recover* — a recoverable element still missing takes the entity of least sentential
   distance (nearest earlier clause, last mention in it) whose class fits; otherwise it is
   unspecified. Which elements are recoverable, and which classes fit, is taxonomy data.
Steps 2 and 3 go frame by frame in reading order, so that a recovered role is an antecedent
for the pronouns after it ("fill with water", "put it back": the kettle filled).
"""

from __future__ import annotations

import bisect
import hashlib
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from functools import cached_property
from pathlib import Path

from frameplan.knowledge.lexicon import Lexicon
from frameplan.knowledge.taxonomy import Taxonomy
from frameplan.knowledge.text import check_text
from frameplan.nlp.dependencies import (
    TIME_NOUNS,
    TO_PREPS,
    Dependent,
    dependents,
    phrase,
    repair_conjoined_goal_pps,
    repair_imperative_lemmas,
    repair_misread_imperatives,
    repair_noun_compounds,
    repair_pronoun_pps,
    repair_purpose_infinitives,
    repair_reported_subjects,
    repair_to_nouns,
    subject_of_state,
    ungapped_text,
)
from frameplan.nlp.entities import Annotator
from frameplan.nlp.frame_id import FrameIdentifier
from frameplan.nlp.instructions import clause_range, is_desire, lines_as_sentences
from frameplan.nlp.role_rules import RoleRules
from frameplan.types import (
    Clause,
    FrameInstance,
    FramePrediction,
    Origin,
    ParsedInstruction,
    RoleFiller,
    Span,
)

PRONOUNS = frozenset({"it", "them", "this", "that", "these", "those", "one", "there", "him",
                      "her", "ones", "he", "she", "they"})
_PLURAL = frozenset({"them", "these", "those", "ones", "they"})
#: Words for a part of some food: said without "of ..." ("cut the cake, put a piece on a
#: plate"), they stand for the food mentioned last, as a pronoun would.
_PARTS = frozenset({"piece", "pieces", "slice", "slices", "half", "halves", "bit", "bits",
                    "portion", "portions", "chunk", "chunks", "wedge", "wedges", "serving",
                    "helping"})
_PREPOSITIONS = frozenset({"in", "into", "on", "onto", "to", "for", "with", "from", "at", "by",
                           "of", "under", "over", "inside"})
_PERSONAL = frozenset({"him", "her", "he", "she"})
#: Taxonomy classes of what "to" + a bare noun names as a goal ("walk to toaster").
_PLACES = frozenset({"Location", "Room", "Furniture", "Appliance"})
_GOERS = frozenset({"Holdable_Obj", "Person"})

#: The taxonomy class a personal pronoun cannot refer to ("him" is never Grandma).
_OTHER_GENDER = {"him": "Female", "he": "Female", "her": "Male", "she": "Male"}
#: dependencies of a word that heads an argument noun phrase of its verb or preposition
_ARGUMENT_DEPS = frozenset({"dobj", "pobj", "nsubj", "nsubjpass", "conj", "appos", "attr"})
#: How salient a mention is as an antecedent: objects first, then PP objects, then modifiers.
_SALIENCE = {"dobj": 0, "obj": 0, "nsubjpass": 0, "dative": 0, "attr": 0, "oprd": 0,
             "nsubj": 0, "appos": 0, "conj": 1, "pobj": 1}
_STATE_POS = frozenset({"a", "n"})
_ROBOT = frozenset({"you", "u"})
_ARTICLES = frozenset({"the", "a", "an"})
_CLAUSAL = frozenset({"ccomp", "advcl", "xcomp", "acomp", "npadvmod"})
#: The most specific classes first: the label a role shows when the rule gives no class.
_LABEL_ORDER = ("Person", "Body_part", "Room", "Drink", "Food", "Medicine", "Toy", "Dishware",
                "Clothing", "Cloth", "Door", "Openable_Obj", "Switchable_Obj", "Containable_Obj",
                "Supportable_Obj", "Holdable_Obj", "Furniture", "Appliance", "Animal", "Location",
                "Object")

MetaTaskNamer = Callable[[str, str], str]


def lemma_meta_task(frame: str, lu: str) -> str:
    """take.v in Taking → take-Taking: the name used when no Re-FrameNet name is known."""
    return f"{lu.rpartition('.')[0].replace(' ', '_')}-{frame}"


@dataclass(frozen=True)
class Mention:
    """An entity mentioned in the flow, in reading order."""

    order: tuple[int, int]  # (item, token index)
    clause: int
    item: int
    span: Span
    head: Span
    text: str
    lemma: str
    classes: frozenset[str]
    synset: str | None
    plural: bool
    salience: int = 2
    #: For a pronoun already resolved ("warm *it* up"): the mention it stands for. Later
    #: pronouns and recovery find the entity at the pronoun's place, and refer to this.
    antecedent: Mention | None = None
    #: A role recovered from context, at its frame's target ("fill *[the kettle]* with
    #: water"): an antecedent for later pronouns, never a source of recovery itself.
    implicit: bool = False


class SemanticParser:
    """spaCy → frames → roles, with recovery across the clauses and items of an instruction."""

    def __init__(self, nlp, identifier: FrameIdentifier, lexicon: Lexicon, taxonomy: Taxonomy,
                 rules: RoleRules, meta_task: MetaTaskNamer = lemma_meta_task) -> None:
        self.nlp = nlp
        self.identifier = identifier
        self.lexicon = lexicon
        self.taxonomy = taxonomy
        self.rules = rules
        self.meta_task = meta_task
        # the pipeline as the parser runs it: the named-entity recognizer only where its
        # labels can matter (``nlp`` itself stays the whole pipeline)
        self._annotate = Annotator(nlp, self._is_noun)

    @classmethod
    def load(cls, nlp=None, model=None, data_dir=None) -> SemanticParser:
        """The shipped frame model, FrameNet lexicon, taxonomy and role rules, around ``nlp``
        (default: frameplan's spaCy pipeline)."""
        from frameplan.knowledge.lexicon import load_lexicon
        from frameplan.knowledge.taxonomy import load_taxonomy
        from frameplan.nlp.pipeline import load_spacy

        lexicon, _ = load_lexicon(data_dir)
        identifier = FrameIdentifier.load(lexicon, model)
        return cls(nlp if nlp is not None else load_spacy(), identifier, lexicon,
                   load_taxonomy(data_dir=data_dir), RoleRules.load())

    @cached_property
    def fingerprint(self) -> str:
        """What this parser's parses depend on: frameplan's parsing code and knowledge
        files, the frame model and the spaCy pipeline. A parse remembered under another
        fingerprint (in the knowledge store's index) is never used."""
        import frameplan

        root = Path(frameplan.__file__).parent
        h = hashlib.sha256(frameplan.__version__.encode())
        files = [root / "types.py", *sorted((root / "nlp").glob("*.py")),
                 *sorted(p for p in (root / "knowledge").rglob("*") if p.is_file()
                         and "__pycache__" not in p.parts)]
        for path in files:
            h.update(str(path.relative_to(root)).encode())
            h.update(path.read_bytes())
        meta = getattr(self.nlp, "meta", {})
        h.update(f"{meta.get('lang')}_{meta.get('name')} {meta.get('version')}".encode())
        h.update(str(self.identifier.model.meta.get("digest", "")).encode())
        return h.hexdigest()[:32]

    # -- public ---------------------------------------------------------------------------
    def parse(self, text: str) -> ParsedInstruction:
        return self.parse_flow([text], flow=False)

    def parse_flow(self, items: Sequence[str], *, flow: bool = True) -> ParsedInstruction:
        for text in items:
            check_text(text)
        items = [lines_as_sentences(text) for text in items]
        docs = list(self._annotate.pipe(items)) if len(items) > 1 else \
            [self._annotate(items[0])]
        return self.parse_docs(docs, flow=flow)

    def parse_many(self, texts: Sequence[str], batch_size: int = 128
                   ) -> list[ParsedInstruction]:
        """Single instructions parsed in spaCy batches: the same parses as ``parse`` of
        each, about twice as fast."""
        return self.parse_flows([(text,) for text in texts], batch_size)

    def parse_flows(self, flows: Sequence[Sequence[str]], batch_size: int = 128
                    ) -> list[ParsedInstruction]:
        """Many flows (a task's steps each) parsed in spaCy batches: the parses of
        ``parse_flow`` (of ``parse`` for a flow of one text)."""
        items = [text for f in flows for text in f]
        for text in items:
            check_text(text)
        items = [lines_as_sentences(text) for text in items]
        docs = iter(self._annotate.pipe(items, batch_size=batch_size))
        return [self.parse_docs([next(docs) for _ in f], flow=len(f) > 1) for f in flows]

    def parse_docs(self, docs, *, flow: bool = True,
                   predictions: Sequence[Sequence[FramePrediction]] | None = None
                   ) -> ParsedInstruction:
        """Parse already-tokenised docs (predictions may be given, e.g. with gold frames)."""
        clauses: list[Clause] = []
        frames: list[FrameInstance] = []
        mentions: list[Mention] = []
        docs = list(docs)
        for k, doc in enumerate(docs):
            if predictions is None:
                again = ungapped_text(doc)
                doc = docs[k] = self._annotate(again) if again is not None else doc
            repair_misread_imperatives(doc, self._is_verb, self._is_thing)
            repair_imperative_lemmas(doc)
            repair_noun_compounds(doc, self._is_noun)
            repair_to_nouns(doc, self._is_thing)
            repair_pronoun_pps(doc)
            repair_conjoined_goal_pps(doc)
            repair_purpose_infinitives(doc)
            repair_reported_subjects(doc)
            preds = (self.identifier.predict(doc) if predictions is None else predictions[k])
            preds = [p for p in preds if p.frame is not None]
            # "put it back where it belongs": the clause says where, it is no step of its own
            placing = {p.target.head for p in preds if p.frame == "Placing"}
            preds = [p for p in preds if not (doc[p.target.head].head.i in placing
                                              and _where_its_place(doc[p.target.head]))]
            ranges = sorted(((clause_range(doc, p.target.head), p) for p in preds),
                            key=lambda rp: (rp[0].start, rp[0].head))
            first = len(clauses)
            item = k if flow else None
            text = doc.text  # built from the tokens on each access
            for offset, (rng, _) in enumerate(ranges):
                span = (doc[rng.start].idx, doc[rng.end - 1].idx + len(doc[rng.end - 1]))
                clauses.append(Clause(first + offset, span, text[span[0]:span[1]], item))
            heads = frozenset(p.target.head for p in preds)
            for offset, (_, pred) in enumerate(ranges):
                frames.append(self._match(doc, pred, first + offset, item, heads))
            mentions += self._mentions(doc, k, [r for r, _ in ranges], first, heads)
        targets = [(f.item, f.target) for f in frames]
        done = []
        for f in frames:  # in reading order: a recovered role is salient for later pronouns
            f = self._recover(self._resolve(f, mentions, targets), mentions)
            done.append(f)
            implicit = [self._implicit(f, e, mentions) for e in f.elements
                        if e.rule == "recovered"]
            mentions += [m for m in implicit if m is not None]
        frames = done
        kind = "desire" if docs and is_desire(docs[0]) else "task"
        return ParsedInstruction(kind, tuple(frames), tuple(clauses),
                                 tuple(d.text for d in docs))

    # -- matching -------------------------------------------------------------------------
    def _match(self, doc, pred: FramePrediction, clause: int, item: int | None,
               heads: frozenset[int] = frozenset()) -> FrameInstance:
        target = pred.target
        frame = self.lexicon.frame(pred.frame)
        names = frozenset(fe.name for fe in frame.elements)
        particles = frozenset(target.lemma.split()[1:])
        deps = dependents(doc, target.head, particles)
        if target.pos in _STATE_POS:
            deps = subject_of_state(doc, target.head) + deps
        filled: dict[str, tuple[Dependent, str, str | None]] = {}
        taken_pps: dict[int, set[int]] = {}
        described: list[Dependent] = []  # verb PPs that say where the object before is
        # what the verb governs first: a phrase says more than a place adverb ("place the
        # novel back on the bookcase": "back" alone had been the Goal), and a PP of the verb
        # more than one of its object ("move the cup on the table to the sink")
        deps = sorted(deps, key=lambda d: d.on_object is not None or (
            d.relation.startswith("adv:") and d.relation not in ("adv:time", "adv:degree")))
        put_again = None  # "back" or "away": the thing goes to its place, unsaid
        for dep in deps:
            if dep.relation == "nsubj" and doc[dep.head].lower_ in _ROBOT:
                continue  # "could you ...": the addressee is the robot, the implicit agent
            if frame.name == "Placing" and (again := _its_own_place(doc, dep)) is not None:
                put_again = put_again or again
                continue  # "place the novel back", "put it back where it belongs"
            if dep.relation in _CLAUSAL and heads.intersection(range(dep.start, dep.end)) \
                    and _separate_clause(doc, target.head, dep):
                continue  # a clause with a frame of its own ("I'm cold, bring me ...")
            classes = self._classes(doc, dep.head)
            if dep.on_object is not None and "Clothing" in classes \
                    and "Person" in self._classes(doc, dep.on_object):
                continue  # "the person in green pyjamas": what they wear, not a place
            for rule in self.rules.candidates(frame.name, dep.relation, names,
                                              pred.lu or target.lu):
                if rule.element in filled and _where_it_is(filled[rule.element][0], dep,
                                                           filled):
                    # "move the cup on the table to the sink": which cup, then where to
                    described.append(filled.pop(rule.element)[0])
                if rule.element in filled or (dep.on_object is not None and (
                        rule.frame == "*" or rule.learned)):
                    continue
                if rule.cls is not None and rule.cls not in classes:
                    continue
                filled[rule.element] = (dep, rule)
                if dep.on_object is not None:
                    taken_pps.setdefault(dep.on_object, set()).add(dep.start)
                break
        spans = {}
        for name, (dep, _rule) in filled.items():
            start, end = dep.start, dep.end
            if dep.head in taken_pps:  # the object without the PPs given to the verb
                start, end = phrase(doc, doc[dep.head], frozenset(taken_pps[dep.head]))
            spans[name] = [start, end]
        for dep in described:
            left = next((n for n, sp in spans.items() if sp[1] == dep.start), None)
            if left is not None:
                spans[left][1] = dep.end
        for name, (dep, rule) in sorted(filled.items(), key=lambda kv: kv[1][0].start):
            if (rule.frame == "*" or rule.from_framenet) and _describes_neighbour(doc, dep):
                left = next((n for n, sp in spans.items() if sp[1] == dep.start), None)
                if left is not None:  # "the trash in the yard": a modifier of the object
                    spans[left][1] = spans.pop(name)[1]
        elements = [self._filler(doc, name, frame.name, start, end, filled[name][0].head,
                                 filled[name][1].name, filled[name][1].cls, item)
                    for name, (start, end) in spans.items()]
        elements = self._split_vessel(doc, frame.name, elements,
                                      {name: filled[name][0].head for name in spans}, item)
        elements.sort(key=lambda e: e.span)
        verb = doc[target.head]
        # "don't open the fridge"; "bring it without opening the fridge"
        negated = any(c.dep_ == "neg" for c in verb.children) or (
            verb.dep_ == "pcomp" and verb.head.lower_ == "without")
        lu = pred.lu or target.lu
        # said without its particle ("place it back"): the meta-task of "put back", whose
        # role defaults say where the thing goes
        named_as = f"put {put_again}.v" if put_again and "Goal" not in spans else lu
        return FrameInstance(frame.name, self.meta_task(frame.name, named_as),
                             lu, target.span, clause, round(pred.score, 6),
                             tuple(elements), (), item, negated)

    def _split_vessel(self, doc, frame: str, elements: list[RoleFiller],
                      heads: Mapping[str, int], item: int | None) -> list[RoleFiller]:
        """"pour a glass of milk": the milk is what flows and the glass where it goes (the
        taxonomy's ``vessel`` of the frame), when no place was said. A person the verb
        serves ("pour me a glass of milk", "pour me some juice") is no place to pour into:
        whom such a task is for, as in "make me a coffee"; the place is then unsaid, or
        the vessel. Unchanged when the contents are no food or drink."""
        for el in elements:
            into = self.taxonomy.vessel(frame, el.name)
            if into is None or el.name not in heads:
                continue
            place = next((e for e in elements if e.name == into), None)
            if place is not None and not (place.cls == "Person" and ":dative->" in place.rule):
                continue  # "pour a glass of milk into the jug": said as one thing
            kept = [e for e in elements if e is not place]
            vessel = doc[heads[el.name]]
            of = next((c for c in vessel.children if c.dep_ == "prep" and c.lower_ == "of"
                       and c.i == vessel.i + 1), None)
            contents = next((c for c in of.children if c.dep_ == "pobj"), None) \
                if of is not None else None
            if "Dishware" not in self._classes(doc, vessel.i) or contents is None \
                    or not self._classes(doc, contents.i) & {"Food", "Drink"}:
                return kept
            start = doc.char_span(*el.span, alignment_mode="expand").start
            fluid = self._filler(doc, el.name, frame, *phrase(doc, contents), contents.i,
                                 el.rule, None, item)
            goal = self._filler(doc, into, frame, start, of.i, vessel.i,
                                f"vessel:{frame}:{el.name}->{into}", None, item)
            return [*(e for e in kept if e is not el), fluid, goal]
        return elements

    def _filler(self, doc, name: str, frame: str, start: int, end: int, head: int, rule: str,
                cls: str | None, item: int | None) -> RoleFiller:
        tok = doc[head]
        span = (doc[start].idx, doc[end - 1].idx + len(doc[end - 1]))
        sense = self.taxonomy.sense(self._noun_key(doc, head))
        label = cls or self._label(sense.classes, self.taxonomy.allowed(frame, name))
        return RoleFiller(name, span, (tok.idx, tok.idx + len(tok)), doc[start:end].text,
                          sense.synset, label, rule, item=item)

    def _noun_key(self, doc, head: int) -> str:
        # remembered per doc: every modifier of a noun asks for the noun's key, and a long
        # run of compounds ("bag bag bag ...") made that quadratic
        keys = doc.user_data.setdefault("frameplan_noun_keys", {})
        if head not in keys:
            keys[head] = self._find_noun_key(doc, head)
        return keys[head]

    def _find_noun_key(self, doc, head: int) -> str:
        tok = doc[head]
        if tok.pos_ == "PRON":
            return tok.lower_
        # a name; the tagger also calls a common noun a PERSON now and then ("the bin"),
        # but a lower-case word WordNet does not know is still a name ("give lucas a cup")
        # and a lower-case noun WordNet knows, after an article, is never a name: names
        # take none ("the kitchen bin", tagged a proper noun and a PERSON)
        if (tok.ent_type_ == "PERSON" or tok.pos_ == "PROPN") and not (
                tok.text.islower() and self._is_noun(tok.lower_)
                and any(c.dep_ == "det" and c.lower_ in _ARTICLES for c in tok.children)):
            unknown = not self._is_noun(tok.lower_)
            if (tok.pos_ == "PROPN" and unknown) or (tok.ent_type_ == "PERSON" and (
                    tok.pos_ == "PROPN" or tok.text[:1].isupper() or unknown)):
                return "person"  # a name: the world model says who; the class is Person
        compounds = [c for c in tok.children if c.dep_ == "compound" and c.i < tok.i]
        lemma = tok.lemma_.lower() if tok.pos_ != "PROPN" else tok.lower_
        if compounds:
            key = "_".join([c.lower_ for c in compounds] + [lemma])
            if self.taxonomy.sense(key).synset is not None:
                return key
        before = doc[head - 1] if head else None
        if before is not None and before.head.i == head and before.dep_ in ("amod", "nmod"):
            # "remote control", WordNet's word, with an adjective; kept only when it says at
            # least what the head says ("back door" is WordNet's secret way in, not a door)
            key = self._one_noun(before, lemma)
            if key and self.taxonomy.classes_of(key) >= self.taxonomy.classes_of(lemma):
                return key
        after = doc[head + 1] if head + 1 < len(doc) else None
        if after is not None and after.pos_ not in ("NOUN", "PROPN") and after.head.i != head:
            key = f"{tok.lower_}_{after.lower_}"  # "watering can" with "can" read as a modal
            if key in self.taxonomy.spec.words or self.taxonomy.has_word(key):
                return key
        return lemma

    def _one_noun(self, modifier, lemma: str) -> str | None:
        """WordNet's word for an adjective and the noun after it ("remote_control")."""
        key = f"{modifier.lower_}_{lemma}"
        return key if self.taxonomy.has_word(key) else None

    def _is_noun(self, word: str) -> bool:
        return self.taxonomy.sense(word).synset is not None

    def _is_verb(self, word: str) -> bool:
        return bool(self.lexicon.units(word, "v"))

    def _is_thing(self, word: str) -> bool:
        """A noun a robot can go to: a place, furniture or an appliance; or a holdable
        thing or a person whose word FrameNet has no verb for ("towel", "grandma"; not
        "wash" or "cook")."""
        classes = self.taxonomy.classes_of(word)
        if classes & _PLACES:
            return True
        return bool(classes & _GOERS) and not self.lexicon.units(word, "v")

    def _classes(self, doc, head: int) -> frozenset[str]:
        return self.taxonomy.classes_of(self._noun_key(doc, head))

    @staticmethod
    def _label(classes: frozenset[str], allowed: Sequence[str] | None) -> str | None:
        if allowed:
            fit = [c for c in _LABEL_ORDER if c in classes and c in allowed]
            if fit:
                return fit[0]
        return next((c for c in _LABEL_ORDER if c in classes), None)

    # -- mentions -------------------------------------------------------------------------
    def _mentions(self, doc, item: int, ranges, first_clause: int,
                  targets: frozenset[int] = frozenset()) -> list[Mention]:
        out = []
        for tok in doc:
            if tok.lower_ in PRONOUNS or (tok.pos_ not in ("NOUN", "PROPN")
                                          and not self._noun_read_as_adjective(tok)):
                continue
            if tok.i in targets:
                continue  # a frame's word is a predicate, even when the tagger makes a
                # noun of a one-word step ("Slice.", "Toast."): never an entity
            if self._part_of_name(tok):
                continue
            inside = [(r.end - r.start, n) for n, r in enumerate(ranges)
                      if r.start <= tok.i < r.end]
            if inside:
                clause = first_clause + min(inside)[1]
            else:
                before = [n for n, r in enumerate(ranges) if r.start <= tok.i]
                clause = first_clause + (before[-1] if before else 0)
            if tok.dep_ in ("compound", "amod"):
                start, end = tok.i, tok.i + 1
            else:
                start, end = phrase(doc, tok)
                rights = [c.i for c in tok.children if c.i > tok.i and c.dep_ != "compound"]
                end = min([end, *rights]) if rights else end
                start = min(start, tok.i)
            key = self._noun_key(doc, tok.i)
            sense = self.taxonomy.sense(key)
            classes = sense.classes
            if key == "person":  # a name: its title or kin word may say more ("Mrs. Brown")
                for word in (tok, *(c for c in tok.children if c.dep_ == "compound")):
                    found = self.taxonomy.classes_of(word.lower_)
                    if "Person" in found:
                        classes = classes | found
            span = (doc[start].idx, doc[end - 1].idx + len(doc[end - 1]))
            out.append(Mention((item, tok.idx), clause, item, span, (tok.idx, tok.idx + len(tok)),
                               doc[start:end].text, key, classes, sense.synset,
                               tok.tag_ in ("NNS", "NNPS") or any(
                                   c.dep_ == "conj" for c in tok.children),
                               _SALIENCE.get(tok.dep_, 2)))
        return out

    def _part_of_name(self, tok) -> bool:
        """A modifier inside a noun WordNet names as a whole ("washing" of "the washing
        machine", "coffee" of "the coffee machine"): no entity of its own, unlike the
        modifier of a compound WordNet lacks ("fridge" of "the fridge door")."""
        if tok.dep_ not in ("compound", "amod") or tok.head.i <= tok.i:
            return False
        key = self._noun_key(tok.doc, tok.head.i)
        return tok.lower_ in key.split("_")[:-1] and (
            self.taxonomy.has_word(key) or key in self.taxonomy.spec.words)

    def _noun_read_as_adjective(self, tok) -> bool:
        """A household noun the tagger took for an adjective: before a noun ("the *oven*
        door"), a modifier like a compound noun; or heading its own phrase ("find *the
        remote* and bring it to me"), an entity a pronoun may refer to."""
        if tok.pos_ == "ADJ" and tok.dep_ in _ARGUMENT_DEPS \
                and any(c.dep_ == "det" for c in tok.children):
            return bool(self.taxonomy.classes_of(tok.lower_) - {"Object", "Location"})
        if tok.pos_ != "ADJ" or tok.dep_ != "amod" or tok.head.pos_ != "NOUN" \
                or tok.head.i != tok.i + 1:
            return False
        if self._one_noun(tok, tok.head.lemma_.lower()):
            return False  # "remote control": one noun, named by its head
        return bool(self.taxonomy.classes_of(tok.lower_) - {"Object", "Location"})

    # -- pronouns -------------------------------------------------------------------------
    def _resolve(self, frame: FrameInstance, mentions: list[Mention],
                 targets: Sequence[tuple[int | None, Span]] = ()) -> FrameInstance:
        changed = []
        item = frame.item or 0
        # a pronoun never stands for another argument of its own frame, but it may for an
        # entity inside a clause of its own ("when the plumber arrives, show him ...")
        own = [e.span for e in frame.elements
               if not any(i == frame.item and t != frame.target and e.span[0] <= t[0]
                          and t[1] <= e.span[1] for i, t in targets)]
        for el in frame.elements:
            word = el.text[el.head[0] - el.span[0]:el.head[1] - el.span[0]].lower()
            if word in _PARTS:
                changed.append(self._whole_of(el, frame, mentions, (item, el.head[0])))
                continue
            if word not in PRONOUNS:
                changed.append(el)
                continue
            allowed = self.taxonomy.recover_classes(frame.frame, el.name) or ("Object", "Person",
                                                                       "Location")
            if word in _PERSONAL:
                allowed = ("Person",)
            elif word == "there":  # a place, or a thing one puts things in or on
                allowed = ("Room", "Location", "Containable_Obj", "Supportable_Obj")
            position = (item, el.head[0])
            prior = [m for m in mentions if (m.item, m.head[0]) < position
                     and not (m.item == item and any(a <= m.head[0] < b for a, b in own))]
            before = [m for m in prior if _agrees(m, word)]
            if word in _PLURAL and not before:
                # "pick up the lego, put them in the box": a mass or collective noun, when
                # no plural was mentioned ("put ice cubes in a glass, pour the cola over
                # them": the cubes, though the glass is the container)
                before += [m for m in prior if not _agrees(m, word) and "Person" not in
                           m.classes and self.taxonomy.fits(m.classes, allowed)]
            elif word == "it" and not before:
                # "find the keys and give it to me": a plural thing said "it", when nothing
                # singular was mentioned
                before += [m for m in prior if m.plural and "Person" not in m.classes
                           and self.taxonomy.fits(m.classes, allowed)]
            # nearest clause first; in it the most salient, then the latest mention; a
            # mention whose class fits the role beats one that does not.
            # "there" is rather the place a PP named ("take the bag to the garage").
            ranked = sorted(before, key=lambda m: (
                not self.taxonomy.fits(m.classes, allowed), -m.clause,
                m.salience != 1 if word == "there" else m.salience, -m.order[1]))
            if not ranked:
                changed.append(el)
                continue
            found = ranked[0]
            source = found.antecedent or found
            changed.append(replace(el, synset=found.synset,
                                   cls=self._label(found.classes, allowed), rule="pronoun",
                                   refers_to=Origin(source.clause, source.span,
                                                    source.item if frame.item is not None
                                                    else None)))
            if word != "there":  # the pronoun now stands for the entity where it is
                mentions.append(replace(found, order=(item, el.head[0]), clause=frame.clause,
                                        item=item, head=el.head, salience=0,
                                        antecedent=source))
        return replace(frame, elements=tuple(changed))

    @staticmethod
    def _whole_of(el: RoleFiller, frame: FrameInstance, mentions: list[Mention],
                  position: tuple[int, int]) -> RoleFiller:
        """A part of some food said without the food ("put two slices in the toaster"):
        it refers to the food mentioned last before it. Inside a PP ("cut it into
        slices") or with "of" ("a piece of cake") it names its own thing."""
        words = el.text.lower().split()
        if not words or words[0] in _PREPOSITIONS or "of" in words:
            return el
        prior = [m for m in mentions if m.order < position and "Food" in m.classes
                 and m.lemma not in _PARTS and m.text.lower() not in _PARTS]
        if not prior:
            return el
        found = max(prior, key=lambda m: m.order)
        source = found.antecedent or found
        return replace(el, synset=found.synset, cls="Food", rule="pronoun",
                       refers_to=Origin(source.clause, source.span,
                                        source.item if frame.item is not None else None))

    # -- recovery -------------------------------------------------------------------------
    @staticmethod
    def _implicit(frame: FrameInstance, el: RoleFiller,
                  mentions: list[Mention]) -> Mention | None:
        """The recovered entity as a mention at the frame's target, standing for its source."""
        item = frame.item or 0
        where = ((el.recovered_from.item if el.recovered_from else None) or 0, el.span, el.head)
        source = next((m for m in mentions if (m.item, m.span, m.head) == where
                       and m.antecedent is None), None)
        if source is None:
            return None
        return replace(source, order=(item, frame.target[0]), clause=frame.clause, item=item,
                       head=frame.target, salience=0, antecedent=source, implicit=True)

    def _fitting_element(self, frame: str, group: Sequence[str],
                         classes: frozenset[str]) -> str | None:
        """The element of ``group`` the entity fits by its most specific class: a window
        is Closure's Container_portal (a Door), a fridge its Containing_object."""
        best = None
        for n, fe in enumerate(group):
            fit = [_LABEL_ORDER.index(c) if c in _LABEL_ORDER else len(_LABEL_ORDER)
                   for c in classes if c in (self.taxonomy.recover_classes(frame, fe) or ())]
            if fit and (best is None or (min(fit), n) < best[0]):
                best = ((min(fit), n), fe)
        return best[1] if best else None

    def _recover(self, frame: FrameInstance, mentions: list[Mention]) -> FrameInstance:
        have = {e.name for e in frame.elements}
        # (item, head) of the frame's own fillers: an element's item is its frame's unless
        # it was recovered, and a single text is item 0
        used = {(e.item if e.item is not None else frame.item or 0, e.head)
                for e in frame.elements}
        # no recovered filler is a noun the frame names itself, or what its pronoun stands
        # for ("grab the rag, ..., put back the rag": not on the rag; "take the bag ...,
        # put it down": not on the bag)
        referred = {(e.refers_to.clause, e.refers_to.span) for e in frame.elements
                    if e.refers_to is not None}
        named = {(m.antecedent or m).lemma for m in mentions
                 if (m.item, m.head) in used or (m.clause, m.span) in referred}
        added, missing = [], []
        for group in self.taxonomy.recoverable(frame.frame):
            if have.intersection(group):
                continue
            found = None
            earlier = [m for m in mentions if m.clause < frame.clause and not m.implicit
                       and (m.antecedent or m).lemma not in named]
            for m in sorted(earlier, key=lambda m: (m.clause, m.order), reverse=True):
                name = self._fitting_element(frame.frame, group, m.classes)
                if name is not None:
                    found = (name, m)
                    break
            if found is None:
                missing.append(group[0])
                continue
            name, m = found
            m = m.antecedent or m
            flow_item = m.item if frame.item is not None else None
            added.append(RoleFiller(
                name, m.span, m.head, m.text, m.synset,
                self._label(m.classes, self.taxonomy.allowed(frame.frame, name)), "recovered",
                recovered_from=Origin(m.clause, m.span, flow_item), item=flow_item))
        if not added and not missing:
            return frame
        return replace(frame, elements=frame.elements + tuple(added), unspecified=tuple(missing))


#: Prepositions of a PP that, right after another argument, usually describes that argument.
_LOCATIVE = frozenset({"prep:in", "prep:on", "prep:near", "prep:at", "prep:under",
                       "prep:above", "prep:behind", "prep:beside", "prep:next_to",
                       "prep:in_front_of", "prep:on_top_of", "prep:inside", "prep:below",
                       "prep:by", "prep:underneath", "prep:beneath", "prep:over"})


def _describes_neighbour(doc, dep: Dependent) -> bool:
    """A locative PP that only a generic rule would give the verb ("the child in the blue
    pajamas", "the closet at the end"), not a time ("at eight", "in the morning")."""
    if dep.relation not in _LOCATIVE or dep.on_object is not None:
        return False
    tok = doc[dep.head]
    return not (tok.like_num or tok.ent_type_ in ("DATE", "TIME")
                or tok.lemma_.lower() in TIME_NOUNS)


#: Verbs of a "where" clause that name a thing's usual place ("where it belongs").
_PLACE_VERBS = frozenset({"belong", "go", "live", "stay", "be", "find", "keep"})


def _its_own_place(doc, dep: Dependent) -> str | None:
    """"back" or "away" when ``dep`` says only that a thing goes to its own place: the
    adverb "back" or "away" ("place the novel back"), or a "where" clause of its usual
    place ("where it belongs", "where you found it": back); else None."""
    if dep.relation in ("adv:back", "adv:away"):
        return dep.relation[4:]
    if dep.relation == "advcl" and _where_its_place(doc[dep.head]):
        return "back"
    return None


def _where_its_place(verb) -> bool:
    """Whether ``verb`` heads a clause of a thing's usual place ("where it belongs")."""
    return verb.dep_ == "advcl" and verb.lemma_.lower() in _PLACE_VERBS and any(
        c.lower_ == "where" and c.dep_ == "advmod" for c in verb.children)


#: Relations of a PP of direction (where a thing goes, never where it is).
_TOWARDS = frozenset(f"prep:{p}" for p in TO_PREPS)


def _where_it_is(earlier: Dependent, later: Dependent,
                 filled: Mapping[str, tuple[Dependent, object]]) -> bool:
    """Whether a locative PP of the verb that took an element says where the object just
    before it is, because a PP of direction for the same element follows it at once ("move
    the cup on the table to the sink"; spaCy hangs both PPs on the verb)."""
    return (later.relation in _TOWARDS and later.on_object is None
            and earlier.on_object is None and earlier.relation.startswith("prep:")
            and earlier.relation not in _TOWARDS and earlier.end == later.start
            and any(d.end == earlier.start and d.relation in ("dobj", "obj")
                    for d, _ in filled.values()))


def _separate_clause(doc, head: int, dep: Dependent) -> bool:
    """A clausal dependent that is a sentence of its own rather than the target's argument:
    it comes first ("I'm cold, bring me a blanket") or after a comma or semicolon."""
    if dep.start < head:
        return True
    seps = _separators(doc)
    k = bisect.bisect_right(seps, head)
    return k < len(seps) and seps[k] < dep.start


def _separators(doc) -> list[int]:
    """Indexes of the doc's commas, semicolons and colons, found once per doc (a long
    text has many targets, each asking)."""
    seps = doc.user_data.get(_SEPARATORS)
    if seps is None:
        seps = doc.user_data[_SEPARATORS] = [t.i for t in doc if t.text in (",", ";", ":")]
    return seps


_SEPARATORS = ("frameplan", "separators")


def _agrees(m: Mention, word: str) -> bool:
    """Number and person agreement between a pronoun and a mention."""
    if word in _PLURAL:
        return m.plural or "Person" in m.classes
    if word in _PERSONAL:
        return "Person" in m.classes and _OTHER_GENDER[word] not in m.classes
    if word in ("it", "this", "that", "one"):
        return "Person" not in m.classes and not (m.plural and word == "it")
    return True
