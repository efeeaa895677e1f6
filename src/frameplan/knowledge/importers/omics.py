"""OMICS-shaped TSV: ``task<TAB>step 1<TAB>step 2...`` (tasks) or ``desire<TAB>task`` (help).

Blank lines and lines starting with ``#`` are skipped; trailing tabs are tolerated; an empty
field in between, or too few fields, is an error naming the line.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

from frameplan.errors import UnknownNameError, error
from frameplan.knowledge.importers._lines import tsv_rows
from frameplan.knowledge.records import HelpRecord, Record, StepRecord, TaskRecord

TABLES = ("tasks", "help")


def read_omics(path: Path, *, table: str = "tasks") -> Iterator[Record]:
    if table not in TABLES:
        raise error(UnknownNameError, "E305", name=table, opts=", ".join(TABLES))
    if table == "tasks":
        for number, fields in tsv_rows(path, (2, None), "task<TAB>step 1<TAB>step 2..."):
            yield TaskRecord(fields[0], tuple(StepRecord(s) for s in fields[1:]), number)
    else:
        for number, fields in tsv_rows(path, (2, 2), "desire<TAB>task"):
            yield HelpRecord(fields[0], fields[1], number)
