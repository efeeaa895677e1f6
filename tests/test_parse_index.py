"""The knowledge store's index of parsed texts: what one planner parsed, the next reads."""

from __future__ import annotations

import sqlite3

from frameplan import api
from frameplan.knowledge.store import KnowledgeStore
from frameplan.types import parsed_from_json, parsed_to_json


def test_a_parse_survives_its_json(parser):
    parsed = parser.parse_flow(["go to the kitchen and take the coke", "bring it to me"])
    again = parsed_from_json(parsed_to_json(parsed))
    assert again == parsed
    assert any(e.rule == "pronoun" and e.refers_to is not None
               for f in again.frames for e in f.elements)


def test_parse_flows_gives_the_parses_of_parse_flow(parser):
    flows = [("open the fridge", "take the milk"), ("clean up toys",), ("I am thirsty",)]
    got = parser.parse_flows(flows)
    assert got[0] == parser.parse_flow(list(flows[0]))
    assert got[1] == parser.parse("clean up toys")
    assert got[2] == parser.parse("I am thirsty")


def test_a_new_planner_reads_the_parses_of_the_last_one(parser, tmp_path):
    """ "I have a headache" makes the planner parse help tasks, titles and steps of the
    shipped knowledge; a second planner on the same store parses none of them and plans
    the same actions."""
    db = tmp_path / "kb.sqlite"
    with KnowledgeStore(db) as store:
        first = api.load_planner("headache", "kejia", store=store, parser=parser,
                                 open_knowledge=False)
        plan = first.plan("I have a headache")
        stored = store.parse_count(parser.fingerprint)
        assert plan.ok and stored > 10
    calls = []
    original = parser.parse_flows

    def counting(flows, *args, **kwargs):
        calls.extend(flows)
        return original(flows, *args, **kwargs)

    with KnowledgeStore(db) as store:
        second = api.load_planner("headache", "kejia", store=store, parser=parser,
                                  open_knowledge=False)
        parser.parse_flows = counting  # an instance attribute: the parser stays real
        try:
            again = second.plan("I have a headache")
        finally:
            del parser.parse_flows
        assert calls == []  # every store text came from the index
        assert [str(a) for a in again.actions] == [str(a) for a in plan.actions]
        assert store.parse_count(parser.fingerprint) == stored


def test_parses_of_another_parser_are_not_used_and_a_bad_entry_is_parsed_again(
        parser, tmp_path):
    db = tmp_path / "kb.sqlite"
    with KnowledgeStore(db) as store:
        store.save_parses("another parser", [("x", "{}")])
        first = api.load_planner("toys", "kejia", store=store, parser=parser,
                                 open_knowledge=False)
        plan = first.plan("clean up toys")
        assert store.parse_count("another parser") == 0  # one parser's index is kept
        keys = [k for (k,) in store._db.execute("SELECT text FROM parse")]
        assert keys and plan.ok
        store.save_parses(parser.fingerprint, [(k, "not a parse") for k in keys])
        second = api.load_planner("toys", "kejia", store=store, parser=parser,
                                  open_knowledge=False)
        again = second.plan("clean up toys")
        assert [str(a) for a in again.actions] == [str(a) for a in plan.actions]
        repaired = store.stored_parses(parser.fingerprint, keys)
        flows = [k for k in keys if "\x1f" in k]  # the steps the plan read: parsed again
        assert flows and all(parsed_from_json(repaired[k]).texts for k in flows)
        # the titles are indexed with the store; a bad one is parsed again when searched
        assert set(store.unparsed(parser.fingerprint, store.task_titles())) == set()


def test_a_read_only_store_plans_without_the_index(parser, tmp_path):
    db = tmp_path / "kb.sqlite"
    with KnowledgeStore(db) as store:
        api.load_planner("toys", "kejia", store=store, parser=parser, open_knowledge=False)
        titles = store.parse_count(parser.fingerprint)  # parsed as the planner loaded
    assert titles > 300
    with KnowledgeStore(db) as store:
        store._db.close()  # reopen the same file read-only, as a shared deployment might
        store._db = sqlite3.connect(f"file:{db}?mode=ro", uri=True, isolation_level=None)
        planner = api.load_planner("toys", "kejia", store=store, parser=parser,
                                   open_knowledge=False)
        plan = planner.plan("clean up toys")
        assert plan.ok and len(plan.actions) == 19
        assert store.parse_count(parser.fingerprint) == titles  # nothing more written


def test_cli_kb_index(tmp_path, capsys):
    from frameplan.cli import main

    db = tmp_path / "kb.sqlite"
    with KnowledgeStore(db) as store:
        from frameplan.knowledge.kb import ensure_shipped

        ensure_shipped(store)
        titles = len(store.task_titles())
    assert main(["--db", str(db), "kb", "index"]) == 0
    out = capsys.readouterr().out
    # the titles went in as the planner loaded; the rest now
    assert f"texts parsed now, {titles:,} already indexed" in out
    assert main(["--db", str(db), "kb", "index"]) == 0
    out = capsys.readouterr().out
    assert ": 0 texts parsed now" in out
    indexed = int(out.split("parsed now, ")[1].split(" already")[0].replace(",", ""))
    assert indexed > titles  # titles, and the desires, help tasks and steps of the KB


def test_a_new_store_has_its_titles_parsed_when_the_planner_loads(parser, tmp_path):
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        titles_before = store.task_titles()
        assert titles_before == []  # the shipped KB goes in with the planner
        planner = api.load_planner("toys", "kejia", store=store, parser=parser,
                                   open_knowledge=False)
        titles = store.task_titles()
        assert len(titles) > 300 and store.unparsed(parser.fingerprint, titles) == []
        plan = planner.plan("clean up toys")
        assert plan.ok
