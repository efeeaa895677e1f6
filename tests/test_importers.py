import json

import pytest

from frameplan.errors import ImportFormatError, KnowledgeError, UnknownNameError
from frameplan.knowledge.importers import import_directory, import_file
from frameplan.knowledge.importers.virtualhome import parse_script, render
from tests.conftest import dump

TASKS_TSV = (
    "# household tasks\n"
    "serve a drink\tget a glass\tget a bottle\tfill glass from bottle\tgive glass to person\n"
    "clean up toys\tpick up toys from floor\tput toys in the toybox\n"
    "\n"
    "make coffee\tput hot water in a cup\tpour the coffee\t\n"
)
HELP_TSV = "feel thirsty\tserve a drink\nhave a headache\tgive them an aspirin\n"


def write(path, text):
    path.write_text(text, encoding="utf-8")
    return path


def test_omics_tasks_and_help(store, tmp_path):
    report = import_file(store, write(tmp_path / "tasks.tsv", TASKS_TSV), "omics")
    assert report.tasks == 3 and report.counts["steps"] == 8
    [task] = store.find_tasks("clean up toys")
    assert [s.text for s in task.steps] == ["pick up toys from floor", "put toys in the toybox"]
    assert task.line == 3
    help_report = import_file(store, write(tmp_path / "help.tsv", HELP_TSV), "omics",
                              table="help")
    assert help_report.help == 2
    assert [h.task for h in store.find_help("have a headache")] == ["give them an aspirin"]


def test_lookup_by_normalised_text(store, tmp_path):
    import_file(store, write(tmp_path / "tasks.tsv", TASKS_TSV), "omics")
    assert store.find_tasks("Serve the drink.")[0].title == "serve a drink"
    assert store.find_tasks("serve a drink")[0].title == "serve a drink"
    assert store.find_tasks("serve a meal") == []


@pytest.mark.parametrize("bad, reason", [
    ("only-a-task-no-tab\n", "found 1 field"),
    ("task\t\tstep two\n", "field 2 is empty"),
])
def test_malformed_line_names_the_line_and_changes_nothing(store, tmp_path, bad, reason):
    import_file(store, write(tmp_path / "good.tsv", TASKS_TSV), "omics")
    before = dump(store.path)
    bad_file = write(tmp_path / "bad.tsv", "wash dishes\tfill sink\tscrub plates\n" * 3 + bad)
    with pytest.raises(ImportFormatError) as exc:
        import_file(store, bad_file, "omics")
    assert exc.value.line == 4
    assert f"{bad_file}:4:" in str(exc.value) and reason in str(exc.value)
    assert dump(store.path) == before


def test_invalid_utf8_and_json_name_the_line(store, tmp_path):
    bad = tmp_path / "bad.tsv"
    bad.write_bytes(b"ok\tstep\nbad \xff byte\tstep\n")
    with pytest.raises(ImportFormatError, match=r"bad.tsv:2: not valid UTF-8"):
        import_file(store, bad, "omics")
    jl = write(tmp_path / "lp.jsonl", json.dumps({"task": "a", "steps": ["b"]}) + "\n{oops\n")
    with pytest.raises(ImportFormatError, match=r"lp.jsonl:2: invalid JSON"):
        import_file(store, jl, "language-planner")
    vh = write(tmp_path / "vh.jsonl", json.dumps({"title": "t", "steps": ["walk kitchen"]}))
    with pytest.raises(ImportFormatError, match="not a VirtualHome script step"):
        import_file(store, vh, "virtualhome")
    assert store.stats().tasks == 0 and store.stats().sources == ()


def test_unknown_format_and_table_are_refused(store, tmp_path):
    path = write(tmp_path / "tasks.tsv", TASKS_TSV)
    with pytest.raises(UnknownNameError) as exc:
        import_file(store, path, "omcis")
    assert "E301" in str(exc.value) and "omics, virtualhome" in str(exc.value)
    with pytest.raises(UnknownNameError, match="E305"):
        import_file(store, path, "omics", table="steps")
    with pytest.raises(KnowledgeError, match="no such file"):
        import_file(store, tmp_path / "missing.tsv", "omics")


def test_reimport_is_idempotent_and_a_changed_file_replaces(store, tmp_path):
    path = write(tmp_path / "tasks.tsv", TASKS_TSV)
    import_file(store, path, "omics")
    before = dump(store.path)
    again = import_file(store, path, "omics")
    assert again.unchanged and again.tasks == 3
    assert dump(store.path) == before
    write(path, TASKS_TSV + "water plants\tfill the watering can\twater the plants\n")
    changed = import_file(store, path, "omics")
    assert changed.replaced and changed.tasks == 4
    assert store.stats().tasks == 4 and len(store.sources()) == 1


def test_conceptnet_orders_prerequisites_first_subevents_last(store, tmp_path):
    rows = [
        ("relation", "head", "tail", "split"),
        ("HasSubevent", "cook dinner", "stir the pot", "train"),
        ("HasLastSubevent", "cook dinner", "serve food", "train"),
        ("HasPrerequisite", "cook dinner", "buy food", "train"),
        ("HasFirstSubevent", "cook dinner", "turn on stove", "train"),
        ("HasSubevent", "cook dinner", "serve food", "train"),
        ("CausesDesire", "be thirsty", "drink water", "train"),
        ("MotivatedByGoal", "open fridge", "be hungry", "test"),
        ("AtLocation", "beer", "fridge", "train"),
    ]
    path = write(tmp_path / "cn.tsv", "".join("\t".join(r) + "\n" for r in rows))
    report = import_file(store, path, "conceptnet")
    [task] = store.find_tasks("cook dinner")
    assert [(s.text, s.kind) for s in task.steps] == [
        ("buy food", "prerequisite"), ("turn on stove", "first"), ("stir the pot", "step"),
        ("serve food", "last")]
    assert [h.task for h in store.find_help("be thirsty")] == ["drink water"]
    assert [h.task for h in store.find_help("be hungry")] == ["open fridge"]
    assert report.counts["help:CausesDesire"] == 1 and report.counts["help:MotivatedByGoal"] == 1


def test_virtualhome_script_rendering():
    assert parse_script("[PutBack] <plate> (1) <kitchen_table> (1)") == (
        "PutBack", ["plate", "kitchen_table"])
    assert render("PUTBACK", ["plate", "kitchen_table"]) == "put plate on kitchen table"
    assert render("WALK", ["home_office"]) == "walk to home office"
    assert render("STANDUP", []) == "stand up"
    assert render("FROBNICATE", ["thing"]) == "frobnicate thing"
    assert parse_script("walk to kitchen") is None
    # an object is said without its category ("walk to clothes shirt" went to the clothes)
    assert render("PUTBACK", ["clothes_shirt", "bed"]) == "put shirt on bed"
    assert render("PUTBACK", ["food_vegetable", "food_bread"]) == "put vegetable on bread"
    assert render("WALK", ["food_food"]) == "walk to food"
    assert render("WASH", ["hands_both"]) == "wash hands"
    assert render("SWITCHON", ["coffe_maker"]) == "switch on coffee maker"


def test_a_file_is_imported_again_when_its_rendering_changes(store, tmp_path, monkeypatch):
    from dataclasses import replace

    from frameplan.knowledge import importers

    vh = write(tmp_path / "vh.jsonl", json.dumps(
        {"title": "Put away", "steps": ["[PutBack] <clothes_shirt> (1) <bed> (1)"]}) + "\n")
    assert not import_file(store, vh, "virtualhome").unchanged
    assert import_file(store, vh, "virtualhome").unchanged
    # other templates (a new frameplan): the same file's steps read differently
    changed = replace(importers.IMPORTERS["virtualhome"], revision=lambda: "other templates")
    monkeypatch.setitem(importers.IMPORTERS, "virtualhome", changed)
    report = import_file(store, vh, "virtualhome")
    assert not report.unchanged and report.replaced and report.tasks == 1
    [task] = store.find_tasks("Put away")
    assert [s.text for s in task.steps] == ["put shirt on bed"]


def test_importing_the_shared_knowledge(store, shared_knowledge):
    reports = {r.format: r for r in import_directory(store, shared_knowledge)}
    vh, lp, cn = reports["virtualhome"], reports["language-planner"], reports["conceptnet"]
    assert (vh.tasks, vh.counts["titles"]) == (2807, 575)
    assert (lp.read, lp.tasks, lp.counts["titles"]) == (5088, 1121, 204)
    assert cn.counts["help:CausesDesire"] == 990
    assert cn.counts["help:MotivatedByGoal"] == 3009
    assert cn.tasks == 2433
    [watch] = [t for t in store.find_tasks("Watch TV")
               if (t.ext_id or "").endswith("file1057_1.txt")]
    assert watch.steps[0].text == "walk to living room"
    assert watch.steps[0].script == "[Walk] <living_room> (1)"
    before = dump(store.path)
    assert all(r.unchanged for r in import_directory(store, shared_knowledge))
    assert dump(store.path) == before
