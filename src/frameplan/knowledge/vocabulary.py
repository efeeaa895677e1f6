"""The predicate vocabulary shared by Re-FrameNet definitions, action models and worlds.

It is fixed in code, not data, because the planner's semantics depend on it: which
predicates change over time (fluents), which follow from others in the same state
(derived), and which come from an entity's classes (static). Keeping one table lets the
parsers check arity and the planner and simulator agree on meaning.
"""

from __future__ import annotations

from dataclasses import dataclass

FLUENT, DERIVED, STATIC = "fluent", "derived", "static"


@dataclass(frozen=True)
class Predicate:
    name: str
    arity: int
    kind: str  # FLUENT, DERIVED or STATIC
    meaning: str


_TABLE = [
    # fluents
    ("at", 2, FLUENT, "the robot's base stands at X (one X at a time; moveto sets it)"),
    ("found", 2, FLUENT, "the robot has located X (the paper's believe-location)"),
    ("grasping", 2, FLUENT, "A holds X"),
    ("in", 2, FLUENT, "X is inside container or room Y"),
    ("on", 2, FLUENT, "X stands on support Y"),
    ("has", 2, FLUENT, "person P has X"),
    ("opened", 1, FLUENT, "X is open"), ("closed", 1, FLUENT, "X is closed"),
    ("switched_on", 1, FLUENT, "X is on"), ("switched_off", 1, FLUENT, "X is off"),
    ("clean", 1, FLUENT, "X is clean"), ("dirty", 1, FLUENT, "X is dirty"),
    ("wet", 1, FLUENT, "X is wet"), ("dry", 1, FLUENT, "X is dry"),
    ("hot", 1, FLUENT, "X is hot"), ("cold", 1, FLUENT, "X is cold"),
    ("filled", 1, FLUENT, "X is full"), ("empty", 1, FLUENT, "X is empty"),
    ("cut", 1, FLUENT, "X has been cut"),
    ("attached", 2, FLUENT, "X is attached to Y"),
    ("following", 2, FLUENT, "A follows person P"),
    ("told", 1, FLUENT, "something was said to P"),
    ("informed", 1, FLUENT, "P was informed of something"),
    # derived from the fluents of the same state
    ("near", 2, DERIVED, "the robot is at X, at what holds X (through open containers and "
                         "supports), holds X, follows or guides person X, or stands in "
                         "room X"),
    ("reachable", 1, DERIVED, "X is not shut inside a closed container"),
    ("cleared", 1, DERIVED, "nothing is in or on X (an emptied bin, a cleared table)"),
    # static, from the entity's classes
    ("holdable", 1, STATIC, "X can be picked up"),
    ("container", 1, STATIC, "things can be put in X"),
    ("support", 1, STATIC, "things can be put on X"),
    ("openable", 1, STATIC, "X can be opened and closed"),
    ("switchable", 1, STATIC, "X can be switched on and off"),
    ("person", 1, STATIC, "X is a person"),
    ("room", 1, STATIC, "X is a room"),
    ("location", 1, STATIC, "X is a place one can go to"),
    ("food", 1, STATIC, "X is food"),
    ("drink", 1, STATIC, "X is a drink"),
    ("heater", 1, STATIC, "X heats what is put in it (an oven, a kettle; not a fridge)"),
]

PREDICATES: dict[str, Predicate] = {name: Predicate(name, arity, kind, meaning)
                                    for name, arity, kind, meaning in _TABLE}
STATIC_PREDICATES = tuple(p.name for p in PREDICATES.values() if p.kind == STATIC)

#: Pairs of fluents that exclude each other: making one true makes the other false.
ANTONYMS: dict[str, str] = {}
for _a, _b in [("opened", "closed"), ("switched_on", "switched_off"), ("clean", "dirty"),
               ("wet", "dry"), ("hot", "cold"), ("filled", "empty")]:
    ANTONYMS[_a], ANTONYMS[_b] = _b, _a

#: Fluents that place an object (argument index of the object): an object has at most one
#: place, so adding one of these removes its other places.
PLACEMENTS: dict[str, int] = {"in": 0, "on": 0, "grasping": 1, "has": 1}

#: Fluents with one value per first argument: the robot stands at one place at a time.
FUNCTIONAL: frozenset[str] = frozenset({"at"})

#: Argument positions that always denote the acting robot (``near(A, X)``: A is the robot).
AGENT_POSITIONS: dict[str, int] = {"at": 0, "near": 0, "found": 0, "grasping": 0,
                                   "following": 0}

#: The constants a definition may use besides parameters and entity ids.
ROBOT, USER = "robot", "user"
