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
    FLUENT,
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
    """The derived atoms of a state (the least fixpoint the ASP rules compute), in time
    linear in the state: each entity's places are followed up, and nearness down, once."""
    rooms = {a[1] for a in static if a[0] == "room"}
    closed = {a[1] for a in fluents if a[0] == "closed"}
    parents: dict[str, list[tuple[str, bool]]] = {}  # x -> [(y, x is *in* y)]
    children: dict[str, list[tuple[str, bool]]] = {}
    owned: dict[str, list[str]] = {}
    for a in fluents:
        if a[0] in ("in", "on"):
            parents.setdefault(a[1], []).append((a[2], a[0] == "in"))
            children.setdefault(a[2], []).append((a[1], a[0] == "in"))
        elif a[0] == "has":
            owned.setdefault(a[1], []).append(a[2])
    rooms_of: dict[str, frozenset[str]] = {}
    enclosed: dict[str, bool] = {}

    def located(x: str, seen: frozenset[str] = frozenset()) -> frozenset[str]:
        """Rooms x is in at any depth (the ASP located(x, R))."""
        if x not in rooms_of:
            found: set[str] = set()
            for y, inside in parents.get(x, ()):
                if y in seen:
                    continue
                if inside and y in rooms:
                    found.add(y)
                found |= located(y, seen | {x})
            rooms_of[x] = frozenset(found)
        return rooms_of[x]

    def shut(x: str, seen: frozenset[str] = frozenset()) -> bool:
        """x is inside a closed container at some depth."""
        if x not in enclosed:
            enclosed[x] = any((inside and y in closed) or (y not in seen and shut(y, seen | {x}))
                              for y, inside in parents.get(x, ()))
        return enclosed[x]

    at = [a[2] for a in fluents if a[0] == "at" and a[1] == ROBOT]
    near = set(at) | {a[2] for a in fluents if a[0] == "grasping" and a[1] == ROBOT}
    for z in at:
        near |= located(z)
    todo = list(near)
    while todo:
        y = todo.pop()
        reached = [x for x, inside in children.get(y, ())
                   if y not in rooms and not (inside and y in closed)]
        reached += owned.get(y, [])
        for x in reached:
            if x not in near:
                near.add(x)
                todo.append(x)
    atoms = {("near", ROBOT, x) for x in near}
    atoms |= {("reachable", x) for x in entities if not shut(x)}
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
        domains = [_domain(v, eff.condition, base, f.fluents, entities) for v in eff.variables]
        for values in product(*domains):
            binding = {**base, **dict(zip(eff.variables, values, strict=True))}
            cond = tuple(tuple(lit.ground(binding) for lit in c) for c in eff.condition)
            if f.satisfies(cond):
                lit = eff.literal.ground(binding)
                (adds if lit.positive else dels).add(lit.atom)
    for atom in adds:
        dels |= implicit_deletes(atom, f.fluents)
    return frozenset((f.fluents - dels) | adds)


def _domain(variable: str, condition: CNF, base: dict[str, str], fluents: frozenset[Atom],
            entities: tuple[str, ...]) -> tuple[str, ...] | list[str]:
    """The values a forall variable can take for its effect's condition to hold: those of
    the fluent atoms that match a positive fluent literal of the condition over it (e.g.
    ``(at robot ?s)``), else every entity. Exact: other values fail that literal."""
    for clause in condition:
        if len(clause) != 1:
            continue
        lit = clause[0].ground(base)
        if not lit.positive or PREDICATES[lit.predicate].kind != FLUENT \
                or lit.args.count(variable) != 1 \
                or any(a.startswith("?") and a != variable for a in lit.args):
            continue
        i = lit.args.index(variable)
        return sorted({a[1 + i] for a in fluents if a[0] == lit.predicate
                       and len(a) == len(lit.args) + 1
                       and all(x == y for j, (x, y) in enumerate(zip(a[1:], lit.args,
                                                                       strict=True))
                               if j != i)})
    return entities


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
