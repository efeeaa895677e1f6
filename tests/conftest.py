"""Shared fixtures: real FrameNet, WordNet, spaCy and SQLite; nothing is mocked.

The tests need FrameNet 1.7 and WordNet in an NLTK data directory (found as frameplan finds
them: FRAMEPLAN_DATA, NLTK_DATA, NLTK's paths, or ../shared/data beside the checkout). A
missing corpus fails the tests with frameplan's own message, it does not skip them.
"""

from __future__ import annotations

import sqlite3
from pathlib import Path

import pytest

from frameplan.knowledge.lexicon import load_lexicon
from frameplan.knowledge.resources import knowledge_dir
from frameplan.knowledge.store import KnowledgeStore
from frameplan.knowledge.wordnet import load_wordnet


@pytest.fixture(autouse=True)
def _isolated_user_files(tmp_path_factory, monkeypatch):
    """Keep tests away from the user's knowledge store (the lexicon cache is shared: it is
    keyed by the FrameNet copy, so sharing it is safe and saves a rebuild per run)."""
    home = tmp_path_factory.mktemp("frameplan-home")
    monkeypatch.setenv("FRAMEPLAN_HOME", str(home))
    monkeypatch.delenv("FRAMEPLAN_DB", raising=False)


@pytest.fixture(scope="session")
def lexicon():
    lex, _ = load_lexicon()
    return lex


@pytest.fixture(scope="session")
def wordnet():
    wn, _ = load_wordnet()
    return wn


@pytest.fixture(scope="session")
def parser():
    """The semantic parser (spaCy, the frame identifier, role rules), loaded once."""
    from frameplan import api

    return api.load_semantic_parser()


@pytest.fixture(scope="session")
def library(lexicon):
    """The shipped Re-FrameNet definitions."""
    from frameplan.knowledge.reframenet import load_reframenet

    return load_reframenet(lexicon)


@pytest.fixture(scope="session")
def kejia():
    from frameplan.knowledge.action_model import load_action_model

    return load_action_model("kejia")


@pytest.fixture(scope="session")
def extended():
    from frameplan.knowledge.action_model import load_action_model

    return load_action_model("extended")


@pytest.fixture(scope="session")
def shared_knowledge() -> Path:
    directory = knowledge_dir()
    if directory is None:
        pytest.fail("the open knowledge files (../shared/data/knowledge or "
                    "FRAMEPLAN_KNOWLEDGE) are needed by these tests")
    return directory


@pytest.fixture
def store(tmp_path):
    with KnowledgeStore(tmp_path / "kb.sqlite") as s:
        yield s


def dump(path: Path) -> list[str]:
    """Every row of a store as SQL text: equal dumps mean nothing changed."""
    con = sqlite3.connect(path)
    try:
        return list(con.iterdump())
    finally:
        con.close()
