"""The global planner's configuration and results: what a round switches on, and what each
step of a plan did, where its knowledge came from, and why it failed.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from frameplan.planning.explain import Definition, Provenance, RoleUse, render
from frameplan.planning.plan import Action, actions_json, check_status

#: A plan's third status: the planner needs an answer before it can go on.
NEEDS_CLARIFICATION = "needs_clarification"
#: Why a question is asked: several entities fit a definite singular filler ("the cup"), or
#: a role the step needs is unsaid and has no default ("put the cup": where?).
AMBIGUOUS, UNSPECIFIED = "ambiguous", "unspecified"
#: Which role of the instruction a question (and its answer) is about: the clause, the
#: frame's target span and the frame element.
RoleKey = tuple[int, tuple[int, int], str]

#: Failure kinds (the paper's Table 8, plus grounding):
PARSE = "parse"  # no frame is evoked
RFN = "rfn"  # the frame is no primitive and has no usable Re-FrameNet definition
GLOBAL = "global"  # the search over task knowledge failed: no help task, cycle, depth
LOCAL = "local"  # the local planner found no plan for a defined meta-task
GROUNDING = "grounding"  # a role denotes no entity of the world
FAILURE_KINDS = (PARSE, RFN, GLOBAL, LOCAL, GROUNDING)

#: The rounds of the paper's Table 6, by name.
ROUNDS = ("AM", "FN", "SMR_0", "SMR_1")


@dataclass(frozen=True)
class PlannerConfig:
    """What the global planner may use. The four rounds of the paper's experiments:

    - ``AM``: the robot's primitive actions only, named by their own verbs; equivalent tasks
      only by the same normalised text;
    - ``FN``: plus FrameNet synonymy (a frame's units name its primitive) and frame
      relations for semantic equivalence;
    - ``SMR_0``: plus Re-FrameNet definitions solved by the local planner, without roles
      recovered from the step flow;
    - ``SMR_1``: plus roles recovered from earlier steps (the full system, the default).
    """

    frame_synonyms: bool = True
    reframenet: bool = True
    recover_roles: bool = True
    max_depth: int = 4  # nested task decompositions
    max_alternatives: int = 5  # decompositions or equivalent tasks tried per step
    max_candidates: int = 3  # entities tried for an ambiguous singular role
    ask: bool = True  # ask which entity the instruction means, or what fills an unsaid role
    budget: int = 60  # task decompositions tried per instruction, across all alternatives
    seconds: float = 5.0  # search time per instruction before no new task is tried
    horizon: int = 12  # actions per local plan
    timeout: float = 10.0  # seconds per local plan
    limit: float = 10.0  # seconds per instruction in all: a local plan gets what is left

    @classmethod
    def round(cls, name: str, **overrides) -> PlannerConfig:
        """The configuration of a round of the paper's Table 6 (AM, FN, SMR_0, SMR_1)."""
        flags = {"AM": (False, False, False), "FN": (True, False, False),
                 "SMR_0": (True, True, False), "SMR_1": (True, True, True)}
        if name not in flags:
            raise ValueError(f"unknown round {name!r}; rounds are {', '.join(ROUNDS)}")
        synonyms, rfn, recover = flags[name]
        return replace(cls(synonyms, rfn, recover), **overrides)

    @property
    def name(self) -> str:
        """The round this configuration is (or ``custom``)."""
        key = (self.frame_synonyms, self.reframenet, self.recover_roles)
        return {(False, False, False): "AM", (True, False, False): "FN",
                (True, True, False): "SMR_0", (True, True, True): "SMR_1"}.get(key, "custom")


@dataclass(frozen=True)
class PlanFailure:
    kind: str  # one of FAILURE_KINDS
    message: str
    code: str = ""

    def as_dict(self) -> dict:
        return {"kind": self.kind, "message": self.message, "code": self.code}


@dataclass(frozen=True)
class StepResult:
    """One low-level step: its text, meta-task, actions and the knowledge it came from."""

    text: str
    meta_task: str | None
    actions: tuple[Action, ...] = ()
    source: str = "instruction"
    failure: PlanFailure | None = None
    depth: int = 0  # 0: the instruction itself; n: n task decompositions down
    bindings: tuple[tuple[str, tuple[str, ...]], ...] = ()  # element → entities
    primitive: str | None = None  # the robot's action that carried it out directly
    via: tuple[Provenance, ...] = ()  # the knowledge above the step, outermost first
    definition: Definition | None = None
    roles: tuple[RoleUse, ...] = ()

    def as_dict(self) -> dict:
        return {"text": self.text, "meta_task": self.meta_task, "primitive": self.primitive,
                "actions": actions_json(self.actions), "source": self.source, "depth": self.depth,
                "bindings": {k: list(v) for k, v in self.bindings},
                "failure": None if self.failure is None else self.failure.as_dict(),
                "knowledge": [link.as_dict() for link in self.via],
                "definition": None if self.definition is None else self.definition.as_dict(),
                "roles": [r.as_dict() for r in self.roles]}


@dataclass(frozen=True)
class Option:
    """One entity a question offers, with words that tell it from the others."""

    id: str
    description: str

    def as_dict(self) -> dict:
        return {"id": self.id, "description": self.description}


@dataclass(frozen=True)
class Clarification:
    """A question about one role of the instruction, and what an answer is checked
    against: the options (several entities fit) or the whole world (an unsaid role)."""

    kind: str  # AMBIGUOUS or UNSPECIFIED
    key: RoleKey
    frame: str
    role: str
    filler: str  # the words that fit several entities ('' for an unsaid role)
    noun: str  # what is asked about: "cup", "person", "place"
    step: str  # the clause the role is in
    question: str
    options: tuple[Option, ...] = ()
    note: str = ""  # why the question is asked again
    state: frozenset[tuple[str, ...]] = field(default=frozenset(), compare=False, repr=False)

    def as_dict(self) -> dict:
        return {"kind": self.kind, "role": self.role, "filler": self.filler,
                "step": self.step, "note": self.note}


@dataclass(frozen=True)
class Answer:
    """What the user's answer bound a role to."""

    entities: tuple[str, ...]
    text: str


@dataclass(frozen=True)
class GlobalPlan:
    """The plan for one instruction (or why there is none), step by step."""

    text: str
    kind: str  # task or desire
    status: str
    actions: tuple[Action, ...] = ()
    steps: tuple[StepResult, ...] = ()
    failure: PlanFailure | None = None
    world: str = ""
    robot: str = ""
    config: str = "SMR_1"
    seconds: float = 0.0
    final_state: frozenset[tuple[str, ...]] = field(default=frozenset(), compare=False,
                                                    repr=False)
    clarification: Clarification | None = None

    def __post_init__(self) -> None:
        if self.status == NEEDS_CLARIFICATION or self.clarification is not None:
            if self.status != NEEDS_CLARIFICATION or self.clarification is None \
                    or self.failure is not None:
                raise ValueError(f"a plan with a question is {NEEDS_CLARIFICATION}, "
                                 "without a failure")
        else:
            check_status(self.status, self.failure)

    @property
    def ok(self) -> bool:
        """Whether the plan is there (not failed, no question pending)."""
        return self.failure is None and self.clarification is None

    @property
    def decomposed(self) -> bool:
        """Whether Tasks/Steps knowledge was used (the paper's "Tasksteps" row)."""
        return any(s.depth > 0 for s in self.steps if s.failure is None)

    def explain(self) -> str:
        """The readable tree of the plan (``frameplan plan --explain``)."""
        return "\n".join(render(self))

    def as_dict(self, id: object = None, session: str | None = None) -> dict:
        """The JSON object of ``frameplan plan --json`` (see docs/formats.md); a plan with a
        question adds ``question``, ``options``, ``clarification`` and ``session``."""
        out = {"id": id, "text": self.text, "status": self.status, "type": self.kind,
               "robot": self.robot, "world": self.world, "round": self.config,
               "actions": actions_json(self.actions), "steps": [s.as_dict() for s in self.steps],
               "failure": None if self.failure is None else self.failure.as_dict(),
               "decomposed": self.decomposed, "seconds": round(self.seconds, 4)}
        if self.clarification is not None:
            out |= {"question": self.clarification.question,
                    "options": [o.as_dict() for o in self.clarification.options],
                    "clarification": self.clarification.as_dict(), "session": session}
        elif session is not None:
            out["session"] = session
        out["explanation"] = self.explain()
        return out
