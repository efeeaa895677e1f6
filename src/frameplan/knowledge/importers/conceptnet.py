"""ConceptNet CN-100K TSV (``relation<TAB>head<TAB>tail[<TAB>split]``, optional header).

- HasPrerequisite, HasFirstSubevent, HasSubevent, HasLastSubevent of a head become that
  task's steps: prerequisites first, then the first subevent, the other subevents in file
  order, and the last subevent at the end.
- CausesDesire(state, action) is a help entry "state -> action"; MotivatedByGoal(action,
  goal) is read the other way round, "goal -> action".
Other relations are read and ignored.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from frameplan.knowledge.importers._lines import fail, numbered_lines
from frameplan.knowledge.records import HelpRecord, Record, StepRecord, TaskRecord

_STEP_KIND = {"HasPrerequisite": "prerequisite", "HasFirstSubevent": "first",
              "HasSubevent": "step", "HasLastSubevent": "last"}
_ORDER = ("prerequisite", "first", "step", "last")


def read_conceptnet(path: Path) -> Iterator[Record]:
    tasks: dict[str, tuple[int, dict[str, list[str]]]] = {}
    seen_help: set[tuple[str, str, str]] = set()
    for number, text in numbered_lines(path):
        if not text.strip():
            continue
        fields = text.split("\t")
        if number == 1 and fields[0].strip().lower() == "relation":
            continue
        if len(fields) not in (3, 4):
            fail(path, number, f"expected relation<TAB>head<TAB>tail[<TAB>split], "
                               f"found {len(fields)} fields")
        relation, head, tail = (f.strip() for f in fields[:3])
        if not relation or not head or not tail:
            fail(path, number, "relation, head and tail must be non-empty")
        if relation in _STEP_KIND:
            _, parts = tasks.setdefault(head, (number, {k: [] for k in _ORDER}))
            bucket = parts[_STEP_KIND[relation]]
            if tail not in bucket:
                bucket.append(tail)
        elif relation in ("CausesDesire", "MotivatedByGoal"):
            desire, task = (head, tail) if relation == "CausesDesire" else (tail, head)
            if (desire, task, relation) not in seen_help:
                seen_help.add((desire, task, relation))
                yield HelpRecord(desire, task, number, relation=relation)
    for head, (number, parts) in tasks.items():
        first = parts["first"]
        last = [t for t in parts["last"] if t not in first]
        ends = set(first) | set(last)
        ordered = [("prerequisite", [t for t in parts["prerequisite"] if t not in ends]),
                   ("first", first), ("step", [t for t in parts["step"] if t not in ends]),
                   ("last", last)]
        steps = tuple(StepRecord(text, kind=kind) for kind, texts in ordered for text in texts)
        yield TaskRecord(head, steps, number)
