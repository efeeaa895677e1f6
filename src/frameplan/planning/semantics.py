"""The meaning of states and actions, in Python: derived predicates, conditions, effects.

A state is a frozenset of ground fluent atoms. Derived predicates (``near``,
``reachable``) are computed from a state, static ones come from the world. The ASP
encoding (``asp/core.lp`` and ``asp.py``) states the same rules; the simulator uses these
functions, and the tests check that every ASP plan replays here.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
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
        kind = PREDICATES[lit.predicate].kind
        pool = self.static if kind == STATIC else self.derived if kind == DERIVED \
            else self.fluents
        return (lit.atom in pool) == lit.positive

    def satisfies(self, cnf: CNF) -> bool:
        return all(any(self.holds(lit) for lit in clause) for clause in cnf)

    def satisfies_condition(self, cond: Condition) -> bool:
        return any(self.satisfies(cnf) for cnf in cond.alternatives)


def derive(fluents: frozenset[Atom], static: frozenset[Atom],
           entities: Iterable[str]) -> frozenset[Atom]:
    """The derived atoms of a state (a least fixpoint, as the ASP rules compute it)."""
    rooms = {a[1] for a in static if a[0] == "room"}
    closed = {a[1] for a in fluents if a[0] == "closed"}
    inside = [(a[1], a[2]) for a in fluents if a[0] == "in"]
    onto = [(a[1], a[2]) for a in fluents if a[0] == "on"]
    has = [(a[1], a[2]) for a in fluents if a[0] == "has"]
    # located(Z, R): Z is, at any depth, in room R
    located = {(z, r) for z, r in inside if r in rooms}
    enclosed = {x for x, y in inside if y in closed}
    changed = True
    while changed:
        changed = False
        for x, y in inside + onto:
            for z, r in list(located):
                if z == y and (x, r) not in located:
                    located.add((x, r))
                    changed = True
            if y in enclosed and x not in enclosed:
                enclosed.add(x)
                changed = True
    at = {a[2] for a in fluents if a[0] == "at" and a[1] == ROBOT}
    near = set(at) | {a[2] for a in fluents if a[0] == "grasping" and a[1] == ROBOT}
    near |= {r for z, r in located if z in at}
    changed = True
    while changed:
        changed = False
        for x, y in inside:
            if y in near and y not in closed and y not in rooms and x not in near:
                near.add(x)
                changed = True
        for x, y in onto:
            if y in near and y not in rooms and x not in near:
                near.add(x)
                changed = True
        for p, x in has:
            if p in near and x not in near:
                near.add(x)
                changed = True
    atoms = {("near", ROBOT, x) for x in near}
    atoms |= {("reachable", x) for x in entities if x not in enclosed}
    return frozenset(atoms)


def facts(fluents: frozenset[Atom], static: frozenset[Atom], entities: tuple[str, ...]
          ) -> Facts:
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
        for values in product(entities, repeat=len(eff.variables)):
            binding = {**base, **dict(zip(eff.variables, values, strict=True))}
            cond = tuple(tuple(lit.ground(binding) for lit in c) for c in eff.condition)
            if f.satisfies(cond):
                lit = eff.literal.ground(binding)
                (adds if lit.positive else dels).add(lit.atom)
    for atom in adds:
        dels |= implicit_deletes(atom, f.fluents)
    return frozenset((f.fluents - dels) | adds)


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
