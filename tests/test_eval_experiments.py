"""Test 1 and Test 2 analogues on real records: a few tasks and desires through the real
global planner, the rounds ordered as the paper's, and the household subset rule."""

from __future__ import annotations

import json

import pytest

from frameplan import api
from frameplan.eval import desires as ds
from frameplan.eval import tasks as ts
from frameplan.eval.virtualhome import split_of


@pytest.fixture(scope="module")
def parser():
    return api.load_semantic_parser()


@pytest.fixture(scope="module")
def library():
    return api.load_library()


@pytest.fixture(scope="module")
def household():
    return api.resolve_world("household")


def test_household_subset_rule(parser, library):
    ok = ds.household_pair
    assert ok("watch tv", parser, library) == ds.Verdict(True, "household",
                                                         "Perception_active")
    assert ok("clean house", parser, library).household
    assert not ok("find information", parser, library).household  # not a household thing
    assert ok("kill someone", parser, library).reason == "frame marked unsupported"
    assert ok("play tennis", parser, library).reason == "frame without a Re-FrameNet definition"


def test_household_subset_counts(shared_knowledge, parser, library):
    pairs = ds.conceptnet_pairs(shared_knowledge)
    assert len(pairs) == 990
    kept, reasons = ds.household_subset(pairs, parser, library)
    assert sum(reasons.values()) == 990 and reasons["household"] == len(kept)
    assert 150 <= len(kept) <= 400
    assert {p.relation for p in kept} == {"CausesDesire"}


def test_virtualhome_tasks_in_four_rounds(shared_knowledge, parser, library, household):
    results = ts.evaluate_tasks(shared_knowledge, parser, library, household,
                                sets=["virtualhome"], splits=["dev"], limit=12,
                                wording="articles")
    rounds = results["sets"]["virtualhome"]["dev"]["rounds"]
    assert list(rounds) == ["AM", "FN", "SMR_0", "SMR_1"]
    planned = [rounds[r]["tasksteps_plus"] for r in rounds]
    assert planned == sorted(planned)  # each round adds knowledge
    assert rounds["SMR_1"]["tasksteps_plus"] >= 4
    assert all(r["tasksteps"] <= r["tasksteps_plus"] <= r["n"] == 12 for r in rounds.values())
    failed = 12 - rounds["SMR_1"]["tasksteps_plus"]
    assert sum(rounds["SMR_1"]["failures"].values()) == failed
    outcomes = ts.outcome_dicts(results)
    assert len(outcomes) == 48
    curve = results["sets"]["virtualhome"]["dev"]["curve"]
    assert curve[-1]["planned"] == rounds["SMR_1"]["tasksteps_plus"]
    assert [p["planned"] for p in curve] == sorted(p["planned"] for p in curve)
    checked = [o for o in outcomes if o["verified"] is not None]
    assert all(o["planned"] for o in checked)
    assert "| Tasksteps+ |" in ts.tasks_markdown(results, "dev")


def test_desires_in_two_rounds(shared_knowledge, parser, library, household):
    results = ds.evaluate_desires(shared_knowledge, parser, library, household,
                                  sets=["curated"], rounds=["AM", "SMR_1"], splits=["test"],
                                  limit=6)
    rows = results["sets"]["curated"]["test"]["rounds"]
    assert rows["AM"]["help_tasksteps"] <= rows["SMR_1"]["help_tasksteps"]
    assert rows["SMR_1"]["help_tasksteps"] >= 4
    assert rows["SMR_1"]["help"] <= rows["SMR_1"]["help_tasksteps"]
    assert all(split_of(o["desire"]) == "test" for o in ts.outcome_dicts(results))
    assert "| Help+Tasksteps |" in ds.desires_markdown(results)


def test_eval_commands_write_json_png_and_markdown(tmp_path, capsys):
    from frameplan.cli import main

    out = tmp_path / "tasks.json"
    md = tmp_path / "results.md"
    assert main(["eval", "tasks", "--set", "virtualhome", "--round", "SMR_1", "--split", "dev",
                 "--limit", "3", "--wording", "articles", "--json", str(out), "--png",
                 str(tmp_path / "curve.png"), "--markdown", str(md)]) == 0
    results = json.loads(out.read_text())
    assert len(ts.outcome_dicts(results)) == 3
    assert (tmp_path / "curve.png").stat().st_size > 1000
    assert "<!-- tasks-articles:begin -->" in md.read_text()
    assert "| Tasksteps+ |" in capsys.readouterr().out
    assert main(["eval", "desires", "--set", "curated", "--round", "SMR_1", "--split", "dev",
                 "--limit", "2", "--json", str(tmp_path / "d.json")]) == 0
    assert "| Help+Tasksteps |" in capsys.readouterr().out


def test_unknown_set_is_a_typed_error(capsys):
    from frameplan.cli import main

    assert main(["eval", "tasks", "--set", "omics"]) == 2
    assert "unknown set 'omics'; sets are virtualhome, conceptnet" in capsys.readouterr().err
