"""Language-planner examples (JSONL: ``task`` and natural-language ``steps``).

The file repeats the same (task, steps) pair many times; the importer stores each distinct
pair once (the import report counts the duplicates).
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from frameplan.knowledge.importers._lines import json_lines, required_str, required_str_list
from frameplan.knowledge.records import Record, StepRecord, TaskRecord


def read_language_planner(path: Path) -> Iterator[Record]:
    for number, obj in json_lines(path):
        title = required_str(path, number, obj, "task")
        steps = tuple(StepRecord(s) for s in required_str_list(path, number, obj, "steps"))
        yield TaskRecord(title, steps, number)
