"""Importers of open task knowledge into the store, registered by format name.

An importer is a generator of records (``TaskRecord``/``HelpRecord``) read from one file; it
raises ``ImportFormatError`` naming file and line at the first bad record. ``import_file``
runs it inside one transaction: a bad file changes nothing, and importing a file whose
content is already in the store changes nothing either.
"""

from __future__ import annotations

import hashlib
import os
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from frameplan.errors import KnowledgeError, UnknownNameError, error
from frameplan.knowledge.importers.conceptnet import read_conceptnet
from frameplan.knowledge.importers.language_planner import read_language_planner
from frameplan.knowledge.importers.omics import TABLES, read_omics
from frameplan.knowledge.importers.virtualhome import read_virtualhome
from frameplan.knowledge.importers.virtualhome import revision as vh_revision
from frameplan.knowledge.records import HelpRecord, Record, TaskRecord
from frameplan.knowledge.store import KnowledgeStore


@dataclass(frozen=True)
class Importer:
    name: str
    read: Callable[..., Iterator[Record]]
    licence: str
    summary: str
    #: Records without an ``ext_id`` that repeat an earlier one exactly are stored once.
    dedupe: bool = True
    #: What else decides the records read from a file (shipped templates): part of the
    #: hash a store knows the file by, so that a change re-imports it.
    revision: Callable[[], str] = str


IMPORTERS: dict[str, Importer] = {
    imp.name: imp for imp in (
        Importer("omics", read_omics, "as stated by the file's author",
                 "OMICS-shaped TSV: task<TAB>steps... (--table tasks) or desire<TAB>task "
                 "(--table help)"),
        Importer("virtualhome", read_virtualhome, "MIT (VirtualHome)",
                 "VirtualHome ActivityPrograms JSONL (title, description, script steps)",
                 revision=vh_revision),
        Importer("language-planner", read_language_planner, "MIT (language-planner)",
                 "language-planner examples JSONL (task, natural-language steps)"),
        Importer("conceptnet", read_conceptnet, "CC BY-SA 4.0 (ConceptNet)",
                 "ConceptNet CN-100K TSV: subevents/prerequisites -> steps, CausesDesire and "
                 "MotivatedByGoal -> help"),
    )
}

#: The files of ../shared/data/knowledge that ``import_directory`` recognises.
KNOWN_FILES = {
    "virtualhome_activityprograms.jsonl": "virtualhome",
    "language_planner_examples.jsonl": "language-planner",
    "conceptnet100k_all.tsv": "conceptnet",
}


def get_importer(name: str) -> Importer:
    try:
        return IMPORTERS[name]
    except KeyError:
        raise error(UnknownNameError, "E301", name=name, opts=", ".join(IMPORTERS)) from None


@dataclass(frozen=True)
class ImportReport:
    path: str
    format: str
    read: int
    duplicates: int
    counts: dict[str, int] = field(default_factory=dict)
    unchanged: bool = False
    replaced: bool = False
    seconds: float = 0.0

    @property
    def tasks(self) -> int:
        return self.counts.get("tasks", 0)

    @property
    def help(self) -> int:
        return self.counts.get("help", 0)


def _sha256(path: Path, revision: str = "") -> str:
    """The file's SHA-256; with its importer's revision, that of both."""
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    if not revision:
        return digest.hexdigest()
    return hashlib.sha256(f"{digest.hexdigest()}|{revision}".encode()).hexdigest()


def _key(record: Record) -> tuple:
    if isinstance(record, TaskRecord):
        return ("task", record.title, tuple((s.text, s.kind) for s in record.steps))
    return ("help", record.desire, record.task, record.relation)


def import_file(store: KnowledgeStore, path: str | os.PathLike[str], format: str,
                *, table: str | None = None) -> ImportReport:
    """Import one file into ``store`` atomically; return what was stored."""
    importer = get_importer(format)
    if table is not None and format != "omics":
        raise error(KnowledgeError, "E303", path=path,
                    reason=f"--table applies to the omics format only, not {format}")
    if format == "omics" and table is not None and table not in TABLES:
        raise error(UnknownNameError, "E305", name=table, opts=", ".join(TABLES))
    source = Path(path)
    if not source.is_file():
        raise error(KnowledgeError, "E303", path=source, reason="no such file")
    started = time.perf_counter()
    try:
        sha = _sha256(source, importer.revision())
    except OSError as exc:
        raise error(KnowledgeError, "E303", path=source, reason=exc.strerror or exc) from exc
    kind = f"omics-{table or 'tasks'}" if format == "omics" else format
    options = {"table": table or "tasks"} if format == "omics" else {}
    resolved = str(source.resolve())
    with store.transaction():
        existing = store.source_by_hash(kind, sha)
        if existing is not None:
            store.move_source(existing, kind, resolved)
            return ImportReport(resolved, kind, 0, 0, store.source_counts(existing),
                                unchanged=True, seconds=time.perf_counter() - started)
        replaced = store.remove_sources_at(kind, resolved) > 0
        source_id = store.add_source(kind, resolved, sha, importer.licence)
        read = duplicates = 0
        seen: set[tuple] = set()
        for record in importer.read(source, **options):
            read += 1
            if importer.dedupe and getattr(record, "ext_id", None) is None:
                key = _key(record)
                if key in seen:
                    duplicates += 1
                    continue
                seen.add(key)
            if isinstance(record, HelpRecord):
                store.add_help(source_id, record)
            else:
                store.add_task(source_id, record)
        store.finish_source(source_id, read, duplicates)
        counts = store.source_counts(source_id)
    return ImportReport(resolved, kind, read, duplicates, counts, replaced=replaced,
                        seconds=time.perf_counter() - started)


def import_directory(store: KnowledgeStore,
                     directory: str | os.PathLike[str]) -> list[ImportReport]:
    """Import every known file found in ``directory`` (see KNOWN_FILES)."""
    root = Path(directory)
    found = [(root / name, fmt) for name, fmt in KNOWN_FILES.items() if (root / name).is_file()]
    if not found:
        raise error(KnowledgeError, "E306", path=root, opts=", ".join(KNOWN_FILES))
    return [import_file(store, path, fmt) for path, fmt in found]
