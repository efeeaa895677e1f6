"""Replay a plan on a world: check each action, apply its effects, report the first failure.

It reads ``semantics`` (Python) and never the ASP encoding, so it is an independent check
of every plan the solver returns, and of plans written by hand.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from itertools import product

from frameplan.knowledge.action_model import ANY, ActionModel
from frameplan.planning.goal import Goal
from frameplan.planning.plan import Action
from frameplan.planning.semantics import Atom, Facts, apply, facts, typed, unmet
from frameplan.planning.world import World

#: Relations no action may give a thing to itself (the ASP core says so too).
_TO_ITSELF = {"in": "in", "on": "on", "attached": "attached to"}


@dataclass(frozen=True)
class Simulation:
    """The states a plan passes through, and the first action that could not run."""

    states: tuple[frozenset[Atom], ...]  # states[0] is the start; one more per action run
    failed: int | None = None  # index of the failing action
    reason: str = ""
    facts: tuple[Facts, ...] = field(default=(), compare=False, repr=False)  # of states

    @property
    def ok(self) -> bool:
        return self.failed is None

    @property
    def final(self) -> frozenset[Atom]:
        return self.states[-1]


def simulate(actions: tuple[Action, ...] | list[Action], world: World, robot: ActionModel,
             state: frozenset[Atom] | None = None) -> Simulation:
    """Run ``actions`` from ``state`` (default: the world's initial state)."""
    static, entities = world.static_facts(), world.ids
    current = world.initial_state() if state is None else state
    states = [current]
    seen: list[Facts] = []
    for i, act in enumerate(actions):
        schema = robot.action(act.name)
        if schema is None:
            return Simulation(tuple(states), i, f"robot {robot.name} has no action "
                                                f"{act.name}")
        if not typed(schema, act.args, static, entities):
            types = ", ".join(f"{p.name} {p.type}" for p in schema.parameters)
            return Simulation(tuple(states), i, f"{act} does not fit the parameters "
                                                f"({types})")
        f = facts(current, static, entities)
        seen.append(f)
        missing = unmet(schema, act.args, f)
        if missing:
            return Simulation(tuple(states), i, f"{act}: precondition "
                              f"{', '.join(map(str, missing))} does not hold")
        current = apply(schema, act.args, f, entities)
        looped = next((a for a in sorted(current - f.fluents)
                       if a[0] in _TO_ITSELF and a[1] == a[2]), None)
        if looped is not None:  # put down where the robot stands: at the thing it holds
            return Simulation(tuple(states), i, f"{act} would put {looped[1]} "
                                                f"{_TO_ITSELF[looped[0]]} itself")
        states.append(current)
    seen.append(facts(current, static, entities))
    return Simulation(tuple(states), facts=tuple(seen))


def achieved(goal: Goal, sim: Simulation, world: World) -> bool:
    """Whether the trajectory meets the goal as the ASP encoding defines it: for some choice
    of the free parameters (among their candidates), the process starts at S, the first
    time before the end n at which the precondition holds (S = 0 for the empty plan); the
    invariant holds from S to n; the postcondition and the closing of ``restore`` at n."""
    return next(choices_met(goal, sim, world), None) is not None


def choices_met(goal: Goal, sim: Simulation, world: World) -> Iterator[dict[str, str]]:
    """The choices of the free parameters (``?Name`` → entity) for which the trajectory
    meets the goal (see ``achieved``), in candidate order."""
    if not sim.ok:
        return
    static, entities = world.static_facts(), world.ids
    all_facts: list[Facts] = list(sim.facts) if len(sim.facts) == len(sim.states) else \
        [facts(s, static, entities) for s in sim.states]
    n = len(all_facts) - 1
    end = all_facts[-1]
    if any(("closed", x) not in end.fluents for x in goal.restore):
        return
    for values in product(*goal.candidates):
        b = dict(zip(goal.free, values, strict=True))
        pre, post, inv = (c.ground(b) for c in goal.conditions)
        start = next((s for s in (range(n) if n else range(1))
                      if all_facts[s].satisfies_condition(pre)), None)
        if start is not None and end.satisfies_condition(post) \
                and _invariant(inv, all_facts[start:n + 1]):
            yield b


def one_action_plans(goal: Goal, world: World, robot: ActionModel,
                     start: frozenset[Atom]) -> Iterator[tuple[Action, dict[str, str]]]:
    """Each action on entities the goal names (moving to the cup, not to the table it
    stands on) that alone meets the goal from ``start`` (see ``achieved``), in the robot's
    and the world's order, with the first choice of the free parameters that it meets.
    Where the goal does not hold at the start, the first one is a shortest plan; trying
    them costs a small part of a solver call."""
    static, entities = world.static_facts(), world.ids
    now = facts(start, static, entities)
    said = goal.named()
    named = tuple(e for e in entities if e in said)
    for schema in robot.actions:
        domains = [named if p.type == ANY else tuple(e for e in named if (p.type, e) in static)
                   for p in schema.parameters]
        for args in product(*domains):
            if unmet(schema, args, now):
                continue
            act = Action(schema.name, args)
            choice = next(choices_met(goal, simulate((act,), world, robot, start), world),
                          None)
            if choice is not None:
                yield act, choice


def _invariant(inv, span: list[Facts]) -> bool:
    """Rule 3/4: one alternative must hold at every time point of the span."""
    return any(all(f.satisfies(cnf) for f in span) for cnf in inv.alternatives)
