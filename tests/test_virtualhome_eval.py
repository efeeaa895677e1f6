"""VirtualHome records as worlds and gold goals: built from the real files, checked by
replaying the programs themselves with the virtualhome action model."""

from __future__ import annotations

import pytest

from frameplan.eval import virtualhome as vh
from frameplan.knowledge.action_model import load_action_model
from frameplan.knowledge.logic import Literal
from frameplan.planning.goal_check import check_goal
from frameplan.planning.plan import Action
from frameplan.planning.simulator import simulate


@pytest.fixture(scope="module")
def files(shared_knowledge):
    return shared_knowledge


@pytest.fixture(scope="module")
def affordances(files):
    return vh.read_affordances(files / vh.AVAILABLE)


@pytest.fixture(scope="module")
def goals(files):
    return vh.read_gold_goals(files / vh.GOALS)


@pytest.fixture(scope="module")
def tasks(files):
    return vh.read_tasks(files)


@pytest.fixture(scope="module")
def robot():
    return load_action_model("virtualhome")


def by_program(tasks, program):
    return next(t for t in tasks if t.program == program)


def test_language_planner_steps_read_back_as_script_lines(affordances):
    step = vh.invert_step("Put coffee filter on coffee maker", affordances)
    assert step == vh.ScriptStep("PUTBACK", ("coffee_filter", "coffee_maker"))
    assert vh.invert_step("Walk to dining room", affordances) == vh.ScriptStep(
        "WALK", ("dining_room",))
    assert vh.invert_step("Put back remote control", affordances) == vh.ScriptStep(
        "PUTOBJBACK", ("remote_control",))
    assert vh.invert_step("Switch on television", affordances).action == "SWITCHON"
    assert vh.invert_step("Stand up", affordances) == vh.ScriptStep("STANDUP", ())
    assert vh.invert_step("Grab water", affordances) == vh.ScriptStep("GRAB", ("water",))


def test_program_lines_keep_instances():
    steps = vh.parse_program(["[Walk] <kitchen> (1)", "[Grab] <clothes_pants> (2)",
                              "[PutBack] <plate> (1) <table> (1)", "[StandUp]"])
    assert steps == (vh.ScriptStep("WALK", ("kitchen",)),
                     vh.ScriptStep("GRAB", ("clothes_pants_2",)),
                     vh.ScriptStep("PUTBACK", ("plate", "table")), vh.ScriptStep("STANDUP", ()))
    with pytest.raises(ValueError):
        vh.parse_program(["walk to the kitchen"])


def test_the_task_set_links_examples_to_gold_goals(tasks, goals):
    assert len(tasks) == 1121  # distinct (task, steps) pairs of the language-planner file
    assert all(not t.unreadable for t in tasks)
    linked = [t for t in tasks if t.program]
    assert 200 <= len(linked) <= 300
    assert all(goals[t.program].title.lower() == t.title.lower() for t in linked)
    splits = {t.split for t in tasks}
    assert splits == {"dev", "test"}
    for title in {t.title for t in tasks}:  # a title is in one split only
        assert len({t.split for t in tasks if t.title == title}) == 1


def test_world_of_washing_clothes(tasks, affordances):
    task = by_program(tasks, "27_2")
    world = vh.world_from_script(task.script, affordances)
    assert world.robot_at == "dining_room"
    machine = world.entity("washing_machine")
    assert {"openable", "switchable", "support"} <= machine.types
    assert set(machine.state) == {"closed", "switched_off"}
    assert world.entity("soap").inside == "dining_room"
    assert "holdable" in world.entity("clothes_jacket").types


def test_things_taken_from_an_open_container_start_inside_it(tasks, affordances):
    task = next(t for t in tasks if t.title == "Put groceries in Fridge"
                and any(s.action == "OPEN" for s in t.script[:3]))
    world = vh.world_from_script(task.script, affordances)
    opened = next(s.objects[0] for s in task.script if s.action == "OPEN")
    grabbed = next(s.objects[0] for s in task.script if s.action == "GRAB")
    put_into = {s.objects[0] for s in task.script if s.action in ("PUTIN", "PUTBACK")
                and s.objects[1] == opened}
    assert world.entity(grabbed).inside == (opened if grabbed not in put_into
                                            else world.robot_at)


def test_gold_goal_of_washing_clothes(tasks, affordances, goals):
    task = by_program(tasks, "27_2")
    world = vh.world_from_script(task.script, affordances)
    spec = vh.goal_spec(goals["27_2"], world)
    assert (Literal("switched_on", ("washing_machine",)),) in spec.clauses
    assert (Literal("on", ("soap", "washing_machine")),
            Literal("in", ("soap", "washing_machine"))) in spec.clauses
    assert spec.unmodelled == ("PLUGGED_IN(washing_machine.1001)",)
    assert spec.checkable


def test_replaying_the_programs_meets_their_gold_goals(tasks, affordances, goals, robot):
    """The world builder, the action model and the goal checker agree with VirtualHome: the
    programs' own scripts, replayed, reach their gold goals; doing nothing does not."""
    met = checked = empty_met = replayed = 0
    for task in tasks:
        world = vh.world_from_script(task.script, affordances, name=task.key)
        actions, sim = vh.replay_script(task.script, world, robot)
        replayed += sim.ok
        if task.program is None:
            continue
        spec = vh.goal_spec(goals[task.program], world)
        if not spec.checkable:
            continue
        checked += 1
        met += check_goal(spec, sim.final, world, actions).ok
        empty_met += check_goal(spec, world.initial_state(), world).ok
    assert replayed >= 0.98 * len(tasks)
    assert checked >= 200
    assert met >= 0.95 * checked
    assert empty_met <= 0.02 * checked


def test_a_wrong_plan_fails_the_goal(tasks, affordances, goals, robot):
    task = by_program(tasks, "11_1")  # Turn on light: the floor lamp
    world = vh.world_from_script(task.script, affordances)
    spec = vh.goal_spec(goals["11_1"], world)
    walk = (Action("walk", ("floor_lamp",)), Action("find", ("floor_lamp",)))
    sim = simulate(walk, world, robot)
    assert sim.ok and not check_goal(spec, sim.final, world, walk).ok
    plan = (*walk, Action("switchon", ("floor_lamp",)))
    sim = simulate(plan, world, robot)
    assert check_goal(spec, sim.final, world, plan).ok


def test_action_goals_need_the_action(tasks, affordances, goals, robot):
    program = next(p for p, g in goals.items() if g.title == "Drink" and any(
        t.program == p for t in tasks))
    task = by_program(tasks, program)
    world = vh.world_from_script(task.script, affordances)
    spec = vh.goal_spec(goals[program], world)
    assert spec.actions == (frozenset({"drink"}),)
    actions, sim = vh.replay_script(task.script, world, robot)
    assert check_goal(spec, sim.final, world, actions).ok
    no_drink = tuple(a for a in actions if a.name != "drink")
    check = check_goal(spec, simulate(no_drink, world, robot).final, world, no_drink)
    assert check.missing_actions == (frozenset({"drink"}),)
