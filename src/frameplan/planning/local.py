"""The local planner: the shortest plan of primitive actions for one grounded meta-task.

It grounds the meta-task in the world, rules out what cannot work (an unsupported frame,
a literal no primitive can achieve), then solves the ASP translation with clingo's
multi-shot interface, one time step at a time, until a plan exists, the horizon is
reached or time runs out. Every plan is replayed in the simulator before it is returned.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Hashable, Iterable, Mapping
from functools import lru_cache
from itertools import islice
from typing import Protocol

import clingo
import clingo.ast

from frameplan.errors import Errors
from frameplan.knowledge.action_model import ANY, ActionModel
from frameplan.knowledge.logic import Literal
from frameplan.knowledge.reframenet import MetaTask, ReFrameNet
from frameplan.knowledge.vocabulary import (
    ANTONYMS,
    FLUENT,
    FUNCTIONAL,
    PLACEMENTS,
    PREDICATES,
    STATIC,
)
from frameplan.planning.asp import translate
from frameplan.planning.focus import Focus, focus
from frameplan.planning.goal import Goal, ground
from frameplan.planning.plan import (
    FAILED,
    HORIZON,
    IMPOSSIBLE,
    INTERNAL,
    PLANNED,
    STEP,
    TIMEOUT,
    UNACHIEVABLE,
    UNSUPPORTED,
    Action,
    Failure,
    LocalPlan,
)
from frameplan.planning.renaming import Renaming, renaming
from frameplan.planning.semantics import Atom, facts
from frameplan.planning.simulator import achieved, choices_met, one_action_plans, simulate
from frameplan.planning.watchdog import WATCHDOG
from frameplan.planning.world import World

log = logging.getLogger(__name__)

DEFAULT_HORIZON = 12
DEFAULT_TIMEOUT = 20.0  # seconds for one meta-task
MAX_FOCUS = 500  # entities a goal may depend on (the household world has 313 in all)


def plan_local(meta: MetaTask, roles: Mapping[str, object], world: World,
               robot: ActionModel, *, library: ReFrameNet | None = None,
               horizon: int = DEFAULT_HORIZON, timeout: float = DEFAULT_TIMEOUT,
               state: frozenset[Atom] | None = None, focused: bool = True) -> LocalPlan:
    """Plan ``meta`` with ``roles`` (frame element → entity id) in ``world`` for ``robot``.

    A composite meta-task (with ``:steps``) is planned step by step, each from the state
    the previous one leaves; its sub-meta-tasks are looked up in ``library``. Bad requests
    (unknown entity or role) raise PlanningInputError; planning failures are returned.
    ``focused`` solves on the part of the world the goal can depend on (planning.focus);
    False solves on the whole world.
    """
    started = time.perf_counter()
    start = world.initial_state() if state is None else state
    goal = ground(meta, roles, world, start)
    if meta.steps:
        return _plan_steps(meta, goal, world, robot, library, horizon, timeout, start, started,
                           focused)
    return _plan_goal(goal, world, robot, horizon, timeout, start, started, focused)


def _result(goal: Goal, robot: ActionModel, started: float, *, actions=(), failure=None,
            bindings=(), final: frozenset[Atom] = frozenset()) -> LocalPlan:
    return LocalPlan(FAILED if failure else PLANNED, goal.meta_task, tuple(actions), failure,
                     tuple(bindings) or goal.binding, robot.name,
                     time.perf_counter() - started, final)


def _fail(goal: Goal, model: ActionModel, started: float, kind: str, code: str,
          **fields: object) -> LocalPlan:
    message = getattr(Errors, code).format(**fields)
    return _result(goal, model, started, failure=Failure(kind, message, code))


def blocked_failure(goal: Goal, world: World, robot: ActionModel, start: frozenset[Atom]
                    ) -> Failure | None:
    """The failure (E615 or E612) of a goal no plan can reach, whatever its free parameters
    are bound to: a clause of its conditions that can never become true (see
    ``diagnose``); None when none is found."""
    blocked = diagnose(goal, robot, world, start)
    if blocked is None:
        return None
    kind, lit = blocked
    code = "E615" if kind == IMPOSSIBLE else "E612"
    fields = {"name": goal.meta_task} if kind == IMPOSSIBLE else {"robot": robot.name}
    return Failure(kind, getattr(Errors, code).format(literal=lit, **fields), code)


def _plan_goal(goal: Goal, world: World, robot: ActionModel, horizon: int, timeout: float,
               start: frozenset[Atom], started: float, focused: bool = True,
               solved: SolvedProblems | None = None) -> LocalPlan:
    if goal.unsupported is not None:
        return _fail(goal, robot, started, UNSUPPORTED, "E611", frame=goal.frame,
                     reason=goal.unsupported)
    blocked = blocked_failure(goal, world, robot, start)
    if blocked is not None:
        return _result(goal, robot, started, failure=blocked)
    part = focus(goal, world, robot, start) if focused else Focus(goal, world, start, robot)
    while True:
        if len(part.world.ids) > MAX_FOCUS:
            # clingo's grounding cannot be interrupted, and over this size one grounding
            # call alone runs past any limit (about 10 s for 1,000 entities)
            return _fail(goal, robot, started, TIMEOUT, "E616", name=goal.meta_task,
                         n=len(part.world.ids), most=MAX_FOCUS)
        outcome, reached, found = _solve(part.goal, part.world, part.robot, horizon,
                                         timeout, part.state, started, solved)
        if not (outcome == HORIZON and part.narrowed):
            break
        # the narrowed focus had no plan: solve the problem it narrowed
        part = focus(goal, world, robot, start, narrow=False)
    if outcome == TIMEOUT:
        return _fail(goal, robot, started, TIMEOUT, "E614", name=goal.meta_task,
                     seconds=round(time.perf_counter() - started, 1), steps=reached)
    if outcome == HORIZON:
        return _fail(goal, robot, started, HORIZON, "E613", horizon=horizon,
                     name=goal.meta_task)
    actions, chosen = found
    bound = goal.bind(chosen)
    actions = _let_go_plainly(actions, bound, world, robot, start)
    sim = simulate(actions, world, robot, start)
    if not (sim.ok and achieved(bound, sim, world)):
        why = sim.reason or "the goal does not hold at the end"
        return _result(goal, robot, started, failure=Failure(
            INTERNAL, f"the solver's plan {', '.join(map(str, actions))} does not replay in "
                      f"the simulator: {why}"))
    return _result(goal, robot, started, actions=actions, bindings=bound.binding,
                   final=sim.final)


def _let_go_plainly(actions: tuple[Action, ...], goal: Goal, world: World,
                    robot: ActionModel, start: frozenset[Atom]) -> tuple[Action, ...]:
    """The plan with each ``attach`` the goal does not ask for made a ``put_down``, where
    the plan still meets the goal. Attaching also lets go of a thing, so among plans of
    the same length the solver may tie it to the fridge after pouring from it; putting it
    down is what was meant."""
    if robot.action("put_down") is None or any(
            lit.predicate == "attached" for c in goal.conditions for lit in c.literals):
        return actions
    out = actions
    for i, act in enumerate(actions):
        if act.name != "attach":
            continue
        trial = (*out[:i], Action("put_down", act.args[:1]), *out[i + 1:])
        sim = simulate(trial, world, robot, start)
        if sim.ok and achieved(goal, sim, world):
            out = trial
    return out


class Exchange(Protocol):
    """Solved problems passed between processes that plan with copies of one planner (a
    forked batch): what one solves, the others need not. Best effort: an item may be lost,
    never changed."""

    def send(self, item: object) -> None: ...

    def received(self) -> Iterable[object]: ...


class SolvedProblems:
    """Local problems a planner solved, by their key up to renaming entities
    (planning.renaming): the outcome, the horizon reached and, for a plan, its actions and
    chosen parameters in the key's names. A timeout is not kept: another call may have
    more time. With an ``exchange``, what other processes solved answers too."""

    def __init__(self, limit: int = 4096) -> None:
        self._kept: dict[Hashable, tuple[str, int, object]] = {}
        self._lengths: dict[tuple[str, str], int] = {}  # (robot, meta-task) -> last length
        self.limit = limit
        self.exchange: Exchange | None = None
        self.answered = 0  # problems answered from one solved before
        self.solved = 0  # problems the solver ran on
        self.one_action = 0  # problems a single action was found for, without the solver

    def first_steps(self, goal: Goal, robot: ActionModel, entities: int) -> int:
        """The time steps to ground with the base: as many as the last plan of the same
        meta-task took, in a small focus (one grounding call, not two)."""
        usual = _first_steps(entities)
        last = self._lengths.get((robot.name, _kind(goal)))
        if last is None or entities > _SMALL_FOCUS:
            return usual
        return max(usual, min(last, _MOST_FIRST_STEPS))

    def get(self, names: Renaming):
        known = self._kept.get(names.key)
        if known is None and self.exchange is not None:
            for key, entry in self.exchange.received():
                self._keep(key, entry)
            known = self._kept.get(names.key)
        if known is None:
            return None
        self.answered += 1
        outcome, reached, found = known
        return outcome, reached, _renamed(found, names.original)

    def put(self, names: Renaming, outcome: str, reached: int, found) -> None:
        if outcome == TIMEOUT:
            return
        entry = (outcome, reached, _renamed(found, names.canonical))
        self._keep(names.key, entry)
        if self.exchange is not None:
            self.exchange.send((names.key, entry))

    def _keep(self, key: Hashable, entry: tuple[str, int, object]) -> None:
        if len(self._kept) >= self.limit:
            self._kept.clear()
        self._kept[key] = entry

    def counted(self, goal: Goal, robot: ActionModel, outcome: str, reached: int, *,
                solver: bool) -> None:
        """A problem decided anew (by the solver, or by one action found without it); a
        plan's length is the last of its meta-task (for ``first_steps``)."""
        if solver:
            self.solved += 1
        else:
            self.one_action += 1
        if outcome == PLANNED:
            self._lengths[(robot.name, _kind(goal))] = reached


def _renamed(found, names: Mapping[str, str]):
    """A solver's (actions, chosen parameters) with its entities renamed."""
    if found is None:
        return None
    actions, chosen = found
    return (tuple(Action(a.name, tuple(names.get(x, x) for x in a.args)) for a in actions),
            {v: names.get(e, e) for v, e in chosen.items()})


def _kind(goal: Goal) -> str:
    """A goal's meta-task, without the entity of a primitive's precondition."""
    return goal.meta_task.partition("(")[0]


_SMALL_FOCUS = 15  # entities: grounding a few steps too many costs well under a call
_MOST_FIRST_STEPS = 7


def _solve(goal: Goal, world: World, robot: ActionModel, horizon: int, timeout: float,
           start: frozenset[Atom], started: float, solved: SolvedProblems | None = None):
    """(PLANNED, horizon, (actions, chosen free parameters)) for the first horizon with a
    plan, else (HORIZON or TIMEOUT, the last horizon tried, None); with ``solved``, a
    problem the same as one solved before up to the names of its entities is answered
    from that one."""
    met = _met_at_start(goal, world, robot, start)
    if met is not None and len(met) == 1:
        return PLANNED, 0, ((), met[0])
    names = renaming(goal, world, start, robot, horizon) if solved is not None else None
    if names is not None:
        known = solved.get(names)
        if known is not None:
            return known
    one = next(one_action_plans(goal, world, robot, start), None) \
        if met == [] and horizon and len(world.ids) <= _SMALL_FOCUS else None
    if one is not None:
        outcome, reached, found = PLANNED, 1, ((one[0],), one[1])
    else:
        first = solved.first_steps(goal, robot, len(world.ids)) if solved is not None \
            else _first_steps(len(world.ids))
        outcome, reached, found = _solve_anew(goal, world, robot, horizon, timeout, start,
                                              started, first, empty=met != [])
    if solved is not None:
        solved.counted(goal, robot, outcome, reached, solver=one is None)
    if names is not None:
        solved.put(names, outcome, reached, found)
    return outcome, reached, found


def _met_at_start(goal: Goal, world: World, robot: ActionModel, start: frozenset[Atom]
                  ) -> list[dict[str, str]] | None:
    """The choices of the free parameters for which the goal holds already (the first two
    found), or None when there are too many choices to try. With one, the solver's plan is
    empty, with that choice (where several fit, the pick is the solver's); with none, it
    need not look for an empty plan. Deciding it here costs a tenth of a solver call."""
    if math.prod(len(c) for c in goal.candidates) > _FEW_CHOICES:
        return None
    return list(islice(choices_met(goal, simulate((), world, robot, start), world), 2))


_FEW_CHOICES = 8


def _solve_anew(goal: Goal, world: World, robot: ActionModel, horizon: int, timeout: float,
                start: frozenset[Atom], started: float, first: int, empty: bool = True):
    program = translate(goal, robot, world, start)
    ctl = clingo.Control(["--warn=none"])
    token = WATCHDOG.watch(ctl, started + timeout)
    try:
        return _search(ctl, program, goal, horizon, timeout, started, first,
                       _batch(len(world.ids)), empty)
    finally:
        WATCHDOG.release(token)


def _search(ctl: clingo.Control, program, goal: Goal, horizon: int, timeout: float,
            started: float, first: int = 0, batch: int = 1, empty: bool = True):
    """The shortest plan, one more step at each solver call; from no step at all only
    when ``empty`` (the goal may hold at the start)."""
    ctl.add("base", [], "\n".join((program.base, "#show occ/2. #show bind/2.")))
    with clingo.ast.ProgramBuilder(ctl) as builder:
        for part, text in (("base", program.core), ("state(t)", program.state),
                           ("step(t)", program.step), ("check(t)", program.check)):
            for statement in _parsed(part, text):
                builder.add(statement)
    grounding = 0.0  # seconds the last grounding call took: the next one takes longer
    grounded = -1  # the last time step grounded
    for t in range(horizon + 1):
        remaining = timeout - (time.perf_counter() - started)
        if remaining <= 0:
            return TIMEOUT, max(0, t - 1), None
        if t > grounded:
            if t and 1.5 * grounding >= remaining:
                # grounding cannot be interrupted: stop before one that would overrun
                return TIMEOUT, max(0, t - 1), None
            last = min(t + batch - 1 if t else first, horizon)
            parts = [("base", [])] if t == 0 else []
            for k in range(t, last + 1):
                parts += [("step", [clingo.Number(k)])] if k else []
                parts += [("state", [clingo.Number(k)]), ("check", [clingo.Number(k)])]
            before = time.perf_counter()
            ctl.ground(parts)
            grounding = time.perf_counter() - before
            grounded = last
        if not (t or empty):
            continue
        if t:
            ctl.assign_external(clingo.Function("active", [clingo.Number(t)]), True)
        query = clingo.Function("query", [clingo.Number(t)])
        ctl.assign_external(query, True)
        models: list[list[clingo.Symbol]] = []
        remaining = timeout - (time.perf_counter() - started)
        if remaining <= 0:
            return TIMEOUT, max(0, t - 1), None
        result = ctl.solve(on_model=lambda m, out=models: out.append(
            list(m.symbols(shown=True))))
        if result.interrupted:
            return TIMEOUT, max(0, t - 1), None
        if result.satisfiable and models:
            return PLANNED, t, _read_model(models[-1], goal)
        ctl.release_external(query)
        log.debug("no plan of %d actions for %s", t, goal.meta_task)
    return HORIZON, horizon, None


@lru_cache(maxsize=256)
def _parsed(part: str, text: str) -> tuple[clingo.ast.AST, ...]:
    """The statements of one program part, parsed once: the core theory and a robot's
    actions are the same in every problem, and adding parsed statements takes a fifth of
    the time of parsing them again."""
    statements: list[clingo.ast.AST] = []
    clingo.ast.parse_string(f"#program {part}.\n{text}", statements.append)
    return tuple(statements)


def _first_steps(entities: int) -> int:
    """The last time step grounded with the base. Each grounding call costs about a
    millisecond besides its steps, and most plans in a small focus take a few steps, so
    those are grounded at once; in a large focus one step alone may take long."""
    return 3 if entities <= 40 else 0


def _batch(entities: int) -> int:
    """Time steps to ground in one call after the first: in a small focus several at a
    time (a step too many costs less than a call), in a large one step by step (grounding
    cannot be interrupted, so a call must not run far past the time limit; a step's cost
    grows with the square of the entities: about 1 ms at 10, 200 ms at 320). Decided by
    size, not by the time the last call took, so that the same problem is always grounded
    the same way and gets the same plan, however busy the machine."""
    return 4 if entities <= 25 else 2 if entities <= 70 else 1


def _read_model(symbols: list[clingo.Symbol], goal: Goal):
    steps: dict[int, Action] = {}
    chosen: dict[str, str] = {}
    for sym in symbols:
        if sym.name == "occ":
            act, t = sym.arguments
            steps[t.number] = Action(act.name, tuple(a.string for a in act.arguments))
        elif sym.name == "bind":
            i, value = sym.arguments
            chosen[goal.free[i.number]] = value.string
    return tuple(steps[t] for t in sorted(steps)), chosen


# -- what no plan can do ------------------------------------------------------------------


def diagnose(goal: Goal, robot: ActionModel, world: World, start: frozenset[Atom]
             ) -> tuple[str, Literal] | None:
    """(IMPOSSIBLE or UNACHIEVABLE, literal) when a clause of the precondition or the
    postcondition can never become true: each of its literals is false now and static, or
    no action's effect (nor implicit delete) can produce it (for a literal over a free
    parameter: no effect of its predicate at all). None when no such clause is found (not
    a proof that a plan exists)."""
    now = facts(start, world.static_facts(), world.ids)
    # the precondition must hold at the start of the process: a clause of it that can
    # never become true dooms it too ("pour the soap": a bar of soap is never full)
    conditions = [c for c in (goal.precondition, goal.postcondition) if not c.is_disjunctive]
    for clause in (clause for c in conditions for clause in c.alternatives[0]):
        if any((not lit.variables and now.holds(lit)) or _producible(lit, robot, world)
               for lit in clause):
            continue
        if any(lit.variables and PREDICATES[lit.predicate].kind == STATIC for lit in clause):
            continue  # some choice of the free parameter may make it true
        statics = [lit for lit in clause if PREDICATES[lit.predicate].kind == STATIC]
        if len(statics) == len(clause):
            return IMPOSSIBLE, clause[0]
        return UNACHIEVABLE, next(lit for lit in clause if lit not in statics)
    return None


def _producible(lit: Literal, robot: ActionModel, world: World) -> bool:
    kind = PREDICATES[lit.predicate].kind
    if kind == STATIC:
        return False
    if kind != FLUENT:
        return True  # derived: follows from fluents, assume some action changes them
    static = world.static_facts()
    for schema in robot.actions:
        types = {p.name: p.type for p in schema.parameters}
        for eff in schema.effects:
            e = eff.literal
            if _produces(e, lit) and _fits(e, lit, types, static):
                return True
    return False


def _produces(effect: Literal, lit: Literal) -> bool:
    """Whether making ``effect`` true/false can make ``lit`` true, directly or implicitly."""
    if effect.predicate == lit.predicate and effect.positive == lit.positive:
        return True
    if lit.positive or not effect.positive:
        return False
    name = lit.predicate
    return (ANTONYMS.get(effect.predicate) == name
            or (name in PLACEMENTS and effect.predicate in PLACEMENTS)
            or (name in FUNCTIONAL and effect.predicate == name))


def _fits(effect: Literal, lit: Literal, types: dict[str, str], static) -> bool:
    if effect.predicate != lit.predicate:
        return True  # an implicit delete: any value may do it
    for e, g in zip(effect.args, lit.args, strict=True):
        if g.startswith("?"):
            continue  # a free parameter: some value may fit
        if e.startswith("?"):
            t = types.get(e, ANY)
            if t != ANY and (t, g) not in static:
                return False
        elif e != g:
            return False
    return True


# -- composite meta-tasks -----------------------------------------------------------------


def _plan_steps(meta: MetaTask, goal: Goal, world: World, robot: ActionModel,
                library: ReFrameNet | None, horizon: int, timeout: float,
                start: frozenset[Atom], started: float, focused: bool) -> LocalPlan:
    if library is None:
        raise ValueError(f"{meta.name} has steps; pass the ReFrameNet library to plan them")
    values = {f"?{k}": v for k, v in goal.binding}
    actions: list[Action] = []
    state = start
    for number, step in enumerate(meta.steps, start=1):
        sub = library.get(step.meta_task)
        roles = {fe: values.get(t, t) for fe, t in step.roles
                 if not (t.startswith("?") and t not in values)}
        left = max(0.1, timeout - (time.perf_counter() - started))
        part = plan_local(sub, roles, world, robot, library=library, horizon=horizon,
                          timeout=left, state=state, focused=focused)
        if part.failure is not None:
            return _result(goal, robot, started, failure=Failure(
                STEP, f"step {number} ({sub.name}) failed: {part.failure.message}",
                part.failure.code))
        actions.extend(part.actions)
        state = part.final_state
    own = _plan_goal(ground(MetaTask(meta.name, meta.frame, meta.lexical_units,
                                     meta.parameters, meta.precondition, meta.postcondition,
                                     meta.invariant), dict(goal.binding), world, state),
                     world, robot, horizon, timeout, state, started, focused)
    if own.failure is not None:
        return _result(goal, robot, started, failure=own.failure)
    return _result(goal, robot, started, actions=(*actions, *own.actions),
                   final=own.final_state)


def plan_goal(goal: Goal, world: World, robot: ActionModel, *,
              horizon: int = DEFAULT_HORIZON, timeout: float = DEFAULT_TIMEOUT,
              state: frozenset[Atom] | None = None,
              solved: SolvedProblems | None = None) -> LocalPlan:
    """The shortest plan for an already grounded goal: a primitive action's precondition,
    or the instances of one meta-task for several entities conjoined. ``solved``: the
    planner's problems solved before (SolvedProblems)."""
    started = time.perf_counter()
    start = world.initial_state() if state is None else state
    return _plan_goal(goal, world, robot, horizon, timeout, start, started, solved=solved)
