"""Check a plan's outcome against a gold goal: conditions on the final state, actions done.

A gold goal (a dataset's "the washing machine is on and the jacket is in it") is written as
clauses of ground literals over the predicate vocabulary: each clause is a disjunction, so a
gold condition the vocabulary states in two ways (on a support *or* in a container) is one
clause. Some gold goals also ask that an action happened (the person drank); those are sets
of action names, one of which must occur in the plan. What the vocabulary cannot state is
kept as ``unmodelled`` text, so a report can say what was not checked.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from frameplan.knowledge.logic import Clause
from frameplan.planning.plan import Action
from frameplan.planning.semantics import Atom, facts
from frameplan.planning.world import World


@dataclass(frozen=True)
class GoalSpec:
    """Gold conditions of one task, in frameplan's terms."""

    clauses: tuple[Clause, ...] = ()
    actions: tuple[frozenset[str], ...] = ()  # one name of each set must occur in the plan
    unmodelled: tuple[str, ...] = ()  # gold conditions the vocabulary cannot state
    unresolved: tuple[str, ...] = ()  # gold conditions naming things the world lacks

    @property
    def checkable(self) -> bool:
        """Whether anything is checked at all, and nothing checked refers to a missing thing."""
        return bool(self.clauses or self.actions) and not self.unresolved


@dataclass(frozen=True)
class GoalCheck:
    """Which gold clauses held at the end, which did not, and which actions never ran."""

    held: tuple[Clause, ...]
    failed: tuple[Clause, ...]
    missing_actions: tuple[frozenset[str], ...]

    @property
    def ok(self) -> bool:
        return not self.failed and not self.missing_actions


def check_goal(spec: GoalSpec, final: frozenset[Atom], world: World,
               actions: Sequence[Action] = ()) -> GoalCheck:
    """Evaluate ``spec`` in the ``final`` fluent state of ``world`` after ``actions``."""
    now = facts(final, world.static_facts(), world.ids)
    held, failed = [], []
    for clause in spec.clauses:
        (held if any(now.holds(lit) for lit in clause) else failed).append(clause)
    done = {a.name for a in actions}
    missing = tuple(names for names in spec.actions if not names & done)
    return GoalCheck(tuple(held), tuple(failed), missing)


def clause_text(clause: Clause) -> str:
    return " | ".join(map(str, clause))
