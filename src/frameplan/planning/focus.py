"""The part of a world a goal can depend on: fewer entities, a much smaller ASP grounding.

Most entities of a home have nothing to do with one meta-task: "put the coke in the fridge"
needs the coke, the fridge, what holds them (the cupboard, the kitchen) and where the robot
stands, not the socks in the bedroom. The focus keeps

- every entity the grounded goal names (bound roles, candidates of free parameters) and
  the robot's position;
- for each action whose effect can change a predicate the goal needs (directly, through
  the derived ``near``/``reachable``, or through an implicit delete), the predicates of its
  precondition and effect conditions; and, for a typed parameter neither the effect nor
  its condition mentions (the device of ``heat``, the jug of ``pour``), every entity of
  that type (an untyped one may be any entity already kept);
- every place (container, support, room, person) holding a kept entity, at any depth, so
  that ``near`` and ``reachable`` of kept entities are computed as in the whole world;
- one room besides those: ``moveto`` needs its target not near, so a robot standing in
  the kitchen must step out (to another room, in the whole world to anything elsewhere)
  before it can move to the kitchen itself. Rooms that hold nothing in the focus are
  alike for that, so one of them is kept (the first in the world file).

The assumption is that acting on an entity outside the focus never shortens a plan for the
goal. The local planner replays every plan on the whole world, and the benchmark
(bench/local_planner.py) compares focused plan lengths with the whole world's.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from frameplan.knowledge.action_model import ANY, ActionModel
from frameplan.knowledge.vocabulary import ANTONYMS, FUNCTIONAL, PLACEMENTS, ROBOT
from frameplan.planning.goal import Goal
from frameplan.planning.semantics import Atom
from frameplan.planning.world import World

#: Fluents ``near`` and ``reachable`` are derived from.
_DERIVED_FROM = frozenset({"at", "grasping", "in", "on", "has", "closed", "opened"})


@dataclass(frozen=True)
class Focus:
    """What the solver needs to see of one planning problem."""

    goal: Goal
    world: World
    state: frozenset[Atom]
    robot: ActionModel


def focus(goal: Goal, world: World, robot: ActionModel, state: frozenset[Atom]) -> Focus:
    """The goal, world, ``state`` and actions restricted to the focus. Containers to close
    again that nothing else needs are left out: no action touches them, so they stay
    closed. Actions whose effects change no predicate in the focus are left out too."""
    keep = _named(goal) | {a[2] for a in state if a[0] == "at" and a[1] == ROBOT}
    preds = {lit.predicate for c in goal.conditions for lit in c.literals}
    by_type: dict[str, set[str]] = {}
    for e in world.entities:
        for t in e.types:
            by_type.setdefault(t, set()).add(e.id)
    changed = True
    while changed:
        changed = False
        if preds & {"near", "reachable"} and not preds >= _DERIVED_FROM:
            preds |= _DERIVED_FROM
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
                where = {*eff.literal.args, *(a for c in eff.condition for lit in c
                                              for a in lit.args)}
                for name, typ in types.items():
                    if name in where or typ == ANY:
                        continue
                    more = by_type.get(typ, set())
                    if not more <= keep:
                        keep |= more
                        changed = True
    keep |= _holders(keep, state)
    # a room to step away to, since moveto needs the target not near: the rooms outside
    # the focus hold nothing in it, so any one of them serves as well as all of them
    keep |= next(({e.id} for e in world.entities if "room" in e.types and e.id not in keep),
                 set())
    actions = tuple(a for a in robot.actions
                    if any(_touches(e.literal.predicate, preds) for e in a.effects))
    model = ActionModel(robot.name, actions, robot.path) if actions else robot
    if len(keep) >= len(world.entities):
        return Focus(goal, world, state, model)
    entities = tuple(e for e in world.entities if e.id in keep)
    user = world.user if world.user in keep else None
    sub = World(world.robot_at if world.robot_at in keep else next(iter(keep)), user,
                entities, world.path)
    kept = frozenset(a for a in state if all(x in keep or x == ROBOT for x in a[1:]))
    return Focus(replace(goal, restore=tuple(x for x in goal.restore if x in keep)), sub,
                 kept, model)


def _named(goal: Goal) -> set[str]:
    names = {a for c in goal.conditions for lit in c.literals for a in lit.args
             if not a.startswith("?") and a != ROBOT}
    names |= {e for cands in goal.candidates for e in cands}
    names |= {v for _, v in goal.binding if v != ROBOT}
    return names


def _touches(predicate: str, preds: set[str]) -> bool:
    """Whether an effect on ``predicate`` can change one of ``preds`` (implicit deletes
    included)."""
    if predicate in preds or ANTONYMS.get(predicate) in preds:
        return True
    if predicate in PLACEMENTS and preds & PLACEMENTS.keys():
        return True
    return predicate in FUNCTIONAL and predicate in preds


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
