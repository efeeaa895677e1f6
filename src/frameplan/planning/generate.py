"""GeneratePlans (the paper's Algorithm 3) for one grounded step: a primitive action of the
robot, or a Re-FrameNet meta-task solved by the local planner.

A primitive step runs its action once its precondition holds: what is missing ("near the
toy", "the toy found") is planned first by the local planner, and containers opened on the
way are closed again (the tidiness convention of the definitions). A meta-task step binds
the definition's parameters to the grounded entities, fills unsaid ones from the role
defaults, and asks the local planner; a plural role ("toys") is planned for all its
entities at once when the definition allows, else one after the other.

Each local plan is solved in the part of the world the step concerns (its entities, what
holds them, the robot's and the user's places), which keeps the ASP program small in a
large home; the plan is then applied to the whole state.
"""

from __future__ import annotations

import time
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, replace
from functools import lru_cache
from itertools import product

from frameplan.errors import Errors
from frameplan.knowledge.action_model import ActionModel
from frameplan.knowledge.logic import TRUE, Condition, Literal
from frameplan.knowledge.primitives import PrimitiveVerb
from frameplan.knowledge.reframenet import MetaTask, ReFrameNet
from frameplan.knowledge.role_defaults import ANY_DEFAULT, HERE_DEFAULT, RoleDefault, RoleDefaults
from frameplan.knowledge.vocabulary import ANTONYMS, PREDICATES, ROBOT, STATIC
from frameplan.planning import local
from frameplan.planning.focus import contents_to_clear
from frameplan.planning.global_plan import LOCAL, RFN, PlanFailure
from frameplan.planning.goal import Goal, ground
from frameplan.planning.grounding import Referent, holders
from frameplan.planning.kept_open import left_open
from frameplan.planning.plan import TIMEOUT, UNSUPPORTED, Action, LocalPlan
from frameplan.planning.semantics import Atom, apply, facts, typed, unmet
from frameplan.planning.simulator import simulate
from frameplan.planning.world import World


@dataclass(frozen=True)
class Execution:
    """What a step did: its actions, the state after them, and the entities it used."""

    actions: tuple[Action, ...]
    state: frozenset[Atom]
    bindings: tuple[tuple[str, tuple[str, ...]], ...]
    #: parameters no role gave: filled by a role default or chosen by the local planner
    extra: tuple[tuple[str, tuple[str, ...]], ...] = ()


_PLAN_CACHE = 4096  # local plans remembered per world
#: Instances of a plural role planned as one conjunction at most; more are planned in turn,
#: as one joint plan of them would pass the horizon (and grounding grows with each).
_JOINT_MAX = 3
#: Instances of a plural role planned one by one when together they pass the horizon: the
#: toys of a room, not every piece of tableware in the house ("the dishes": twenty).
_IN_TURN_MAX = 8
#: candidates of an ambiguous role tried when judging whether a postcondition holds
_JUDGED_MAX = 8


class StepPlanner:
    """Plans grounded steps in one world for one robot."""

    def __init__(self, world: World, robot: ActionModel, library: ReFrameNet | None,
                 defaults: RoleDefaults, *, horizon: int, timeout: float,
                 solved: local.SolvedProblems | None = None) -> None:
        self.world = world
        self.robot = robot
        self.library = library
        self.defaults = defaults
        self.horizon = horizon
        self.timeout = timeout
        #: perf_counter time by which the current instruction must be done (None: no limit)
        self.deadline: float | None = None
        self._unit: str | None = None  # the lexical unit's meta-task being planned
        self._static = world.static_facts()
        self._worlds: dict[frozenset[str], World] = {}
        self._plans: dict[tuple, LocalPlan] = {}
        #: problems solved before, up to renaming entities (shared by a planner's worlds)
        self.solved = local.SolvedProblems() if solved is None else solved

    # -- primitives ----------------------------------------------------------------------
    def run_primitive(self, verb: PrimitiveVerb, roles: Mapping[str, Referent],
                      state: frozenset[Atom], tries: int) -> Execution | PlanFailure:
        """The action for each entity of a plural role, or the first candidate that works."""
        self._unit = None  # no lexical unit's meta-task: the verb is the action itself
        params = []
        for _, elements in verb.parameters:
            element = next(e for e in elements if e in roles)
            params.append((element, roles[element]))
        first_failure: PlanFailure | None = None
        for args in _combinations([_nearest_first(r, state) for _, r in params], tries):
            out = self._primitive(verb.action, args, state)
            if isinstance(out, Execution):
                used = tuple((e, tuple(dict.fromkeys(a[i] for a in args)))
                             for i, (e, _) in enumerate(params))
                return Execution(out.actions, out.state, used)
            first_failure = first_failure or out
        assert first_failure is not None
        return first_failure

    def _primitive(self, name: str, runs: list[tuple[str, ...]], state: frozenset[Atom]
                   ) -> Execution | PlanFailure:
        schema = self.robot.action(name)
        actions: list[Action] = []
        start = state
        for args in runs:
            if not typed(schema, args, self._static, self.world.ids):
                types = ", ".join(f"{p.name} {p.type}" for p in schema.parameters)
                return PlanFailure(LOCAL, f"{name}({','.join(args)}) does not fit the "
                                          f"parameters of {name} ({types})", "E612")
            f = facts(state, self._static, self.world.ids)
            if _done(schema, args, f):
                continue  # "close the cupboard" when it is closed: nothing to do
            missing = unmet(schema, args, f)
            if missing:
                binding = schema.binding(args)
                need = tuple(tuple(lit.ground(binding) for lit in clause)
                             for clause in schema.precondition)
                label = f"{name}({','.join(args)})"
                before = self._achieve(label, Condition((need,)), args, state,
                                       self._keep_closed(need, args, state))
                if isinstance(before, PlanFailure):
                    return before
                actions += before.actions
                state = before.state
                f = facts(state, self._static, self.world.ids)
            state = apply(schema, args, f, self.world.ids)
            actions.append(Action(name, args))
        tidy = self._close_again(start, state, name, {a for r in runs for a in r})
        if isinstance(tidy, PlanFailure):
            return tidy
        return Execution((*actions, *tidy.actions), tidy.state, ())

    def _close_again(self, start: frozenset[Atom], state: frozenset[Atom], action: str,
                     args: set[str]) -> Execution | PlanFailure:
        """Close what was closed before the step and was opened on the way (not what the
        step is about: "open the fridge" leaves it open)."""
        reopened = sorted(e for (p, e, *_) in state if p == "opened"
                          and ("closed", e) in start and e not in args)
        if not reopened or self.robot.action("close") is None:
            return Execution((), state, ())
        goal = Condition((tuple((Literal("closed", (e,)),) for e in reopened),))
        return self._achieve(f"close again after {action}", goal, tuple(reopened), state)

    def _achieve(self, name: str, condition: Condition, entities: Iterable[str],
                 state: frozenset[Atom], restore: tuple[str, ...] = ()
                 ) -> Execution | PlanFailure:
        goal = Goal(name, "", (), (), TRUE, condition, TRUE, restore)
        return self._solve(goal, set(entities) | set(restore), state)

    def _keep_closed(self, need, args: tuple[str, ...], state: frozenset[Atom]
                     ) -> tuple[str, ...]:
        """Containers closed now that the precondition does not need open (none of its
        objects must be reachable through them): bringing it about closes them again, so
        the robot shuts the cabinet before it walks away with the aspirin."""
        world = self._sub_world(set(args), state)
        enclosing = {h for clause in need for lit in clause if lit.predicate == "reachable"
                     for h in holders(lit.args[0], state)}
        # nor what the precondition wants open ("pour into the coffee maker": not closed)
        enclosing |= {lit.args[0] for clause in need for lit in clause
                      if lit.predicate in ("opened", "closed")}
        return tuple(e for e in world.ids if ("closed", e) in state and e not in enclosing
                     and "openable" in world.entity(e).types)

    # -- meta-tasks ----------------------------------------------------------------------
    def run_meta(self, meta: MetaTask, roles: Mapping[str, Referent],
                 state: frozenset[Atom], tries: int, unit: str | None = None
                 ) -> Execution | PlanFailure:
        """The meta-task for the grounded roles: all entities of a plural role together
        (or in turn), the first candidate of an ambiguous singular role that plans.
        ``unit`` names the lexical unit's own meta-task ("put_away-Placing"), whose role
        defaults go over the frame's."""
        self._unit = unit
        elements = [e for e in meta.parameters if e in roles]
        referents = [_nearest_first(roles[e], state) for e in elements]
        first_failure: PlanFailure | None = None
        for runs in _combinations(referents, tries):
            bindings = [dict(zip(elements, args, strict=True)) for args in runs]
            out = self._meta_runs(meta, bindings, state)
            if isinstance(out, Execution):
                used = tuple((e, tuple(dict.fromkeys(b[e] for b in bindings)))
                             for e in elements)
                extra = tuple((k, v) for k, v in out.bindings
                              if k not in elements and v != (ROBOT,))
                return Execution(out.actions, out.state, used, extra)
            first_failure = first_failure or out
        assert first_failure is not None
        return first_failure

    def _meta_runs(self, meta: MetaTask, bindings: list[dict[str, str]],
                   state: frozenset[Atom]) -> Execution | PlanFailure:
        if meta.steps:
            return self._in_turn(meta, bindings, state)
        roles = [self._with_defaults(meta, b, state) for b in bindings]
        if len(roles) > 1:
            wanting = self._wanting(meta, roles, state)
            if any(wanting) and not all(wanting):
                # "wash the clothes": the ones said to be dirty, not every piece of clothing
                # whose state the world does not say (nor those clean already)
                kept = [i for i, w in enumerate(wanting) if w]
                roles, bindings = [roles[i] for i in kept], [bindings[i] for i in kept]
        if len(roles) > 1:
            # "wash the dishes" of twenty, three of them dirty: the clean ones need nothing,
            # and leaving them out keeps the problem small; they must still be clean at the
            # end, else the whole conjunction is planned after all
            held = self._achieved(meta, roles, state)
            if all(held):
                return Execution((), state, ())
            if any(held):
                rest = [i for i, h in enumerate(held) if not h]
                out = (self._jointly(meta, [roles[i] for i in rest],
                                     [bindings[i] for i in rest], state)
                       if len(rest) <= _JOINT_MAX
                       else self._in_turn(meta, [bindings[i] for i in rest], state))
                done = [r for r, h in zip(roles, held, strict=True) if h]
                if isinstance(out, PlanFailure) or all(self._achieved(meta, done, out.state)):
                    return out
        out = self._jointly(meta, roles, bindings, state)
        if len(roles) > 1 and isinstance(out, PlanFailure) and out.code in ("E613", "E614"):
            if len(roles) <= _IN_TURN_MAX:
                # "put the toys in the toybox": five toys on the floor together pass the
                # horizon, one by one they do not
                return self._in_turn(meta, bindings, state)
            return self._too_many(meta, bindings) or out
        return out

    def _too_many(self, meta: MetaTask, bindings: list[dict[str, str]]) -> PlanFailure | None:
        """Why a plural of more entities than are planned one by one has no plan ("put the
        dishes in the dishwasher": every piece of tableware in the house), naming them."""
        varying = [e for e in meta.parameters
                   if len({b.get(e) for b in bindings}) > 1]
        if len(varying) != 1:
            return None
        things = list(dict.fromkeys(b[varying[0]] for b in bindings if varying[0] in b))
        some = ", ".join(things[:4]) + (", ..." if len(things) > 4 else "")
        return PlanFailure(LOCAL, Errors.E617.format(
            name=meta.name, n=len(things), element=varying[0], some=some,
            most=_IN_TURN_MAX, horizon=self.horizon), "E617")

    def blocked(self, meta: MetaTask, roles: Mapping[str, Referent], state: frozenset[Atom],
                unit: str | None = None) -> PlanFailure | None:
        """The failure no plan of the meta-task escapes, whatever fills its unsaid roles
        (a literal no action of the robot makes true: "follow me" with a robot that cannot
        follow), for the first reading of the roles said; None when none is found. Asking
        the user about an unsaid role is then pointless."""
        if meta.steps or meta.unsupported:
            return None
        self._unit = unit
        elements = [e for e in meta.parameters if e in roles]
        runs = next(_combinations([roles[e] for e in elements], 1), [()])
        binding = self._with_defaults(meta, dict(zip(elements, runs[0], strict=True)), state)
        goal = ground(meta, binding, self.world, state)
        failure = local.blocked_failure(goal, self.world, self.robot, state)
        return None if failure is None else PlanFailure(LOCAL, failure.message, failure.code)

    def unmet_after(self, meta: MetaTask, roles: Mapping[str, Referent],
                    state: frozenset[Atom], unit: str | None = None) -> Literal | None:
        """A literal of the meta-task's postcondition false in ``state`` for every way the
        roles can be read (all entities of a plural role, any candidate of a singular one);
        None when it holds for one of them, or when it cannot be judged (a parameter left
        free, steps instead of a postcondition, an unsupported definition)."""
        judged, false = self._judge(meta, roles, state, unit)
        return false if judged else None

    def holds_now(self, meta: MetaTask, roles: Mapping[str, Referent],
                  state: frozenset[Atom], unit: str | None = None) -> bool:
        """Whether the meta-task's postcondition holds in ``state`` for some reading of the
        roles (False when that cannot be judged)."""
        judged, false = self._judge(meta, roles, state, unit)
        return judged and false is None

    def _judge(self, meta: MetaTask, roles: Mapping[str, Referent], state: frozenset[Atom],
               unit: str | None) -> tuple[bool, Literal | None]:
        """(whether the postcondition can be judged, a literal false for every reading or
        None when one reading has it hold)."""
        if meta.steps or meta.unsupported:
            return False, None
        self._unit = unit
        elements = [e for e in meta.parameters if e in roles]
        now = facts(state, self._static, self.world.ids)
        first: Literal | None = None
        for runs in _combinations([roles[e] for e in elements], _JUDGED_MAX):
            for args in runs:
                binding = self._with_defaults(meta, dict(zip(elements, args, strict=True)),
                                              state)
                goal, held = self._holds(meta, binding, state, now)
                if held is None:
                    return False, None
                if not held:
                    first = first or _false_literal(goal.postcondition, now)
                    break
            else:
                return True, None
        return True, first

    def _holds(self, meta: MetaTask, binding: Mapping[str, str], state: frozenset[Atom],
               now) -> tuple[Goal, bool | None]:
        """The instance's goal and whether its postcondition holds in ``state`` (None when
        that cannot be judged: a parameter left free, an unsupported definition)."""
        goal = ground(meta, binding, self.world, state)
        if goal.free or goal.unsupported is not None:
            return goal, None
        return goal, now.satisfies_condition(goal.postcondition)

    def primitive_done(self, verb: PrimitiveVerb, roles: Mapping[str, Referent],
                       state: frozenset[Atom]) -> bool:
        """Whether the action's effects hold already for every entity of its roles ("close
        the door" when it is closed)."""
        schema = self.robot.action(verb.action)
        f = facts(state, self._static, self.world.ids)
        params = []
        for _, elements in verb.parameters:
            element = next((e for e in elements if e in roles), None)
            if element is None:
                return False
            params.append(roles[element])
        if not params:
            return False
        runs = next(_combinations(params, 1))
        return all(_done(schema, args, f) for args in runs)

    def _achieved(self, meta: MetaTask, instances: list[dict[str, str]],
                  state: frozenset[Atom]) -> list[bool]:
        """For each instance (its roles all bound): whether the meta-task's postcondition
        already holds in ``state``."""
        now = facts(state, self._static, self.world.ids)
        return [self._holds(meta, roles, state, now)[1] is True for roles in instances]

    def _wanting(self, meta: MetaTask, instances: list[dict[str, str]],
                 state: frozenset[Atom]) -> list[bool]:
        """For each instance: whether ``state`` says the opposite of a state its goal asks
        for (dirty, where the goal is clean)."""
        out = []
        for roles in instances:
            post = ground(meta, roles, self.world, state).postcondition
            out.append(not post.is_disjunctive and any(
                len(clause) == 1 and clause[0].positive and clause[0].predicate in ANTONYMS
                and (ANTONYMS[clause[0].predicate], *clause[0].args) in state
                for clause in post.alternatives[0]))
        return out

    def _jointly(self, meta: MetaTask, roles: list[dict[str, str]],
                 bindings: list[dict[str, str]], state: frozenset[Atom]
                 ) -> Execution | PlanFailure:
        """One plan for the conjunction of the instances' goals (in turn when they clash)."""
        out: Execution | PlanFailure | None = None
        for world in self._worlds_for(meta, roles, state):
            start = _restrict(state, world)
            goals = [ground(meta, r, world, start) for r in roles]
            never = next((v for v in map(self._never, goals) if v is not None), None)
            if never is not None:
                return never
            joint = _conjoin(goals)
            if joint is None:
                return self._in_turn(meta, bindings, state)
            out = self._applied(self._plan(joint, world, start), world, state)
            if isinstance(out, Execution) or out.code not in ("E613", "E614"):
                return out  # only a plan too long for the small part may exist in the whole
        assert out is not None
        return out

    def _never(self, goal: Goal) -> PlanFailure | None:
        """A precondition clause of static literals all false ("holdable(office_chair)"):
        no plan can start the meta-task, whatever the horizon."""
        if goal.precondition.is_disjunctive:
            return None
        for clause in goal.precondition.alternatives[0]:
            if all(PREDICATES[lit.predicate].kind == STATIC and not lit.variables
                   and ((lit.predicate, lit.args[0]) in self._static) != lit.positive
                   for lit in clause):
                return PlanFailure(LOCAL, f"{goal.meta_task} cannot start: "
                                          f"{' or '.join(map(str, clause))} is false in "
                                          f"this world", "E615")
        return None

    def _in_turn(self, meta: MetaTask, bindings: list[dict[str, str]],
                 state: frozenset[Atom]) -> Execution | PlanFailure:
        runs: list[tuple[Action, ...]] = []
        chosen: dict[str, list[str]] = {}
        started = state
        for binding in bindings:
            roles = self._with_defaults(meta, binding, state)
            out: Execution | PlanFailure | None = None
            for world in self._worlds_for(meta, [roles], state):
                start = _restrict(state, world)
                if meta.steps:
                    plan = local.plan_local(meta, roles, world, self.robot,
                                            library=self.library, horizon=self.horizon,
                                            timeout=self._time_left(), state=start)
                else:
                    goal = ground(meta, roles, world, start)
                    never = self._never(goal)
                    if never is not None:
                        return never
                    plan = self._plan(goal, world, start)
                out = self._applied(plan, world, state)
                if isinstance(out, Execution) or out.code not in ("E613", "E614"):
                    break
            if isinstance(out, PlanFailure):
                return out
            assert out is not None
            runs.append(out.actions)
            state = out.state
            for k, v in out.bindings:
                chosen.setdefault(k, []).extend(v)
        return Execution(self._kept_open(runs, started, state), state,
                         tuple((k, tuple(dict.fromkeys(v))) for k, v in chosen.items()))

    def _kept_open(self, runs: list[tuple[Action, ...]], started: frozenset[Atom],
                   end: frozenset[Atom]) -> tuple[Action, ...]:
        """The actions of things done in turn, a container the next one opens again left
        open ("put all the toys in the toy box"), where they still end in ``end``."""
        if len(runs) > 1:
            runs = left_open(runs, self.world, self.robot, _nothing_asked, started,
                             away=True, end=end)
        return tuple(a for r in runs for a in r)

    def _worlds_for(self, meta: MetaTask, roles: list[dict[str, str]],
                    state: frozenset[Atom]) -> Iterator[World]:
        """The parts of the world to plan in, in turn, each made only when the one before
        had no plan: the instances' entities (with what holds them), where a parameter
        left free is chosen among those; then also every entity such a parameter may take,
        so that the planner's choice is never narrowed in the end; then also what the
        instruction has changed so far ("pour the hot water into the cup": the kettle it
        filled); last the whole world (the local planner's focus keeps what the goal can
        depend on: "pour into the glass" needs something to pour that no role named)."""
        keep = {v for r in roles for v in r.values()}
        keep |= {e for r in roles for e in contents_to_clear(ground(meta, r, self.world, state),
                                                             state)}
        part = self._sub_world(keep, state)
        yield part
        if meta.steps:
            return
        free = {e for r in roles for candidates in ground(meta, r, self.world, state).candidates
                for e in candidates}
        start = self.world.initial_state()
        handled = {x for a in state - start for x in a[1:]
                   if x != ROBOT and self.world.entity(x) is not None}
        for more in (free, handled):
            if not more <= set(part.ids):
                part = self._sub_world(set(part.ids) | more, state)
                yield part
        if len(part.ids) < len(self.world.ids):
            yield self.world

    def _with_defaults(self, meta: MetaTask, binding: Mapping[str, str],
                       state: frozenset[Atom]) -> dict[str, str]:
        """The binding with unsaid parameters the definition uses filled by the defaults."""
        roles = dict(binding)
        used = used_parameters(meta)
        for element, default in self.defaults.for_frame(meta.frame, self._unit).items():
            if element in roles or element not in meta.parameters or element not in used:
                continue
            if default.default == ANY_DEFAULT:
                continue  # left for the planner to choose
            if default.default == HERE_DEFAULT:
                place = next((a[2] for a in state if a[:2] == ("at", ROBOT)), None)
                if place is not None:
                    roles[element] = place
            elif default.placed is not None:
                place = put_to(self.world, default, roles.get(default.placed, ""))
                if place is not None:
                    roles[element] = place
            elif default.thing is not None:
                found = thing_named(self.world, default.thing, state)
                if found is not None:  # else the planner chooses, as with no default
                    roles[element] = found
            elif default.same_as is not None:
                if default.same_as in roles:
                    roles[element] = roles[default.same_as]
            elif default.holder_of is None:
                if self.world.user is not None:
                    roles[element] = self.world.user
            elif default.holder_of in roles:
                chain = holders(roles[default.holder_of], state)
                if chain and chain[0] not in roles.values():
                    # not a place the binding names already: the bottles in the recycling
                    # box, thrown in the recycling box, are not taken from where they go
                    roles[element] = chain[0]
        return roles

    # -- the local planner on the relevant part of the world -----------------------------
    def _solve(self, goal: Goal, entities: set[str], state: frozenset[Atom]
               ) -> Execution | PlanFailure:
        """A goal over fixed entities (no free parameters), planned in their part of the
        world."""
        world = self._sub_world(entities | contents_to_clear(goal, state), state)
        return self._applied(self._plan(goal, world, _restrict(state, world)), world, state)

    def _plan(self, goal: Goal, world: World, start: frozenset[Atom]) -> LocalPlan:
        """The local plan, remembered: the same goal from the same state of the same part
        of the world always has the same shortest plan. Said with a verb that names one of
        the robot's actions, the plan does it with that action (see ``_as_said``)."""
        return self._as_said(self._solved_plan(goal, world, start), goal, world, start)

    def _as_said(self, plan: LocalPlan, goal: Goal, world: World, start: frozenset[Atom]
                 ) -> LocalPlan:
        """The plan with each action that does what the verb's own action would do
        (wiping makes a cup clean, as washing does) replaced by the verb's action, when
        the plan then still runs and reaches the goal: "wash the cup" washes it, where
        the solver, between plans of one length, may have picked wiping."""
        said = self.robot.action((self._unit or "").partition("-")[0])
        if said is None or plan.failure is not None or not plan.actions:
            return plan
        makes = _made_by(said)
        bound = {x for lit in goal.postcondition.literals for x in lit.args}

        rivals = [a.name != said.name and len(a.args) == len(said.parameters)
                  and bound.issuperset(a.args)  # on the goal's own things only
                  and bool(makes & _made_by(self.robot.action(a.name))) for a in plan.actions]
        if not any(rivals):
            return plan
        actions = tuple(Action(said.name, a.args) if r else a
                        for a, r in zip(plan.actions, rivals, strict=True))
        run = simulate(actions, world, self.robot, start)
        if not run.ok or not facts(run.final, self._static, world.ids).satisfies_condition(
                goal.postcondition):
            return plan
        return replace(plan, actions=actions, final_state=run.final)

    def _solved_plan(self, goal: Goal, world: World, start: frozenset[Atom]) -> LocalPlan:
        key = (goal, frozenset(world.ids), start)
        plan = self._plans.get(key)
        if plan is None:
            timeout = self._time_left()
            plan = local.plan_goal(goal, world, self.robot, horizon=self.horizon,
                                   timeout=timeout, state=start, solved=self.solved)
            if plan.failure is not None and plan.failure.kind == TIMEOUT \
                    and timeout < self.timeout:
                return plan  # cut short by the instruction's limit: another may have time
            if len(self._plans) >= _PLAN_CACHE:
                self._plans.clear()
            self._plans[key] = plan
        return plan

    def _time_left(self) -> float:
        """The local planner's timeout: its own, or less when the instruction's limit is
        nearer."""
        if self.deadline is None:
            return self.timeout
        return max(0.0, min(self.timeout, self.deadline - time.perf_counter()))

    def _applied(self, plan: LocalPlan, world: World, state: frozenset[Atom]
                 ) -> Execution | PlanFailure:
        if plan.failure is not None:
            kind = RFN if plan.failure.kind == UNSUPPORTED else LOCAL
            return PlanFailure(kind, plan.failure.message, plan.failure.code)
        before = _restrict(state, world)
        after = plan.final_state if plan.actions else before
        return Execution(plan.actions, (state - (before - after)) | (after - before),
                         tuple((k, (v,)) for k, v in plan.bindings))

    def _sub_world(self, keep: set[str], state: frozenset[Atom]) -> World:
        """The entities ``keep``, what holds them, and where the robot and the user are."""
        at = next((a[2] for a in state if a[0] == "at" and a[1] == ROBOT), self.world.robot_at)
        ids = {e for e in keep if e != ROBOT and self.world.entity(e) is not None}
        ids |= {at} | ({self.world.user} if self.world.user else set())
        for e in list(ids):
            ids.update(holders(e, state))
        key = frozenset(ids)
        if key not in self._worlds:
            self._worlds[key] = World(at, self.world.user if self.world.user in ids else None,
                                      tuple(e for e in self.world.entities if e.id in ids),
                                      self.world.path)
        return self._worlds[key]


def thing_named(world: World, word: str, state: frozenset[Atom]) -> str | None:
    """The entity a thing default's word names: one called so (by its id or class noun, or
    a package named for it: the water_bottle), a full one first ("fill the jug": with the
    water in the full bottle); a word of several ("trash_can") names a whole id or class
    noun, not the trash bags. None when the world has none."""
    if "_" in word:
        called = [e.id for e in world.entities if word in (e.id, e.cls)]
    else:
        called = [e.id for e in world.entities
                  if word in e.id.split("_") or word in e.cls.split("_")]
    return next((e for e in called if ("filled", e) in state), called[0] if called else None)


def put_to(world: World, default: RoleDefault, entity: str) -> str | None:
    """Where a home or back default puts ``entity``: where the world keeps it (its
    ``home``; "put the puzzle away"), and for back, else where it was when the instruction
    began ("put the watering jug back"). None when there is no such place."""
    thing = world.entity(entity)
    if thing is None:
        return None
    if thing.home is not None or default.back_of is None:
        return thing.home
    was = holders(entity, world.initial_state())[:1]
    return was[0] if was else None


def used_parameters(meta: MetaTask) -> frozenset[str]:
    """The parameters a definition's conditions or steps mention (the others it ignores)."""
    used = {v[1:] for c in (meta.precondition, meta.postcondition, meta.invariant)
            for lit in c.literals for v in lit.variables}
    used |= {t[1:] for step in meta.steps for _, t in step.roles if t.startswith("?")}
    return frozenset(used)


def unsupported_failure(meta: MetaTask) -> PlanFailure:
    return PlanFailure(RFN, Errors.E611.format(frame=meta.frame, reason=meta.unsupported),
                       "E611")


def _done(schema, args: tuple[str, ...], f) -> bool:
    """Whether every unconditional effect of the action already holds."""
    binding = schema.binding(args)
    plain = [e.literal.ground(binding) for e in schema.effects
             if not e.condition and not e.variables]
    return bool(plain) and all(f.holds(lit) for lit in plain)


def _false_literal(condition: Condition, now) -> Literal:
    """A literal of a false condition to name: of its first alternative, the first literal
    of a clause none of whose literals holds."""
    for clause in condition.alternatives[0]:
        if not any(now.holds(lit) for lit in clause):
            return clause[0]
    return condition.alternatives[0][0][0]


def _restrict(state: frozenset[Atom], world: World) -> frozenset[Atom]:
    ids = _with_robot(world.ids)
    return frozenset([a for a in state if ids.issuperset(a[1:])])


def _made_by(schema) -> set[str]:
    """The predicates an action makes true (none for no action)."""
    return {e.literal.predicate for e in schema.effects if e.literal.positive} \
        if schema is not None else set()


@lru_cache(maxsize=256)
def _with_robot(ids: tuple[str, ...]) -> frozenset[str]:
    """A part of the world's entities and the robot (parts recur: their plans are kept)."""
    return frozenset(ids) | {ROBOT}


def _conjoin(goals: list[Goal]) -> Goal | None:
    """One goal for several instances of a meta-task, or None when they cannot be merged
    (a disjunctive condition, or a parameter still free)."""
    if len(goals) == 1:
        return goals[0]
    if any(g.free or any(c.is_disjunctive for c in g.conditions) for g in goals):
        return None
    first = goals[0]

    def merged(i: int) -> Condition:
        return Condition((tuple(cl for g in goals for cl in g.conditions[i].alternatives[0]),))

    return Goal(first.meta_task, first.frame, first.binding, (), merged(0), merged(1),
                merged(2), tuple(dict.fromkeys(r for g in goals for r in g.restore)),
                first.unsupported, ())


def _nearest_first(ref: Referent, state: frozenset[Atom]) -> Referent:
    """An indefinite singular's candidates, what the robot holds first, then what is in
    its room, then the rest (the first that plans is taken): "take the fish food, put a
    little food in the tank" puts in the fish food, not the juice from the fridge."""
    if ref.plural or ref.choice or len(ref.entities) < 2:
        return ref
    held = {a[2] for a in state if a[0] == "grasping" and a[1] == ROBOT}
    at = next((a[2] for a in state if a[:2] == ("at", ROBOT)), None)
    here = {at, *holders(at, state)} if at is not None else set()

    def rank(entity: str) -> int:
        return 0 if entity in held else 1 if here & {entity, *holders(entity, state)} else 2

    return replace(ref, entities=tuple(sorted(ref.entities, key=rank)))


def _combinations(referents: list[Referent], tries: int):
    """Runs to attempt, in order: each a list of argument tuples to execute in turn. A
    plural referent contributes all its entities to one run; a singular one its first
    ``tries`` candidates, one per run."""
    choices = []
    for ref in referents:
        if ref.plural:
            choices.append([ref.entities])
        else:
            choices.append([(e,) for e in ref.entities[:max(1, tries)]])
    for combo in product(*choices):
        runs = [tuple(values) for values in product(*combo)]
        yield runs


def _nothing_asked(_: int) -> frozenset:
    """Of the things a step does in turn, none asks for an action by itself: the step's
    meaning is its end."""
    return frozenset()
