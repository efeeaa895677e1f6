"""Every planned step says where it came from, and every failure names what is missing:
real parses, the shipped KB in SQLite, Re-FrameNet, clingo, the shipped worlds and robots."""

import json
from importlib import resources
from pathlib import Path

import pytest

from frameplan import api
from frameplan.cli import main
from frameplan.knowledge.store import KnowledgeStore

DATA = Path(str(resources.files("frameplan.knowledge.data").joinpath("kb"))).parent


@pytest.fixture(scope="module")
def planner(parser, tmp_path_factory):
    with KnowledgeStore(tmp_path_factory.mktemp("kb") / "kb.sqlite") as store:
        yield api.load_planner("home", store=store, parser=parser, open_knowledge=False)


def line_of(path: Path, number: int) -> str:
    return path.read_text(encoding="utf-8").splitlines()[number - 1]


def test_a_desire_names_its_help_entry_the_task_standing_in_and_the_bound_roles(planner):
    plan = planner.plan("I have a headache", api.resolve_world("headache"))
    assert plan.ok and plan.kind == "desire"
    take, bring = plan.steps
    help_entry, task = take.via
    assert (help_entry.kind, help_entry.file, help_entry.desire, help_entry.task) == (
        "help", "paper_help.tsv", "have a headache", "give them an aspirin")
    assert line_of(DATA / "kb" / "paper_help.tsv", help_entry.line) == \
        "have a headache\tgive them an aspirin"
    assert help_entry.tried == (("with pain medication", "parse"),)  # the first entry failed
    assert (task.kind, task.task, task.step, task.stands_for, task.match) == (
        "task", "give someone an object", 1, "give them an aspirin", "equivalent frame")
    assert line_of(DATA / "kb" / "paper_tasks.tsv", task.line).startswith(
        "give someone an object\t")
    assert bring.via[1].step == 2 and bring.via[1].step_text == "bring it to the person"
    # the definitions, with the file and line that define them
    assert (take.definition.kind, take.definition.name, take.definition.frame) == (
        "primitive", "pick_up", "Taking")
    assert line_of(DATA / "primitives.tsv", take.definition.line).startswith("pick_up\t")
    assert (bring.definition.kind, bring.definition.name) == ("meta_task", "bring-Bringing")
    rfn = DATA / "reframenet" / bring.definition.file
    assert "(meta-task bring-Bringing)" in line_of(rfn, bring.definition.line)
    # roles: the task's generic words bound by the step they stand for, a pronoun
    roles = {r.role: r for r in take.roles + bring.roles}
    theme = next(r for r in take.roles if r.role == "Theme")
    assert (theme.text, theme.entities, theme.origin, theme.source) == (
        "the object", ("aspirin",), "bound", "object")
    it = next(r for r in bring.roles if r.role == "Theme")
    assert (it.text, it.entities, it.origin, it.source) == ("it", ("aspirin",), "pronoun",
                                                            "the object")
    assert it.where == "step 1 'pick up the object'"
    assert roles["Goal"].entities == ("alex",) and roles["Goal"].origin == "bound"
    # JSON: the issue 6 keys, and the provenance beside them
    out = plan.as_dict(1)
    step = out["steps"][0]
    assert {"text", "meta_task", "actions", "source"} <= set(step)
    assert step["knowledge"][0] == {
        "kind": "help", "file": "paper_help.tsv", "line": help_entry.line,
        "task": "give them an aspirin", "desire": "have a headache",
        "tried": [{"task": "with pain medication", "failure": "parse"}]}
    assert step["definition"]["name"] == "pick_up"
    assert {"role": "Theme", "text": "the object", "entities": ["aspirin"],
            "origin": "bound", "from": "object"} in step["roles"]
    tree = out["explanation"]
    assert "help entry paper_help.tsv:5: 'have a headache' → 'give them an aspirin'" in tree
    assert "standing in for 'give them an aspirin' (equivalent frame)" in tree


def test_a_decomposed_task_names_task_step_and_source(planner):
    plan = planner.plan("clean up toys", api.resolve_world("toys"))
    assert plan.ok and plan.decomposed
    for number, step in enumerate(plan.steps, start=1):
        (link,) = step.via
        assert (link.kind, link.file, link.task, link.step) == (
            "task", "paper_tasks.tsv", "clean up toys", number)
        assert line_of(DATA / "kb" / "paper_tasks.tsv", link.line).startswith(
            "clean up toys\t")
    put = plan.steps[1]
    assert put.definition.name == "put-Placing" and put.definition.file == "manipulation.rfn"
    assert "(meta-task put-Placing)" in line_of(DATA / "reframenet" / "manipulation.rfn",
                                                put.definition.line)
    goal = next(r for r in put.roles if r.role == "Goal")
    assert (goal.text, goal.entities, goal.origin) == ("in the toybox", ("toybox",), "said")
    lines = plan.explain().splitlines()
    assert lines[1] == "  task 'clean up toys' (paper_tasks.tsv:5)"
    assert lines[2] == "    - step 1 'pick up toys from the floor'"
    assert sum(1 for x in lines if "task 'clean up toys'" in x) == 1  # one node, two steps


def test_a_pronoun_of_the_instruction_names_its_clause(planner):
    plan = planner.plan("go to the kitchen, take the coke and bring it to me")
    it = next(r for r in plan.steps[2].roles if r.role == "Theme")
    assert (it.origin, it.source, it.where) == ("pronoun", "the coke",
                                                "clause 2 'take the coke'")
    assert plan.steps[2].via == () and plan.steps[2].source == "instruction"


def test_no_definition_for_the_frame_is_named(planner):
    plan = planner.plan("count the apples")
    assert plan.failure.kind == "rfn" and plan.failure.code == "E703"
    assert plan.failure.message.startswith(
        "No Re-FrameNet definition for frame Categorization")


def test_no_primitive_that_achieves_the_goal_is_named(parser, planner, tmp_path):
    kejia = (DATA / "robots" / "kejia.am").read_text(encoding="utf-8")
    start, end = kejia.index("  (:action open"), kejia.index("  (:action close")
    rover = tmp_path / "rover.am"
    rover.write_text(kejia[:start].replace("(robot kejia)", "(robot rover)") + kejia[end:],
                     encoding="utf-8")
    rover_planner = api.load_planner("home", str(rover), store=planner.store, parser=parser,
                                     open_knowledge=False)
    plan = rover_planner.plan("open the fridge")
    assert plan.failure.kind == "local" and plan.failure.code == "E612"
    assert plan.failure.message.startswith(
        "No primitive of robot rover achieves opened(fridge).")
    # not a primitive of this robot: its Re-FrameNet definition was tried
    definitions = [s.definition for s in plan.steps if s.definition is not None]
    assert ("meta_task", "Closure", "open.v") in [(d.kind, d.frame, d.lu) for d in definitions]


def test_no_entity_of_the_class_is_named(planner):
    plan = planner.plan("bring me the cup", api.resolve_world("toys"))
    assert plan.failure.kind == "grounding" and plan.failure.code == "E704"
    assert "no entity of class cup in the world" in plan.failure.message
    plural = planner.plan("bring me the cups", api.resolve_world("toys"))
    assert "no entity of class cup in the world" in plural.failure.message
    # the singular WordNet has, not one only a compound reading gives a sense ("grocerie":
    # a compound of Erie)
    groceries = planner.plan("bring me the groceries", api.resolve_world("toys"))
    assert "no entity of class grocery in the world" in groceries.failure.message


def test_cli_explain_prints_the_tree(tmp_path, capsys):
    db = str(tmp_path / "kb.sqlite")
    assert main(["--db", db, "plan", "--explain", "--world", "toys", "clean up toys"]) == 0
    out = capsys.readouterr().out
    assert "task 'clean up toys' (paper_tasks.tsv:5)" in out
    assert "by primitive pick_up of robot kejia (primitives.tsv:" in out
    assert "Theme 'toys' → ball, doll, teddy, toy_car" in out
    assert main(["--db", db, "plan", "--explain", "count the apples"]) == 1
    assert "failure: [E703] No Re-FrameNet definition for frame Categorization" in \
        capsys.readouterr().out
    assert main(["--db", db, "plan", "--json", "--world", "toys", "clean up toys"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["steps"][0]["knowledge"][0]["task"] == "clean up toys"
    assert out["explanation"].startswith("'clean up toys' (task, robot kejia")
