"""The local planner's results: ground actions, typed failures and the plan itself."""

from __future__ import annotations

from dataclasses import dataclass, field

PLANNED, FAILED = "planned", "failed"

#: Failure kinds: why no plan came back.
UNSUPPORTED = "unsupported"  # the definition marks the frame as beyond the robot
UNACHIEVABLE = "unachievable"  # no primitive action can make a needed literal true
IMPOSSIBLE = "impossible"  # a needed static literal is false in this world
HORIZON = "horizon"  # no plan within the horizon
TIMEOUT = "timeout"  # the time limit ran out
STEP = "step"  # a step of a composite meta-task failed
INTERNAL = "internal"  # the solver's plan did not replay in the simulator (a bug)


@dataclass(frozen=True)
class Action:
    """A ground primitive action, e.g. ``Action("moveto", ("fridge",))``."""

    name: str
    args: tuple[str, ...]

    def __str__(self) -> str:
        return f"{self.name}({','.join(self.args)})"


def actions_json(actions) -> list[dict]:
    """Actions as JSON objects ``{"name", "args"}``."""
    return [{"name": a.name, "args": list(a.args)} for a in actions]


def check_status(status: str, failure: object) -> None:
    """A plan's status is planned or failed, and a failure goes with failed only."""
    if status not in (PLANNED, FAILED):
        raise ValueError(f"status must be {PLANNED} or {FAILED}, not {status!r}")
    if (status == FAILED) != (failure is not None):
        raise ValueError("a failed plan has a failure, a planned one has none")


@dataclass(frozen=True)
class Failure:
    kind: str
    message: str
    code: str = ""


@dataclass(frozen=True)
class LocalPlan:
    """The shortest action sequence for one meta-task, or why there is none."""

    status: str
    meta_task: str
    actions: tuple[Action, ...] = ()
    failure: Failure | None = None
    bindings: tuple[tuple[str, str], ...] = ()  # parameter → entity, incl. chosen ones
    robot: str = ""
    seconds: float = 0.0
    final_state: frozenset[tuple[str, ...]] = field(default=frozenset(), compare=False,
                                                    repr=False)

    def __post_init__(self) -> None:
        check_status(self.status, self.failure)

    def as_dict(self) -> dict:
        """The JSON form of ``frameplan plan-local --json``."""
        return {"status": self.status, "meta_task": self.meta_task, "robot": self.robot,
                "actions": actions_json(self.actions), "bindings": dict(self.bindings),
                "failure": None if self.failure is None else
                {"kind": self.failure.kind, "message": self.failure.message,
                 "code": self.failure.code}}
