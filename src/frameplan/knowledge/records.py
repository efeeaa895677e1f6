"""The records that importers produce and the store keeps: OMICS Tasks/Steps and Help shapes."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class StepRecord:
    text: str
    kind: str = "step"  # step | prerequisite | first | last
    script: str | None = None


@dataclass(frozen=True)
class TaskRecord:
    """A task with its ordered steps, as read from a file (``line`` is where it starts)."""

    title: str
    steps: tuple[StepRecord, ...]
    line: int
    description: str = ""
    ext_id: str | None = None

    def __post_init__(self) -> None:
        if not self.title.strip():
            raise ValueError("a task needs a title")
        if not self.steps:
            raise ValueError(f"task {self.title!r} has no steps")


@dataclass(frozen=True)
class HelpRecord:
    """A desire and a task that may meet it (``relation`` names the source relation)."""

    desire: str
    task: str
    line: int
    relation: str = ""

    def __post_init__(self) -> None:
        if not self.desire.strip() or not self.task.strip():
            raise ValueError("a help entry needs a desire and a task")


Record = TaskRecord | HelpRecord


@dataclass(frozen=True)
class StoredStep:
    position: int
    text: str
    kind: str
    script: str | None


@dataclass(frozen=True)
class StoredTask:
    id: int
    title: str
    steps: tuple[StoredStep, ...]
    source: str
    description: str
    ext_id: str | None
    line: int | None


@dataclass(frozen=True)
class StoredHelp:
    id: int
    desire: str
    task: str
    relation: str
    source: str
    line: int | None


@dataclass(frozen=True)
class SourceInfo:
    id: int
    format: str
    path: str
    sha256: str
    licence: str
    imported_at: str
    records_read: int
    duplicates: int
    tasks: int
    help: int


@dataclass(frozen=True)
class StoreStats:
    path: str
    tasks: int
    titles: int  # distinct titles, case-insensitive
    steps: int
    help: int
    desires: int
    sources: tuple[SourceInfo, ...]
    help_by_relation: dict[str, int]
