"""Conditions and effects over the predicate vocabulary, read from s-expressions.

A condition is the paper's normal form: a conjunction of disjunctions of literals (rules
1-3), or a disjunction of such conjunctions (rule 4's disjunctive invariant). Both
Re-FrameNet and action-model files use these readers, so both check terms and arities
the same way.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass

from frameplan.errors import KnowledgeFileError
from frameplan.knowledge.sexpr import Atom, Node, SList
from frameplan.knowledge.vocabulary import PREDICATES

IDENTIFIER = re.compile(r"[a-z][a-z0-9_]*\Z")


@dataclass(frozen=True)
class Literal:
    """``predicate(args)`` or its negation; args are ``?Var`` names or constants."""

    predicate: str
    args: tuple[str, ...]
    positive: bool = True

    def ground(self, binding: Mapping[str, str]) -> Literal:
        """The literal with every ``?Var`` in ``binding`` replaced by its value (itself
        when none is: literals are grounded by the thousand while planning)."""
        args = tuple(map(binding.get, self.args, self.args))
        return self if args == self.args else Literal(self.predicate, args, self.positive)

    @property
    def atom(self) -> tuple[str, ...]:
        """The (positive) ground atom as a tuple ``(predicate, *args)``."""
        return (self.predicate, *self.args)

    @property
    def variables(self) -> tuple[str, ...]:
        return tuple(a for a in self.args if a.startswith("?"))

    def __str__(self) -> str:
        text = f"{self.predicate}({','.join(self.args)})"
        return text if self.positive else f"not {text}"


Clause = tuple[Literal, ...]  # a disjunction
CNF = tuple[Clause, ...]  # a conjunction of disjunctions


@dataclass(frozen=True)
class Condition:
    """A disjunction of CNF alternatives; one alternative is an ordinary condition."""

    alternatives: tuple[CNF, ...] = ((),)

    @property
    def is_disjunctive(self) -> bool:
        return len(self.alternatives) > 1

    @property
    def literals(self) -> tuple[Literal, ...]:
        return tuple(lit for cnf in self.alternatives for clause in cnf for lit in clause)

    def ground(self, binding: Mapping[str, str]) -> Condition:
        return Condition(tuple(tuple(tuple(lit.ground(binding) for lit in clause)
                                     for clause in cnf) for cnf in self.alternatives))

    def __str__(self) -> str:
        def cnf_text(cnf: CNF) -> str:
            return " & ".join("(" + " | ".join(map(str, c)) + ")" if len(c) > 1 else str(c[0])
                              for c in cnf) or "true"
        return " OR ".join(f"[{cnf_text(c)}]" for c in self.alternatives) \
            if self.is_disjunctive else cnf_text(self.alternatives[0])


TRUE = Condition()


@dataclass(frozen=True)
class Effect:
    """A literal made true, under an optional condition, for every value of ``variables``."""

    literal: Literal
    condition: CNF = ()
    variables: tuple[str, ...] = ()


def fail(path: str, node: Node, reason: str) -> KnowledgeFileError:
    return KnowledgeFileError.at(path, node.line, node.col, reason)


def read_term(node: Node, path: str, variables: frozenset[str]) -> str:
    """A ``?Var`` from ``variables`` or a constant (an identifier such as robot or an id)."""
    if not isinstance(node, Atom):
        raise fail(path, node, "a term must be a ?Variable or an identifier")
    text = node.text
    if text.startswith("?"):
        if text not in variables:
            known = ", ".join(sorted(variables)) or "none"
            raise fail(path, node, f"unknown variable {text}; declared: {known}")
        return text
    if not IDENTIFIER.match(text):
        raise fail(path, node, f"'{text}' is not a constant (lower-case identifier "
                               "[a-z][a-z0-9_]*) nor a ?Variable")
    return text


def read_literal(node: Node, path: str, variables: frozenset[str]) -> Literal:
    """``(pred t...)`` or ``(not (pred t...))``, checked against the vocabulary."""
    if not isinstance(node, SList) or node.head is None:
        raise fail(path, node, "expected a literal (predicate arg...) or (not (...))")
    if node.head == "not":
        if len(node.items) != 2:
            raise fail(path, node, "(not ...) takes exactly one literal")
        inner = read_literal(node.items[1], path, variables)
        if not inner.positive:
            raise fail(path, node.items[1], "double negation; write the literal itself")
        return Literal(inner.predicate, inner.args, positive=False)
    name = node.head
    pred = PREDICATES.get(name)
    if pred is None:
        raise fail(path, node.items[0], f"unknown predicate '{name}'; the vocabulary is "
                                        f"{', '.join(sorted(PREDICATES))}")
    args = node.items[1:]
    if len(args) != pred.arity:
        raise fail(path, node, f"{name} takes {pred.arity} argument"
                               f"{'s' if pred.arity != 1 else ''}, found {len(args)}")
    return Literal(name, tuple(read_term(a, path, variables) for a in args))


def _is_literal(node: Node) -> bool:
    return isinstance(node, SList) and node.head not in ("conj", "disj")


def read_clause(node: Node, path: str, variables: frozenset[str]) -> Clause:
    """A literal or ``(disj literal...)``."""
    if isinstance(node, SList) and node.head == "disj":
        if len(node.items) < 2:
            raise fail(path, node, "(disj) needs at least one literal")
        for item in node.items[1:]:
            if not _is_literal(item):
                raise fail(path, item, "inside (conj (disj ...)) only literals may appear")
        return tuple(read_literal(i, path, variables) for i in node.items[1:])
    return (read_literal(node, path, variables),)


def read_cnf(node: Node, path: str, variables: frozenset[str]) -> CNF:
    """``(conj clause...)``, or a single clause."""
    if isinstance(node, SList) and node.head == "conj":
        return tuple(read_clause(i, path, variables) for i in node.items[1:])
    return (read_clause(node, path, variables),)


def read_condition(node: Node, path: str, variables: frozenset[str]) -> Condition:
    """A CNF, or ``(disj (conj ...) (conj ...) ...)`` for a disjunction of CNFs."""
    if (isinstance(node, SList) and node.head == "disj"
            and any(isinstance(i, SList) and i.head == "conj" for i in node.items[1:])):
        return Condition(tuple(read_cnf(i, path, variables)
                               for i in node.items[1:]))
    return Condition((read_cnf(node, path, variables),))
