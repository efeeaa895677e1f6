"""The curated household knowledge base: it imports, is large enough, has no repeats, and its
steps are instructions the parser maps onto frames that Re-FrameNet defines."""

from __future__ import annotations

from collections import Counter
from importlib import resources
from pathlib import Path

import pytest

from frameplan import api
from frameplan.knowledge.importers import import_file
from frameplan.knowledge.importers.omics import read_omics
from frameplan.knowledge.text import normalize

KB = Path(str(resources.files("frameplan.knowledge.data").joinpath("kb")))
TASKS = KB / "household_tasks.tsv"
HELP = KB / "household_help.tsv"


@pytest.fixture(scope="module")
def tasks():
    return list(read_omics(TASKS, table="tasks"))


@pytest.fixture(scope="module")
def helps():
    return list(read_omics(HELP, table="help"))


def test_files_import_into_the_store(store):
    tasks = import_file(store, TASKS, "omics", table="tasks")
    helps = import_file(store, HELP, "omics", table="help")
    assert tasks.tasks >= 300 and tasks.duplicates == 0
    assert helps.help >= 150 and helps.duplicates == 0
    shown = store.find_tasks("Bring me a glass of water.")
    assert [s.text for s in shown[0].steps][:2] == ["get a clean glass", "go to the sink"]
    assert {h.task for h in store.find_help("I am thirsty")} >= {"serve a drink",
                                                                  "bring me a glass of water"}


def test_counts_and_no_duplicates(tasks, helps):
    titles = Counter(normalize(t.title) for t in tasks)
    assert len(titles) >= 300
    assert [t for t, n in titles.items() if n > 1] == []
    desires = {normalize(h.desire) for h in helps}
    assert len(desires) >= 100
    pairs = Counter((normalize(h.desire), normalize(h.task)) for h in helps)
    assert [p for p, n in pairs.items() if n > 1] == []
    several = Counter(normalize(h.desire) for h in helps)
    assert sum(1 for n in several.values() if n > 1) >= 15  # desires met by several tasks


def test_hierarchy_and_help_tasks_name_tasks(tasks, helps):
    titles = {normalize(t.title) for t in tasks}
    named = {normalize(s.text) for t in tasks for s in t.steps} & titles
    assert len(named) >= 50  # steps that are tasks of their own
    for t in tasks:  # no task lists itself as a step
        assert normalize(t.title) not in {normalize(s.text) for s in t.steps}, t.title
    missing = [h.task for h in helps if normalize(h.task) not in titles]
    assert len(missing) <= len(helps) // 20, missing


def test_covers_the_household_areas(tasks, helps):
    text = " ".join(normalize(t.title) for t in tasks)
    for word in ("dishes", "drink", "breakfast", "floor", "laundry", "toys", "window", "light",
                 "door", "medicine", "guests", "plants", "dog", "cat", "tv"):
        assert word in text, word
    desires = " ".join(normalize(h.desire) for h in helps)
    for word in ("thirsty", "hungry", "cold", "hot", "tired", "bored", "head", "wet"):
        assert word in desires, word


def test_steps_parse_to_defined_frames(tasks):
    """A deterministic sample of tasks, parsed as flows: nearly every step that is not itself
    a task gets a frame that Re-FrameNet defines, and later steps' pronouns are resolved."""
    parser = api.load_semantic_parser()
    library = api.load_library()
    titles = {normalize(t.title) for t in tasks}
    sample = tasks[::8]
    steps = defined = pronouns = 0
    for task in sample:
        texts = [s.text for s in task.steps]
        parsed = parser.parse_flow(texts)
        for i, text in enumerate(texts):
            if normalize(text) in titles:
                continue
            steps += 1
            frames = [f for f in parsed.frames if f.item == i]
            if frames and frames[0].frame in library.by_frame:
                defined += 1
            pronouns += sum(1 for f in frames for e in f.elements if e.refers_to is not None)
    assert steps >= 150
    assert defined >= 0.97 * steps
    assert pronouns >= 20


def test_a_store_built_by_an_install_elsewhere_knows_the_shipped_kb_again(tmp_path):
    # the user's store outlives an install: the shipped files keep their content and
    # change their path, and shipped knowledge is tried first only when it is known
    from frameplan.knowledge.kb import ensure_shipped, is_shipped, shipped_files
    from frameplan.knowledge.store import KnowledgeStore

    elsewhere = tmp_path / "old-install"
    elsewhere.mkdir()
    for path, _ in shipped_files():
        (elsewhere / path.name).write_bytes(path.read_bytes())
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        ensure_shipped(store, elsewhere)
        before = store.stats().tasks
        assert not any(is_shipped(source) for _, source in store.task_sources())
        reports = ensure_shipped(store)
        assert all(r.unchanged for r in reports)  # nothing read again
        assert store.stats().tasks == before
        assert all(is_shipped(source) for _, source in store.task_sources())
