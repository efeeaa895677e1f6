"""Explanations: where each planned step came from, and the readable tree of a plan.

A step's provenance is the chain of knowledge that led to it (a help entry, the task whose
step it is, the task that stood in for a step that could not be planned directly), the
definition that carried it out (a primitive action of the robot or a Re-FrameNet
meta-task, with the file and line that define it) and its roles: the words that filled
each, the entities they were bound to and how (said, recovered from an earlier step, a
pronoun's antecedent, bound by the enclosing task, the user's answer, a role default).
``render`` turns a plan into the tree ``frameplan plan --explain`` prints.
"""

from __future__ import annotations

from dataclasses import dataclass

#: How a role got its entities.
SAID = "said"  # grounded from the instruction's (or the step's) own words
RECOVERED = "recovered"  # a role the step left unsaid, recovered from an earlier one
PRONOUN = "pronoun"  # a pronoun, bound to what its antecedent denoted
BOUND = "bound"  # a generic word of a task ("an object"), bound by the step it stands for
ANSWER = "answer"  # the user's answer to a question
DEFAULT = "default"  # a role default (role_defaults.tsv)
CHOSEN = "chosen"  # a parameter the local planner chose
ORIGINS = (SAID, RECOVERED, PRONOUN, BOUND, ANSWER, DEFAULT, CHOSEN)


@dataclass(frozen=True)
class Provenance:
    """One link of the knowledge chain above a step: a help entry, or a step of a task."""

    kind: str  # help or task
    file: str
    line: int | None
    task: str  # the task's title (help: the help task)
    step: int | None = None  # 1-based number of the step in the task
    step_text: str = ""
    desire: str = ""  # help: the desire the entry answers
    stands_for: str = ""  # the step this task stands in for, when it was found as equivalent
    match: str = ""  # how: "same text" or "equivalent frame"
    tried: tuple[tuple[str, str], ...] = ()  # help: (task, failure kind) tried before it

    @property
    def where(self) -> str:
        return f"{self.file}:{self.line}" if self.line else self.file

    def as_dict(self) -> dict:
        out = {"kind": self.kind, "file": self.file, "line": self.line, "task": self.task}
        if self.kind == "help":
            out |= {"desire": self.desire,
                    "tried": [{"task": t, "failure": k} for t, k in self.tried]}
        else:
            out |= {"step": self.step, "step_text": self.step_text}
        if self.stands_for:
            out |= {"stands_for": self.stands_for, "match": self.match}
        return out

    def describe(self) -> str:
        if self.kind == "help":
            text = f"help entry {self.where}: '{self.desire}' → '{self.task}'"
            if self.tried:
                text += " (after " + ", ".join(f"'{t}' failed: {k}" for t, k in self.tried) \
                    + ")"
            return text
        head = f"task '{self.task}' ({self.where})"
        if self.stands_for:
            head += f", standing in for '{self.stands_for}' ({self.match})"
        return head


@dataclass(frozen=True)
class Definition:
    """What carried a step out: a primitive action, or a Re-FrameNet meta-task."""

    kind: str  # primitive or meta_task
    name: str  # the action (pick_up) or the meta-task (put-Placing)
    frame: str
    lu: str
    file: str
    line: int
    robot: str = ""

    def as_dict(self) -> dict:
        return {"kind": self.kind, "name": self.name, "frame": self.frame, "lu": self.lu,
                "file": self.file, "line": self.line,
                **({"robot": self.robot} if self.robot else {})}

    def describe(self) -> str:
        where = f"{self.file}:{self.line}" if self.line else self.file
        if self.kind == "primitive":
            return (f"primitive {self.name} of robot {self.robot} ({where}), "
                    f"frame {self.frame} by '{self.lu}'")
        return f"Re-FrameNet {self.name} ({where}), frame {self.frame} by '{self.lu}'"


@dataclass(frozen=True)
class RoleUse:
    """One role of a step: its words, the entities they were bound to, and how."""

    role: str
    text: str  # the filler's words ('' for a default or a chosen parameter)
    entities: tuple[str, ...]
    origin: str  # one of ORIGINS
    source: str = ""  # recovered/pronoun: the antecedent's words; bound: the word; answer
    where: str = ""  # recovered/pronoun: the clause or step the antecedent is in

    def as_dict(self) -> dict:
        out = {"role": self.role, "text": self.text, "entities": list(self.entities),
               "origin": self.origin}
        if self.source:
            out["from"] = self.source
        if self.where:
            out["where"] = self.where
        return out

    def describe(self) -> str:
        words = f" '{self.text}'" if self.text else ""
        bound = ", ".join(self.entities) or "nothing"
        how = {SAID: "", RECOVERED: f"recovered from '{self.source}' in {self.where}",
               PRONOUN: f"refers to '{self.source}' in {self.where}",
               BOUND: f"'{self.source}' of the task, bound by the step it stands for",
               ANSWER: f"your answer '{self.source}'", DEFAULT: "role default",
               CHOSEN: "chosen by the local planner"}[self.origin]
        return f"{self.role}{words} → {bound}" + (f" ({how})" if how else "")


def render(plan) -> list[str]:
    """The readable tree of a GlobalPlan: the instruction, the knowledge chain above each
    step, each step's definition, roles and actions, and the failure or the question."""
    if plan.status == "planned":
        result = f"planned, {len(plan.actions)} action{'s' * (len(plan.actions) != 1)}"
    elif plan.status == "failed":
        result = f"failed ({plan.failure.kind})"
    else:
        result = "needs an answer"
    lines = [f"'{plan.text}' ({plan.kind}, robot {plan.robot}, world {plan.world}, "
             f"round {plan.config}): {result}"]
    shown: list[tuple] = []
    if not plan.steps and plan.failure is None and plan.clarification is None:
        lines.append("  (nothing to do)")
    for step in plan.steps:
        nodes = _nodes(step.via)
        common = 0
        while common < min(len(nodes), len(shown)) and nodes[common] == shown[common]:
            common += 1
        for depth, node in enumerate(nodes[common:], start=common):
            lines.append("  " * (depth + 1) + node[-1])
        shown = nodes
        pad = "  " * (len(nodes) + 1)
        mark = "x" if step.failure else "-"
        last = step.via[-1] if step.via else None
        number = f"step {last.step} " if last is not None and last.kind == "task" else ""
        lines.append(f"{pad}{mark} {number}'{step.text}'")
        if step.definition is not None:
            lines.append(f"{pad}    by {step.definition.describe()}")
        elif step.meta_task:
            lines.append(f"{pad}    by {step.meta_task}")
        for role in step.roles:
            lines.append(f"{pad}    {role.describe()}")
        if step.actions:
            lines.append(f"{pad}    actions: {', '.join(map(str, step.actions))}")
        elif step.failure is None:
            lines.append(f"{pad}    actions: none (it holds already)")
        if step.failure is not None and step.failure != plan.failure:
            lines.append(f"{pad}    failed: {_failure(step.failure)}")
    if plan.failure is not None:
        lines.append(f"  failure: {_failure(plan.failure)}")
    if plan.clarification is not None:
        if plan.clarification.note:
            lines.append(f"  ({plan.clarification.note})")
        lines.append(f"  question: {plan.clarification.question}")
        for number, option in enumerate(plan.clarification.options, start=1):
            lines.append(f"    {number}. {option.id}: {option.description}")
    return lines


def _nodes(via) -> list[tuple]:
    """The tree nodes above a step: each link's help entry or task, and, above a deeper
    task, the step of the outer task that it stands in for."""
    nodes: list[tuple] = []
    for i, link in enumerate(via):
        nodes.append((i, "link", link.kind, link.file, link.line, link.task, link.stands_for,
                      link.describe()))
        if link.kind == "task" and i < len(via) - 1:
            nodes.append((i, "step", link.step, f"- step {link.step} '{link.step_text}'"))
    return nodes


def _failure(failure) -> str:
    code = f"[{failure.code}] " if failure.code else ""
    return f"{code}{failure.message}"
