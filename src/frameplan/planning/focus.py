"""The part of a world a goal can depend on: fewer entities, a much smaller ASP grounding.

Most entities of a home have nothing to do with one meta-task: "put the coke in the fridge"
needs the coke, the fridge, what holds them (the cupboard, the kitchen) and where the robot
stands, not the socks in the bedroom. The focus keeps

- every entity the grounded goal names (bound roles, candidates of free parameters) and
  the robot's position;
- what is in or on a place the goal wants ``cleared`` (the bag in the bin to empty);
- for each action whose effect can change a predicate the goal needs (directly, through
  the derived ``near``/``reachable``/``cleared``, or through an implicit delete), the
  predicates of its precondition and effect conditions; and, for a typed parameter
  neither the effect nor its condition mentions (the device of ``heat``, the jug of
  ``pour``), every entity of that type (an untyped one may be any entity already kept);
- every place (container, support, room, person) holding a kept entity, at any depth, so
  that ``near`` and ``reachable`` of kept entities are computed as in the whole world;
- one room besides those: an action model may let ``moveto`` go only to what is not near
  (frameplan's own robots did so until session 6; now they need only not being *at* it),
  and then a robot standing in the kitchen must step out (to another room, in the whole
  world to anything elsewhere) before it can move to the kitchen itself. Rooms that hold
  nothing in the focus are alike for that, so one of them is kept (the first in the world
  file).

The assumption is that acting on an entity outside the focus never shortens a plan for the
goal. The local planner replays every plan on the whole world, and the benchmark
(bench/local_planner.py) compares focused plan lengths with the whole world's.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from frameplan.knowledge.action_model import ANY, ActionModel, ActionSchema
from frameplan.knowledge.logic import Literal
from frameplan.knowledge.vocabulary import (
    ANTONYMS,
    FLUENT,
    FUNCTIONAL,
    PLACEMENTS,
    PREDICATES,
    ROBOT,
    STATIC,
)
from frameplan.planning.goal import Goal
from frameplan.planning.semantics import Atom
from frameplan.planning.world import World

#: A free parameter with more candidates than this is narrowed to the candidates the focus
#: keeps anyway (see ``focus``).
MANY_CANDIDATES = 12

#: Fluents ``near``, ``reachable`` and ``cleared`` are derived from.
_DERIVED_FROM = frozenset({"at", "grasping", "following", "in", "on", "has", "closed",
                           "opened"})
_DERIVED = frozenset({"near", "reachable", "cleared"})


@dataclass(frozen=True)
class Focus:
    """What the solver needs to see of one planning problem."""

    goal: Goal
    world: World
    state: frozenset[Atom]
    robot: ActionModel
    narrowed: bool = False  # a free role's candidates or an action's helpers were narrowed


def focus(goal: Goal, world: World, robot: ActionModel, state: frozenset[Atom], *,
          narrow: bool = True) -> Focus:
    """The goal, world, ``state`` and actions restricted to the focus. Containers to close
    again that nothing else needs are left out: no action touches them, so they stay
    closed. Actions whose effects change no predicate in the focus are left out too.

    With ``narrow``, two choices are narrowed to what most likely gives the shortest plan:
    a free parameter with many candidates (the unsaid Goal of "follow Alex", any entity of
    the house) keeps only those among the named entities, the robot's position and what
    holds them, when there are any; and an action's helper (the jug to pour from) only
    the entities ready for it (``_ready``). Choosing from the rest would mostly add steps,
    and keeping all of them would bring the whole house into the focus. A narrowed focus
    may miss the only way (the lamps are on, but nothing heats in a lamp), so
    ``Focus.narrowed`` says whether narrowing happened, for the caller to retry without
    it when the narrowed problem has no plan."""
    here = {a[2] for a in state if a[0] == "at" and a[1] == ROBOT}
    narrowed = False
    if narrow and any(len(c) > MANY_CANDIDATES for c in goal.candidates):
        near = _holders(goal.named(candidates=False) | here, state)
        cands = tuple(tuple(e for e in c if e in near) if len(c) > MANY_CANDIDATES else c
                      for c in goal.candidates)
        cands = tuple(n or c for n, c in zip(cands, goal.candidates, strict=True))
        narrowed = cands != goal.candidates
        goal = replace(goal, candidates=cands)
    keep = goal.named() | here | contents_to_clear(goal, state)
    preds = {lit.predicate for c in goal.conditions for lit in c.literals}
    # (predicate, polarity) pairs some plan may need to make true
    wanted = {(lit.predicate, lit.positive) for c in goal.conditions for lit in c.literals}
    wanted |= {("closed", True)} if goal.restore else set()
    by_type = world.by_type
    changed = True
    while changed:
        changed = False
        if preds & _DERIVED and not preds >= _DERIVED_FROM:
            preds |= _DERIVED_FROM
            changed = True
        if {p for p, _ in wanted} & _DERIVED:
            derived = {(p, v) for p in _DERIVED_FROM for v in (True, False)}
            if not derived <= wanted:
                wanted |= derived
                changed = True
        for schema in robot.actions:
            types = {p.name: p.type for p in schema.parameters}
            for eff in schema.effects:
                if not _touches(eff.literal.predicate, preds):
                    continue
                needed = {lit.predicate for c in schema.precondition for lit in c}
                needed |= {lit.predicate for c in eff.condition for lit in c}
                if not needed <= preds:
                    preds |= needed
                    changed = True
                if not _helps(eff.literal, wanted):
                    continue  # it can only undo what is wanted: nothing to bring in for it
                more_wanted = {(lit.predicate, lit.positive)
                               for c in (*schema.precondition, *eff.condition) for lit in c}
                if not more_wanted <= wanted:
                    wanted |= more_wanted
                    changed = True
                where = {*eff.literal.args, *(a for c in eff.condition for lit in c
                                              for a in lit.args)}
                for name, typ in types.items():
                    if name in where or typ == ANY:
                        continue
                    every = _fitting(by_type.get(typ, frozenset()), name, schema,
                                     world.static_facts())
                    more = _ready(every, name, schema, state) if narrow else every
                    narrowed |= more != every
                    if not more <= keep:
                        keep |= more
                        changed = True
    keep |= _holders(keep, state)
    # a room to step away to, for a moveto that needs its target not near: the rooms outside
    # the focus hold nothing in it, so any one of them serves as well as all of them
    keep |= next(({e.id} for e in world.entities if "room" in e.types and e.id not in keep),
                 set())
    actions = _without_idle_pairs(tuple(
        a for a in robot.actions if any(_touches(e.literal.predicate, preds) for e in a.effects)),
        goal, state)
    model = ActionModel(robot.name, actions, robot.path) if actions else robot
    if len(keep) >= len(world.entities):
        return Focus(goal, world, state, model, narrowed)
    entities = tuple(e for e in world.entities if e.id in keep)
    user = world.user if world.user in keep else None
    sub = World(world.robot_at if world.robot_at in keep else next(iter(keep)), user,
                entities, world.path)
    kept = frozenset(a for a in state if all(x in keep or x == ROBOT for x in a[1:]))
    return Focus(replace(goal, restore=tuple(x for x in goal.restore if x in keep)), sub,
                 kept, model, narrowed)


def contents_to_clear(goal: Goal, state: frozenset[Atom]) -> set[str]:
    """What is in or on a place the goal wants cleared ("empty the bin": the bag in it):
    it must be taken away, so it is part of the problem, though no role names it."""
    places = {a for a in goal.arguments_of("cleared") if not a.startswith("?")}
    return {a[1] for a in state if a[0] in ("in", "on") and a[2] in places} if places else set()


def _without_idle_pairs(actions: tuple[ActionSchema, ...], goal: Goal,
                        state: frozenset[Atom]) -> tuple[ActionSchema, ...]:
    """The actions without an action and its undoing (attach and detach) when what the
    action makes true is nowhere in the goal nor in the state, and their other effects
    (letting go, taking hold) are effects of actions kept anyway (put_down, pick_up): a
    plan through the pair could use those instead. Such a pair only adds to the grounding
    (a fifth of it for the extended robot), and attaching a thing to the fridge is no way
    to put it down."""
    goal_preds = {lit.predicate for c in goal.conditions for lit in c.literals}
    held = {a[0] for a in state}
    out = list(actions)
    for a in actions:
        made = {e.literal.predicate for e in a.effects if e.literal.positive
                and PREDICATES[e.literal.predicate].kind == FLUENT}
        if not made or made & (goal_preds | held | _DERIVED_FROM) or a not in out:
            continue
        users = [b for b in out if b is not a and any(
            lit.positive and lit.predicate in made for c in b.precondition for lit in c)]
        if not all(any(not e.literal.positive and e.literal.predicate in made
                       for e in b.effects) for b in users):
            continue  # something else needs what a makes true
        pair = [a, *users]
        others = [b for b in out if b not in pair]
        side = {(e.literal.predicate, e.literal.positive) for b in pair for e in b.effects
                if e.literal.predicate not in made}
        if all(any((e.literal.predicate, e.literal.positive) == s for b in others
                   for e in b.effects) for s in side):
            out = others
    return tuple(out)


def _ready(entities: set[str], param: str, schema: ActionSchema,
           state: frozenset[Atom]) -> set[str]:
    """Of ``entities`` for ``param`` of ``schema``, those for which its precondition's
    positive fluents of that parameter alone already hold (the jugs that are filled, for
    pouring), when there are any; else all of them. Making another one ready first (fill a
    jug to pour it) only adds steps to a plan that could use a ready one."""
    wanted = [lit.predicate for clause in schema.precondition if len(clause) == 1
              for lit in clause if lit.positive and lit.args == (param,)
              and PREDICATES[lit.predicate].kind == FLUENT]
    if not wanted:
        return entities
    ready = {e for e in entities if all((p, e) in state for p in wanted)}
    return ready or entities


def _fitting(entities: set[str], param: str, schema: ActionSchema,
             static: frozenset[Atom]) -> set[str]:
    """Of ``entities`` for ``param``, those its precondition's static clauses about that
    parameter alone allow (pour: a drink, a food or a container; the shampoo never is).
    Static facts do not change, so this narrows nothing a plan could use."""
    clauses = [clause for clause in schema.precondition
               if all(lit.args == (param,) and PREDICATES[lit.predicate].kind == STATIC
                      for lit in clause)]
    return {e for e in entities
            if all(any(((lit.predicate, e) in static) == lit.positive for lit in clause)
                   for clause in clauses)}


def _touches(predicate: str, preds: set[str]) -> bool:
    """Whether an effect on ``predicate`` can change one of ``preds`` (implicit deletes
    included)."""
    if predicate in preds or ANTONYMS.get(predicate) in preds:
        return True
    if predicate in PLACEMENTS and preds & PLACEMENTS.keys():
        return True
    return predicate in FUNCTIONAL and predicate in preds


def _helps(effect: Literal, wanted: set[tuple[str, bool]]) -> bool:
    """Whether ``effect`` can make a wanted (predicate, polarity) true, directly or through
    an implicit delete (an antonym, another place, another position)."""
    pred = effect.predicate
    if (pred, effect.positive) in wanted:
        return True
    if not effect.positive:
        return False
    if pred in ANTONYMS and (ANTONYMS[pred], False) in wanted:
        return True
    if pred in PLACEMENTS and any((q, False) in wanted for q in PLACEMENTS):
        return True
    return pred in FUNCTIONAL and (pred, False) in wanted


def _holders(keep: set[str], state: frozenset[Atom]) -> set[str]:
    """``keep`` and everything holding one of its entities, at any depth."""
    parent: dict[str, str] = {}
    for a in state:
        if a[0] in PLACEMENTS:
            obj = a[1 + PLACEMENTS[a[0]]]
            holder = a[2 - PLACEMENTS[a[0]]]
            if holder != ROBOT:
                parent[obj] = holder
    out = set(keep)
    for e in keep:
        node = parent.get(e)
        while node is not None and node not in out:
            out.add(node)
            node = parent.get(node)
    return out
