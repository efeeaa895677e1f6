"""The meaning of states and actions, in Python: derived predicates, conditions, effects.

A state is a frozenset of ground fluent atoms. Derived predicates (``near``,
``reachable``; ``cleared`` is decided when asked) are computed from a state, static ones
come from the world. The ASP encoding (``asp/core.lp`` and ``asp.py``) states the same
rules; the simulator uses these functions, and the tests check that every ASP plan
replays here.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from functools import cached_property, lru_cache
from itertools import product

from frameplan.knowledge.action_model import ANY, ActionSchema
from frameplan.knowledge.logic import CNF, Condition, Literal
from frameplan.knowledge.vocabulary import (
    ANTONYMS,
    DERIVED,
    FUNCTIONAL,
    PLACEMENTS,
    PREDICATES,
    ROBOT,
    STATIC,
)

Atom = tuple[str, ...]


@dataclass(frozen=True)
class Facts:
    """Everything true in one state: fluents, derived atoms and the world's static atoms."""

    fluents: frozenset[Atom]
    derived: frozenset[Atom]
    static: frozenset[Atom]

    def holds(self, lit: Literal) -> bool:
        if lit.predicate == "cleared":  # not listed: one atom per entity of every state
            return (lit.args[0] not in self._holding) == lit.positive
        kind = PREDICATES[lit.predicate].kind
        pool = self.static if kind == STATIC else self.derived if kind == DERIVED \
            else self.fluents
        return (lit.atom in pool) == lit.positive

    @cached_property
    def _holding(self) -> frozenset[str]:
        """The entities something is in or on (none of them is cleared)."""
        return frozenset(a[2] for a in self.fluents if a[0] == "in" or a[0] == "on")

    def satisfies(self, cnf: CNF) -> bool:
        return all(any(self.holds(lit) for lit in clause) for clause in cnf)

    def satisfies_condition(self, cond: Condition) -> bool:
        return any(self.satisfies(cnf) for cnf in cond.alternatives)


def derive(fluents: frozenset[Atom], static: frozenset[Atom],
           entities: Iterable[str]) -> frozenset[Atom]:
    """The derived atoms of a state (the least fixpoint the ASP rules compute), by walks
    over the placement graph."""
    rooms = _rooms(static)
    closed: set[str] = set()
    parents: dict[str, list[tuple[str, str]]] = {}  # x -> [(in|on, holder)]
    children: dict[str, list[tuple[str, str]]] = {}  # holder -> [(in|on|has, x)]
    at: set[str] = set()
    near: set[str] = set()
    for a in fluents:
        name = a[0]
        if name == "in" or name == "on":
            parents.setdefault(a[1], []).append((name, a[2]))
            children.setdefault(a[2], []).append((name, a[1]))
        elif name == "closed":
            closed.add(a[1])
        elif name == "has":
            children.setdefault(a[1], []).append(("has", a[2]))
        elif a[1] == ROBOT:
            if name == "at":
                at.add(a[2])
            elif name == "grasping" or name == "following":
                near.add(a[2])
    near |= at
    # located(Z, R): Z is, at any depth, in room R (through in and on; "in" only at a room)
    todo = list(at)
    seen = set(at)
    while todo:
        z = todo.pop()
        for kind, w in parents.get(z, ()):
            if kind == "in" and w in rooms:
                near.add(w)
            if w not in seen:
                seen.add(w)
                todo.append(w)
    todo = list(near)
    while todo:
        y = todo.pop()
        for kind, x in children.get(y, ()):
            if x in near:
                continue
            if kind == "has" or (y not in rooms and (kind == "on" or y not in closed)):
                near.add(x)
                todo.append(x)
    # shut inside a closed container, at any depth: down from the closed containers
    enclosed = {x for y in closed for kind, x in children.get(y, ()) if kind == "in"}
    todo = list(enclosed)
    while todo:
        y = todo.pop()
        for kind, x in children.get(y, ()):
            if kind != "has" and x not in enclosed:
                enclosed.add(x)
                todo.append(x)
    reach = _reachable_atoms(entities if isinstance(entities, tuple) else tuple(entities))
    if enclosed:
        reach = reach.difference([("reachable", x) for x in enclosed])
    return reach.union([("near", ROBOT, x) for x in near])


@lru_cache(maxsize=64)
def _reachable_atoms(entities: tuple[str, ...]) -> frozenset[Atom]:
    """Every entity reachable: a world's (or a focus's) few entity tuples, remembered."""
    return frozenset(("reachable", x) for x in entities)


@lru_cache(maxsize=64)
def _rooms(static: frozenset[Atom]) -> frozenset[str]:
    """The rooms among the static facts (a world's, or a focus's: a few distinct sets)."""
    return frozenset(a[1] for a in static if a[0] == "room")


@lru_cache(maxsize=1024)
def facts(fluents: frozenset[Atom], static: frozenset[Atom], entities: tuple[str, ...]
          ) -> Facts:
    """Remembered: the planner and the simulator ask again for the states they pass
    through (a step's end state is the next step's start, every plan is replayed)."""
    return Facts(fluents, derive(fluents, static, entities), static)


def typed(schema: ActionSchema, args: tuple[str, ...], static: frozenset[Atom],
          entities: tuple[str, ...]) -> bool:
    """Whether ``args`` fit the schema's parameter types (entities of the world)."""
    return len(args) == len(schema.parameters) and all(
        a in entities and (p.type == ANY or (p.type, a) in static)
        for p, a in zip(schema.parameters, args, strict=True))


def applicable(schema: ActionSchema, args: tuple[str, ...], f: Facts) -> bool:
    """The precondition, grounded with ``args``, holds in ``f``."""
    binding = schema.binding(args)
    return f.satisfies(tuple(tuple(lit.ground(binding) for lit in c)
                             for c in schema.precondition))


def unmet(schema: ActionSchema, args: tuple[str, ...], f: Facts) -> tuple[Literal, ...]:
    """The grounded precondition clauses that fail in ``f`` (their first literal each)."""
    binding = schema.binding(args)
    out = []
    for clause in schema.precondition:
        ground = tuple(lit.ground(binding) for lit in clause)
        if not any(f.holds(lit) for lit in ground):
            out.append(ground[0])
    return tuple(out)


def apply(schema: ActionSchema, args: tuple[str, ...], f: Facts,
          entities: tuple[str, ...]) -> frozenset[Atom]:
    """The successor fluents: explicit effects, then the implicit deletes of the vocabulary
    (one place per object, one position for the robot, antonyms exclude each other)."""
    adds: set[Atom] = set()
    dels: set[Atom] = set()
    base = schema.binding(args)
    for eff in schema.effects:
        for values in product(*_domains(eff, base, f, entities)):
            binding = {**base, **dict(zip(eff.variables, values, strict=True))}
            cond = tuple(tuple(lit.ground(binding) for lit in c) for c in eff.condition)
            if f.satisfies(cond):
                lit = eff.literal.ground(binding)
                (adds if lit.positive else dels).add(lit.atom)
    for atom in adds:
        dels |= implicit_deletes(atom, f.fluents)
    return frozenset((f.fluents - dels) | adds)


def _domains(eff, base: dict[str, str], f: Facts, entities: tuple[str, ...]
             ) -> list[tuple[str, ...]]:
    """The values each of the effect's variables can take: all entities, narrowed by the
    condition's positive one-literal clauses (only values that make them true)."""
    allowed = {v: None for v in eff.variables}
    for clause in eff.condition:
        if len(clause) != 1 or not clause[0].positive:
            continue
        lit = clause[0].ground(base)
        if lit.predicate == "cleared":
            continue  # not listed among the derived atoms (see Facts.holds)
        kind = PREDICATES[lit.predicate].kind
        pool = f.static if kind == STATIC else f.derived if kind == DERIVED else f.fluents
        for i, a in enumerate(lit.args):
            if a not in allowed:
                continue
            fixed = [(j, x) for j, x in enumerate(lit.args) if not x.startswith("?")]
            values = {atom[i + 1] for atom in _by_predicate(pool).get(lit.predicate, ())
                      if all(atom[j + 1] == x for j, x in fixed)}
            allowed[a] = values if allowed[a] is None else allowed[a] & values
    return [entities if allowed[v] is None else tuple(e for e in entities if e in allowed[v])
            for v in eff.variables]


@lru_cache(maxsize=1024)
def _by_predicate(pool: frozenset[Atom]) -> dict[str, tuple[Atom, ...]]:
    """A state's (or a world's static) atoms by predicate: every effect with a condition
    looks one predicate up, and a plan's replay asks again of the states it passes."""
    out: dict[str, list[Atom]] = {}
    for atom in pool:
        out.setdefault(atom[0], []).append(atom)
    return {k: tuple(v) for k, v in out.items()}


def implicit_deletes(atom: Atom, fluents: Iterable[Atom]) -> set[Atom]:
    """Fluents that adding ``atom`` makes false."""
    name = atom[0]
    out: set[Atom] = set()
    if name in ANTONYMS:
        out.add((ANTONYMS[name], *atom[1:]))
    if name in FUNCTIONAL:
        out |= {a for a in fluents if a[0] == name and a[1] == atom[1] and a != atom}
    if name in PLACEMENTS:
        obj = atom[1 + PLACEMENTS[name]]
        out |= {a for a in fluents if a[0] in PLACEMENTS and a[1 + PLACEMENTS[a[0]]] == obj
                and a != atom}
    return out
