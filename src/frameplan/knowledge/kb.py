"""The curated knowledge base shipped with frameplan, and how a store gets it.

Every ``data/kb/*_tasks.tsv`` (OMICS Tasks/Steps shape) and ``data/kb/*_help.tsv`` (OMICS
Help shape) is part of it. ``ensure_shipped`` imports them into a store; imports are
idempotent, so calling it on every start costs one hash per file. Open knowledge from
elsewhere (``frameplan kb import-dir``) lives in the same store beside it.
"""

from __future__ import annotations

from functools import lru_cache
from importlib import resources
from pathlib import Path

from frameplan.knowledge.importers import ImportReport, import_file
from frameplan.knowledge.store import KnowledgeStore

TASKS_SUFFIX, HELP_SUFFIX = "_tasks.tsv", "_help.tsv"


def kb_directory() -> Path:
    return Path(str(resources.files("frameplan.knowledge.data").joinpath("kb")))


def shipped_files(directory: Path | None = None) -> list[tuple[Path, str]]:
    """(file, OMICS table) for each shipped KB file, tasks before help, in name order."""
    root = directory or kb_directory()
    tasks = sorted(root.glob(f"*{TASKS_SUFFIX}"))
    helps = sorted(root.glob(f"*{HELP_SUFFIX}"))
    return [(p, "tasks") for p in tasks] + [(p, "help") for p in helps]


def ensure_shipped(store: KnowledgeStore, directory: Path | None = None) -> list[ImportReport]:
    """Import the shipped KB files into ``store`` (unchanged files are skipped)."""
    return [import_file(store, path, "omics", table=table)
            for path, table in shipped_files(directory)]


def is_shipped(source: str) -> bool:
    """Whether a stored source (``format:path``) is one of the shipped KB files."""
    return _is_shipped_path(source.partition(":")[2])


@lru_cache(maxsize=256)
def _is_shipped_path(path: str) -> bool:
    return Path(path).parent == kb_directory().resolve()
