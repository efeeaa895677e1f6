"""The class taxonomy: which household classes a noun belongs to, and which fit a role.

Classes are data (``data/taxonomy.json``, format in docs/formats.md) anchored on WordNet
synsets. Resolving a noun needs WordNet, which takes seconds to open, so the whole noun
vocabulary is resolved once into a cache file; after that a lookup is a dict access.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path

from frameplan.errors import KnowledgeError, UnknownNameError, error
from frameplan.knowledge.cache import read_json_gz, remove_siblings, write_json_gz
from frameplan.knowledge.resources import WORDNET, locate, open_wordnet
from frameplan.paths import cache_dir

log = logging.getLogger(__name__)

FORMAT = "frameplan-taxonomy/1"
CACHE_FORMAT = 4


@dataclass(frozen=True)
class TaxonomyClass:
    name: str
    parents: tuple[str, ...]
    synsets: tuple[str, ...]
    exceptions: tuple[str, ...] = ()


@dataclass(frozen=True)
class Sense:
    """What the taxonomy knows of a noun: the WordNet sense chosen and the classes it is in."""

    word: str
    synset: str | None
    classes: frozenset[str]


@dataclass(frozen=True)
class TaxonomySpec:
    """The taxonomy file, validated; independent of WordNet."""

    classes: Mapping[str, TaxonomyClass]
    senses: Mapping[str, str | None]  # None: the word has no WordNet sense here (pronouns)
    words: Mapping[str, tuple[str, ...]]
    roles: Mapping[str, Mapping[str, tuple[str, ...]]]
    recover: Mapping[str, tuple[tuple[str, ...], ...]]
    digest: str
    #: frame → element → the classes a filler recovered from context may have
    recover_classes: Mapping[str, Mapping[str, tuple[str, ...]]] = field(default_factory=dict)
    #: frame → element → the element a vessel said with its contents fills ("pour a glass
    #: of milk": the milk is the Fluid, the glass the Goal)
    vessels: Mapping[str, Mapping[str, str]] = field(default_factory=dict)


def default_taxonomy_path() -> Path:
    return Path(str(resources.files("frameplan.knowledge") / "data" / "taxonomy.json"))


def read_spec(path: str | os.PathLike[str] | None = None) -> TaxonomySpec:
    path = Path(path) if path is not None else default_taxonomy_path()
    try:
        raw = path.read_bytes()
        data = json.loads(raw.decode("utf-8-sig"))
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise error(KnowledgeError, "E310", path=path, reason=exc) from None

    def bad(reason: str) -> KnowledgeError:
        return error(KnowledgeError, "E310", path=path, reason=reason)

    if not isinstance(data, dict) or data.get("format") != FORMAT:
        raise bad(f'expected an object with "format": "{FORMAT}"')
    classes: dict[str, TaxonomyClass] = {}
    for name, body in _object(data, "classes", bad).items():
        if not isinstance(body, dict):
            raise bad(f"class {name}: expected an object")
        classes[name] = TaxonomyClass(name, _names(body.get("parents", []), f"{name}.parents", bad),
                                      _names(body.get("synsets", []), f"{name}.synsets", bad),
                                      _names(body.get("except", []), f"{name}.except", bad))
    known = set(classes)

    def check(names: Iterable[str], where: str) -> tuple[str, ...]:
        names = tuple(names)
        unknown = [n for n in names if n not in known]
        if unknown:
            raise bad(f"{where}: unknown class {unknown[0]!r}")
        return names

    for cls in classes.values():
        check(cls.parents, f"class {cls.name}")
    senses = {str(k).lower(): (None if v is None else str(v))
              for k, v in _object(data, "senses", bad).items()}
    words = {str(k).lower(): check(_names(v, f"words.{k}", bad), f"words.{k}")
             for k, v in _object(data, "words", bad).items()}
    roles: dict[str, dict[str, tuple[str, ...]]] = {}
    recover: dict[str, tuple[tuple[str, ...], ...]] = {}
    recover_classes: dict[str, dict[str, tuple[str, ...]]] = {}
    vessels: dict[str, dict[str, str]] = {}
    for frame, table in _object(data, "roles", bad).items():
        if not isinstance(table, dict):
            raise bad(f"roles.{frame}: expected an object")
        entry: dict[str, tuple[str, ...]] = {}
        for element, allowed in table.items():
            if element == "recover":
                names = _names(allowed, f"{frame}.recover", bad)
                recover[frame] = tuple(tuple(g.split("|")) for g in names)
            elif element == "recover_classes":
                if not isinstance(allowed, dict):
                    raise bad(f"roles.{frame}.recover_classes: expected an object")
                recover_classes[frame] = {
                    str(fe): check(_names(v, f"roles.{frame}.recover_classes.{fe}", bad),
                                   f"roles.{frame}.recover_classes.{fe}")
                    for fe, v in allowed.items()}
            elif element == "vessel":
                if not isinstance(allowed, dict) or not all(
                        isinstance(v, str) and v and v != fe for fe, v in allowed.items()):
                    raise bad(f"roles.{frame}.vessel: expected an object of element names, "
                              "each naming another element")
                vessels[frame] = {str(fe): v for fe, v in allowed.items()}
            else:
                entry[element] = check(_names(allowed, f"roles.{frame}.{element}", bad),
                                       f"roles.{frame}.{element}")
        roles[frame] = entry
    for frame, groups in recover.items():
        for element in (e for g in groups for e in g):
            if _allowed(roles, frame, element) is None:
                raise bad(f"roles.{frame}.recover: {element} has no allowed classes")
    for frame, table in recover_classes.items():
        for element in table:
            if element not in {e for g in recover.get(frame, ()) for e in g}:
                raise bad(f"roles.{frame}.recover_classes: {element} is not recovered")
    digest = hashlib.sha256(raw).hexdigest()[:16]
    return TaxonomySpec(classes, senses, words, roles, recover, digest, recover_classes,
                        vessels)


def _object(data: dict, key: str, bad) -> dict:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise bad(f'"{key}" must be an object')
    return value


def _names(value, where: str, bad) -> tuple[str, ...]:
    if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
        raise bad(f"{where}: expected a list of names")
    return tuple(value)


def _allowed(roles, frame: str, element: str) -> tuple[str, ...] | None:
    own = roles.get(frame, {})
    if element in own:
        return own[element]
    return roles.get("*", {}).get(element)


class Taxonomy:
    """Noun → classes, class → ancestors, and the classes that fit a frame element."""

    def __init__(self, spec: TaxonomySpec, nouns: Mapping[str, tuple[str | None, tuple[str, ...]]],
                 other_words: frozenset[str] = frozenset()):
        self.spec = spec
        self._nouns = nouns
        self._other_words = other_words  # one-word WordNet nouns of no class ("information")
        self._ancestors = {name: self._closure(name) for name in spec.classes}

    def _closure(self, name: str) -> frozenset[str]:
        seen, todo = set(), [name]
        while todo:
            cls = todo.pop()
            if cls not in seen:
                seen.add(cls)
                todo.extend(self.spec.classes[cls].parents)
        return frozenset(seen)

    @property
    def class_names(self) -> tuple[str, ...]:
        return tuple(self.spec.classes)

    def sense(self, noun: str) -> Sense:
        """The classes of a noun ("coke", "fridge door", "coffee_table"), with the sense used.

        A compound WordNet does not list falls back to its last word (its head).
        """
        key = full = "_".join(noun.lower().split())
        entry = self._nouns.get(key)
        if entry is None and "_" in key:
            key = key.rsplit("_", 1)[1]
            entry = self._nouns.get(key)
        if entry is None:  # a plural: its singular's sense ("blocks"), even with words
            for singular in singular_forms(key):
                if singular in self._nouns:
                    key, entry = singular, self._nouns[singular]
                    break
        if entry is None and key not in self.spec.words and key not in self._other_words:
            head = self._closed_head(key)
            if head is not None:
                key, entry = head, self._nouns[head]
        synset, classes = entry if entry is not None else (None, ())
        found = set(classes)
        for extra in {*self.spec.words.get(full, ()), *self.spec.words.get(key, ())}:
            found |= self._ancestors[extra]
        return Sense(noun, synset, frozenset(found))

    def _closed_head(self, word: str) -> str | None:
        """The head of a compound written as one word that WordNet lacks, the longest noun
        it ends in after at least three letters ("cookingpot" is a pot, "kitchentable" a
        table: VirtualHome's object names), or its singular's ("cookingpots")."""
        if not word.isalpha() or len(word) < 6 or any(
                f in self._other_words for f in singular_forms(word)):
            return None
        for i in range(3, len(word) - 2):
            for tail in (word[i:], *singular_forms(word[i:])):
                if len(tail) >= 3 and tail in self._nouns:
                    return tail
        return None

    def has_word(self, noun: str) -> bool:
        """Whether WordNet (through the taxonomy) knows the word itself, not only its head."""
        return "_".join(noun.lower().split()) in self._nouns

    def classes_of(self, noun: str) -> frozenset[str]:
        return self.sense(noun).classes

    def is_a(self, noun: str, cls: str) -> bool:
        self._known(cls)
        return cls in self.classes_of(noun)

    def ancestors(self, cls: str) -> frozenset[str]:
        """The class and all its ancestors."""
        self._known(cls)
        return self._ancestors[cls]

    def fits(self, classes: Iterable[str], allowed: Iterable[str]) -> bool:
        return not set(allowed).isdisjoint(classes)

    def allowed(self, frame: str, element: str) -> tuple[str, ...] | None:
        """Classes that may fill ``element`` of ``frame``; None when nothing is said."""
        return _allowed(self.spec.roles, frame, element)

    def recoverable(self, frame: str) -> tuple[tuple[str, ...], ...]:
        """Groups of elements that may be recovered from context for ``frame``."""
        return self.spec.recover.get(frame, ())

    def recover_classes(self, frame: str, element: str) -> tuple[str, ...] | None:
        """Classes an entity recovered from context may fill ``element`` with: narrower
        than what may be said ("take the cup from the kitchen"; a room mentioned before is
        where the robot went, not where the cup is taken from)."""
        own = self.spec.recover_classes.get(frame, {})
        return own[element] if element in own else self.allowed(frame, element)

    def vessel(self, frame: str, element: str) -> str | None:
        """The element the vessel fills when ``element`` is said as a vessel of something
        ("pour a glass of milk": Cause_fluidic_motion's Fluid is the milk, the glass its
        Goal); None when the frame reads such a phrase as one thing ("bring me a glass of
        milk": the milk)."""
        return self.spec.vessels.get(frame, {}).get(element)

    def _known(self, cls: str) -> None:
        if cls not in self.spec.classes:
            raise error(UnknownNameError, "E311", name=cls, opts=", ".join(self.spec.classes))


def singular_forms(word: str) -> tuple[str, ...]:
    """Candidate singulars of a plural the caller did not lemmatise, likeliest first:
    "cookies" before "cooky", then "berries"; "es" is an ending of its own only after a
    sibilant ("boxes", "dishes"), else the singular ends in e ("plates" is no plat,
    "tubes" no tub) or the e is part of the ending after all ("tomatoes")."""
    if word.endswith("ies"):
        return (word[:-1], word[:-3] + "y")
    if word.endswith("es"):
        stem = word[:-2]
        return (stem, word[:-1]) if stem.endswith(("s", "x", "z", "ch", "sh")) \
            else (word[:-1], stem)
    if word.endswith("s") and not word.endswith("ss"):
        return (word[:-1],)
    return ()


def resolve_nouns(spec: TaxonomySpec, wn) -> tuple[
        dict[str, tuple[str | None, tuple[str, ...]]], frozenset[str]]:
    """Every WordNet noun lemma with a class → (chosen synset, classes, ancestors included);
    and the one-word lemmas of no class, so that a word WordNet has is never split.

    A word's sense is the one ``senses`` names, else its most frequent sense that falls in
    some class other than the catch-all Object, else its most frequent sense.
    """
    anchors: dict[str, list[str]] = {}
    vetoes: dict[str, list[str]] = {}
    for cls in spec.classes.values():
        for name in cls.synsets:
            anchors.setdefault(_synset(wn, name, cls.name), []).append(cls.name)
        for name in cls.exceptions:
            vetoes.setdefault(_synset(wn, name, cls.name), []).append(cls.name)
    for word, name in spec.senses.items():
        if name is not None:
            _synset(wn, name, f"senses.{word}")
    memo: dict[str, frozenset[str]] = {}

    def classes(synset) -> frozenset[str]:
        key = synset.name()
        if key not in memo:
            closure = {s.name() for s in synset.closure(
                lambda s: s.hypernyms() + s.instance_hypernyms())} | {key}
            found = {c for s in closure for c in anchors.get(s, ())}
            found -= {c for s in closure for c in vetoes.get(s, ())}
            memo[key] = frozenset(found)
        return memo[key]

    parents = {name: cls.parents for name, cls in spec.classes.items()}

    def with_ancestors(found: frozenset[str]) -> tuple[str, ...]:
        out, todo = set(), list(found)
        while todo:
            c = todo.pop()
            if c not in out:
                out.add(c)
                todo.extend(parents[c])
        return tuple(sorted(out))

    nouns: dict[str, tuple[str | None, tuple[str, ...]]] = {}
    for lemma in wn.all_lemma_names(pos="n"):
        key = lemma.lower()
        if key in nouns:
            continue
        if key in spec.senses:
            if spec.senses[key] is None:
                continue
            chosen = wn.synset(spec.senses[key])
        else:
            senses = wn.synsets(lemma, pos="n")
            chosen = _household_sense(senses, classes)
            if chosen is None:
                chosen = next((s for s in senses if classes(s) - {"Object"}), None)
            if chosen is None:
                chosen = next((s for s in senses if classes(s)), None)
        if chosen is not None and classes(chosen):
            nouns[key] = (chosen.name(), with_ancestors(classes(chosen)))
    other = frozenset(k for k in map(str.lower, wn.all_lemma_names(pos="n"))
                      if k not in nouns and k.isalpha())
    return nouns, other


#: Classes a sense may be chosen for over a more frequent one that is only holdable.
_HOUSEHOLD = frozenset({"Food", "Drink", "Medicine", "Toy", "Dishware", "Clothing", "Cloth",
                        "Containable_Obj", "Supportable_Obj", "Openable_Obj", "Switchable_Obj",
                        "Appliance", "Furniture", "Door"})
#: Classes of senses never skipped over: beings, body parts and places.
_NEVER_SKIPPED = frozenset({"Person", "Animal", "Body_part", "Location", "Room"})


def _household_sense(senses, classes):
    """The first sense in a household class, when the senses before it are only things
    ("carrot": the vegetable, not the root; "cherry": the fruit, not the wood; "iron": the
    appliance, not the tool); never past a person, an animal, a body part or a place ("dog"
    stays the animal, "peach" is not skipped to a woman, "cellar" stays a room)."""
    for s in senses:
        found = classes(s)
        if found & _HOUSEHOLD:
            return s
        if found & _NEVER_SKIPPED:
            return None
    return None


def _synset(wn, name: str, where: str) -> str:
    try:
        return wn.synset(name).name()
    except Exception as exc:  # NLTK raises WordNetError or ValueError for a bad name
        raise error(KnowledgeError, "E310", path="taxonomy",
                    reason=f"{where}: {name!r} is not a WordNet 3.0 synset ({exc})") from None


def _compact(nouns, other: frozenset[str]) -> dict:
    """Columns instead of records: the few distinct class sets are stored once (fast to load)."""
    combos: dict[tuple[str, ...], int] = {}
    for _, classes in nouns.values():
        combos.setdefault(classes, len(combos))
    return {"classes": [list(c) for c in combos], "words": list(nouns),
            "synsets": [s for s, _ in nouns.values()],
            "combo": [combos[c] for _, c in nouns.values()], "other": sorted(other)}


def load_taxonomy(path: str | os.PathLike[str] | None = None, *,
                  data_dir: str | os.PathLike[str] | None = None,
                  cache: Path | None = None) -> Taxonomy:
    """The taxonomy, from its cache when the file and WordNet are unchanged."""
    spec = read_spec(path)
    location = locate(WORDNET, data_dir)
    key = hashlib.sha256(
        f"{CACHE_FORMAT}|{spec.digest}|{location.fingerprint()}".encode()).hexdigest()[:20]
    cache_file = (cache or cache_dir()) / f"taxonomy-{key}.json.gz"
    data = read_json_gz(cache_file)
    try:
        combos = [tuple(c) for c in data["classes"]]
        nouns = {k: (synset, combos[i]) for k, synset, i in
                 zip(data["words"], data["synsets"], data["combo"], strict=True)}
        other = frozenset(data["other"])
    except (TypeError, KeyError, IndexError, ValueError):
        log.info("resolving WordNet nouns into the taxonomy (first use only)")
        nouns, other = resolve_nouns(spec, open_wordnet(location))
        write_json_gz(cache_file, _compact(nouns, other))
        remove_siblings(cache_file, "taxonomy-*.json.gz")
    return Taxonomy(spec, nouns, other)
