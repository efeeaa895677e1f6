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
