import sqlite3

import pytest

from frameplan.errors import KnowledgeError
from frameplan.knowledge.store import KnowledgeStore
from frameplan.knowledge.text import normalize


def test_normalize():
    assert normalize("Serve a drink.") == "serve drink"
    assert normalize("  Put_the  toys IN the toybox! ") == "put toys in toybox"
    assert normalize("Please, get some water") == "get water"
    assert normalize("don't") == "don't"


def test_lookups_use_indexes(store):
    plans = [row[3] for q in (
        "SELECT * FROM task WHERE norm = 'x'", "SELECT * FROM task WHERE title = 'x'",
        "SELECT * FROM help WHERE desire_norm = 'x'", "SELECT * FROM step WHERE norm = 'x'")
        for row in store._db.execute("EXPLAIN QUERY PLAN " + q)]
    assert all("USING INDEX" in p or "USING COVERING INDEX" in p for p in plans), plans


def test_foreign_database_is_refused(tmp_path):
    path = tmp_path / "other.sqlite"
    con = sqlite3.connect(path)
    con.execute("CREATE TABLE customers (id INTEGER)")
    con.commit()
    con.close()
    with pytest.raises(KnowledgeError, match="E304"):
        KnowledgeStore(path)


def test_not_a_database_is_refused(tmp_path):
    path = tmp_path / "junk.sqlite"
    path.write_bytes(b"this is not sqlite" * 100)
    with pytest.raises(KnowledgeError, match="E304"):
        KnowledgeStore(path)


def test_revision_sees_writes_by_this_and_by_another_connection(tmp_path):
    """A planner re-indexes when the revision changes; it is recounted only after a write,
    so a write by another process (``frameplan kb import`` beside a server) must show."""
    from frameplan.knowledge.records import HelpRecord, StepRecord, TaskRecord

    path = tmp_path / "kb.sqlite"
    with KnowledgeStore(path) as mine, KnowledgeStore(path) as other:
        first = mine.revision()
        assert mine.revision() == first  # nothing written: the same
        src = other.add_source("tsv", "b.tsv", "0" * 64, "CC BY 4.0")
        other.add_task(src, TaskRecord("water the plants", (StepRecord("fill the jug"),), 1))
        after_other = mine.revision()
        assert after_other != first and after_other[1] == first[1] + 1
        src = mine.add_source("tsv", "a.tsv", "1" * 64, "CC BY 4.0")
        mine.add_help(src, HelpRecord("I am thirsty", "bring me water", 1))
        assert mine.revision()[2] == after_other[2] + 1
