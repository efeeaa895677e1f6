"""Export a local planning problem to PDDL: the robot's actions, the world and the goal.

The export says in PDDL what the ASP encoding says, for users of classical planners:

- ``near``, ``reachable`` (and the helpers ``located``, ``enclosed``) are PDDL 2.2 derived
  predicates with the rules of ``asp/core.lp``; static predicates (``holdable`` ...) are
  facts of the initial state, and ``entity`` marks world entities (the robot is a constant).
- The vocabulary's implicit deletes become explicit effects: adding ``at(robot, X)``
  deletes every other position, adding a place of an object (``in``, ``on``, ``grasping``,
  ``has``) deletes its other places, adding one of an antonym pair deletes the other. PDDL
  applies deletes before adds, as the ASP encoding does.
- The goal is the postcondition at the end, the closing of ``restore``; free parameters are
  an ``exists`` over their candidates. The meta-task's precondition and invariant (the
  paper's rules 1, 3, 4) are compiled into bookkeeping every action updates from the
  state it starts in: ``task_started`` once the precondition has held, ``invariant_broken_K``
  once alternative K of the invariant failed after that; the goal asks for the first and
  for some K without the second. Domains with this bookkeeping are specific to the task.

Names are frameplan identifiers (checked again here) and never other user text; a name
that PDDL reserves gets a ``frameplan_`` prefix.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from itertools import product

from frameplan.knowledge.action_model import ANY, ActionModel, ActionSchema
from frameplan.knowledge.logic import CNF, IDENTIFIER, Condition, Effect, Literal
from frameplan.knowledge.vocabulary import ANTONYMS, FUNCTIONAL, PLACEMENTS, PREDICATES, ROBOT
from frameplan.planning.goal import Goal
from frameplan.planning.semantics import Atom, facts
from frameplan.planning.world import World

REQUIREMENTS = (":strips :negative-preconditions :disjunctive-preconditions :equality "
                ":existential-preconditions :universal-preconditions :conditional-effects "
                ":derived-predicates")
_RESERVED = frozenset({"and", "or", "not", "imply", "exists", "forall", "when", "either",
                       "object", "define", "domain", "problem", "number", "increase",
                       "decrease", "assign", "at", "over", "start", "end", "all"})
_VARIABLE = re.compile(r"\?[A-Za-z][A-Za-z0-9_-]*\Z")
_HELPERS = {"located": 2, "enclosed": 1, "entity": 1}


@dataclass(frozen=True)
class PddlTask:
    """The text of ``domain.pddl`` and ``problem.pddl`` for one grounded meta-task."""

    domain: str
    problem: str
    domain_name: str
    problem_name: str


def name(text: str) -> str:
    """An entity, robot or predicate name as a PDDL name; refuses anything else."""
    if not IDENTIFIER.match(text):
        raise ValueError(f"not an identifier: {text!r}")
    return f"frameplan_{text}" if text in _RESERVED else text


def _symbol(text: str) -> str:
    """A meta-task or robot name (``take-Taking``) as a PDDL name."""
    out = re.sub(r"[^a-z0-9_-]", "_", text.lower())
    return out if out[:1].isalpha() else f"t_{out}"


def variable(text: str) -> str:
    if not _VARIABLE.match(text):
        raise ValueError(f"not a variable: {text!r}")
    return "?" + text[1:].lower().replace("-", "_")


def _term(t: str) -> str:
    return variable(t) if t.startswith("?") else name(t)


def _atom(lit: Literal) -> str:
    # ``at`` is a PDDL 2.1 keyword in timed initial literals only; FD and pddl accept it as
    # a predicate name, so vocabulary predicates are written as they are
    return f"({lit.predicate}{''.join(' ' + _term(a) for a in lit.args)})"


def _literal(lit: Literal) -> str:
    return _atom(lit) if lit.positive else f"(not {_atom(lit)})"


def _and(parts: list[str]) -> str:
    if not parts:
        return "(and)"
    return parts[0] if len(parts) == 1 else f"(and {' '.join(parts)})"


def _or(parts: list[str]) -> str:
    return parts[0] if len(parts) == 1 else f"(or {' '.join(parts)})"


def _cnf(cnf: CNF) -> str:
    return _and([_or([_literal(lit) for lit in clause]) for clause in cnf])


def _condition(cond: Condition) -> str:
    return _or([_cnf(cnf) for cnf in cond.alternatives])


# -- the domain ---------------------------------------------------------------------------


def _predicates(extra: list[str]) -> str:
    letters = "abcdefgh"
    decl = [f"({p.name}{''.join(f' ?{letters[i]}' for i in range(p.arity))})"
            for p in PREDICATES.values()]
    decl += [f"({h}{''.join(f' ?{letters[i]}' for i in range(n))})"
             for h, n in _HELPERS.items()]
    return "  (:predicates\n    " + "\n    ".join(decl + extra) + ")"


_DERIVED_RULES = """\
  ; near(robot, X): at X, holding X, following person X, near what holds X (through
  ; containers that are not closed, supports and persons' hands), or standing in room X
  ; (as asp/core.lp)
  (:derived (near ?a ?x)
    (and (= ?a robot)
         (or (at robot ?x) (grasping robot ?x) (following robot ?x)
             (exists (?y) (and (near robot ?y) (in ?x ?y) (not (closed ?y)) (not (room ?y))))
             (exists (?y) (and (near robot ?y) (on ?x ?y) (not (room ?y))))
             (exists (?p) (and (near robot ?p) (has ?p ?x)))
             (exists (?z) (and (at robot ?z) (located ?z ?x))))))
  (:derived (located ?z ?r)
    (or (and (in ?z ?r) (room ?r))
        (exists (?w) (and (in ?z ?w) (located ?w ?r)))
        (exists (?w) (and (on ?z ?w) (located ?w ?r)))))
  ; reachable(X): not shut inside a closed container, at any depth
  (:derived (enclosed ?x)
    (exists (?y) (or (and (in ?x ?y) (closed ?y))
                     (and (in ?x ?y) (enclosed ?y))
                     (and (on ?x ?y) (enclosed ?y)))))
  (:derived (reachable ?x) (and (entity ?x) (not (enclosed ?x))))
  ; cleared(X): nothing is in or on X
  (:derived (cleared ?x) (and (entity ?x) (forall (?y) (and (not (in ?y ?x)) (not (on ?y ?x))))))"""


def _action(schema: ActionSchema, bookkeeping: list[str]) -> str:
    params = " ".join(variable(p.name) for p in schema.parameters)
    types = [f"({'entity' if p.type == ANY else p.type} {variable(p.name)})"
             for p in schema.parameters]
    pre = _and(types + ([_cnf(schema.precondition)] if schema.precondition else []))
    effects = []
    for eff in schema.effects:
        effects.extend(_effect(eff))
    effects += bookkeeping
    return (f"  (:action {schema.name}\n    :parameters ({params})\n"
            f"    :precondition {pre}\n    :effect {_and(effects)})")


def _effect(eff: Effect) -> list[str]:
    """The effect and its implicit deletes, each a PDDL c-effect ``(forall (vars) (when
    condition primitive-effects))`` under the effect's condition and variables."""
    lit = eff.literal
    cond = [f"(entity {variable(v)})" for v in eff.variables]
    cond += [_or([_literal(x) for x in clause]) for clause in eff.condition]
    scope = [variable(v) for v in eff.variables]

    def c_effect(prims: list[str], extra: tuple[str, ...] = ()) -> list[str]:
        names = [*scope, *extra]
        if not cond and not names:
            return prims
        body = _and(prims)
        if cond:
            body = f"(when {_and(cond)} {body})"
        return [f"(forall ({' '.join(names)}) {body})" if names else body]

    prims = [_literal(lit)]
    if lit.positive and lit.predicate in ANTONYMS:
        prims.append(_literal(Literal(ANTONYMS[lit.predicate], lit.args, False)))
    out = c_effect(prims)
    if not lit.positive:
        return out
    other = "?frameplan_other"
    if lit.predicate in FUNCTIONAL:
        out += c_effect([f"(not ({lit.predicate} {_term(lit.args[0])} {other}))"], (other,))
    if lit.predicate in PLACEMENTS:
        obj = _term(lit.args[PLACEMENTS[lit.predicate]])
        out += c_effect([f"(not ({p} {obj} {other}))" if PLACEMENTS[p] == 0
                         else f"(not ({p} {other} {obj}))" for p in sorted(PLACEMENTS)],
                        (other,))
    return out


# -- the task bookkeeping (rules 1, 3, 4) ---------------------------------------------------


def _free_vars(goal: Goal) -> list[str]:
    return [variable(v) for v in goal.free]


def _candidates(goal: Goal, free: list[str] | None = None) -> list[str]:
    """``(candidate_i ?v)`` for the free parameters ``free`` (default: all)."""
    return [f"(candidate_{i} {variable(v)})" for i, v in enumerate(goal.free)
            if free is None or v in free]


def _tracks(goal: Goal) -> tuple[bool, bool]:
    """(the precondition needs tracking, the invariant needs tracking)."""
    return goal.precondition != Condition(), goal.invariant != Condition()


def _scope(goal: Goal) -> tuple[list[str], list[str]]:
    """The free parameters the precondition mentions, and those the invariant's
    bookkeeping needs (its own and the precondition's), in ``goal.free`` order: the
    bookkeeping atoms take only these as arguments."""
    def used(*conds: Condition) -> list[str]:
        names = {a for c in conds for lit in c.literals for a in lit.variables}
        return [v for v in goal.free if v in names]

    return used(goal.precondition), used(goal.precondition, goal.invariant)


def _args(free: list[str]) -> str:
    return "".join(f" {variable(v)}" for v in free)


def _bookkeeping(goal: Goal) -> tuple[list[str], list[str]]:
    """(predicate declarations, effects added to every action)."""
    pre, inv = _tracks(goal)
    pre_vars, inv_vars = _scope(goal)
    decl, effects = [], []
    decl += [f"(candidate_{i} ?a)" for i in range(len(goal.free))]
    started_now = _condition(goal.precondition)

    def scoped(free: list[str], cond: list[str], effect: str) -> str:
        body = f"(when {_and([*_candidates(goal, free), *cond])} {effect})"
        return f"(forall ({_args(free).strip()}) {body})" if free else body

    if pre:
        decl.append(f"(task_started{_args(pre_vars)})")
        effects.append(scoped(pre_vars, [started_now], f"(task_started{_args(pre_vars)})"))
    if inv:
        since = _or([f"(task_started{_args(pre_vars)})", started_now]) if pre else None
        for k, cnf in enumerate(goal.invariant.alternatives):
            decl.append(f"(invariant_broken_{k}{_args(inv_vars)})")
            cond = ([since] if since else []) + [_negation(cnf)]
            effects.append(scoped(inv_vars, cond, f"(invariant_broken_{k}{_args(inv_vars)})"))
    return decl, effects


def _negation(cnf: CNF) -> str:
    """The CNF is false: some clause has every literal false."""
    return _or([_and([_literal(Literal(x.predicate, x.args, not x.positive)) for x in clause])
                for clause in cnf])


def constants(goal: Goal) -> tuple[str, ...]:
    """The robot, and the entities the bookkeeping names (domain constants, not objects)."""
    pre, inv = _tracks(goal)
    named = [a for c in (goal.precondition, goal.invariant) if c != Condition()
             for lit in c.literals for a in lit.args if not a.startswith("?")]
    return tuple(dict.fromkeys([ROBOT, *(named if pre or inv else [])]))


def domain_text(goal: Goal, robot: ActionModel) -> str:
    decl, bookkeeping = _bookkeeping(goal)
    actions = "\n".join(_action(a, bookkeeping) for a in robot.actions)
    return (f"; robot {robot.name}'s primitive actions, exported by frameplan\n"
            f"(define (domain {_symbol(robot.name)})\n  (:requirements {REQUIREMENTS})\n"
            f"  (:constants {' '.join(name(c) for c in constants(goal))})\n"
            f"{_predicates(decl)}\n{_DERIVED_RULES}\n{actions})\n")


# -- the problem --------------------------------------------------------------------------


def _fact(atom: Atom) -> str:
    return f"({atom[0]}{''.join(' ' + name(a) for a in atom[1:])})"


def problem_text(goal: Goal, robot: ActionModel, world: World, state: frozenset[Atom],
                 problem: str) -> str:
    init = [f"(entity {name(e)})" for e in world.ids]
    init += [_fact(a) for a in sorted(world.static_facts())]
    init += [_fact(a) for a in sorted(state)]
    init += [f"(candidate_{i} {name(e)})" for i, cands in enumerate(goal.candidates)
             for e in cands]
    pre, inv = _tracks(goal)
    pre_vars, inv_vars = _scope(goal)
    if pre:
        now = facts(state, world.static_facts(), world.ids)
        index = {v: i for i, v in enumerate(goal.free)}
        for values in product(*(goal.candidates[index[v]] for v in pre_vars)):
            bound = goal.precondition.ground(dict(zip(pre_vars, values, strict=True)))
            if now.satisfies_condition(bound):
                init.append(f"(task_started{''.join(' ' + name(v) for v in values)})")
    body = [_condition(goal.postcondition)]
    body += [f"(closed {name(x)})" for x in goal.restore]
    if pre:
        body.append(f"(task_started{_args(pre_vars)})")
    if inv:
        body.append(_or([_and([f"(not (invariant_broken_{k}{_args(inv_vars)}))", _cnf(cnf)])
                         for k, cnf in enumerate(goal.invariant.alternatives)]))
    target = _and(body)
    if goal.free:
        target = f"(exists ({' '.join(_free_vars(goal))}) {_and([*_candidates(goal), target])})"
    fixed = set(constants(goal))
    objects = " ".join(name(e) for e in world.ids if e not in fixed)
    return (f"; {goal.meta_task} ({', '.join(f'{k}={v}' for k, v in goal.binding)}), "
            f"exported by frameplan\n(define (problem {problem})\n"
            f"  (:domain {_symbol(robot.name)})\n  (:requirements {REQUIREMENTS})\n"
            f"  (:objects {objects})\n"
            f"  (:init\n    " + "\n    ".join(init) + ")\n"
            f"  (:goal {target}))\n")


def export(goal: Goal, robot: ActionModel, world: World,
           state: frozenset[Atom] | None = None) -> PddlTask:
    """The PDDL domain and problem of planning ``goal`` with ``robot`` in ``world``."""
    start = world.initial_state() if state is None else state
    problem = _symbol(goal.meta_task)
    return PddlTask(domain_text(goal, robot), problem_text(goal, robot, world, start, problem),
                    _symbol(robot.name), problem)
