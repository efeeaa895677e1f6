"""The world model: a JSON semantic map of entities, validated on load.

A world says where the robot stands, who the user (the speaker, "me") is, and which
entities exist, with their class, place (``in`` or ``on`` another entity) and state. It
becomes the planner's initial state (fluent atoms) and static facts. The format is in
docs/formats.md; every error names the file, the line and column, and the JSON path of the
bad value.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path

from frameplan.errors import Errors, KnowledgeFileError
from frameplan.knowledge.jsonpos import locate
from frameplan.knowledge.logic import IDENTIFIER
from frameplan.knowledge.taxonomy import Taxonomy, load_taxonomy
from frameplan.knowledge.vocabulary import ROBOT, STATIC_PREDICATES, USER
from frameplan.planning.classes import static_predicates

Atom = tuple[str, ...]  # a ground atom: (predicate, arg, ...)

#: World state words → fluent (``open`` and ``opened`` both mean opened, ``on`` switched_on).
STATE_WORDS: dict[str, str] = {
    "open": "opened", "opened": "opened", "closed": "closed", "on": "switched_on",
    "switched_on": "switched_on", "off": "switched_off", "switched_off": "switched_off",
    "clean": "clean", "dirty": "dirty", "wet": "wet", "dry": "dry", "hot": "hot",
    "cold": "cold", "full": "filled", "filled": "filled", "empty": "empty", "cut": "cut",
}
_PERSON_FIELDS = ("name", "pose", "gesture", "clothes")
#: Descriptive attributes (for the NLP side's "the red ball"); the planner ignores them.
_ATTRIBUTES = ("color", "size", "material", "shape")
_ENTITY_FIELDS = frozenset({"id", "class", "in", "on", "home", "state", "types", "description",
                            *_PERSON_FIELDS, *_ATTRIBUTES})
_TOP_FIELDS = frozenset({"robot", "user", "entities", "description"})


@dataclass(frozen=True)
class Entity:
    """One thing, place or person of the world."""

    id: str
    cls: str
    inside: str | None = None
    on: str | None = None
    state: tuple[str, ...] = ()  # fluent names: opened, switched_off, ...
    types: frozenset[str] = frozenset()  # static predicates (class-derived and declared)
    name: str | None = None
    pose: str | None = None
    gesture: str | None = None
    clothes: str | None = None
    attributes: tuple[tuple[str, str], ...] = ()  # (color, red), ...
    home: str | None = None  # where it is kept: "put it away", "put it back" put it there


@dataclass(frozen=True)
class World:
    """Robot position, the user's entity id, and the entities in file order."""

    robot_at: str
    user: str | None
    entities: tuple[Entity, ...]
    path: str = ""

    def entity(self, id: str) -> Entity | None:
        return self._by_id.get(id)

    @cached_property
    def _by_id(self) -> dict[str, Entity]:
        out: dict[str, Entity] = {}
        for e in self.entities:
            out.setdefault(e.id, e)
        return out

    @cached_property
    def ids(self) -> tuple[str, ...]:
        return tuple(e.id for e in self.entities)

    @cached_property
    def by_type(self) -> dict[str, frozenset[str]]:
        """Entity ids by static type (holdable, container, ...): the focus asks per goal."""
        out: dict[str, set[str]] = {}
        for e in self.entities:
            for t in e.types:
                out.setdefault(t, set()).add(e.id)
        return {t: frozenset(ids) for t, ids in out.items()}

    def resolve(self, term: str) -> str:
        """``user`` → the user's entity id; other terms unchanged."""
        return self.user if term == USER and self.user else term

    def static_facts(self) -> frozenset[Atom]:
        return self._static

    @cached_property
    def _static(self) -> frozenset[Atom]:  # planning reads it for every state
        return frozenset((t, e.id) for e in self.entities for t in e.types)

    def initial_state(self) -> frozenset[Atom]:
        """The fluent atoms true at the start."""
        return self._initial

    @cached_property
    def _initial(self) -> frozenset[Atom]:  # every plan starts from it and is replayed
        atoms: set[Atom] = {("at", ROBOT, self.robot_at)}
        for e in self.entities:
            if e.inside:
                atoms.add(("in", e.id, e.inside))
            if e.on:
                atoms.add(("on", e.id, e.on))
            atoms.update((s, e.id) for s in e.state)
        return frozenset(atoms)


def load_world(path: str | os.PathLike[str], taxonomy: Taxonomy | None = None) -> World:
    """Read and validate a world file; classes resolve through ``taxonomy`` (default: the
    shipped one)."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8-sig")
        data = json.loads(text)
    except (OSError, UnicodeDecodeError) as exc:
        raise KnowledgeFileError(Errors.E506.format(path=path, reason=exc), path=str(path),
                                 code="E506") from exc
    except json.JSONDecodeError as exc:
        raise KnowledgeFileError.at(str(path), exc.lineno, exc.colno,
                                    f"not JSON: {exc.msg}") from exc
    try:
        return world_from_dict(data, str(path), taxonomy)
    except _WorldError as exc:  # point into the file: path:line:col: pointer: reason
        line, col = locate(text, exc.pointer)
        raise KnowledgeFileError(Errors.E505.format(path=f"{path}:{line}:{col}",
                                                    pointer=exc.pointer or "/",
                                                    reason=exc.reason),
                                 path=str(path), line=line, col=col, code="E505") from None


class _WorldError(KnowledgeFileError):
    """A world that is JSON but not a valid world; ``pointer`` is the JSON path."""

    def __init__(self, path: str, pointer: str, reason: str) -> None:
        super().__init__(Errors.E505.format(path=path, pointer=pointer or "/", reason=reason),
                         path=path, code="E505")
        self.pointer, self.reason = pointer, reason


def _fail(path: str, pointer: str, reason: str) -> KnowledgeFileError:
    return _WorldError(path, pointer, reason)


def _ident(value: object, path: str, pointer: str) -> str:
    if not isinstance(value, str) or not IDENTIFIER.match(value):
        raise _fail(path, pointer, f"{json.dumps(value)} is not an id (lower-case identifier "
                                   "[a-z][a-z0-9_]*)")
    return value


def world_from_dict(data: object, path: str = "<world>",
                    taxonomy: Taxonomy | None = None) -> World:
    """Validate a parsed world object (see docs/formats.md) into a World."""
    if not isinstance(data, dict):
        raise _fail(path, "", "a world is a JSON object with robot, user and entities")
    for key in data:
        if key not in _TOP_FIELDS:
            raise _fail(path, f"/{key}", "unknown field; a world has "
                                         f"{', '.join(sorted(_TOP_FIELDS))}")
    robot = data.get("robot")
    if not isinstance(robot, dict) or set(robot) != {"at"}:
        raise _fail(path, "/robot", 'expected {"at": ENTITY-ID}')
    items = data.get("entities")
    if not isinstance(items, list) or not items:
        raise _fail(path, "/entities", "expected a non-empty list of entities")
    raw: list[dict] = []
    seen: dict[str, int] = {}
    for i, item in enumerate(items):
        where = f"/entities/{i}"
        if not isinstance(item, dict):
            raise _fail(path, where, "an entity is a JSON object")
        for key in item:
            if key not in _ENTITY_FIELDS:
                raise _fail(path, f"{where}/{key}", "unknown field; an entity has "
                                                    f"{', '.join(sorted(_ENTITY_FIELDS))}")
        eid = _ident(item.get("id"), path, f"{where}/id")
        if eid in (ROBOT, USER):
            raise _fail(path, f"{where}/id", f"'{eid}' is reserved")
        if eid in seen:
            raise _fail(path, f"{where}/id", f"duplicate id '{eid}' (first at "
                                             f"/entities/{seen[eid]})")
        seen[eid] = i
        raw.append(item)
    # an "in" target that no entity declares is a room (the issue's own example puts the
    # user in living_room without declaring it)
    for item in list(raw):
        target = item.get("in")
        if isinstance(target, str) and IDENTIFIER.match(target) and target not in seen \
                and target not in (ROBOT, USER):
            seen[target] = len(raw)
            raw.append({"id": target, "class": "room"})
    taxonomy = taxonomy if taxonomy is not None else load_taxonomy()
    entities = [_entity(item, i, path, seen, taxonomy) for i, item in enumerate(raw)]
    _check_places(entities, path, seen)
    at = _ident(robot["at"], path, "/robot/at")
    if at not in seen:
        raise _fail(path, "/robot/at", f"'{at}' is not an entity id")
    user = data.get("user")
    if user is not None:
        user = _ident(user, path, "/user")
        if user not in seen:
            raise _fail(path, "/user", f"'{user}' is not an entity id")
        if "person" not in entities[seen[user]].types:
            raise _fail(path, "/user", f"'{user}' is not a person")
    return World(at, user, tuple(entities), path)


def _entity(item: dict, i: int, path: str, ids: dict[str, int], taxonomy: Taxonomy) -> Entity:
    where = f"/entities/{i}"
    cls = item.get("class")
    if not isinstance(cls, str) or not cls.strip():
        raise _fail(path, f"{where}/class", "expected the class noun, e.g. \"refrigerator\"")
    places = {}
    for key in ("in", "on", "home"):  # home: where it is kept
        if key in item:
            target = _ident(item[key], path, f"{where}/{key}")
            if target not in ids:
                raise _fail(path, f"{where}/{key}", f"'{target}' is not an entity id")
            if target == item["id"]:
                raise _fail(path, f"{where}/{key}", "an entity cannot be in or on itself")
            places[key] = target
    home = places.pop("home", None)
    if len(places) > 1:
        raise _fail(path, where, "an entity is either in or on another, not both")
    types = _strings(item.get("types", []), path, f"{where}/types")
    for j, t in enumerate(types):
        if t not in STATIC_PREDICATES:
            raise _fail(path, f"{where}/types/{j}", f"unknown type '{t}'; types are "
                                                    f"{', '.join(STATIC_PREDICATES)}")
    all_types = static_predicates(taxonomy, cls, tuple(types))
    state = []
    for j, word in enumerate(_strings(item.get("state", []), path, f"{where}/state")):
        if word not in STATE_WORDS:
            raise _fail(path, f"{where}/state/{j}", f"unknown state '{word}'; states are "
                                                    f"{', '.join(STATE_WORDS)}")
        state.append(STATE_WORDS[word])
    if {"opened", "closed"} & set(state) and "openable" not in all_types:
        # a closed thing no one can open would hide what is in it for ever
        raise _fail(path, f"{where}/state", f"'{item['id']}' is open or closed but a "
                                             f"{cls.strip()} is not openable; add the type "
                                             "openable or drop the state")
    # an openable thing is closed and a switchable thing off unless the world says otherwise
    if "openable" in all_types and not {"opened", "closed"} & set(state):
        state.append("closed")
    if "switchable" in all_types and not {"switched_on", "switched_off"} & set(state):
        state.append("switched_off")
    for key in (*_PERSON_FIELDS, *_ATTRIBUTES):
        if key in item and not isinstance(item[key], str):
            raise _fail(path, f"{where}/{key}", "expected a string")
    extra = {key: item[key] for key in _PERSON_FIELDS if key in item}
    attributes = tuple((key, item[key]) for key in _ATTRIBUTES if key in item)
    return Entity(item["id"], cls.strip(), places.get("in"), places.get("on"),
                  tuple(dict.fromkeys(state)), all_types, **extra, attributes=attributes,
                  home=home)


def _strings(value: object, path: str, pointer: str) -> list[str]:
    if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
        raise _fail(path, pointer, "expected a list of strings")
    return value


def _check_places(entities: list[Entity], path: str, ids: dict[str, int]) -> None:
    """The first entity (in file order) whose chain of places loops is an error. Each
    entity is walked once: a chain that reaches an entity already checked stops there."""
    parent = {e.id: e.inside or e.on for e in entities}
    placed: set[str] = set()  # entities whose chain of places ends
    for e in entities:
        chain, node = {e.id}, parent[e.id]
        while node is not None and node not in placed:
            if node in chain:
                raise _fail(path, f"/entities/{ids[e.id]}", f"'{e.id}' is (indirectly) in "
                                                             "or on itself")
            chain.add(node)
            node = parent[node]
        placed |= chain
