"""Robot action models: the primitive actions a robot can execute, read from ``.am`` files.

An action has typed parameters, a precondition (a CNF over the predicate vocabulary) and
effects, which may be conditional and quantified (``forall``/``when``, as in PDDL). The
planner and the simulator both read these objects, so a robot's skills are data
(``knowledge/data/robots/NAME.am``) and one definition drives planning and checking.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from frameplan.errors import Errors, KnowledgeFileError, UnknownNameError, error
from frameplan.knowledge.logic import CNF, IDENTIFIER, Effect, Literal, fail, read_cnf, read_literal
from frameplan.knowledge.sexpr import Atom, Node, SList, read
from frameplan.knowledge.vocabulary import FLUENT, PREDICATES, STATIC_PREDICATES

#: The type of a parameter that any world entity may fill.
ANY = "object"
#: Words that cannot name an action (they mean something to the ASP translation).
_RESERVED = frozenset({"not", "conj", "disj", "when", "forall"})


@dataclass(frozen=True)
class Parameter:
    name: str  # with the leading "?"
    type: str  # a static predicate, or ANY


@dataclass(frozen=True)
class ActionSchema:
    """A primitive action: ``applicable`` when ``precondition`` holds; ``effects`` apply."""

    name: str
    parameters: tuple[Parameter, ...]
    precondition: CNF
    effects: tuple[Effect, ...]

    def binding(self, args: tuple[str, ...]) -> dict[str, str]:
        return {p.name: a for p, a in zip(self.parameters, args, strict=True)}


@dataclass(frozen=True)
class ActionModel:
    """A robot's name and its primitive actions, in file order."""

    name: str
    actions: tuple[ActionSchema, ...]
    path: str = ""

    def action(self, name: str) -> ActionSchema | None:
        return next((a for a in self.actions if a.name == name), None)


def robots_directory() -> Path:
    return Path(str(resources.files("frameplan.knowledge.data").joinpath("robots")))


def shipped_robots() -> tuple[str, ...]:
    """Names of the shipped action models (``kejia``, ``extended``)."""
    return tuple(sorted(p.stem for p in robots_directory().glob("*.am")))


def load_action_model(robot: str | os.PathLike[str]) -> ActionModel:
    """A shipped action model by name, or the ``.am`` file at a path."""
    text = str(robot)
    if IDENTIFIER.match(text) and (robots_directory() / f"{text}.am").is_file():
        return parse_action_model_file(robots_directory() / f"{text}.am")
    path = Path(text)
    if path.suffix == ".am" or os.sep in text or "/" in text:
        return parse_action_model_file(path)
    raise error(UnknownNameError, "E502", name=text, opts=", ".join(shipped_robots()))


def parse_action_model_file(path: str | os.PathLike[str]) -> ActionModel:
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise KnowledgeFileError(Errors.E506.format(path=path, reason=exc), path=str(path),
                                 code="E506") from exc
    return parse_action_model(text, str(path))


def parse_action_model(text: str, path: str = "<string>") -> ActionModel:
    """``(define (robot NAME) (:action NAME ...)...)``, checked; syntax in docs/formats.md."""
    nodes = read(text, path)
    if len(nodes) != 1:
        raise KnowledgeFileError.at(path, 1, 1, "an action-model file holds exactly one "
                                    f"(define (robot NAME) ...) form, found {len(nodes)}")
    node = nodes[0]
    if not (isinstance(node, SList) and node.head == "define" and len(node.items) >= 2):
        raise fail(path, node, "expected (define (robot NAME) (:action ...) ...)")
    header = node.items[1]
    if not (isinstance(header, SList) and header.head == "robot" and len(header.items) == 2
            and isinstance(header.items[1], Atom) and IDENTIFIER.match(header.items[1].text)):
        raise fail(path, header, "expected (robot NAME), NAME an identifier")
    actions: list[ActionSchema] = []
    for item in node.items[2:]:
        action = _action(item, path)
        if any(a.name == action.name for a in actions):
            raise fail(path, item, f"action {action.name} is defined twice")
        actions.append(action)
    if not actions:
        raise fail(path, node, "the robot has no actions")
    return ActionModel(header.items[1].text, tuple(actions), path)


def _action(node: Node, path: str) -> ActionSchema:
    if not (isinstance(node, SList) and node.head == ":action" and len(node.items) >= 2
            and isinstance(node.items[1], Atom) and IDENTIFIER.match(node.items[1].text)):
        raise fail(path, node, "expected (:action NAME (:parameters ...) (:precondition ...) "
                               "(:effect ...)), NAME an identifier")
    name = node.items[1].text
    if name in _RESERVED:
        raise fail(path, node.items[1], f"'{name}' is reserved; choose another action name")
    sections: dict[str, SList] = {}
    for item in node.items[2:]:
        if not (isinstance(item, SList) and item.head in (":parameters", ":precondition",
                                                          ":effect")):
            raise fail(path, item, "expected (:parameters ...), (:precondition ...) or "
                                   "(:effect ...)")
        if item.head in sections:
            raise fail(path, item, f"section {item.head} appears twice")
        sections[item.head] = item
    params = _parameters(sections.get(":parameters"), path)
    variables = frozenset(p.name for p in params)
    pre: CNF = ()
    if ":precondition" in sections:
        sec = sections[":precondition"]
        if len(sec.items) != 2:
            raise fail(path, sec, "(:precondition ...) takes one condition, e.g. (conj ...)")
        pre = read_cnf(sec.items[1], path, variables)
    if ":effect" not in sections or len(sections[":effect"].items) != 2:
        raise fail(path, sections.get(":effect", node), f"action {name} needs one "
                                                        "(:effect (conj ...))")
    effects = _effects(sections[":effect"].items[1], path, variables)
    return ActionSchema(name, params, pre, effects)


def _parameters(sec: SList | None, path: str) -> tuple[Parameter, ...]:
    if sec is None:
        return ()
    params: list[Parameter] = []
    for item in sec.items[1:]:
        if isinstance(item, Atom):
            var, typ, where = item.text, ANY, item
        elif (isinstance(item, SList) and len(item.items) == 2
              and all(isinstance(i, Atom) for i in item.items)):
            var, typ, where = item.items[0].text, item.items[1].text, item
        else:
            raise fail(path, item, "a parameter is ?name or (?name TYPE)")
        if not (var.startswith("?") and IDENTIFIER.match(var[1:])):
            raise fail(path, where, f"'{var}' is not a ?variable (?name, lower case)")
        if typ != ANY and typ not in STATIC_PREDICATES:
            raise fail(path, where, f"unknown type '{typ}'; types are {ANY} or one of "
                                    f"{', '.join(STATIC_PREDICATES)}")
        if any(p.name == var for p in params):
            raise fail(path, where, f"parameter {var} is listed twice")
        params.append(Parameter(var, typ))
    return tuple(params)


def _effects(node: Node, path: str, variables: frozenset[str]) -> tuple[Effect, ...]:
    items = node.items[1:] if isinstance(node, SList) and node.head == "conj" else (node,)
    effects: list[Effect] = []
    for item in items:
        effects.extend(_effect(item, path, variables, ()))
    return tuple(effects)


def _effect(node: Node, path: str, variables: frozenset[str],
            bound: tuple[str, ...]) -> list[Effect]:
    if isinstance(node, SList) and node.head == "forall":
        if len(node.items) != 3 or not isinstance(node.items[1], SList):
            raise fail(path, node, "(forall (?v ...) (when CONDITION EFFECT...))")
        new = []
        for v in node.items[1].items:
            if not (isinstance(v, Atom) and v.text.startswith("?")
                    and IDENTIFIER.match(v.text[1:])):
                raise fail(path, v, "forall binds ?variables")
            if v.text in variables:
                raise fail(path, v, f"{v.text} is already a parameter")
            new.append(v.text)
        return _effect(node.items[2], path, variables | set(new), (*bound, *new))
    if isinstance(node, SList) and node.head == "when":
        if len(node.items) < 3:
            raise fail(path, node, "(when CONDITION EFFECT...) needs a condition and effects")
        cond = node.items[1]
        parts = cond.items[1:] if isinstance(cond, SList) and cond.head == "conj" else (cond,)
        # a conjunction of literals: effect conditions stay within what PDDL planners read
        cnf = tuple((read_literal(c, path, variables),) for c in parts)
        return [Effect(_effect_literal(e, path, variables), cnf, bound)
                for e in node.items[2:]]
    if bound:
        raise fail(path, node, "inside forall, effects go in (when CONDITION EFFECT...)")
    return [Effect(_effect_literal(node, path, variables))]


def _effect_literal(node: Node, path: str, variables: frozenset[str]) -> Literal:
    lit = read_literal(node, path, variables)
    if PREDICATES[lit.predicate].kind != FLUENT:
        raise fail(path, node, f"{lit.predicate} is {PREDICATES[lit.predicate].kind}; "
                               "effects may only change fluents")
    return lit
