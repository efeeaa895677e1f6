"""PDDL export, read back by the ``pddl`` library and solved by Fast Downward (both real).

The classical planner's plan must have clingo's length and replay in frameplan's simulator:
the export says what the ASP encoding says.
"""

import json
from importlib import resources
from pathlib import Path

import pytest

from frameplan import api
from frameplan.cli import main
from frameplan.errors import PlanningInputError
from frameplan.eval.classical import parse, solve
from frameplan.knowledge.action_model import load_action_model
from frameplan.planning.goal import ground
from frameplan.planning.local import plan_local
from frameplan.planning.pddl import export, name
from frameplan.planning.plan import Action
from frameplan.planning.simulator import achieved, simulate
from frameplan.planning.world import load_world

WORLDS = Path(str(resources.files("frameplan.knowledge.data").joinpath("worlds")))


def _check(meta, roles, world, robot, state=None):
    """Export, parse, solve with Fast Downward; return (clingo plan, FD plan as Actions)."""
    plan = plan_local(meta, roles, world, robot, state=state)
    assert plan.failure is None, plan.failure
    goal = ground(meta, roles, world, state)
    task = export(goal, robot, world, state)
    domain, problem = parse(task)
    assert domain.name == robot.name and {a.name for a in domain.actions} == \
        {a.name for a in robot.actions}
    assert {d.predicate.name for d in domain.derived_predicates} >= {"near", "reachable"}
    assert problem.domain_name == domain.name
    fd = solve(task, timeout=120)
    assert fd.status == "planned", fd.message
    actions = [Action(s.split()[0], tuple(s.split()[1:])) for s in fd.plan]
    sim = simulate(actions, world, robot, state)
    assert sim.ok and achieved(goal, sim, world), (fd.plan, sim.reason)
    assert len(actions) == len(plan.actions)
    return plan, actions


def test_get_food_from_the_fridge_in_pddl(library):
    w, kejia = load_world(WORLDS / "kitchen.json"), load_action_model("kejia")
    _, fd = _check(library.for_frame("Taking"), {"Theme": "food", "Source": "fridge"}, w,
                      kejia)
    assert [str(a) for a in fd] == ["moveto(fridge)", "open(fridge)", "find(food)",
                                    "pick_up(food)", "close(fridge)"]


def test_clean_up_toys_in_pddl_step_by_step(library):
    w, kejia = load_world(WORLDS / "toys.json"), load_action_model("kejia")
    first, _ = _check(library.for_frame("Taking"),
                      {"Theme": "toy_car", "Source": "kids_room_floor"}, w, kejia)
    _, fd = _check(library.for_frame("Placing"), {"Theme": "toy_car", "Goal": "toybox"}, w,
                   kejia, first.final_state)
    assert str(fd[-1]) == "close(toybox)"


def test_give_them_an_aspirin_in_pddl(library):
    w, extended = load_world(WORLDS / "headache.json"), load_action_model("extended")
    _, fd = _check(library.for_frame("Giving"), {"Recipient": "me", "Theme": "aspirin"}, w,
                   extended)
    assert str(fd[-1]) == "give(aspirin,alex)"


def test_the_invariant_is_kept_in_pddl(library, lexicon):
    """Rule 4 compiled: only the alternative that can hold throughout gives a plan."""
    from frameplan.knowledge.reframenet import parse_text

    from .test_planning import RULE4

    w, kejia = load_world(WORLDS / "kitchen.json"), load_action_model("kejia")
    roles = {"Theme": "food", "Source": "fridge"}
    (ok,) = parse_text(RULE4.replace("ALTERNATIVE", "(near ?Agent ?Theme)"), lexicon)
    _check(ok, roles, w, kejia)
    (never,) = parse_text(RULE4.replace("ALTERNATIVE", "(on ?Theme table)"), lexicon)
    task = export(ground(never, roles, w), kejia, w)
    assert "invariant_broken_1" in task.domain and "task_started" in task.problem
    assert solve(task, timeout=120).status == "unsolvable"


def test_names_are_identifiers_only():
    assert name("fridge") == "fridge" and name("and") == "frameplan_and"
    for bad in ("put it in the box). :- a.", "Fridge", "a)(b", ""):
        with pytest.raises(ValueError):
            name(bad)


def test_cli_writes_both_files(tmp_path, capsys):
    req = tmp_path / "mt.json"
    req.write_text(json.dumps({"frame": "Taking", "roles": {"Theme": "food",
                                                            "Source": "fridge"}}))
    out = tmp_path / "out"
    assert main(["pddl", "--world", str(WORLDS / "kitchen.json"), str(req), "-o", str(out)]) == 0
    assert "domain kejia, problem take-taking" in capsys.readouterr().out
    assert sorted(p.name for p in out.iterdir()) == ["domain.pddl", "problem.pddl"]
    assert "(:derived (near ?a ?x)" in (out / "domain.pddl").read_text()
    assert main(["pddl", "--focus", "--world", str(WORLDS / "home.json"), str(req), "-o",
                 str(tmp_path / "f")]) == 2  # no food in home.json
    assert "[E601]" in capsys.readouterr().err


def test_what_cannot_be_exported_is_a_typed_error(library):
    w = load_world(WORLDS / "headache.json")
    with pytest.raises(PlanningInputError, match=r"\[E621\] provide-Supply is planned in steps"):
        api.export_pddl(None, {"Theme": "aspirin"}, w, "extended", frame="Supply",
                        library=library)
    with pytest.raises(PlanningInputError, match=r"\[E611\]"):
        api.export_pddl(None, {}, w, "kejia", frame="Ingestion", library=library)


def test_focused_export_is_small_and_solves_the_same(library):
    w, kejia = load_world(WORLDS / "home.json"), load_action_model("kejia")
    task = api.export_pddl("put-Placing", {"Theme": "coke", "Goal": "fridge"}, w, kejia,
                           library=library, focused=True)
    domain, problem = parse(task)
    objects = {str(o) for o in problem.objects} | {str(c) for c in domain.constants}
    assert objects == {"robot", "coke", "cupboard", "fridge", "kitchen", "hallway",
                       "living_room"}  # the robot's room and one to step out to
    fd = solve(task, timeout=120)
    plan = plan_local(library.get("put-Placing"), {"Theme": "coke", "Goal": "fridge"}, w,
                      kejia)
    assert fd.status == "planned" and len(fd.plan) == len(plan.actions) == 9


def test_guiding_a_person_in_pddl(library):
    """A person the robot follows or guides goes along: near it wherever it moves. Fast
    Downward plans it in clingo's three actions on the exported domain."""
    w, extended = load_world(WORLDS / "home.json"), load_action_model("extended")
    _, fd = _check(library.get("follow-Cotheme"), {"Cotheme": "emma", "Goal": "bathroom"}, w,
                   extended)
    # the third goes to the bathroom or to something in it (the towel rack): near it too
    assert [str(a) for a in fd[:2]] == ["moveto(emma)", "follow(emma)"]
    assert fd[2].name == "moveto" and ("in", fd[2].args[0], "bathroom") in \
        w.initial_state() | {("in", "bathroom", "bathroom")}
