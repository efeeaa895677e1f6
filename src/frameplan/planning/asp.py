"""Translate a grounded goal, a robot's action model and a world into ASP.

This module is the only bridge from frameplan's objects into ASP text. The program has
the parts clingo's multi-shot solving grounds one horizon at a time: ``base`` (the world,
the action domain, the goal's free parameters), ``state(t)`` (derived predicates, in
``asp/core.lp``), ``step(t)`` (action choice, preconditions, effects, implicit deletes) and
``check(t)`` (the paper's rules 1-4 for the meta-task, switched on by ``query(t)``; the
goal's per-time bookkeeping joins ``state(t)``).

No user string becomes ASP code: every constant is an identifier validated by the world
or definition readers, and it is written as a quoted ASP string on top of that.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import cache, lru_cache
from importlib import resources

from frameplan.knowledge.action_model import ANY, ActionModel, ActionSchema
from frameplan.knowledge.logic import IDENTIFIER, Condition, Literal
from frameplan.knowledge.vocabulary import (
    ANTONYMS,
    DERIVED,
    FUNCTIONAL,
    PLACEMENTS,
    PREDICATES,
    STATIC,
)
from frameplan.planning.goal import Goal
from frameplan.planning.world import World

_VARIABLE = re.compile(r"\?[A-Za-z][A-Za-z0-9_-]*\Z")  # FrameNet has Co-participant


@dataclass(frozen=True)
class AspProgram:
    """The program parts, as text, for ``clingo.Control.add``."""

    base: str
    step: str
    state: str  # the goal's part of state(t); the core theory has the rest
    check: str
    core: str

    def text(self) -> str:
        return "\n".join(("#program base.", self.base, self.core, "#program state(t).",
                          self.state, "#program step(t).", self.step, "#program check(t).",
                          self.check))


@cache
def core_program() -> str:
    return resources.files("frameplan.planning").joinpath("asp", "core.lp").read_text("utf-8")


def const(term: str) -> str:
    """An entity id or robot as a quoted ASP string; refuses anything else."""
    if not IDENTIFIER.match(term):
        raise ValueError(f"not an identifier: {term!r}")
    return f'"{term}"'


def var(term: str) -> str:
    if not _VARIABLE.match(term):
        raise ValueError(f"not a variable: {term!r}")
    return "V_" + term[1:].replace("-", "__")


def term(t: str) -> str:
    return var(t) if t.startswith("?") else const(t)


def atom(lit: Literal) -> str:
    return f"{lit.predicate}({','.join(term(a) for a in lit.args)})"


def truth(lit: Literal, time: str, *, positive: bool | None = None) -> str:
    """The ASP body literal saying ``lit`` holds (or, with positive=False, fails) at time."""
    kind = PREDICATES[lit.predicate].kind
    inner = f"static({atom(lit)})" if kind == STATIC else \
        f"derived({atom(lit)},{time})" if kind == DERIVED else f"holds({atom(lit)},{time})"
    want = lit.positive if positive is None else (lit.positive == positive)
    return inner if want else f"not {inner}"


def violated(clause: tuple[Literal, ...], time: str) -> list[str]:
    """Body literals true exactly when every literal of the clause is false at ``time``."""
    return [truth(lit, time, positive=False) for lit in clause]


def _domain(variables: set[str], typed: dict[str, str]) -> list[str]:
    """Domain atoms binding each variable (entities, or a parameter's type)."""
    out = []
    for v in sorted(variables):
        t = typed.get(v, ANY)
        out.append(f"entity({var(v)})" if t == ANY else f"static({t}({var(v)}))")
    return out


def _vars(lits) -> set[str]:
    return {a for lit in lits for a in lit.variables}


# -- the world ----------------------------------------------------------------------------


def world_facts(world: World, state: frozenset[tuple[str, ...]]) -> str:
    lines = [f"entity({const(e)})." for e in world.ids]
    lines += [f"static({p}({const(x)}))." for p, x in sorted(world.static_facts())]
    lines += [f"holds({a[0]}({','.join(const(x) for x in a[1:])}),0)." for a in sorted(state)]
    return "\n".join(lines)


# -- the action model ---------------------------------------------------------------------


@lru_cache(maxsize=64)
def action_rules(model: ActionModel) -> tuple[str, str]:
    """(base part: the action domain, step part: preconditions and effects); remembered,
    since the focus hands the same few action sets over and over."""
    base, step = [], []
    for a in model.actions:
        base.append(_action_domain(a))
        step.extend(_preconditions(a))
        step.extend(_effects(a))
    added = {e.literal.predicate for a in model.actions for e in a.effects
             if e.literal.positive}
    step.extend(_implicit_deletes(added))
    if any(lit.predicate == "cleared" for a in model.actions
           for c in (*a.precondition, *(c for e in a.effects for c in e.condition))
           for lit in c):
        base.append("clearable(X) :- entity(X).")
    return "\n".join(base), "\n".join(step)


def _occ(a: ActionSchema) -> str:
    if not a.parameters:
        return a.name
    return f"{a.name}({','.join(var(p.name) for p in a.parameters)})"


def _action_domain(a: ActionSchema) -> str:
    typed = {p.name: p.type for p in a.parameters}
    body = _domain(set(typed), typed)
    return f"action({_occ(a)})" + (f" :- {', '.join(body)}." if body else ".")


def _preconditions(a: ActionSchema) -> list[str]:
    return [f":- occ({_occ(a)},t), {', '.join(violated(c, 't-1'))}."
            for c in a.precondition]


def _effects(a: ActionSchema) -> list[str]:
    rules = []
    for eff in a.effects:
        head = "add" if eff.literal.positive else "del"
        body = [f"occ({_occ(a)},t)"]
        body += _domain(set(eff.variables), {})
        body += [_clause_true(c, "t-1") for c in eff.condition]
        rules.append(f"{head}({atom(eff.literal)},t) :- {', '.join(body)}.")
    return rules


def _clause_true(clause: tuple[Literal, ...], time: str) -> str:
    if len(clause) == 1:
        return truth(clause[0], time)
    raise ValueError("disjunctive effect conditions are not supported")


def _implicit_deletes(added: set[str]) -> list[str]:
    """One place per object, one position for the robot, antonyms exclude each other, for
    the predicates some action adds.

    An added place deletes every place the object had (the added atom itself survives,
    since adds win over deletes): going through ``moved`` keeps the grounding linear in
    the places instead of quadratic."""
    rules = []
    for a, b in ANTONYMS.items():
        if a in added:
            rules.append(f"del({b}(X),t) :- add({a}(X),t).")
        if a in added and b in added and a < b:
            # no step makes a thing both (pouring a cup into itself: filled and empty)
            rules.append(f":- add({a}(X),t), add({b}(X),t).")
    for name in sorted(FUNCTIONAL & added):
        rules.append(f"moved({name},A,t) :- add({name}(A,X),t).")
        rules.append(f"del({name}(A,Y),t) :- moved({name},A,t), holds({name}(A,Y),t-1).")

    def placed(pred: str, obj: str, other: str) -> str:
        args = [obj, other] if PLACEMENTS[pred] == 0 else [other, obj]
        return f"{pred}({','.join(args)})"

    if not added & PLACEMENTS.keys():
        return rules
    for p in sorted(PLACEMENTS.keys() & added):
        rules.append(f"moved(place,O,t) :- add({placed(p, 'O', 'Y')},t).")
    for q in sorted(PLACEMENTS):
        rules.append(f"del({placed(q, 'O', 'Z')},t) :- moved(place,O,t), "
                     f"holds({placed(q, 'O', 'Z')},t-1).")
    return rules


# -- the meta-task goal (the paper's rules 1-4) --------------------------------------------
#
# A clause is satisfied when one of its literals is (``sat``); each literal's rule binds only
# its own free parameters, so grounding grows with the candidates of one literal, not with
# the product over all free parameters. The precondition and the invariant are read once
# per time step (in ``state(t)``): ``seen(T)``, the precondition has held at some time <= T,
# marks the process from its start S on, and ``bad(inv,K,T)`` remembers that alternative K
# of the invariant failed at some time in [S, T].


def goal_rules(goal: Goal) -> tuple[str, str, str]:
    """(base: choice of free parameters and restore facts; state(t): precondition and
    invariant bookkeeping; check(t): the constraints switched on by ``query(t)``)."""
    base = [f"cand({i},{const(e)})." for i, cands in enumerate(goal.candidates) for e in cands]
    base += [f"1 {{ bind({i},X) : cand({i},X) }} 1." for i, _ in enumerate(goal.free)]
    base += [f"restore({const(x)})." for x in goal.restore]
    index = {v: i for i, v in enumerate(goal.free)}
    # the places whose being cleared the goal asks about (core.lp derives cleared for them)
    for arg in sorted(goal.arguments_of("cleared")):
        base.append(f"clearable(X) :- cand({index[arg]},X)." if arg in index
                    else f"clearable({const(arg)}).")
    state = _satisfied(goal.precondition, "pre", index)
    state += ["seen(t) :- pre(t).", "seen(t) :- seen(t-1)."]
    state += _satisfied(goal.invariant, "inv", index)
    state += [f"bad(inv,{k},t) :- seen(t), fail(inv,{k},t)."
              for k, _ in enumerate(goal.invariant.alternatives)]
    state += [f"bad(inv,{k},t) :- bad(inv,{k},t-1)."
              for k, _ in enumerate(goal.invariant.alternatives)]
    marks = ", ".join(f"bad(inv,{k},t)" for k, _ in enumerate(goal.invariant.alternatives))
    check = [
        "#external query(t).",
        # the process starts at S, the first time before t at which the precondition holds
        # (S = 0 for the empty plan): rule 1
        ":- query(t), t = 0, not seen(t).",
        ":- query(t), t > 0, not seen(t-1).",
        ":- query(t), restore(X), not holds(closed(X),t).",
        # rules 3-4: some alternative of the invariant held at every time from S to t
        f":- query(t), {marks}.",
        # rule 2: some alternative of the postcondition holds at t
        *_satisfied(goal.postcondition, "post", index),
        ":- query(t), " + ", ".join(f"fail(post,{k},t)"
                                    for k, _ in enumerate(goal.postcondition.alternatives))
        + ".",
    ]
    return "\n".join(base), "\n".join(state), "\n".join(check)


def _binds(lits, index: dict[str, int]) -> list[str]:
    return [f"bind({index[v]},{var(v)})" for v in sorted(_vars(lits))]


def _satisfied(cond: Condition, tag: str, index: dict[str, int]) -> list[str]:
    """``sat(tag,K,C,t)``: clause C of alternative K holds at t; ``fail(tag,K,t)``: some clause
    of alternative K does not; for the precondition, ``pre(t)``: some alternative holds."""
    rules = []
    for k, cnf in enumerate(cond.alternatives):
        for c, clause in enumerate(cnf):
            for lit in clause:
                body = [*_binds((lit,), index), truth(lit, "t")]
                rules.append(f"sat({tag},{k},{c},t) :- {', '.join(body)}.")
            rules.append(f"fail({tag},{k},t) :- time(t), not sat({tag},{k},{c},t).")
        if tag == "pre":
            rules.append(f"pre(t) :- time(t), not fail(pre,{k},t).")
    return rules


def translate(goal: Goal, model: ActionModel, world: World,
              state: frozenset[tuple[str, ...]] | None = None) -> AspProgram:
    """The whole program for planning ``goal`` with ``model`` from ``state``."""
    start = world.initial_state() if state is None else state
    a_base, a_step = action_rules(model)
    g_base, g_state, g_check = goal_rules(goal)
    base = "\n".join((world_facts(world, start), a_base, g_base))
    return AspProgram(base=base, step=a_step, state=g_state, check=g_check,
                      core=core_program())
