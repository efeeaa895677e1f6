"""A meta-task grounded in a world: the goal the local planner plans for.

Grounding binds the meta-task's parameters to world entities (from the request's roles,
``robot`` for agent positions, or left for the planner to choose), resolves ``user`` to
the speaker, and adds the tidiness convention: containers the robot opens are closed again.
The Goal is the one object the ASP translation, the simulator's goal check and a PDDL
exporter all read.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

from frameplan.errors import PlanningInputError, error
from frameplan.knowledge.logic import IDENTIFIER, Condition
from frameplan.knowledge.reframenet import MetaTask
from frameplan.knowledge.vocabulary import AGENT_POSITIONS, PREDICATES, ROBOT, STATIC, USER
from frameplan.planning.world import World

#: Words a request may use for the speaker.
USER_WORDS = frozenset({USER, "me", "speaker"})


@dataclass(frozen=True)
class Goal:
    """Grounded conditions of one meta-task; ``free`` parameters are still ``?Name``."""

    meta_task: str
    frame: str
    binding: tuple[tuple[str, str], ...]  # (parameter without "?", entity id or robot)
    free: tuple[str, ...]  # parameters the planner chooses, as "?Name"
    precondition: Condition
    postcondition: Condition
    invariant: Condition
    restore: tuple[str, ...]  # openable entities that must be closed at the end
    unsupported: str | None = None
    #: For each free parameter, the entities its static clauses allow (in ``free`` order).
    candidates: tuple[tuple[str, ...], ...] = ()

    def bind(self, values: Mapping[str, str]) -> Goal:
        """The goal with free parameters ``values`` (``?Name`` → entity) bound."""
        conds = [c.ground(values) for c in self.conditions]
        left = [(v, c) for v, c in zip(self.free, self.candidates, strict=True)
                if v not in values]
        return Goal(self.meta_task, self.frame,
                    (*self.binding, *((k[1:], v) for k, v in values.items())),
                    tuple(v for v, _ in left), *conds, self.restore, self.unsupported,
                    tuple(c for _, c in left))

    @property
    def conditions(self) -> tuple[Condition, ...]:
        return (self.precondition, self.postcondition, self.invariant)

    def named(self, *, candidates: bool = True) -> set[str]:
        """The entities the goal speaks of: in its literals and bound roles, and (with
        ``candidates``) those its free parameters may take; not the robot."""
        names = {a for c in self.conditions for lit in c.literals for a in lit.args
                 if not a.startswith("?") and a != ROBOT}
        if candidates:
            names |= {e for cands in self.candidates for e in cands}
        names |= {v for _, v in self.binding if v != ROBOT}
        return names

    def arguments_of(self, predicate: str) -> frozenset[str]:
        """The arguments (entities, or ``?Name`` when free) of its literals of
        ``predicate``, in any condition: the places to be ``cleared``, say."""
        return frozenset(a for c in self.conditions for lit in c.literals
                         if lit.predicate == predicate for a in lit.args)


def resolve_value(role: str, value: object, world: World) -> str:
    """A request's role value as an entity id; anything else raises E601 (never passed on)."""
    if isinstance(value, str):
        text = value.strip()
        if text.lower() in USER_WORDS and world.user:
            return world.user
        if text == ROBOT:
            return ROBOT
        if IDENTIFIER.match(text) and world.entity(text) is not None:
            return text
    shown = value if isinstance(value, str) else repr(value)
    raise error(PlanningInputError, "E601", role=role, value=shown,
                opts=", ".join(world.ids))


def ground(meta: MetaTask, roles: Mapping[str, object], world: World,
           state: frozenset[tuple[str, ...]] | None = None) -> Goal:
    """Bind ``roles`` (frame element → entity id, ``robot`` or ``me``) for ``meta``; the
    containers to close again are those closed in ``state`` (default: the world's start)."""
    binding: dict[str, str] = {}
    for role, value in roles.items():
        if role not in meta.parameters:
            raise error(PlanningInputError, "E602", role=role, name=meta.name,
                        opts=", ".join(meta.parameters) or "none")
        binding[role] = resolve_value(role, value, world)
    conditions = (meta.precondition, meta.postcondition, meta.invariant)
    agents = {lit.args[AGENT_POSITIONS[lit.predicate]]
              for c in conditions for lit in c.literals if lit.predicate in AGENT_POSITIONS}
    for param in meta.parameters:
        if param not in binding and f"?{param}" in agents:
            binding[param] = ROBOT
    used = {a for c in conditions for lit in c.literals for a in lit.variables}
    free = tuple(f"?{p}" for p in meta.parameters if p not in binding and f"?{p}" in used)
    mapping = {f"?{k}": v for k, v in binding.items()}
    if world.user:
        mapping[USER] = world.user
    pre, post, inv = (c.ground(mapping) for c in conditions)
    unsaid = {v for v in free if v[1:] in meta.optional}
    if unsaid:
        pre, post, inv = (_unsaid(c, unsaid) for c in (pre, post, inv))
        used = {a for c in (pre, post, inv) for lit in c.literals for a in lit.variables}
        free = tuple(v for v in free if v in used)
    post = _named(free, post)
    idle = _idle(free, (pre, post, inv))
    if idle:
        pre, post, inv = (_without(c, idle) for c in (pre, post, inv))
        free = tuple(v for v in free if v not in idle)
    mentioned = {lit.args[0] for c in (post, inv) for lit in c.literals
                 if lit.predicate in ("opened", "closed")}
    closed = {a[1] for a in (world.initial_state() if state is None else state)
              if a[0] == "closed"}
    restore = tuple(e.id for e in world.entities
                    if "openable" in e.types and e.id in closed
                    and e.id not in mentioned and not any(v.startswith("?")
                                                          for v in mentioned))
    return Goal(meta.name, meta.frame, tuple(binding.items()), free, pre, post, inv, restore,
                meta.unsupported, tuple(_candidates(v, (pre, post, inv), world) for v in free))


def _idle(free: tuple[str, ...], conditions: tuple[Condition, ...]) -> set[str]:
    """Free parameters that occur only alone in negated fluents ("not grasping ?Theme" of
    "fill the kettle", where nothing says what fills it): some entity makes each of those
    true at any time, so there is nothing to choose, and choosing among all the entities
    of a large world would make the grounding large."""
    idle = set()
    for v in free:
        uses = [(lit, clause) for c in conditions for cnf in c.alternatives
                for clause in cnf for lit in clause if v in lit.variables]
        if uses and all(not lit.positive and len(clause) == 1
                        and PREDICATES[lit.predicate].kind != STATIC for lit, clause in uses):
            idle.add(v)
    return idle


def _named(free: tuple[str, ...], condition: Condition) -> Condition:
    """``condition`` without the disjuncts that need a free parameter where a disjunct of
    the same clause is fully bound: "deliver the package to mom" (Delivery: the Recipient
    has it, or it is in or on the Goal) means mom, not any place the planner may choose
    for the unnamed Goal. A clause all of whose disjuncts need a free parameter keeps them."""
    if not free:
        return condition
    left = set(free)

    def keep(clause):
        bound = [lit for lit in clause if not left & set(lit.variables)]
        return tuple(bound) if bound else clause

    return Condition(tuple(tuple(keep(clause) for clause in cnf)
                           for cnf in condition.alternatives))


def _unsaid(condition: Condition, unsaid: set[str]) -> Condition:
    """``condition`` without the literals of optional parameters the request left unbound;
    a clause left with no literal goes too."""
    def keep(clause):
        return tuple(lit for lit in clause if not unsaid & set(lit.variables))

    return Condition(tuple(tuple(k for k in (keep(c) for c in cnf) if k)
                           for cnf in condition.alternatives))


def _without(condition: Condition, idle: set[str]) -> Condition:
    """``condition`` without the clauses that mention an idle free parameter."""
    return Condition(tuple(tuple(clause for clause in cnf
                                 if not idle & {a for lit in clause for a in lit.variables})
                           for cnf in condition.alternatives))


def _candidates(variable: str, conditions, world: World) -> tuple[str, ...]:
    """Entities allowed for a free parameter by the clauses that are static and mention
    only it, e.g. ``(holdable ?Theme)``: they hold at every time or never, so they narrow
    the choice before solving (which keeps grounding small in large worlds)."""
    static = world.static_facts()
    clauses = [clause for cond in conditions if not cond.is_disjunctive
               for clause in cond.alternatives[0]
               if all(PREDICATES[lit.predicate].kind == STATIC for lit in clause)
               and {a for lit in clause for a in lit.variables} == {variable}]

    def fits(entity: str) -> bool:
        return all(any(((lit.predicate, entity) in static) == lit.positive
                       for lit in clause if lit.args == (variable,)) for clause in clauses)

    return tuple(e for e in world.ids if fits(e))
