"""Semantic equivalence (SE) of tasks, and the index that finds equivalent ones quickly.

Two frame instances are semantically equivalent when they are the same meta-task with
compatible roles, after normalisation:

- *frames*: the same frame (any of its lexical units, FrameNet's synonymy, as long as the
  Re-FrameNet definition does not give the two units different conditions, as open.v and
  close.v), or frames related by FrameNet Inheritance that the planner can plan (Getting
  and Taking), or a curated pair (``frame_equivalences.tsv``: Giving and Bringing), each with
  the correspondence of their elements;
- *roles*: the same core elements are filled (after the correspondence; the agent and roles
  recovered from context are not compared), and each pair of fillers is compatible: the
  same word or WordNet sense, one sense a hypernym of the other ("the glass", "an object"),
  both persons, or one a generic word ("someone", "it", "an object"). A pronoun the parser
  resolved is compared by its antecedent's sense ("switch it on", after "go to the
  kettle", is not "turn on the light").

So "give them an aspirin" ≡ "give someone an object" ≡ "take an object to someone".
Without FrameNet (the AM round) only tasks with the same normalised text are equivalent.

The task index keeps the store's titles by their first word (the verb of an imperative)
and parses a title only when a query's frames could evoke it, caching the parse: SE search
never scans, nor parses, every task for every step.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass

from frameplan.knowledge.frame_equivalences import FrameEquivalence
from frameplan.knowledge.hypernyms import Hypernyms
from frameplan.knowledge.lexicon import Lexicon
from frameplan.knowledge.primitives import PrimitiveTable
from frameplan.knowledge.reframenet import ReFrameNet
from frameplan.knowledge.text import normalize
from frameplan.planning.grounding import (
    OBJECT_WORDS,
    PERSON_WORDS,
    PRONOUNS,
    USER_WORDS,
    purpose_of,
    singulars,
    split_phrase,
    stem,
    words_of,
)
from frameplan.types import FrameInstance, ParsedInstruction, RoleFiller

IDENTITY = "identity"
#: Elements never compared: who acts is the robot, whoever the text names.
_AGENTS = frozenset({"Agent", "Donor", "Deliverer", "Supplier", "Self_mover", "Recipient_agent",
                     "Cook", "Perceiver", "Perceiver_agentive", "Cognizer", "Cognizer_agent",
                     "Speaker", "Helper", "Experiencer", "Captor", "Offerer", "Operator"})


@dataclass(frozen=True)
class Correspondence:
    """How an instance of one frame reads as an instance of ``frame``."""

    frame: str
    element_map: tuple[tuple[str, str], ...]  # (element of the source frame, of ``frame``)
    conditions: tuple[tuple[str, str, str], ...] = ()  # (frame, element, class) to hold
    source: str = IDENTITY

    def element(self, name: str) -> str:
        return dict(self.element_map).get(name, name)


class FrameEquivalences:
    """Which frames' instances may be equivalent, and how their elements correspond."""

    def __init__(self, lexicon: Lexicon, plannable: Iterable[str],
                 curated: Iterable[FrameEquivalence] = ()) -> None:
        self.lexicon = lexicon
        plannable = frozenset(plannable)
        self._links: dict[str, list[Correspondence]] = {}
        for rel in lexicon.relations:
            if rel.type == "Inheritance" and rel.parent != rel.child \
                    and rel.parent in plannable and rel.child in plannable:
                self._link(rel.parent, rel.child, rel.element_map, (), f"FrameNet {rel.type}")
        for eq in curated:
            conditions = tuple((eq.other, e, c) for e, c in eq.conditions)
            self._link(eq.frame, eq.other, eq.element_map, conditions, eq.source)

    def _link(self, a: str, b: str, pairs, conditions, source: str) -> None:
        self._links.setdefault(a, []).append(Correspondence(b, tuple(pairs), conditions,
                                                            source))
        self._links.setdefault(b, []).append(Correspondence(
            a, tuple((y, x) for x, y in pairs), conditions, source))

    def of(self, frame: str) -> tuple[Correspondence, ...]:
        """The frame itself first, then its equivalent frames."""
        return (Correspondence(frame, ()), *self._links.get(frame, ()))

    def verbs(self, frame: str, library: ReFrameNet | None = None) -> frozenset[str]:
        """First words of the verbs that evoke ``frame`` or an equivalent frame."""
        out: set[str] = set()
        for corr in self.of(frame):
            units = list(self.lexicon.frames[corr.frame].lexical_units) \
                if corr.frame in self.lexicon.frames else []
            if library is not None and corr.frame in library.by_frame:
                units += library.for_frame(corr.frame).lexical_units
            out |= {u.rpartition(".")[0].split()[0].lower() for u in units if u.endswith(".v")}
        return frozenset(out)


class Equivalence:
    """The SE test between two frame instances of parsed texts."""

    def __init__(self, frames: FrameEquivalences, library: ReFrameNet | None,
                 hypernyms: Hypernyms, classes_of: Callable[[str], frozenset[str]], *,
                 primitives: PrimitiveTable | None = None, frame_synonyms: bool = True) -> None:
        self.frames = frames
        self.library = library
        self.primitives = primitives
        self.hypernyms = hypernyms
        self.classes_of = classes_of
        self.frame_synonyms = frame_synonyms
        self._senses: dict[tuple[str, str, str, str], bool] = {}

    def match(self, a: FrameInstance, a_text: str, b: FrameInstance, b_text: str,
              ignore: frozenset[str] = frozenset()) -> Correspondence | None:
        """How ``a`` reads as ``b`` if the two are semantically equivalent, else None.
        ``*_text`` are the texts their spans index; ``ignore`` lists elements not compared."""
        for corr in self.frames.of(a.frame) if self.frame_synonyms else ():
            if corr.frame != b.frame:
                continue
            if corr.source == IDENTITY and not self._same_sense(a, b):
                continue
            mine = {corr.element(e.name): e for e in _compared(a, ignore)}
            theirs = {e.name: e for e in _compared(b, ignore)}
            if set(mine) != set(theirs):
                continue
            if not all(self.holds(a if a.frame == frame else b,
                                   a_text if a.frame == frame else b_text, element, cls)
                       for frame, element, cls in corr.conditions):
                continue
            if all(self.compatible(mine[k], a_text, theirs[k], b_text) for k in mine):
                return corr
        return None

    def _same_sense(self, a: FrameInstance, b: FrameInstance) -> bool:
        """Units of one frame mean the same unless the definition gives them different
        conditions, or they name different primitive actions (open.v and close.v)."""
        if a.lu == b.lu:
            return True
        key = (a.frame, a.lu, b.frame, b.lu)
        same = self._senses.get(key)
        if same is None:
            same = self._senses[key] = self._same_units(a, b)
        return same

    def _same_units(self, a: FrameInstance, b: FrameInstance) -> bool:
        if self.primitives is not None:
            def actions(f: FrameInstance) -> set[str]:
                return {v.action for v in self.primitives.for_frame(f.frame)
                        if v.named_by(f.frame, f.lu, synonyms=True)}
            mine, theirs = actions(a), actions(b)
            if mine and theirs and not mine & theirs:
                return False
        if self.library is None or a.frame not in self.library.by_frame:
            return True
        meta = self.library.for_frame(a.frame)
        return meta.for_lu(a.lu) == meta.for_lu(b.lu)

    def holds(self, frame: FrameInstance, text: str, element: str, cls: str) -> bool:
        """A correspondence's condition: the element's filler is of class ``cls``."""
        filler = frame.role(element)
        if filler is None:
            return False
        if cls == "Person":
            return _is_person(filler, text, self.classes_of)
        return filler.cls == cls or cls in self.classes_of(head_word(filler, text))

    def compatible(self, x: RoleFiller, x_text: str, y: RoleFiller, y_text: str) -> bool:
        """Whether two fillers may denote the same thing (see the module docstring)."""
        hx, hy = head_word(x, x_text), head_word(y, y_text)
        px, py = _is_person(x, x_text, self.classes_of), _is_person(y, y_text, self.classes_of)
        if px or py:
            return px and py and (_generic_person(hx) or _generic_person(hy) or hx == hy)
        said_x, said_y = _narrowing(x, hx), _narrowing(y, hy)
        if not (_said_fits(said_x, y, hy, said_y) and _said_fits(said_y, x, hx, said_x)):
            return False
        for general, other in ((x, hy), (y, hx)):
            purpose = purpose_of(general.text)
            if purpose is not None and head_word(general, x_text if general is x else y_text) \
                    in OBJECT_WORDS and other not in OBJECT_WORDS:
                # "something to eat" is no money
                return purpose.served_by(self.classes_of(other))
        # a pronoun the parser resolved is its antecedent, by the antecedent's sense
        # ("switch it on" after "go to the kettle" is no "turn on the light")
        rx, ry = _resolved(x, hx), _resolved(y, hy)
        if (hx in OBJECT_WORDS and not rx) or (hy in OBJECT_WORDS and not ry):
            return True
        if not (rx or ry) and set(singulars(hx)) & set(singulars(hy)):
            return True
        if x.synset is None or y.synset is None:
            return False
        return self.hypernyms.is_a(x.synset, y.synset) or self.hypernyms.is_a(y.synset, x.synset)


def head_word(filler: RoleFiller, text: str) -> str:
    """The filler's head word, lower case ("toys" in "from the toys")."""
    a, b = filler.head
    if 0 <= a < b <= len(text):
        return text[a:b].lower()
    words = words_of(filler.text)
    return words[-1] if words else ""


def _narrowing(filler: RoleFiller, head: str) -> frozenset[str]:
    """The words that say what a general word ("something", "an object") is like:
    "sweet" in "something sweet", "cold" in "something cold to drink"; none for a word
    that is not general, nor for a purpose ("something to eat") or a place ("something
    on the table"), which are compared by what they ask for."""
    if head not in OBJECT_WORDS:
        return frozenset()
    return frozenset(split_phrase(filler.text, head).described)


def _said_fits(said: frozenset[str], other: RoleFiller, other_head: str,
               other_said: frozenset[str]) -> bool:
    """Whether what a general word is said to be like fits the other filler: "something
    sweet" is no beer (nothing says a beer is sweet), nor "something hot to drink", but
    may be "something" or "a sweet apple"."""
    if not said:
        return True
    if other_head in OBJECT_WORDS:
        return not other_said or said <= other_said or other_said <= said
    return said <= set(words_of(other.text))


def _compared(frame: FrameInstance, ignore: frozenset[str]) -> list[RoleFiller]:
    return [e for e in frame.elements if e.rule != "recovered" and e.name not in _AGENTS
            and e.name not in ignore]


def _resolved(filler: RoleFiller, head: str) -> bool:
    """A pronoun whose antecedent the parser found, with a WordNet sense."""
    return filler.rule == "pronoun" and filler.synset is not None and head in PRONOUNS


def _is_person(filler: RoleFiller, text: str, classes_of) -> bool:
    word = head_word(filler, text)
    if _resolved(filler, word):  # "them" of "find the keys and give them to me": keys
        return filler.cls == "Person"
    return word in PERSON_WORDS or word in USER_WORDS or filler.cls == "Person" \
        or "Person" in classes_of(word)


def _generic_person(word: str) -> bool:
    return word in PERSON_WORDS or word in USER_WORDS


# -- the index -------------------------------------------------------------------------------


class TextIndex:
    """Texts of the store (task titles or desires) by their words, parsed on demand, in
    batches (spaCy parses a batch several times faster than one text at a time)."""

    def __init__(self, texts: Iterable[str],
                 parse_many: Callable[[list[str]], list[ParsedInstruction]], *,
                 first_word_only: bool, stopwords: frozenset[str] = frozenset()) -> None:
        self._parse_many = parse_many
        self._parsed: dict[str, ParsedInstruction] = {}
        self._by_word: dict[str, list[str]] = {}
        self.size = 0
        for text in texts:
            self.size += 1
            words = normalize(text).split()
            keys = words[:1] if first_word_only else [w for w in words if w not in stopwords]
            for word in {k for w in keys for k in (w, stem(w))}:
                self._by_word.setdefault(word, []).append(text)

    def candidates(self, words: Iterable[str]) -> list[str]:
        """Texts with one of ``words`` where the index looks (first word, or any), in
        store order, each once; their parses are made ready together."""
        found: dict[str, None] = {}
        for word in words:
            for text in self._by_word.get(word, ()):
                found[text] = None
        missing = [t for t in found if t not in self._parsed]
        if missing:
            self._parsed.update(zip(missing, self._parse_many(missing), strict=True))
        return list(found)

    def parsed(self, text: str) -> ParsedInstruction:
        if text not in self._parsed:
            self._parsed[text] = self._parse_many([text])[0]
        return self._parsed[text]

    @property
    def parsed_texts(self) -> frozenset[str]:
        """The texts parsed so far (what SE search has looked at)."""
        return frozenset(self._parsed)
