"""Grounding: which world entities a role filler of a frame instance denotes.

A filler is grounded from its words: "me" is the world's user; a person's name, pose,
gesture or clothes pick that person ("Lucas", "the sitting person in the kids room", "the
person in the red jacket"); a noun picks the entities of its class, by id or class noun, by
WordNet sense ("a drink" is anything whose class is a kind of beverage) or by taxonomy
class ("toys" are the entities in class Toy); modifiers that describe state or colour
("the dirty cup") and relations ("the apple on the shelf", "in the kitchen") narrow the
choice. A plural ("toys", "all the cups") denotes every candidate, an indefinite singular
("a cup") any one of them; a definite singular ("the cup") that several entities fit, none
of the words telling them apart, is a choice the speaker must make (the planner asks).
Pronouns and recovered roles denote what their antecedent denoted (the caller looks that
up); nothing matching is a ``GroundingFailure`` naming the role. An answer to "which cup?"
("the red one", "the one on the table", "the second") is grounded by the same code among
the options offered.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from functools import lru_cache

from frameplan.knowledge.hypernyms import Hypernyms
from frameplan.knowledge.taxonomy import Taxonomy, singular_forms
from frameplan.knowledge.vocabulary import ROBOT
from frameplan.planning.classes import CLASS_PREDICATES
from frameplan.planning.semantics import Atom
from frameplan.planning.world import STATE_WORDS, Entity, World

USER_WORDS = frozenset({"me", "i", "myself", "us", "we", "user", "speaker", "my"})
PERSON_WORDS = frozenset({"person", "someone", "somebody", "them", "him", "her", "they",
                          "he", "she", "people", "anyone", "anybody", "human", "everyone",
                          "everybody"})
#: Nouns for people a world describes by name, pose or clothes, not by class.
PERSON_NOUNS = frozenset({"man", "woman", "boy", "girl", "child", "kid", "guy", "lady",
                          "gentleman", "baby", "father", "mother", "dad", "mom", "mum",
                          "grandma", "grandpa", "grandmother", "grandfather", "son",
                          "daughter", "brother", "sister", "friend", "guest", "visitor",
                          "owner", "host", "adult", "teenager", "patient", "family",
                          "men", "women", "children", "kids", "guys", "ladies", "friends",
                          "guests", "visitors", "persons"})
OBJECT_WORDS = frozenset({"object", "thing", "something", "item", "stuff", "it", "one",
                          "this", "that", "these", "those", "anything"})
PRONOUNS = frozenset({"it", "them", "this", "that", "these", "those", "one", "ones", "him",
                      "her", "he", "she", "they", "there"})
_DETERMINERS = frozenset({"the", "a", "an", "some", "any", "my", "your", "his", "her", "its",
                          "our", "their", "this", "that", "these", "those", "one", "all",
                          "every", "each", "both", "of"})
_PLURAL_QUANTIFIERS = frozenset({"all", "every", "each", "both"})
_UNIVERSAL = frozenset({"all", "every", "each"})
_ADVERBS = frozenset({"here", "now", "please", "too", "again", "also"})
_INDEFINITE = frozenset({"a", "an", "any", "some", "one"})
#: How many things a phrase asks for ("two apples", "3 cups").
_CARDINALS = {"two": 2, "three": 3, "four": 4, "five": 5, "six": 6, "seven": 7, "eight": 8,
              "nine": 9, "ten": 10, "eleven": 11, "twelve": 12}
_DEFINITE = frozenset({"the", "this", "that", "my", "your", "his", "her", "its", "our",
                       "their"})
#: Words that pick an option by its place in the question ("the second one", "2").
ORDINALS = {"first": 0, "second": 1, "third": 2, "fourth": 3, "fifth": 4, "sixth": 5,
            "seventh": 6, "eighth": 7, "ninth": 8, "tenth": 9, "last": -1}
_POLITE = frozenset({"please", "thanks", "thank", "ok", "okay", "yes", "sure"})
_ORDINAL_FILLERS = frozenset({"the", "one", "option", "number", "no", "please", "it", "is",
                              "i", "mean", "want", "that"})
#: Prepositions that start a relation phrase, and the relation they ask for.
_RELATIONS = {"in": "in", "inside": "in", "into": "in", "within": "in", "at": "in",
              "from": "in", "on": "on", "onto": "on", "off": "on", "upon": "on",
              "near": "near", "beside": "near", "by": "near", "next": "near",
              "under": "near", "behind": "near", "wearing": "wearing", "with": "wearing",
              "who": "who", "that": "who"}
_LEADING = frozenset({"to", "from", "in", "into", "on", "onto", "at", "off", "out", "of",
                      "inside", "towards", "toward", "for", "up", "down", "over", "through",
                      "under", "by", "near", "with"})
_COLOURS = frozenset({"red", "blue", "green", "yellow", "black", "white", "grey", "gray",
                      "brown", "pink", "purple", "orange", "silver", "golden", "beige"})
#: Static predicates → the taxonomy class they stand for (holdable → Holdable_Obj).
_TYPE_CLASSES = {predicate: cls for cls, predicate in CLASS_PREDICATES.items()}
_PERSON = "person.n.01"
_WORD = re.compile(r"(?:[^\W_]|')+")  # letters of any script: "café", not "caf"
#: Characters that join or hide within a word (zero-width space and joiners, soft hyphen,
#: byte order mark): "co\u200bke" is the coke.
_INVISIBLE = re.compile("[\u00ad\u200b-\u200f\u2060\ufeff]")
#: How a grounding failure says a dish or drink asked for must be made first.
NOT_READY = "is ready to serve"
#: Words for every thing one can pick up (narrowed by where: "everything on the table").
EVERY_THING = frozenset({"everything", "all"})
#: Packages a food or drink is named in ("the cereal box", "the milk carton").
_PACKAGES = frozenset({"box", "carton", "packet", "pack", "jar", "tin", "can", "bottle",
                       "bag", "tub", "tube", "bar"})
@dataclass(frozen=True)
class Purpose:
    """What "something to drink" / "to eat" / "to write with" / "to read" is (a taxonomy
    class), and the classes it is not (a drink is Food too; flour is not eaten as it is)."""

    wanted: str
    unwanted: tuple[str, ...] = ()

    def served_by(self, classes: Iterable[str]) -> bool:
        classes = set(classes)
        return self.wanted in classes and not classes.intersection(self.unwanted)


_PURPOSES = {"to drink": Purpose("Drink"), "to eat": Purpose("Food", ("Drink", "Ingredient")),
             "drink from": Purpose("Drinking_vessel"), "drink out": Purpose("Drinking_vessel"),
             "write with": Purpose("Writing_implement"), "eat with": Purpose("Cutlery"),
             "cut with": Purpose("Cutting_implement"), "to read": Purpose("Reading_matter"),
             "play with": Purpose("Toy"), "to wear": Purpose("Clothing")}


#: nouns that name things by their purpose: where no entity is one, what serves it is
#: meant ("a snack" where no snack is: something to eat)
_BY_PURPOSE = {"snack": "to eat", "snacks": "to eat", "refreshment": "to drink",
               "refreshments": "to drink"}


def purpose_of(text: str) -> Purpose | None:
    """What a general word's purpose ("something to eat") asks for, or None."""
    return _PURPOSES.get(" ".join(words_of(text)[-2:]))


@dataclass(frozen=True)
class Referent:
    """The entities a filler may denote, best first; a plural filler denotes all of them."""

    entities: tuple[str, ...]
    plural: bool = False
    #: a definite singular that several entities fit: which one is the speaker's choice
    choice: bool = False

    @property
    def meant(self) -> tuple[str, ...]:
        """The entities it stands for when one must be taken: all of a plural, else the
        best."""
        return self.entities if self.plural else self.entities[:1]


@dataclass(frozen=True)
class GroundingFailure:
    """Why a role filler denotes nothing in the world."""

    role: str
    text: str
    reason: str

    @property
    def message(self) -> str:
        return f"{self.role} '{self.text}': {self.reason}"


@dataclass(frozen=True)
class Phrase:
    """A filler's words, split for grounding: determiners, modifiers, head, relations."""

    words: tuple[str, ...]
    head: str
    modifiers: tuple[str, ...]  # words between the determiners and the head
    relations: tuple[tuple[str, tuple[str, ...]], ...]  # (relation, words of its object)
    plural: bool
    indefinite: bool
    definite: bool = False
    universal: bool = False  # "all", "every", "each": every entity of the class
    trailing: tuple[str, ...] = ()  # words after the head: "(the person) raising their arm"
    count: int | None = None  # how many are asked for: "two apples"

    @property
    def described(self) -> tuple[str, ...]:
        """The words that say what it is like: its modifiers, and for a general word what
        follows it ("something cold to drink": cold), not a purpose's verb."""
        if self.head not in OBJECT_WORDS:
            return self.modifiers
        after = self.trailing[:self.trailing.index("to")] if "to" in self.trailing \
            else self.trailing  # not the purpose's verb: "something to cut with"
        return (*self.modifiers, *after)


def without_preposition(text: str) -> str:
    """A place phrase without the words that lead it ("out of the fridge": "the fridge"),
    for messages."""
    words = text.split()
    while len(words) > 1 and words[0].lower() in _LEADING:
        words.pop(0)
    return " ".join(words)


def words_of(text: str) -> tuple[str, ...]:
    return tuple(_WORD.findall(_INVISIBLE.sub("", text.lower()).replace("_", " ")))


def split_phrase(text: str, head: str | None = None) -> Phrase:
    """Split a noun phrase ("to the sitting person in the office") into its parts."""
    words = list(words_of(text))
    while words and words[0] in _LEADING:
        words.pop(0)
    quantifiers = set()
    count = None
    while words and (words[0] in _DETERMINERS
                     or (_cardinal(words[0]) is not None and len(words) > 1)):
        word = words.pop(0)
        number = _cardinal(word)
        if number is not None:
            count = number
        else:
            quantifiers.add(word)
    cut = next((i for i, w in enumerate(words) if i > 0 and w in _RELATIONS), len(words))
    core, rest = words[:cut], words[cut:]
    head_word = (head or "").lower()
    if head_word not in core:
        head_word = core[-1] if core else (head_word or "")
    position = len(core) - 1 - core[::-1].index(head_word) if head_word in core else len(core)
    modifiers = tuple(core[:position])
    relations: list[tuple[str, tuple[str, ...]]] = []
    while rest:
        relation = _RELATIONS[rest[0]]
        nxt = next((i for i, w in enumerate(rest) if i > 1 and w in _RELATIONS
                    and w not in ("with", "who", "that")), len(rest))
        obj = tuple(w for w in rest[1:nxt] if w not in ("to", "of", "is", "are"))
        if obj:
            relations.append((relation, obj))
        rest = rest[nxt:]
    plural = bool(quantifiers & _PLURAL_QUANTIFIERS) or is_plural(head_word) or (
        count is not None and count > 1)
    trailing = tuple(w for w in core[position + 1:]
                     if w not in _DETERMINERS and w not in PRONOUNS and w not in _ADVERBS)
    return Phrase(tuple(words), head_word, modifiers, tuple(relations), plural,
                  bool(quantifiers & _INDEFINITE), bool(quantifiers & _DEFINITE),
                  bool(quantifiers & _UNIVERSAL), trailing, count)


def _cardinal(word: str) -> int | None:
    """The number a word says ("two", "3", also in other scripts' digits), or None; a
    numeral of more than four digits is none (Python refuses very long ones, and no home
    has that many of a thing)."""
    if word in _CARDINALS:
        return _CARDINALS[word]
    return int(word) if word.isdecimal() and len(word) <= 4 else None


def is_plural(word: str) -> bool:
    """A plural noun by its ending ("toys", "dishes"); pronouns and mass nouns are not."""
    if word in PRONOUNS or word in USER_WORDS or word in PERSON_WORDS or len(word) < 4:
        return word in ("them", "they", "these", "those", "ones", "people")
    return word.endswith("s") and not word.endswith(("ss", "us", "is", "ics", "ews"))


def singulars(word: str) -> tuple[str, ...]:
    """The word and its candidate singular forms, likeliest first, for matching ids and
    class nouns."""
    return (word, *singular_forms(word))


def stem(word: str) -> str:
    """A crude stem so that "sitting" meets "sit" and "waves" meets "waving"."""
    for suffix in ("ing", "ed", "es", "s"):
        if word.endswith(suffix) and len(word) - len(suffix) >= 3:
            base = word[:-len(suffix)]
            if len(base) > 2 and base[-1] == base[-2]:
                base = base[:-1]
            return base
    return word


class Grounder:
    """Grounding in one world; what it knows of each entity is computed once."""

    def __init__(self, world: World, taxonomy: Taxonomy, hypernyms: Hypernyms) -> None:
        self.world = world
        self.taxonomy = taxonomy
        self.hypernyms = hypernyms
        self._synset = {e.id: taxonomy.sense(e.cls).synset for e in world.entities}
        hypernyms.prepare(self._synset.values())
        self._closure = {e.id: self.hypernyms.closure(s) if s else frozenset()
                         for e, s in ((e, self._synset[e.id]) for e in world.entities)}
        # the classes of its class noun, and those its declared types name (a world may
        # say that its "mouse" is holdable although WordNet's first mouse is an animal)
        self._classes = {e.id: taxonomy.classes_of(e.cls) | {
            _TYPE_CLASSES[t] for t in e.types if t in _TYPE_CLASSES} for e in world.entities}
        self._keys = {e.id: _entity_keys(e) for e in world.entities}
        self._persons = tuple(e for e in world.entities if "person" in e.types)
        self._person_words = {p.id: _person_words(p) for p in self._persons}
        self._names = {p.name.lower(): p.id for p in self._persons if p.name}
        # colour words: the common ones and any the world's entities are said to have
        self._colours = _COLOURS | {c.lower() for e in world.entities
                                    for k, c in e.attributes if k == "color"}
        # the synset that defines each kind ("toy" is plaything.n.01, the class Toy); the
        # affordance classes (Holdable_Obj, Location, ...) are not kinds a noun names
        self._anchors: dict[str, set[str]] = {}
        for cls in taxonomy.spec.classes.values():
            if cls.synsets and not cls.name.endswith("_Obj") \
                    and cls.name not in ("Object", "Location"):
                self._anchors.setdefault(cls.synsets[0], set()).add(cls.name)
        self._kinds = frozenset(c for names in self._anchors.values() for c in names)

    def classes(self, entity: str) -> frozenset[str]:
        """The taxonomy classes of an entity (of its class noun); robot and user words have
        none."""
        return self._classes.get(entity, frozenset())

    # -- one filler ----------------------------------------------------------------------
    def refer(self, role: str, text: str, head: str | None, synset: str | None,
              state: frozenset[Atom], bound: Mapping[str, tuple[str, ...]] | None = None,
              *, by_id: bool = True) -> Referent | GroundingFailure:
        """The entities ``text`` denotes in ``state``; ``bound`` maps generic words
        (binding keys, see ``binding_key``) to the entities an enclosing task gave them.
        ``by_id=False``: an entity whose id is the bare noun is one candidate of its class
        among the others, not the only one ("the milk" in the shopping bag, not the milk).
        """
        both = self._conjoined(role, text, state, bound, by_id)
        if both is not None:
            return both
        phrase = split_phrase(text, head)
        if not phrase.head:
            return GroundingFailure(role, text, "there is no noun to ground")
        key = binding_key(phrase.head)
        if bound and key in bound:
            return Referent(bound[key], phrase.plural and len(bound[key]) > 1)
        if phrase.head in USER_WORDS:
            if self.world.user is None:
                return GroundingFailure(role, text, "the world names no user (\"me\")")
            return Referent((self.world.user,))
        if phrase.head == "here":
            # where the one speaking is ("come here", "bring it here" after "go to the
            # kitchen"); where the robot is when the world names no user
            if self.world.user is not None and self.world.user in self._classes:
                return Referent((self.world.user,))
            return Referent(tuple(a[2] for a in state if a[:2] == ("at", ROBOT)))
        # a name before a noun for a thing modifies it: "the baby bottle" is no person
        head_classes = self.taxonomy.classes_of(phrase.head)
        content = self._content(phrase, head_classes)
        if content is not None:
            # "a glass of milk": the milk is what is wanted, not an empty glass
            got = self.refer(role, content, None, None, state, bound, by_id=by_id)
            if isinstance(got, GroundingFailure):
                return GroundingFailure(role, text, got.reason)
            # served as it is: "a cup of tea" is a drink of tea, not the tea bags; or from
            # a full vessel named for it ("a glass of water": the water bottle's)
            word = content.split()[-1]
            kinds = self.taxonomy.classes_of(word) & {"Food", "Drink"}
            if not kinds:  # "the box of tissues": the tissues, served or not
                return got
            served = tuple(e for e in got.entities if self._classes[e] & kinds
                           or (word in e.split("_") and ("filled", e) in state))
            if not served:
                return GroundingFailure(role, text, f"no {content.split()[-1]} {NOT_READY}")
            return Referent(served, got.plural and len(served) > 1, got.choice)
        packed = self._packaged(role, text, phrase, state, bound, by_id)
        if packed is not None:
            return packed
        thing = bool(head_classes) and "Person" not in head_classes
        named = [self._names[w] for w in (*(() if thing else phrase.modifiers), phrase.head)
                 if w in self._names]
        if named:
            return Referent(tuple(dict.fromkeys(named)), len(set(named)) > 1)
        if phrase.head in PERSON_WORDS or phrase.head in PERSON_NOUNS:
            return self._person(role, text, phrase, state)
        name = _name_said(text, phrase.head)
        if name is not None and synset and self.hypernyms.is_a(synset, _PERSON):
            # a person's name no one of the world has ("give the cup to Zorblax"): not
            # whichever person comes first
            return GroundingFailure(role, text, f"nothing called {name} in the world")
        if phrase.head in PRONOUNS:
            return GroundingFailure(role, text, "the pronoun refers to nothing mentioned "
                                                "before")
        # "something to drink", also "... from the kitchen" (a relation that narrows it)
        purpose = purpose_of(text) or purpose_of(" ".join((phrase.head, *phrase.trailing)))
        general = phrase.head in OBJECT_WORDS
        modifiers = phrase.described  # "something cold (to drink)"
        if general and purpose is not None:  # "something to drink"
            candidates = self._serving(purpose, state)
        elif (general and any(w in STATE_WORDS or w in self._colours for w in modifiers)) \
                or phrase.head in EVERY_THING:  # "something cold", "everything on it"
            holdable = self.world.by_type.get("holdable", frozenset())
            candidates = [e for e in self.world.ids if e in holdable]
        else:
            # "all the curtains": not only the world's "curtains", every curtain
            candidates = self._by_noun(phrase, synset, by_id and not phrase.universal)
        if phrase.head in EVERY_THING and not phrase.relations:
            return GroundingFailure(role, text, f"'{phrase.head}' needs a place "
                                                f"('{phrase.head} on the table')")
        if not candidates and phrase.head in _BY_PURPOSE:
            candidates = self._serving(_PURPOSES[_BY_PURPOSE[phrase.head]], state)
        if not candidates and general:
            return GroundingFailure(role, text, f"'{phrase.head}' is general and no task "
                                                "said what it is")
        if not candidates:
            # a capital a sentence may begin with is no name ("Touch face")
            if name is not None and not text.startswith(name) \
                    and not self.taxonomy.sense(phrase.head).synset:
                return GroundingFailure(role, text, f"nothing called {name} in the world")
            return GroundingFailure(role, text, f"no entity of class {self._class_word(phrase)}"
                                                " in the world")
        roomed = self._in_rooms_said(candidates, modifiers, state)
        if not roomed:
            return GroundingFailure(role, text, f"no {self._class_word(phrase)} is in the "
                                                f"{' '.join(self._room_words(modifiers)[0])}")
        candidates = self._modified(roomed, modifiers, state, phrase.head)
        if not candidates:  # name the words that narrowed, not "hot water" of a bottle
            said = [w for w in modifiers if self._describes(w)]
            subject = "nothing" if general else f"no '{phrase.head}'"  # "something hot"
            return GroundingFailure(role, text, f"{subject} is {' '.join(said or modifiers)}")
        for relation, obj in phrase.relations:
            narrowed = self._related(candidates, relation, obj, state)
            if isinstance(narrowed, GroundingFailure) and by_id:
                # "the curtains in the bedroom": not the world's "curtains", which hang in
                # the living room, but whichever of the class are there
                return self.refer(role, text, head, synset, state, bound, by_id=False)
            if isinstance(narrowed, GroundingFailure):
                return GroundingFailure(role, text, narrowed.reason)
            candidates = narrowed
        if phrase.head in EVERY_THING:
            return Referent(tuple(candidates), True)
        if phrase.count is not None and phrase.count > 1:
            # "bring me two apples": two of them, or say that there are fewer
            if len(candidates) < phrase.count:
                many = len(candidates)
                return GroundingFailure(role, text, f"{phrase.count} are asked for and only "
                                                    f"{many} {'is' if many == 1 else 'are'} "
                                                    f"in the world")
            return Referent(tuple(candidates[:phrase.count]), True)
        return Referent(tuple(candidates), phrase.plural, _is_choice(phrase, candidates))

    def _serving(self, purpose: Purpose, state: frozenset[Atom]) -> list[str]:
        """The entities that serve a purpose, those at hand first: clean ones before dirty
        ones, and what lies in the open before what is shut in a closed container
        ("something to eat": the apple on the counter, not the bread in the cupboard)."""
        def rank(entity: str) -> tuple[bool, bool]:
            return (("dirty", entity) in state,
                    any(("closed", h) in state for h in holders(entity, state)))
        return sorted((e for e in self.world.ids if purpose.served_by(self._classes[e])),
                      key=rank)

    def _conjoined(self, role: str, text: str, state: frozenset[Atom],
                   bound: Mapping[str, tuple[str, ...]] | None, by_id: bool
                   ) -> Referent | None:
        """"an orange and a banana": each conjunct grounded by itself, all of them together
        (the best of each singular one), a list too ("the ball, the doll and the teddy");
        None unless every conjunct denotes something, so that "the black and white cat" is
        one phrase."""
        words = text.replace(",", " , ").split()
        cuts = [i for i, w in enumerate(words) if w.lower() in ("and", ",")
                and 0 < i < len(words) - 1]
        if not any(words[i].lower() == "and" for i in cuts):
            return None
        parts = [p for p in (" ".join(words[a + 1:b]) for a, b in zip(
            [-1, *cuts], [*cuts, len(words)], strict=True)) if p]
        entities: list[str] = []
        for part in parts:
            got = self.refer(role, part, None, None, state, bound, by_id=by_id)
            if not isinstance(got, Referent) or not got.entities:
                return None
            entities += got.meant
        return Referent(tuple(dict.fromkeys(entities)), True)

    def _content(self, phrase: Phrase, head_classes: frozenset[str]) -> str | None:
        """What a dish or a glass is said to hold ("a glass of milk", "a bowl of
        cereal"): the words after "of", when they name food or a drink; or what a package
        holds ("the box of tissues"), when they name a thing one can hold."""
        package = phrase.head in _PACKAGES
        if not ("Dishware" in head_classes or package) or "of" not in phrase.words:
            return None
        at = phrase.words.index("of")
        if at == 0 or phrase.words[at - 1] != phrase.head:
            return None
        rest = []
        for w in phrase.words[at + 1:]:
            if w in _RELATIONS:
                break
            rest.append(w)
        wanted = {"Food", "Drink", "Holdable_Obj"} if package else {"Food", "Drink"}
        if not rest or not self.taxonomy.classes_of(rest[-1]) & wanted:
            return None
        return " ".join(("the", *rest) if phrase.definite else rest)

    def _packaged(self, role: str, text: str, phrase: Phrase, state: frozenset[Atom],
                  bound: Mapping[str, tuple[str, ...]] | None, by_id: bool
                  ) -> Referent | None:
        """"the cereal box", "the milk carton": a package named for the food or drink it
        holds is that food or drink, when no entity is called by the compound (the
        water_bottle is one) and the world has the food; else None."""
        if phrase.head not in _PACKAGES or not phrase.modifiers:
            return None
        food = phrase.modifiers[-1]
        compound = f"{food}_{phrase.head}"
        if not self.taxonomy.classes_of(food) & {"Food", "Drink"} or any(
                compound in keys for keys in self._keys.values()) or any(
                e == compound or e.endswith(f"_{compound}") for e in self.world.ids):
            return None
        got = self.refer(role, " ".join(("the", food) if phrase.definite else (food,)),
                         None, None, state, bound, by_id=by_id)
        if not isinstance(got, Referent):
            return None
        # what is said of the package is said of the food in it ("the empty milk carton")
        kept = self._modified(list(got.entities), phrase.modifiers[:-1], state, food)
        return Referent(tuple(kept), got.plural, got.choice) if kept else None

    def is_room(self, entity: str) -> bool:
        found = self.world.entity(entity)
        return found is not None and "room" in found.types

    def called(self, entity: str, noun: str) -> bool:
        """Whether ``noun`` is a word for ``entity``: the last word of its id or class noun
        (the trash_bag is a bag, the coffee_machine no coffee), or a WordNet hypernym of
        its sense (the coke is a drink)."""
        forms = set(singulars(noun))
        if any(k.rsplit("_", 1)[-1] in forms for k in (entity, *self._keys.get(entity, ()))):
            return True
        synset = next((s for s in (self.taxonomy.sense(f).synset for f in forms) if s), None)
        return synset is not None and synset in self._closure.get(entity, frozenset())

    def _class_word(self, phrase: Phrase) -> str:
        """The class a head noun names, singular when the taxonomy knows the singular, with
        the modifier it is a compound noun with ("washing machine")."""
        forms = singulars(phrase.head)
        # a singular WordNet has before one only a compound reading gives a sense
        # ("groceries": grocery, not "grocerie", a compound of Erie)
        word = next((f for f in forms[1:] if self.taxonomy.has_word(f)), None) or next(
            (f for f in forms[1:] if self.taxonomy.sense(f).synset), forms[0]) \
            if is_plural(phrase.head) else phrase.head
        return self._compound(phrase, word) or word

    def _by_noun(self, phrase: Phrase, synset: str | None, by_id: bool = True) -> list[str]:
        """Entities the head noun names: one whose id it is with the most of the phrase's
        words ("the kids room"); else every
        entity that is one: of the taxonomy class the noun defines ("toys" are the class
        Toy), or of that class noun or a WordNet hyponym of its sense ("a drink" is the
        milk)."""
        ordered = singulars(phrase.head)
        forms = set(ordered)
        names = forms | {"_".join([*phrase.modifiers[i:], w]) for w in forms
                         for i in range(len(phrase.modifiers))}
        ids = self.world.ids
        compounds = names - forms
        # the id, or a class noun with the phrase's modifiers, naming the most words: "the
        # kids bed" is the kids_bed, not also the bed; "a tea bag" the tea_bags, not the bag
        # (an id before a class noun of as many words: "the trash bag" is the trash_bag)
        # (and of those, one that is the noun as said: "my glasses" are not also the glass)
        said = phrase.head
        matched = {e: max((n.count("_"), n == e, n == said or n.endswith("_" + said))
                          for n in ({e} | self._keys[e]) & names)
                   for e in ids if e in names or self._keys[e] & compounds}
        if matched:
            best = max(matched.values())
            if best[:2] != (0, False) and (by_id or best[0]):
                return [e for e in ids if matched.get(e) == best]
        else:  # a compound said as one word: "the toybox" is the toy_box
            joined = [e for e in ids if any("_" in k and k.replace("_", "") in forms
                                            for k in ({e} | self._keys[e]))]
            if joined:
                return joined
        if phrase.head in OBJECT_WORDS:
            return []  # "the object" of a general task means what the task was bound to
        if synset is None:
            synset = next((s for s in (self.taxonomy.sense(f).synset for f in ordered) if s),
                          None)
        by_class = [e for e in ids if self._keys[e] & names]
        anchored = self._anchors.get(synset, set()) if synset else set()
        specific = {c for c in anchored if not any(
            c != o and c in self.taxonomy.ancestors(o) for o in anchored)}
        if specific:
            members = {e for e in ids if specific & self._classes[e]}
            return [e for e in ids if e in members or e in by_class]
        if synset is None:
            return by_class or self._by_kind_of_word(forms) or self._by_word_of_name(forms)
        below = {e for e in ids if synset in self._closure[e]}
        found = [e for e in ids if e in below or e in by_class]
        if found:
            return found
        named = self._by_word_of_name(forms)
        if self._compound(phrase, phrase.head):
            # a compound that is a kind of its own ("the washing machine") is not whatever
            # shares its head word (the coffee machine), only a thing of a kind that
            # includes it ("the dining table" may be the table)
            named = [e for e in named if self.hypernyms.is_a(synset, self._synset[e])]
        return named

    def _compound(self, phrase: Phrase, head: str) -> str | None:
        """The compound noun of the last modifier and the head when WordNet knows it and
        the modifier is a noun, not a word that describes ("fresh water" is water)."""
        if not phrase.modifiers:
            return None
        modifier = phrase.modifiers[-1]
        if self._describes(modifier) or not self.taxonomy.has_word(modifier):
            return None
        compound = f"{modifier} {head}"
        return compound if self.taxonomy.has_word(compound) else None

    def _by_kind_of_word(self, forms: set[str]) -> list[str]:
        """Entities of the kind the taxonomy's ``words`` file a noun WordNet lacks under
        ("clothe", ConceptNet's lemma of clothes, is Clothing)."""
        kinds = {c for f in forms for c in self.taxonomy.classes_of(f)} & self._kinds
        specific = {c for c in kinds if not any(
            c != o and c in self.taxonomy.ancestors(o) for o in kinds)}
        return [e for e in self.world.ids if specific & self._classes[e]]

    def _by_word_of_name(self, forms: set[str]) -> list[str]:
        """Entities whose id or class noun has the noun as one of its words ("the trash"
        for the trash_can), when nothing names it better."""
        return [e for e in self.world.ids
                if any(forms & set(k.split("_")) for k in (e, *self._keys[e]))]

    def _room_words(self, modifiers: Sequence[str]) -> tuple[tuple[str, ...], set[str]]:
        """The modifiers that name rooms of the world ("kitchen" of "the kitchen cabinet",
        "living room" of "the living room lamp") and those rooms."""
        rooms = self.world.by_type.get("room", frozenset())
        for size in (2, 1):
            for i in range(len(modifiers) - size + 1):
                words = tuple(modifiers[i:i + size])
                name = "_".join(words)
                found = {r for r in rooms if r == name or name in self._keys[r]}
                if found:
                    return words, found
        return (), set()

    def _in_rooms_said(self, candidates: list[str], modifiers: Sequence[str],
                       state: frozenset[Atom]) -> list[str]:
        """The candidates in the room a modifier names: "the kitchen cabinet" is none in
        the bathroom. A candidate whose own name has the word stays ("the kitchen_sink"),
        and so does a room itself."""
        words, rooms = self._room_words(modifiers)
        if not rooms:
            return candidates
        return [c for c in candidates if c in rooms or set(words) & set(c.split("_"))
                or rooms & set(holders(c, state))]

    def _describes(self, word: str) -> bool:
        """Whether a modifier is a colour or a state, the words ``_modified`` narrows by."""
        return word in self._colours or word in STATE_WORDS

    def _modified(self, candidates: list[str], modifiers: Iterable[str],
                  state: frozenset[Atom], head: str = "") -> list[str]:
        """Keep the candidates every descriptive modifier (colour, state) fits; words that
        describe nothing of the kind ("kids" in "kids room") are not constraints, nor is a
        word of the entity's own name ("hot" of the hot_water_bottle)."""
        for word in modifiers:
            if word in self._colours:
                candidates = [c for c in candidates if _names(c, word, head) or (dict(
                    self.world.entity(c).attributes).get("color") or "").lower() == word]
            elif word in STATE_WORDS:
                fluent = STATE_WORDS[word]
                candidates = [c for c in candidates
                              if (fluent, c) in state or _names(c, word, head)]
        return candidates

    def _related(self, candidates: list[str], relation: str, words: tuple[str, ...],
                 state: frozenset[Atom]) -> list[str] | GroundingFailure:
        landmark = self.refer("", " ".join(words), None, None, state)
        if isinstance(landmark, GroundingFailure):
            return GroundingFailure("", "", f"nothing in the world is '{' '.join(words)}'")
        where = with_parts(self.world.ids, landmark.entities, state)
        kept = [c for c in candidates if self._placed(c, relation, where, state)]
        if not kept:
            return GroundingFailure("", "", f"none is {relation} '{' '.join(words)}'")
        return kept

    def _placed(self, entity: str, relation: str, where: set[str],
                state: frozenset[Atom]) -> bool:
        chain = holders(entity, state)
        if relation == "near":
            return bool(chain) and (chain[0] in where or any(
                holders(w, state)[:1] == chain[:1] for w in where))
        return bool(set(chain) & where)

    # -- persons -------------------------------------------------------------------------
    def _person(self, role: str, text: str, phrase: Phrase, state: frozenset[Atom]
                ) -> Referent | GroundingFailure:
        described = [w for w in phrase.modifiers if w not in PERSON_WORDS]
        people = list(self._persons)
        for word in described:
            people = [p for p in people if stem(word) in self._person_words[p.id]]
        if phrase.trailing:  # "the person raising their left arm": what they are doing
            stems = {stem(w) for w in phrase.trailing}
            people = [p for p in people if stems <= self._person_words[p.id]]
        for relation, obj in phrase.relations:
            if relation in ("in", "near", "on"):
                place = self._related([p.id for p in people], relation, obj, state)
                if not isinstance(place, GroundingFailure):
                    people = [p for p in people if p.id in place]
                    continue
            stems = {stem(w) for w in obj if w not in _DETERMINERS}
            people = [p for p in people if stems <= self._person_words[p.id]]
        if not people:
            return GroundingFailure(role, text, "no person of the world fits the "
                                                "description")
        ids = [p.id for p in people]
        if not (described or phrase.trailing or phrase.relations) and self.world.user in ids:
            ids.remove(self.world.user)
            ids.insert(0, self.world.user)  # "the person", "them": the one being helped
            return Referent(tuple(ids), phrase.plural and phrase.head == "people")
        return Referent(tuple(ids), phrase.plural and phrase.head == "people",
                        _is_choice(phrase, ids))

    # -- answers to questions ------------------------------------------------------------
    def choose(self, options: Sequence[str], answer: str, noun: str, state: frozenset[Atom]
               ) -> tuple[str, ...]:
        """The options an answer to "which NOUN?" picks: an entity id, a place in the list
        ("the second one", "2"), or words grounded like a filler among the options ("the
        red one" is "the red NOUN", "the one on the table", "Lucas")."""
        words = tuple(w for w in words_of(answer) if w not in _POLITE)
        joined = "_".join(words)
        if joined in options:
            return (joined,)
        places = [ORDINALS[w] if w in ORDINALS else int(w) - 1 for w in words
                  if w in ORDINALS or w.isdigit()]
        rest = set(words) - _ORDINAL_FILLERS - set(ORDINALS) - {noun} - {
            w for w in words if w.isdigit()}
        if len(places) == 1 and not rest:
            return (options[places[0]],) if -len(options) <= places[0] < len(options) else ()
        got = self.refer("", self._as_phrase(words, noun), None, None, state)
        if isinstance(got, GroundingFailure):
            return ()
        picked = set(got.entities)
        return tuple(o for o in options if o in picked)

    def _as_phrase(self, words: tuple[str, ...], noun: str) -> str:
        """An answer as a noun phrase about ``noun``: "the red one" and "red" are "the red
        cup", "on the table" is "the cup on the table"."""
        words = list(words)
        if words and words[0] in _RELATIONS and words[0] not in ("that", "who"):
            words = ["the", noun, *words]
        cut = next((i for i, w in enumerate(words) if i > 0 and w in _RELATIONS), len(words))
        core, rest = words[:cut], words[cut:]
        if core and core[-1] in ("one", "ones", "it"):
            core[-1] = noun
        elif core and (core[-1] in self._colours or core[-1] in STATE_WORDS or core[-1] in
                       _DETERMINERS):
            core.append(noun)
        return " ".join([*core, *rest])

    def describe(self, entity: str, state: frozenset[Atom], *, states: bool = False) -> str:
        """Words for an entity that a person would use to pick it: a person by name, pose
        and clothes; a thing by colour, class noun and what holds it ("the red cup on the
        kitchen table"), with ``states`` also its state ("(dirty, empty)")."""
        e = self.world.entity(entity)
        if e is None:
            return entity
        chain = holders(entity, state)
        if "person" in e.types:
            where = f" in the {_spoken(chain[-1])}" if chain else ""
            parts = [p for p in (e.pose, where.strip(), e.clothes and f"in {e.clothes}",
                                 e.gesture) if p]
            name = e.name or _spoken(e.id)
            return f"{name} ({', '.join(parts)})" if parts else name
        colour = dict(e.attributes).get("color")
        noun = _spoken(e.cls)
        words = " ".join(w for w in (colour, noun) if w)
        if entity != e.cls and _spoken(entity) not in (noun, words) and not colour:
            words = _spoken(entity)  # "the kitchen sink", not "the sink"
        place = ""
        if chain:
            relation = "on" if ("on", entity, chain[0]) in state else "in"
            place = f" {relation} the {_spoken(chain[0])}"
        found = [w for w in ("dirty", "clean", "full", "empty", "open", "closed", "on")
                 if (STATE_WORDS[w], entity) in state] if states else []
        more = f" ({', '.join(found)})" if found else ""
        return f"the {words}{place}{more}"


def _name_said(text: str, head: str) -> str | None:
    """The head noun as said when it is capitalised, as a name is ("Lucas")."""
    return next((w for w in text.split() if w[:1].isupper() and w.lower() == head), None)


def _names(entity: str, modifier: str, head: str) -> bool:
    """Whether the entity's id is a compound of the modifier and the head noun ("hot" of
    the hot_water_bottle, said "the hot water bottle"; not of "the hot water")."""
    words = entity.split("_")
    return modifier in words[:-1] and words[-1] in singulars(head)


def _is_choice(phrase: Phrase, candidates: Sequence[str]) -> bool:
    return phrase.definite and not phrase.plural and len(candidates) > 1


def _spoken(identifier: str) -> str:
    return identifier.replace("_", " ")


def binding_key(word: str) -> str:
    """The key under which a task's generic filler is bound: "person" for any word for a
    person, "object" for any word for a thing, else the word's first singular form."""
    if word in PERSON_WORDS or word in USER_WORDS:
        return "person"
    if word in OBJECT_WORDS:
        return "object"
    forms = singulars(word)
    return forms[-1] if len(forms) > 1 and forms[0].endswith("s") else forms[0]


def with_parts(ids: Iterable[str], places: Iterable[str], state: frozenset[Atom]
               ) -> set[str]:
    """The places and their parts: a thing named after one and kept beside it (the
    desk_drawer in the office with the desk), so that the pen in the drawer is "from the
    desk"."""
    where = set(places)
    return where | {e for e in ids for w in tuple(where)
                    if e.startswith(f"{w}_") and holders(e, state)[:1] == holders(w, state)[:1]}


def holders(entity: str, state: frozenset[Atom]) -> tuple[str, ...]:
    """What holds ``entity`` now, innermost first (the container, its room, ...)."""
    parent = _parents(state)
    chain: list[str] = []
    seen: set[str] = set()
    node = parent.get(entity)
    while node is not None and node not in seen:
        chain.append(node)
        seen.add(node)
        node = parent.get(node)
    return tuple(chain)


@lru_cache(maxsize=64)
def _parents(state: frozenset[Atom]) -> dict[str, str]:
    # a thing is never its own holder (a world built from a script that merged two
    # instances may say so)
    parent = {a[1]: a[2] for a in state if a[0] in ("in", "on") and a[1] != a[2]}
    parent.update({a[2]: a[1] for a in state if a[0] == "has"})
    return parent


def _entity_keys(entity: Entity) -> frozenset[str]:
    """The words that name an entity's class: its class noun, and its id's singular."""
    return frozenset({"_".join(entity.cls.lower().split()), *singulars(entity.id)[1:]})


def _person_words(person: Entity) -> frozenset[str]:
    text = " ".join(v for v in (person.name, person.pose, person.gesture, person.clothes) if v)
    return frozenset(stem(w) for w in words_of(text))
