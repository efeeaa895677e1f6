"""Local problems that are the same up to the names of their entities.

A batch of instructions asks for many local plans that differ only in which cup, which
table or which room: the ASP program of "pick up the cup" on one table and that of "pick up
the mug" on another are the same program with other names. Each entity is named for what
the problem says of it (its classes, then the start facts and goal literals it takes part
in, refined until stable: colour refinement), ties broken by its own name, and the problem
written in those names is its key. Two problems with the same key are the same problem
(the key is the whole problem, renamed), so a plan found for one is, renamed, a plan of the
same length for the other; a tie broken otherwise costs a miss, never a wrong plan.
"""

from __future__ import annotations

from collections.abc import Hashable, Iterable, Mapping
from dataclasses import dataclass
from functools import lru_cache

from frameplan.knowledge.action_model import ANY, ActionModel
from frameplan.planning.goal import Goal
from frameplan.planning.semantics import Atom
from frameplan.planning.world import World

_PREFIX = "k_"
#: What asp/core.lp reads (near, located, reachable) besides the actions' own.
_CORE_READS = frozenset({"at", "grasping", "following", "in", "on", "has", "closed", "room"})


@dataclass(frozen=True)
class Renaming:
    """The problem's key and the two directions of its entity renaming."""

    key: Hashable
    canonical: Mapping[str, str]  # entity id -> its name in the key
    original: Mapping[str, str]  # name in the key -> entity id


def renaming(goal: Goal, world: World, start: frozenset[Atom], robot: ActionModel,
             extra: Hashable = ()) -> Renaming | None:
    """The key of the problem of planning ``goal`` in ``world`` from ``start`` for
    ``robot`` (with ``extra``: the horizon), or None when a constant that is not an entity
    could be mistaken for a renamed one. Facts that nothing in the problem reads (a cup's
    being dirty or a fridge's being switchable, when neither the goal nor any action
    asks) are left out of the key: they cannot change which plans exist."""
    ids = world.ids
    entities = set(ids)
    literals = _goal_literals(goal)
    read = _read(robot) | {p for _, p, _ in literals}
    start = frozenset(a for a in start if a[0] in read)
    statics = frozenset(a for a in world.static_facts() if a[0] in read)
    if any(t.startswith(_PREFIX) and t not in entities
           for atom in start for t in atom[1:]) or \
            any(t.startswith(_PREFIX) and t not in entities for _, _, args in literals
                for t in args):
        return None
    colour = _refined(ids, statics, start, literals, goal)
    order = sorted(ids, key=lambda e: (colour[e], e))
    canonical = {e: f"{_PREFIX}{i}" for i, e in enumerate(order)}
    original = {v: k for k, v in canonical.items()}

    def named(terms: Iterable[str]) -> tuple[str, ...]:
        return tuple(canonical.get(t, t) for t in terms)

    key = (
        robot.name,  # a store of solved problems serves one planner, whose robot it names
        extra,
        len(ids),
        tuple(sorted((p, canonical[x]) for p, x in statics)),
        tuple(sorted((a[0], *named(a[1:])) for a in start)),
        goal.free,
        tuple(tuple(sorted(named(c))) for c in goal.candidates),
        tuple(sorted(named(goal.restore))),
        tuple(c.ground(canonical) for c in goal.conditions),  # constants renamed too
    )
    return Renaming(key, canonical, original)


@lru_cache(maxsize=16)
def _read(robot: ActionModel) -> frozenset[str]:
    """The predicates the robot's actions (parameter types, preconditions, conditions of
    effects) and the core theory of states read: a fact only ever set or kept decides no
    plan."""
    out = set(_CORE_READS)
    for a in robot.actions:
        out |= {p.type for p in a.parameters if p.type != ANY}
        out |= {lit.predicate for clause in a.precondition for lit in clause}
        for eff in a.effects:
            out |= {lit.predicate for clause in eff.condition for lit in clause}
    return frozenset(out)


def _goal_literals(goal: Goal) -> list[tuple[tuple[int | str | bool, ...], str,
                                              tuple[str, ...]]]:
    """(where the literal stands in the goal, its predicate, its arguments)."""
    out = []
    for k, cond in enumerate(goal.conditions):
        for a, cnf in enumerate(cond.alternatives):
            for c, clause in enumerate(cnf):
                for i, lit in enumerate(clause):
                    out.append(((k, a, c, i, lit.positive), lit.predicate, lit.args))
    return out


def _refined(ids: tuple[str, ...], statics: frozenset[Atom], start: frozenset[Atom],
             literals, goal: Goal) -> dict[str, int]:
    """Colour refinement: an entity's colour is its classes and goal roles at first, then
    also the colours of what it is related to, until no colour splits further."""
    first: dict[str, list[Hashable]] = {e: [] for e in ids}
    for p, x in statics:
        first[x].append(("static", p))
    for i, cands in enumerate(goal.candidates):
        for e in cands:
            if e in first:
                first[e].append(("cand", i))
    for e in goal.restore:
        if e in first:
            first[e].append(("restore",))
    relations = [(("fact", a[0]), a[1:]) for a in start if len(a) > 1]
    relations += [(("goal", where, p), args) for where, p, args in literals]
    colour = _numbered({e: tuple(sorted(map(repr, f))) for e, f in first.items()})
    classes = len(set(colour.values()))
    for _ in range(len(ids)):
        signature: dict[str, list[Hashable]] = {e: [colour[e]] for e in ids}
        for tag, args in relations:
            shown = tuple(colour.get(t, t) for t in args)
            for j, t in enumerate(args):
                if t in signature:
                    signature[t].append(repr((tag, j, shown)))
        colour = _numbered({e: (s[0], tuple(sorted(s[1:]))) for e, s in signature.items()})
        now = len(set(colour.values()))
        if now == classes:
            break
        classes = now
    return colour


def _numbered(signatures: Mapping[str, Hashable]) -> dict[str, int]:
    """Signatures as small numbers, in the order of the signatures themselves (so equal
    problems number them alike)."""
    distinct = sorted(set(signatures.values()), key=repr)
    number = {s: i for i, s in enumerate(distinct)}
    return {e: number[s] for e, s in signatures.items()}
