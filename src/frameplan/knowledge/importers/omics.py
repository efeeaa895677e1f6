"""OMICS-shaped TSV: ``task<TAB>step 1<TAB>step 2...`` (tasks) or ``desire<TAB>task`` (help).

Blank lines and lines starting with ``#`` are skipped; trailing tabs are tolerated; an empty
field in between, or too few fields, is an error naming the line.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from frameplan.errors import UnknownNameError, error
from frameplan.knowledge.importers._lines import fail, numbered_lines
from frameplan.knowledge.records import HelpRecord, Record, StepRecord, TaskRecord

TABLES = ("tasks", "help")


def read_omics(path: Path, *, table: str = "tasks") -> Iterator[Record]:
    if table not in TABLES:
        raise error(UnknownNameError, "E305", name=table, opts=", ".join(TABLES))
    for number, text in numbered_lines(path):
        if not text.strip() or text.lstrip().startswith("#"):
            continue
        fields = [f.strip() for f in text.split("\t")]
        while fields and not fields[-1]:
            fields.pop()
        if "" in fields:
            fail(path, number, f"field {fields.index('') + 1} is empty")
        if table == "tasks":
            if len(fields) < 2:
                fail(path, number, "expected task<TAB>step 1<TAB>step 2..., found "
                                   f"{len(fields)} field (is the separator a tab?)")
            yield TaskRecord(fields[0], tuple(StepRecord(s) for s in fields[1:]), number)
        else:
            if len(fields) != 2:
                fail(path, number, f"expected desire<TAB>task, found {len(fields)} fields")
            yield HelpRecord(fields[0], fields[1], number)
