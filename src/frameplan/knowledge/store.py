"""The knowledge store: an embedded SQLite database of tasks, steps and help entries.

One store holds many sources (files imported with ``frameplan kb import``). Lookups the
planners make (a task by its text, the help entries of a desire) go through indexes on
both the exact and the normalised text.
"""

from __future__ import annotations

import os
import sqlite3
import zlib
from collections.abc import Iterable, Iterator, Sequence
from contextlib import contextmanager
from datetime import UTC, datetime
from importlib import resources
from pathlib import Path

from frameplan.errors import KnowledgeError, error
from frameplan.knowledge.records import (
    HelpRecord,
    SourceInfo,
    StoredHelp,
    StoredStep,
    StoredTask,
    StoreStats,
    TaskRecord,
)
from frameplan.knowledge.text import normalize

SCHEMA_VERSION = "1"


def _schema() -> str:
    return resources.files("frameplan.knowledge.data").joinpath("schema.sql").read_text("utf-8")


class KnowledgeStore:
    """A connection to one store file; use as a context manager or call ``close()``."""

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self._pruned: set[str] = set()  # fingerprints whose save dropped the others' parses
        self._counted: tuple[tuple[int, int], tuple[int, int, int]] | None = None
        if self.path.exists() and not self.path.is_file():
            raise error(KnowledgeError, "E304", path=self.path, reason="not a file")
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            self._db = self._connect()
            self._db.execute("PRAGMA journal_mode = WAL")
            self._init_schema()
        except sqlite3.DatabaseError as exc:
            raise error(KnowledgeError, "E304", path=self.path, reason=exc) from exc

    def _init_schema(self) -> None:
        has_meta = self._db.execute(
            "SELECT 1 FROM sqlite_master WHERE type='table' AND name='meta'").fetchone()
        tables = self._db.execute("SELECT count(*) FROM sqlite_master").fetchone()[0]
        if not has_meta and tables:
            raise error(KnowledgeError, "E304", path=self.path,
                        reason="it holds other tables and no frameplan meta table")
        self._db.executescript(_schema())
        row = self._db.execute("SELECT value FROM meta WHERE key='schema_version'").fetchone()
        if row is None:
            self._db.execute("INSERT INTO meta VALUES ('schema_version', ?)", (SCHEMA_VERSION,))
        elif row[0] != SCHEMA_VERSION:
            raise error(KnowledgeError, "E304", path=self.path,
                        reason=f"schema version {row[0]}, this frameplan reads {SCHEMA_VERSION}")

    def close(self) -> None:
        self._db.close()

    def reopen(self) -> None:
        """A connection of its own for a forked process: an SQLite connection must not be
        used across a fork. The inherited one is kept, unused: closing it here would touch
        the parent's locks."""
        if str(self.path) == ":memory:":
            return  # process-local already
        self._inherited = self._db
        self._db = self._connect()
        self._counted = None  # data_version is a connection's own count

    def _connect(self) -> sqlite3.Connection:
        db = sqlite3.connect(self.path, isolation_level=None)
        db.execute("PRAGMA foreign_keys = ON")
        # no fsync per commit (WAL stays consistent; a power cut may lose the last ones):
        # the parse index writes while planning
        db.execute("PRAGMA synchronous = NORMAL")
        return db

    def __enter__(self) -> KnowledgeStore:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @contextmanager
    def transaction(self) -> Iterator[None]:
        """All writes inside happen together or not at all."""
        self._db.execute("BEGIN IMMEDIATE")
        try:
            yield
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        self._db.execute("COMMIT")

    # -- writing (inside a transaction) --------------------------------------------------

    def source_by_hash(self, format: str, sha256: str) -> int | None:
        row = self._db.execute("SELECT id FROM source WHERE format=? AND sha256=?",
                               (format, sha256)).fetchone()
        return row[0] if row else None

    def move_source(self, source_id: int, format: str, path: str) -> bool:
        """Record that the file stored as ``source_id`` is now at ``path`` (a package
        installed elsewhere: its shipped files keep their content and change their path);
        an older content once stored from ``path`` goes. Whether anything changed."""
        row = self._db.execute("SELECT path FROM source WHERE id=?", (source_id,)).fetchone()
        if row is None or row[0] == path:
            return False
        self._db.execute("DELETE FROM source WHERE format=? AND path=? AND id<>?",
                         (format, path, source_id))
        self._db.execute("UPDATE source SET path=? WHERE id=?", (path, source_id))
        return True

    def remove_sources_at(self, format: str, path: str) -> int:
        """Drop what an earlier import of the file at ``path`` stored (its content changed)."""
        return self._db.execute("DELETE FROM source WHERE format=? AND path=?",
                                (format, path)).rowcount

    def add_source(self, format: str, path: str, sha256: str, licence: str) -> int:
        now = datetime.now(UTC).isoformat(timespec="seconds")
        cur = self._db.execute(
            "INSERT INTO source(format, path, sha256, licence, imported_at) VALUES (?,?,?,?,?)",
            (format, path, sha256, licence, now))
        return int(cur.lastrowid)

    def finish_source(self, source_id: int, records_read: int, duplicates: int) -> None:
        self._db.execute("UPDATE source SET records_read=?, duplicates=? WHERE id=?",
                         (records_read, duplicates, source_id))

    def add_task(self, source_id: int, task: TaskRecord) -> int:
        cur = self._db.execute(
            "INSERT INTO task(source_id, title, norm, description, ext_id, line) "
            "VALUES (?,?,?,?,?,?)",
            (source_id, task.title, normalize(task.title), task.description, task.ext_id,
             task.line))
        task_id = int(cur.lastrowid)
        self._db.executemany(
            "INSERT INTO step(task_id, position, text, norm, kind, script) VALUES (?,?,?,?,?,?)",
            [(task_id, i, s.text, normalize(s.text), s.kind, s.script)
             for i, s in enumerate(task.steps)])
        return task_id

    def add_help(self, source_id: int, entry: HelpRecord) -> int:
        cur = self._db.execute(
            "INSERT INTO help(source_id, desire, desire_norm, task, task_norm, relation, line) "
            "VALUES (?,?,?,?,?,?,?)",
            (source_id, entry.desire, normalize(entry.desire), entry.task,
             normalize(entry.task), entry.relation, entry.line))
        return int(cur.lastrowid)

    # -- reading -------------------------------------------------------------------------

    def find_tasks(self, text: str) -> list[StoredTask]:
        """Decompositions of the task ``text``: exact title matches, then normalised ones."""
        return [self._task(row) for row in self._exact_else_normalised(
            _TASK_SELECT, "t.title", "t.norm", "t.id", text)]

    def find_help(self, desire: str) -> list[StoredHelp]:
        """Help entries for ``desire``: exact matches, then normalised ones."""
        return [StoredHelp(*row) for row in self._exact_else_normalised(
            _HELP_SELECT, "h.desire", "h.desire_norm", "h.id", desire)]

    def _exact_else_normalised(self, select: str, exact: str, norm: str, order: str,
                               text: str) -> list[tuple]:
        rows = self._db.execute(f"{select} WHERE {exact} = ? ORDER BY {order}",
                                (text,)).fetchall()
        seen = {row[0] for row in rows}
        return rows + [row for row in self._db.execute(
            f"{select} WHERE {norm} = ? ORDER BY {order}", (normalize(text),)).fetchall()
            if row[0] not in seen]

    def help_for_task(self, task: str) -> list[StoredHelp]:
        """Help entries whose task is ``task`` (normalised): which desires it meets."""
        rows = self._db.execute(_HELP_SELECT + " WHERE h.task_norm = ? ORDER BY h.id",
                                (normalize(task),)).fetchall()
        return [StoredHelp(*row) for row in rows]

    def task_titles(self) -> list[str]:
        """Every distinct task title (by normalised text), in import order."""
        return [row[0] for row in self._db.execute(
            "SELECT title FROM task GROUP BY norm ORDER BY min(id)")]

    def task_sources(self) -> list[tuple[str, str]]:
        """Each distinct (task title, source as ``format:path``)."""
        return self._db.execute(
            "SELECT DISTINCT t.title, s.format || ':' || s.path FROM task t"
            " JOIN source s ON s.id = t.source_id").fetchall()

    def desires(self) -> list[str]:
        """Every distinct desire of the help entries (by normalised text), in import order."""
        return [row[0] for row in self._db.execute(
            "SELECT desire FROM help GROUP BY desire_norm ORDER BY min(id)")]

    def help_tasks(self) -> list[str]:
        """Every distinct task of the help entries (by normalised text), in import order."""
        return [row[0] for row in self._db.execute(
            "SELECT task FROM help GROUP BY task_norm ORDER BY min(id)")]

    def all_tasks(self) -> Iterator[StoredTask]:
        """Every decomposition, in import order."""
        for row in self._db.execute(_TASK_SELECT + " ORDER BY t.id").fetchall():
            yield self._task(row)

    def revision(self) -> tuple[int, int, int]:
        """Changes whenever the content changes: (last source id, tasks, help entries).
        Counted again only after a write to the file, by this connection (its
        total_changes) or another (SQLite's data_version): a planner asks before every
        instruction, and counting two tables of thousands of rows each time is waste."""
        q = self._db.execute
        written = (q("PRAGMA data_version").fetchone()[0], self._db.total_changes)
        if self._counted is not None and self._counted[0] == written:
            return self._counted[1]
        counts = (q("SELECT coalesce(max(id), 0) FROM source").fetchone()[0],
                  q("SELECT count(*) FROM task").fetchone()[0],
                  q("SELECT count(*) FROM help").fetchone()[0])
        self._counted = (written, counts)
        return counts

    # -- the index of parsed texts --------------------------------------------------------

    def stored_parses(self, fingerprint: str, texts: Sequence[str]) -> dict[str, str]:
        """The stored parses (JSON, see ``frameplan.types.parsed_to_json``) of ``texts``
        under a parser ``fingerprint``."""
        out: dict[str, str] = {}
        for text, blob in self._parse_rows("text, parse", fingerprint, texts):
            try:
                out[text] = zlib.decompress(blob).decode("utf-8")
            except (zlib.error, TypeError, UnicodeDecodeError):
                continue  # not written by save_parses: as if not stored
        return out

    def unparsed(self, fingerprint: str, texts: Sequence[str]) -> list[str]:
        """The ``texts`` (in order, once each) with no stored parse under ``fingerprint``."""
        known = {t for (t,) in self._parse_rows("text", fingerprint, texts)}
        return [t for t in dict.fromkeys(texts) if t not in known]

    def _parse_rows(self, columns: str, fingerprint: str, texts: Sequence[str]):
        """Rows of the parse index for ``texts``, 500 texts to a query."""
        todo = list(dict.fromkeys(texts))
        for i in range(0, len(todo), 500):
            chunk = todo[i:i + 500]
            marks = ",".join("?" * len(chunk))
            yield from self._db.execute(
                f"SELECT {columns} FROM parse WHERE fingerprint = ? AND text IN ({marks})",
                (fingerprint, *chunk))

    def save_parses(self, fingerprint: str, items: Iterable[tuple[str, str]]) -> None:
        """Remember (text, parse JSON) pairs under ``fingerprint``. Parses of any other
        fingerprint are dropped: one parser's index is kept. E307 when the store cannot be
        written (read-only, or locked by another process past SQLite's timeout)."""
        try:
            with self.transaction():
                if fingerprint not in self._pruned:
                    self._db.execute("DELETE FROM parse WHERE fingerprint != ?", (fingerprint,))
                    self._pruned.add(fingerprint)
                self._db.executemany("INSERT OR REPLACE INTO parse VALUES (?, ?, ?)", (
                    (fingerprint, t, zlib.compress(p.encode("utf-8"))) for t, p in items))
        except sqlite3.Error as exc:
            raise error(KnowledgeError, "E307", path=self.path, reason=exc) from exc

    def parse_count(self, fingerprint: str) -> int:
        return self._db.execute("SELECT count(*) FROM parse WHERE fingerprint = ?",
                                (fingerprint,)).fetchone()[0]

    def _task(self, row: tuple) -> StoredTask:
        task_id, title, source, description, ext_id, line = row
        steps = tuple(StoredStep(*s) for s in self._db.execute(
            "SELECT position, text, kind, script FROM step WHERE task_id=? ORDER BY position",
            (task_id,)))
        return StoredTask(task_id, title, steps, source, description, ext_id, line)

    def sources(self) -> tuple[SourceInfo, ...]:
        rows = self._db.execute(
            "SELECT s.id, s.format, s.path, s.sha256, s.licence, s.imported_at, s.records_read,"
            " s.duplicates,"
            " (SELECT count(*) FROM task t WHERE t.source_id = s.id),"
            " (SELECT count(*) FROM help h WHERE h.source_id = s.id)"
            " FROM source s ORDER BY s.id").fetchall()
        return tuple(SourceInfo(*row) for row in rows)

    def source_counts(self, source_id: int) -> dict[str, int]:
        q = self._db.execute
        return {
            "tasks": q("SELECT count(*) FROM task WHERE source_id=?", (source_id,)).fetchone()[0],
            "titles": q("SELECT count(DISTINCT lower(title)) FROM task WHERE source_id=?",
                        (source_id,)).fetchone()[0],
            "steps": q("SELECT count(*) FROM step JOIN task ON task.id = step.task_id"
                       " WHERE source_id=?", (source_id,)).fetchone()[0],
            "help": q("SELECT count(*) FROM help WHERE source_id=?", (source_id,)).fetchone()[0],
            **{f"help:{rel}": n for rel, n in q(
                "SELECT relation, count(*) FROM help WHERE source_id=? GROUP BY relation",
                (source_id,))},
        }

    def stats(self) -> StoreStats:
        q = self._db.execute
        return StoreStats(
            path=str(self.path),
            tasks=q("SELECT count(*) FROM task").fetchone()[0],
            titles=q("SELECT count(DISTINCT lower(title)) FROM task").fetchone()[0],
            steps=q("SELECT count(*) FROM step").fetchone()[0],
            help=q("SELECT count(*) FROM help").fetchone()[0],
            desires=q("SELECT count(DISTINCT desire_norm) FROM help").fetchone()[0],
            sources=self.sources(),
            help_by_relation=dict(q("SELECT relation, count(*) FROM help GROUP BY relation"
                                    " ORDER BY relation").fetchall()),
        )


_TASK_SELECT = ("SELECT t.id, t.title, s.format || ':' || s.path, t.description, t.ext_id, t.line"
                " FROM task t JOIN source s ON s.id = t.source_id")
_HELP_SELECT = ("SELECT h.id, h.desire, h.task, h.relation, s.format || ':' || s.path, h.line"
                " FROM help h JOIN source s ON s.id = h.source_id")
