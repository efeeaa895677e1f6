"""Local problems the same up to renaming entities share one solver run (real clingo)."""

import copy
from importlib import resources
from pathlib import Path

import clingo

from frameplan import api
from frameplan.planning import local
from frameplan.planning.goal import ground
from frameplan.planning.local import SolvedProblems, plan_goal
from frameplan.planning.renaming import renaming
from frameplan.planning.simulator import achieved, simulate
from frameplan.planning.world import load_world, world_from_dict

WORLDS = Path(str(resources.files("frameplan.knowledge.data").joinpath("worlds")))


def two_kitchens(cup_state=("clean",), robot_at="hall"):
    """Two things on two tables in two rooms: the same problem twice, other names."""
    return world_from_dict({"robot": {"at": robot_at}, "user": "alex", "entities": [
        {"id": "hall", "class": "room"}, {"id": "kitchen", "class": "room"},
        {"id": "study", "class": "room"},
        {"id": "table", "class": "table", "in": "kitchen"},
        {"id": "desk", "class": "table", "in": "study"},
        {"id": "cup", "class": "cup", "on": "table", "state": list(cup_state)},
        {"id": "mug", "class": "cup", "on": "desk", "state": ["clean"]},
        {"id": "alex", "class": "person", "in": "hall"}]})


def counting(monkeypatch):
    """The number of problems the solver was really run on."""
    runs = []
    solve = local._solve_anew

    def counted(*args, **kwargs):
        runs.append(args[0].meta_task)
        return solve(*args, **kwargs)

    monkeypatch.setattr(local, "_solve_anew", counted)
    return runs


def goal_for(library, w, theme):
    return ground(library.for_frame("Bringing"), {"Theme": theme, "Goal": "alex"}, w)


def test_an_isomorphic_problem_is_answered_from_the_first(library, kejia, monkeypatch):
    w = two_kitchens()
    runs = counting(monkeypatch)
    solved = SolvedProblems()
    cup = plan_goal(goal_for(library, w, "cup"), w, kejia, solved=solved)
    mug = plan_goal(goal_for(library, w, "mug"), w, kejia, solved=solved)
    assert cup.status == mug.status == "planned"
    assert len(runs) == 1  # the mug's problem is the cup's, renamed
    assert [a.name for a in mug.actions] == [a.name for a in cup.actions]
    assert "mug" in {x for a in mug.actions for x in a.args}
    assert not {"cup", "table", "kitchen"} & {x for a in mug.actions for x in a.args}
    goal = goal_for(library, w, "mug")
    sim = simulate(mug.actions, w, kejia)
    assert sim.ok and achieved(goal, sim, w)


def test_problems_that_differ_beyond_names_are_solved_apart(library, kejia, monkeypatch):
    w = two_kitchens(robot_at="kitchen")  # the robot is nearer the cup than the mug
    runs = counting(monkeypatch)
    solved = SolvedProblems()
    cup = plan_goal(goal_for(library, w, "cup"), w, kejia, solved=solved)
    mug = plan_goal(goal_for(library, w, "mug"), w, kejia, solved=solved)
    assert len(runs) == 2
    assert "cup" in cup.actions[0].args and "mug" in mug.actions[0].args


def test_facts_no_action_or_goal_reads_do_not_tell_problems_apart(library, kejia,
                                                                   monkeypatch):
    w = two_kitchens(cup_state=("dirty",))  # kejia neither washes nor checks cleanness
    runs = counting(monkeypatch)
    solved = SolvedProblems()
    plan_goal(goal_for(library, w, "cup"), w, kejia, solved=solved)
    mug = plan_goal(goal_for(library, w, "mug"), w, kejia, solved=solved)
    assert len(runs) == 1 and mug.status == "planned"


def test_keys_ignore_names_and_keep_the_structure(library, kejia):
    w = two_kitchens()
    cup, mug = goal_for(library, w, "cup"), goal_for(library, w, "mug")
    start = w.initial_state()
    assert renaming(cup, w, start, kejia).key == renaming(mug, w, start, kejia).key
    moved = (start - {("at", "robot", "hall")}) | {("at", "robot", "kitchen")}
    # the robot nearer the cup than the mug
    assert renaming(cup, w, moved, kejia).key != renaming(mug, w, moved, kejia).key
    names = renaming(mug, w, start, kejia)
    assert set(names.canonical) == set(w.ids)
    assert tuple(names.original[names.canonical[e]] for e in w.ids) == w.ids


def test_a_constant_that_looks_renamed_is_never_keyed(library, kejia):
    w = two_kitchens()
    start = w.initial_state() | {("found", "robot", "k_0")}
    assert renaming(goal_for(library, w, "cup"), w, start, kejia) is None


def test_the_planner_keeps_one_store_of_solved_problems_for_its_worlds(library, kejia):
    home = load_world(WORLDS / "home.json")
    solved = SolvedProblems(limit=2)
    for theme in ("coke", "milk", "juice"):
        plan = plan_goal(ground(library.for_frame("Bringing"), {"Theme": theme,
                                                                "Goal": "alex"}, home),
                         home, kejia, solved=solved)
        assert plan.status == "planned"
    assert len(solved._kept) <= 2  # bounded


def test_processes_of_a_batch_answer_from_what_the_others_solved(library, kejia,
                                                                 monkeypatch):
    # the pipes a forked batch passes solved problems through; here both ends are in
    # this process, each SolvedProblems being one process's
    mail = api._Mailboxes(2)
    other = copy.copy(mail)
    other.join(1)
    mine, theirs = SolvedProblems(), SolvedProblems()
    mine.exchange, theirs.exchange = mail, other
    w = two_kitchens()
    runs = counting(monkeypatch)
    cup = plan_goal(goal_for(library, w, "cup"), w, kejia, solved=theirs)
    mug = plan_goal(goal_for(library, w, "mug"), w, kejia, solved=mine)
    assert cup.status == mug.status == "planned"
    assert len(runs) == 1 and (mine.solved, mine.answered) == (0, 1)
    assert "mug" in {x for a in mug.actions for x in a.args}
    sim = simulate(mug.actions, w, kejia)
    assert sim.ok and achieved(goal_for(library, w, "mug"), sim, w)
    assert other.received() == []  # nothing comes back to the sender
    # an item too big for one atomic write is not sent; a full pipe drops, never blocks
    other.send(("big", "x" * 5000))
    assert mail.received() == []
    for i in range(3000):
        other.send((i, "y" * 1000))
    got = mail.received()
    assert 0 < len(got) < 3000 and [i for i, _ in got] == list(range(len(got)))
    mail.close()


def test_the_first_grounding_covers_the_last_plan_of_the_same_meta_task(library, kejia):
    home = load_world(WORLDS / "home.json")
    solved = SolvedProblems()
    goal = ground(library.for_frame("Bringing"), {"Theme": "coke", "Goal": "alex"}, home)
    assert solved.first_steps(goal, kejia, 8) == 3  # nothing planned yet
    plan = plan_goal(goal, home, kejia, solved=solved)
    assert plan.status == "planned" and len(plan.actions) > 3
    assert solved.first_steps(goal, kejia, 8) == min(len(plan.actions), 7)
    assert solved.first_steps(goal, kejia, 60) == 0  # a large focus: one step at a time


def test_a_goal_met_at_the_start_is_decided_without_the_solver(library, kejia, monkeypatch):
    w = two_kitchens(robot_at="kitchen")
    runs = counting(monkeypatch)
    # the cup is on the table already: nothing to do, and no solver run
    placed = ground(library.for_frame("Placing"), {"Theme": "cup", "Goal": "table"}, w)
    plan = plan_goal(placed, w, kejia, solved=SolvedProblems())
    assert plan.status == "planned" and plan.actions == () and runs == []
    # the mug is not: the solver plans it
    moved = ground(library.for_frame("Placing"), {"Theme": "mug", "Goal": "table"}, w)
    plan = plan_goal(moved, w, kejia, solved=SolvedProblems())
    assert plan.status == "planned" and plan.actions and runs == ["put-Placing"]


def test_the_solver_looks_for_no_empty_plan_when_no_choice_fits_at_the_start(
        library, kejia, monkeypatch):
    solves = []
    real = clingo.Control.solve

    def counted(self, *args, **kwargs):
        solves.append(1)
        return real(self, *args, **kwargs)

    monkeypatch.setattr(clingo.Control, "solve", counted)
    w = two_kitchens()
    plan = plan_goal(goal_for(library, w, "cup"), w, kejia, solved=SolvedProblems())
    assert plan.status == "planned"
    assert len(solves) == len(plan.actions)  # one call for each length from 1, none for 0


def test_a_choice_of_several_that_already_fit_is_left_to_the_solver(library, kejia,
                                                                    monkeypatch):
    w = world_from_dict({"robot": {"at": "kitchen"}, "user": "alex", "entities": [
        {"id": "kitchen", "class": "room"},
        {"id": "table", "class": "table", "in": "kitchen"},
        {"id": "cup", "class": "cup", "on": "table"},
        {"id": "mug", "class": "cup", "on": "table"},
        {"id": "alex", "class": "person", "in": "kitchen"}]})
    runs = counting(monkeypatch)
    # "put something on the table": the cup and the mug both are; the pick is the solver's
    goal = ground(library.for_frame("Placing"), {"Goal": "table"}, w)
    assert goal.free == ("?Theme",)
    plan = plan_goal(goal, w, kejia, solved=SolvedProblems())
    assert plan.status == "planned" and plan.actions == () and runs == ["put-Placing"]
    assert dict(plan.bindings)["Theme"] in ("cup", "mug")


def test_a_goal_one_action_meets_is_planned_without_the_solver(library, kejia, monkeypatch):
    w = two_kitchens()
    start = (w.initial_state() - {("on", "cup", "table"), ("in", "alex", "hall")}) | {
        ("grasping", "robot", "cup"), ("found", "robot", "cup"), ("in", "alex", "study")}
    runs = counting(monkeypatch)
    solved = SolvedProblems()
    # the robot holds the cup; alex is in the study: going to alex is the whole plan
    goal = ground(library.for_frame("Bringing"), {"Theme": "cup", "Goal": "alex"}, w, start)
    plan = plan_goal(goal, w, kejia, state=start, solved=solved)
    assert plan.status == "planned" and [str(a) for a in plan.actions] == ["moveto(alex)"]
    assert runs == [] and (solved.solved, solved.one_action) == (0, 1)
    sim = simulate(plan.actions, w, kejia, start)
    assert sim.ok and achieved(goal, sim, w)
    # the mug is still on the desk: the solver plans it
    goal = ground(library.for_frame("Bringing"), {"Theme": "mug", "Goal": "alex"}, w, start)
    plan = plan_goal(goal, w, kejia, state=start, solved=solved)
    assert plan.status == "planned" and len(plan.actions) > 1 and runs == ["bring-Bringing"]
