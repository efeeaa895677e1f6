"""The local planner end to end on the shipped definitions, robots and worlds (real clingo).

Every plan the solver returns is replayed in the simulator and must reach the goal there.
"""

import json
import os
from importlib import resources
from pathlib import Path

import pytest

from frameplan.errors import KnowledgeFileError, PlanningInputError
from frameplan.knowledge.action_model import load_action_model
from frameplan.planning.asp import const, translate
from frameplan.planning.goal import ground
from frameplan.planning.local import plan_local
from frameplan.planning.plan import Action
from frameplan.planning.simulator import achieved, simulate
from frameplan.planning.world import load_world, world_from_dict

WORLDS = Path(str(resources.files("frameplan.knowledge.data").joinpath("worlds")))
HOSTILE = "put it in the box). :- a."


def world(name):
    return load_world(WORLDS / f"{name}.json")


def names(plan):
    return [str(a) for a in plan.actions]


def replays(plan, meta, roles, w, robot, state=None):
    """The plan runs in the simulator and meets the grounded goal there."""
    sim = simulate(plan.actions, w, robot, state)
    goal = ground(meta, roles, w, state)
    return sim.ok and achieved(goal, sim, w)


PAPER_PLAN = ["moveto(fridge)", "open(fridge)", "find(food)", "pick_up(food)",
              "close(fridge)"]


@pytest.mark.parametrize("frame", ["Getting", "Taking"])
def test_get_food_from_the_fridge_is_the_papers_plan(library, kejia, frame):
    w, meta = world("kitchen"), library.for_frame(frame)
    roles = {"Theme": "food", "Source": "fridge"}
    plan = plan_local(meta, roles, w, kejia)
    assert plan.status == "planned" and names(plan) == PAPER_PLAN
    assert replays(plan, meta, roles, w, kejia)


def test_the_issues_core_world_plans_the_same(library, kejia):
    core = {"robot": {"at": "kitchen"}, "user": "alex", "entities": [
        {"id": "fridge", "class": "refrigerator", "in": "kitchen", "state": ["closed"]},
        {"id": "food", "class": "food", "in": "fridge"},
        {"id": "table", "class": "table", "in": "kitchen"},
        {"id": "cup", "class": "cup", "on": "table"},
        {"id": "alex", "class": "person", "in": "living_room"},
        {"id": "kitchen", "class": "room"}]}
    w = world_from_dict(core)
    assert w.entity("living_room").types == {"room", "location"}  # declared by use
    plan = plan_local(library.for_frame("Taking"), {"Theme": "food", "Source": "fridge"},
                      w, kejia)
    assert names(plan) == PAPER_PLAN


def test_put_the_beverage_in_the_fridge(library, kejia):
    w, meta = world("home"), library.for_frame("Placing")
    roles = {"Theme": "coke", "Goal": "fridge"}
    plan = plan_local(meta, roles, w, kejia)
    assert plan.status == "planned"
    assert names(plan)[-3:] == ["open(fridge)", "put_down(coke)", "close(fridge)"]
    assert replays(plan, meta, roles, w, kejia)


def test_a_goal_that_already_holds_needs_no_action(library, kejia):
    plan = plan_local(library.for_frame("Placing"), {"Theme": "beer", "Goal": "fridge"},
                      world("kitchen"), kejia)
    assert plan.status == "planned" and plan.actions == ()


def test_clean_up_toys_in_two_steps(library, kejia):
    """OMICS: clean up toys = pick up toys from the floor; put toys in the toybox."""
    w = world("toys")
    take, place = library.for_frame("Taking"), library.for_frame("Placing")
    first_roles = {"Theme": "toy_car", "Source": "kids_room_floor"}
    first = plan_local(take, first_roles, w, kejia)
    # standing at the floor or at the car itself, either is a shortest plan
    assert names(first)[0] in ("moveto(kids_room_floor)", "moveto(toy_car)")
    assert names(first)[1:] == ["find(toy_car)", "pick_up(toy_car)"]
    assert replays(first, take, first_roles, w, kejia)
    second_roles = {"Theme": "toy_car", "Goal": "toybox"}
    second = plan_local(place, second_roles, w, kejia, state=first.final_state)
    assert names(second) == ["moveto(toybox)", "open(toybox)", "put_down(toy_car)",
                             "close(toybox)"]
    assert replays(second, place, second_roles, w, kejia, first.final_state)
    assert ("in", "toy_car", "toybox") in second.final_state


def test_give_them_an_aspirin_needs_a_robot_that_can_give(library, kejia, extended):
    w, meta = world("headache"), library.for_frame("Giving")
    roles = {"Recipient": "me", "Theme": "aspirin"}
    failed = plan_local(meta, roles, w, kejia)
    assert failed.status == "failed" and failed.failure.kind == "unachievable"
    assert failed.failure.message == "No primitive of robot kejia achieves has(alex,aspirin)."
    plan = plan_local(meta, roles, w, extended)
    assert names(plan) == ["moveto(medicine_cabinet)", "open(medicine_cabinet)",
                           "find(aspirin)", "pick_up(aspirin)", "close(medicine_cabinet)",
                           "moveto(alex)", "give(aspirin,alex)"]
    assert replays(plan, meta, roles, w, extended)


def test_composite_meta_task_plans_its_steps_in_order(library, extended):
    w, meta = world("headache"), library.for_frame("Supply")
    assert [s.meta_task for s in meta.steps] == ["bring-Bringing", "give-Giving"]
    plan = plan_local(meta, {"Recipient": "me", "Theme": "aspirin"}, w, extended,
                      library=library)
    assert plan.status == "planned", plan.failure
    assert names(plan)[-1] == "give(aspirin,alex)"
    sim = simulate(plan.actions, w, extended)
    assert sim.ok and ("has", "alex", "aspirin") in sim.final


def test_unsupported_frame_fails_with_its_reason(library, kejia):
    plan = plan_local(library.for_frame("Ingestion"), {"Ingestibles": "food"},
                      world("kitchen"), kejia)
    assert plan.failure.kind == "unsupported" and plan.failure.code == "E611"
    assert library.for_frame("Ingestion").unsupported in plan.failure.message


def test_a_problem_is_grounded_the_same_way_however_slow_the_machine(library, kejia,
                                                                   monkeypatch):
    """The time steps of each grounding call follow from the problem, not from how long
    the last call took: on a busy machine the same instruction gets the same plan."""
    import time
    from types import SimpleNamespace

    import clingo

    from frameplan.planning import local

    calls: list[list[tuple[str, int]]] = []

    class Recording(clingo.Control):
        def ground(self, parts, *args, **kwargs):
            calls[-1].append([(name, *(a.number for a in params)) for name, params in parts])
            return super().ground(parts, *args, **kwargs)

    monkeypatch.setattr(local.clingo, "Control", Recording)
    w, meta = world("kitchen"), library.for_frame("Taking")
    roles = {"Theme": "food", "Source": "fridge"}
    plans = []
    for lag in (0.0, 0.05):  # every clock reading 50 ms later than the last: a slow machine
        ticks = iter(range(1_000_000))
        monkeypatch.setattr(local, "time", SimpleNamespace(
            perf_counter=lambda lag=lag, ticks=ticks: time.perf_counter() + lag * next(ticks)))
        calls.append([])
        plans.append(names(plan_local(meta, roles, w, kejia)))
    assert plans[0] == plans[1] == PAPER_PLAN
    assert len(calls[0]) == 2 and calls[0] == calls[1]  # steps 0-3, then 4 onwards at once


def test_horizon_reached_is_a_typed_failure(library, kejia):
    plan = plan_local(library.for_frame("Taking"), {"Theme": "food", "Source": "fridge"},
                      world("kitchen"), kejia, horizon=4)
    assert plan.failure.kind == "horizon"
    assert "at most 4 actions" in plan.failure.message


def test_unknown_entities_and_roles_are_refused(library, kejia):
    meta, w = library.for_frame("Taking"), world("kitchen")
    with pytest.raises(PlanningInputError, match=r"\[E601\] Theme = 'unicorn'"):
        plan_local(meta, {"Theme": "unicorn"}, w, kejia)
    with pytest.raises(PlanningInputError, match=r"\[E602\] 'Recipient' is not a parameter"):
        plan_local(meta, {"Recipient": "alex"}, w, kejia)


def test_hostile_strings_never_become_asp_code(library, kejia, tmp_path):
    meta, w = library.for_frame("Taking"), world("kitchen")
    with pytest.raises(PlanningInputError, match=r"\[E601\]"):
        plan_local(meta, {"Theme": HOSTILE, "Source": "fridge"}, w, kejia)
    data = json.loads((WORLDS / "kitchen.json").read_text())
    data["entities"][3]["id"] = HOSTILE
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(data))
    with pytest.raises(KnowledgeFileError, match=r"\[E505\] .*bad.json:1:\d+: /entities/3/id: "
                                                 r'"put it in the box\)\. :- a\." is not an id'):
        load_world(bad)
    with pytest.raises(ValueError):
        const(HOSTILE)
    program = translate(ground(meta, {"Theme": "food"}, w), kejia, w).text()
    assert '"food"' in program and ":- a." not in program


def test_simulator_names_the_first_failing_action(kejia):
    w = world("kitchen")
    sim = simulate([Action("moveto", ("fridge",)), Action("find", ("food",))], w, kejia)
    assert not sim.ok and sim.failed == 1
    assert sim.reason == ("find(food): precondition near(robot,food), reachable(food) "
                          "does not hold")
    sim = simulate([Action("fly", ("fridge",))], w, kejia)
    assert sim.reason == "robot kejia has no action fly"
    sim = simulate([Action("pick_up", ("fridge",))], w, kejia)
    assert "does not fit the parameters (?obj holdable)" in sim.reason


@pytest.mark.parametrize(("patch", "pointer", "reason"), [
    ({"robot": {"at": "garage"}}, "/robot/at", "'garage' is not an entity id"),
    ({"user": "kitchen"}, "/user", "'kitchen' is not a person"),
    ({"entities": [{"id": "a", "class": "box", "on": "b"}, {"id": "b", "class": "box",
                                                           "on": "a"}]},
     "/entities/0", "'a' is (indirectly) in or on itself"),
    ({"entities": [{"id": "a", "class": "box", "state": ["ajar"]}]}, "/entities/0/state/0",
     "unknown state 'ajar'"),
    ({"entities": [{"id": "a", "class": "box", "colour": "red"}]}, "/entities/0/colour",
     "unknown field"),
    ({"entities": [{"id": "a", "class": "sofa", "state": ["closed"]}]}, "/entities/0/state",
     "'a' is open or closed but a sofa is not openable"),
    ({"entities": [{"id": "a", "class": "cup", "home": "shelf"}]}, "/entities/0/home",
     "'shelf' is not an entity id"),
])
def test_world_errors_give_the_json_path(patch, pointer, reason):
    data = {"robot": {"at": "kitchen"}, "entities": [{"id": "kitchen", "class": "room"}]}
    data.update(patch)
    if "entities" in patch:
        data["robot"] = {"at": "a"}
    with pytest.raises(KnowledgeFileError) as info:
        world_from_dict(data, "w.json")
    assert str(info.value).startswith(f"[E505] w.json: {pointer}: {reason}"), str(info.value)


RULE4 = """(define (meta-task take-Taking)
  (:frame Taking)
  (:parameters ?Agent ?Theme ?Source)
  (:precondition (conj (found ?Agent ?Theme)))
  (:postcondition (conj (grasping ?Agent ?Theme)))
  (:invariant (disj (conj (closed ?Source)) (conj ALTERNATIVE))))"""


@pytest.mark.parametrize(("alternative", "status"), [
    ("(on ?Theme table)", "failed"),  # neither alternative holds while the robot takes it
    ("(near ?Agent ?Theme)", "planned"),  # the second holds from find(food) to the end
])
def test_disjunctive_invariant_needs_one_alternative_throughout(lexicon, kejia, alternative,
                                                                status):
    """The process starts when the precondition first holds (after find); from there one
    alternative of the invariant must hold at every step (the paper's rule 4)."""
    from frameplan.knowledge.reframenet import parse_text

    (meta,) = parse_text(RULE4.replace("ALTERNATIVE", alternative), lexicon)
    w, roles = world("kitchen"), {"Theme": "food", "Source": "fridge"}
    program = translate(ground(meta, roles, w), kejia, w).text()
    assert ":- query(t), bad(inv,0,t), bad(inv,1,t)." in program
    plan = plan_local(meta, roles, w, kejia, horizon=6)
    assert plan.status == status
    if status == "planned":  # the goal speaks of closed(fridge), so no tidying close
        assert names(plan) == PAPER_PLAN[:-1] and replays(plan, meta, roles, w, kejia)
    else:
        assert plan.failure.kind == "horizon"


@pytest.mark.parametrize("robot_name", ["kejia", "extended"])
def test_every_shipped_meta_task_plans_or_fails_with_a_reason(library, robot_name):
    """All roles left to the planner, in the kitchen: every plan clingo returns replays in
    the simulator (plan_local checks it and reports 'internal' otherwise)."""
    robot, w = load_action_model(robot_name), world("kitchen")
    kinds = {}
    for meta in library.meta_tasks.values():
        plan = plan_local(meta, {}, w, robot, library=library, horizon=8)
        kinds[meta.name] = plan.status if plan.failure is None else plan.failure.kind
        if plan.failure is None and not meta.steps:
            assert replays(plan, meta,
                           {k: v for k, v in plan.bindings}, w, robot), meta.name
    assert "internal" not in kinds.values()
    planned = sum(1 for k in kinds.values() if k == "planned")
    assert planned >= (70 if robot_name == "extended" else 40), kinds


CLOSURE = """(define (meta-task open-Closure)
  (:frame Closure)
  (:lexical-units open.v close.v shut.v)
  (:parameters ?Agent ?Containing_object)
  (:precondition (conj (openable ?Containing_object)))
  (:postcondition (conj (disj (opened ?Containing_object) (closed ?Containing_object))))
  (:for-lexical-units (open.v) (:postcondition (conj (opened ?Containing_object))))
  (:for-lexical-units (close.v shut.v) (:postcondition (conj (closed ?Containing_object)))))"""


def test_lexical_unit_variants_give_open_and_close_their_own_goal(lexicon, kejia):
    from frameplan.knowledge.reframenet import parse_text

    (meta,) = parse_text(CLOSURE, lexicon)
    w, roles = world("kitchen"), {"Containing_object": "fridge"}
    assert plan_local(meta, roles, w, kejia).actions == ()  # either state will do
    opened = plan_local(meta.for_lu("open.v"), roles, w, kejia)
    assert names(opened) == ["moveto(fridge)", "open(fridge)"]
    assert plan_local(meta.for_lu("shut.v"), roles, w, kejia).actions == ()
    with pytest.raises(KnowledgeFileError, match=r"seal\.v is not among the definition's"):
        parse_text(CLOSURE.replace("(close.v shut.v)", "(close.v seal.v)"), lexicon)


def test_a_local_plan_checks_its_own_consistency():
    from frameplan.planning.plan import Failure, LocalPlan

    with pytest.raises(ValueError, match="a failed plan has a failure"):
        LocalPlan("failed", "take-Taking")
    with pytest.raises(ValueError, match="a failed plan has a failure"):
        LocalPlan("planned", "take-Taking", failure=Failure("horizon", "no plan"))
    with pytest.raises(ValueError, match="status must be planned or failed"):
        LocalPlan("done", "take-Taking")


def test_a_robot_is_chosen_by_name_or_by_file(tmp_path):
    from frameplan.knowledge.action_model import robots_directory

    text = (robots_directory() / "kejia.am").read_text().replace("(robot kejia)",
                                                                "(robot mine)")
    (tmp_path / "mine.am").write_text(text)
    assert load_action_model(str(tmp_path / "mine.am")).name == "mine"
    assert load_action_model(tmp_path / "mine.am").name == "mine"


OPPOSITES = {"open-Closure": ("opened", "closed"),
             "turn_on-Change_operational_state": ("switched_on", "switched_off"),
             "heat-Cause_temperature_change": ("hot", "cold"),
             "freeze-Cause_change_of_phase": ("cold", "hot")}


@pytest.mark.parametrize("name", sorted(OPPOSITES))
def test_every_verb_of_an_opposite_pair_gets_a_real_goal(library, name):
    """The definition's own postcondition (either state) always holds for a device or a
    container; each of its lexical units must ask for one state."""
    meta = library.get(name)
    wanted = set()
    for lu in meta.lexical_units:
        post = meta.for_lu(lu).postcondition
        (cnf,) = post.alternatives
        states = [c[0].predicate for c in cnf
                  if len(c) == 1 and c[0].predicate in OPPOSITES[name]]
        assert len(states) == 1, (lu, str(post))
        wanted.add(states[0])
    assert wanted == set(OPPOSITES[name])


def test_verbs_of_opposite_pairs_plan_their_own_state(library, extended):
    closure, device = library.get("open-Closure"), library.get("turn_on-Change_operational_state")
    w = world("headache")
    assert names(plan_local(closure.for_lu("open.v"), {"Containing_object": "fridge"}, w,
                            extended)) == ["moveto(fridge)", "open(fridge)"]
    assert plan_local(closure.for_lu("shut.v"), {"Containing_object": "fridge"}, w,
                      extended).actions == ()
    assert names(plan_local(device.for_lu("turn off.v"), {"Device": "lamp"}, w,
                            extended)) == ["moveto(lamp)", "switch_off(lamp)"]
    assert plan_local(device.for_lu("switch on.v"), {"Device": "lamp"}, w, extended
                      ).actions == ()
    cool = plan_local(library.get("heat-Cause_temperature_change").for_lu("chill.v"),
                      {"Item": "glass"}, w, extended)
    assert cool.failure.kind == "unachievable" and "cold(glass)" in cool.failure.message


def test_the_time_limit_holds_with_free_roles_in_a_large_world(library, extended):
    """Every role of Detaching left free in home.json: the grounding grows with 95 x 95
    bindings; planning stops near the limit with a timeout failure (E614)."""
    plan = plan_local(library.get("detach-Detaching"), {}, world("home"), extended,
                      timeout=0.5)
    assert plan.failure is not None and plan.failure.kind == "timeout", plan
    assert plan.failure.code == "E614" and "raise --timeout" in plan.failure.message
    assert plan.seconds < 2.0  # the limit and one step's grounding at most, on a busy machine


def test_the_focus_narrows_a_free_role_with_many_candidates(library, extended):
    """ "follow Alex" leaves the Goal free: any of the 95 entities. The focus keeps the
    ones near what is named, and the plan is as short as on the whole world."""
    from frameplan.planning.focus import focus

    w, meta, roles = world("home"), library.get("follow-Cotheme"), {"Cotheme": "alex"}
    goal = ground(meta, roles, w)
    assert len(goal.candidates[0]) == len(w.ids)
    part = focus(goal, w, extended, w.initial_state())
    assert part.narrowed and len(part.world.ids) < 10 and "alex" in part.world.ids
    narrow = plan_local(meta, roles, w, extended)
    whole = plan_local(meta, roles, w, extended, focused=False)
    assert narrow.failure is None and whole.failure is None
    assert len(narrow.actions) == len(whole.actions) >= 1


def test_the_focus_keeps_only_the_ready_helpers_of_an_action(library, extended):
    """Filling a basket in the household world: pouring needs a filled jug, and of the
    200-odd holdable things only the filled ones that can be poured (a drink, a food or a
    container: milk, juice, the water bottle, not the shampoo) are kept, with what holds
    them; the plan pours one of them."""
    from frameplan.planning.focus import focus

    w = world("household")
    meta, roles = library.get("fill-Filling"), {"Goal": "laundry_basket"}
    static = w.static_facts()
    filled = {a[1] for a in w.initial_state() if a[0] == "filled"}
    pourable = {e for e in filled if any((t, e) in static for t in ("drink", "food",
                                                                     "container"))}
    part = focus(ground(meta, roles, w), w, extended, w.initial_state())
    kept = set(part.world.ids)
    assert part.narrowed and pourable <= kept and len(kept) < 40
    assert "shampoo" in filled - kept
    plan = plan_local(meta, roles, w, extended)
    assert plan.failure is None, plan
    pours = [a for a in plan.actions if a.name == "pour"]
    assert len(pours) == 1 and pours[0].args[0] in pourable
    assert pours[0].args[1] == "laundry_basket"


def test_the_focus_keeps_what_the_goal_needs(library, kejia, extended):
    from frameplan.planning.focus import focus

    w = world("home")
    meta, roles = library.get("put-Placing"), {"Theme": "coke", "Goal": "fridge"}
    goal = ground(meta, roles, w)
    part = focus(goal, w, kejia, w.initial_state())
    # the robot's room (hallway), the kitchen holding the rest, one room to step out to
    assert set(part.world.ids) == {"coke", "cupboard", "fridge", "kitchen", "hallway",
                                   "living_room"}
    assert part.goal.restore == ("cupboard",)  # the goal itself says the fridge is closed
    heat = ground(library.get("heat-Cause_temperature_change").for_lu("heat.v"),
                  {"Item": "coke"}, w)
    part = focus(heat, w, extended, w.initial_state())
    # heat needs a heater: the microwave and the stove, none of them on yet, so all are
    # kept; not the switched-on lamps nor the fridge, where nothing gets hot
    assert {"microwave", "stove"} <= set(part.world.ids)
    assert not {"fridge", "floor_lamp", "kettle"} & set(part.world.ids)
    heated = plan_local(library.get("heat-Cause_temperature_change").for_lu("heat.v"),
                        {"Item": "coke"}, w, extended)
    assert heated.failure is None and "heat" in [a.name for a in heated.actions], heated
    whole = plan_local(meta, roles, w, kejia, focused=False)
    assert len(whole.actions) == len(plan_local(meta, roles, w, kejia).actions) == 9
    # standing at the fridge in the kitchen, the robot moves to the kitchen itself to put
    # the food down in the room (no step out and back in: moving needs only not being at)
    meta, roles, k = library.get("put-Placing"), {"Theme": "food", "Goal": "kitchen"}, \
        world("kitchen")
    focused = plan_local(meta, roles, k, extended)
    assert names(focused)[-2:] == ["moveto(kitchen)", "put_down(food)"]
    assert "moveto(living_room)" not in names(focused)
    assert len(plan_local(meta, roles, k, extended, focused=False).actions) == \
        len(focused.actions)


def test_world_file_errors_give_line_and_column(tmp_path):
    text = ('{"robot": {"at": "kitchen"},\n'
            ' "entities": [\n'
            '   {"id": "kitchen", "class": "room"},\n'
            '   {"id": "box", "class": "box", "state": ["closed", "ajar"]}]}\n')
    path = tmp_path / "w.json"
    path.write_text(text)
    with pytest.raises(KnowledgeFileError) as info:
        load_world(path)
    assert str(info.value).startswith(f"[E505] {path}:4:54: /entities/1/state/1: unknown "
                                      "state 'ajar'"), str(info.value)
    assert (info.value.line, info.value.col) == (4, 54)


def test_role_defaults_are_validated_against_framenet(tmp_path, lexicon):
    from frameplan.errors import ImportFormatError
    from frameplan.knowledge.role_defaults import load_role_defaults

    shipped = load_role_defaults(lexicon=lexicon)
    placing = shipped.for_frame("Placing", "put_back-Placing")
    assert placing["Goal"].back_of == "Theme" and placing["Source"].holder_of == "Theme"
    assert shipped.for_frame("Placing", "put_away-Placing")["Goal"].home_of == "Theme"
    assert shipped.for_frame("Placing", "put_down-Placing")["Goal"].default == "any"
    assert shipped.of_unit("put_down-Placing") == {"Goal"}
    assert not shipped.of_unit("put_back-Placing")  # a recovered Goal stays
    assert "Goal" not in shipped.for_frame("Placing", "put-Placing")
    assert shipped.for_frame("Filling")["Theme"].thing == "water"
    for line, reason in (("put_away-Placing\tGoal\thome:", "is not user, here"),
                         ("Filling\tTheme\tthing:hot water", "a thing is a word or a class noun"),
                         ("put_back-Placing\tGoal\tback:Cook", "Cook is not an element"),
                         ("put_away-Placin\tGoal\thome:Theme", "unknown FrameNet frame"),
                         ("put_away-Placing\tGoal\thome:Cook", "Cook is not an element")):
        path = tmp_path / "defaults.tsv"
        path.write_text(line + "\n", encoding="utf-8")
        with pytest.raises(ImportFormatError, match=reason):
            load_role_defaults(path, lexicon=lexicon)


def test_remedies_are_read_and_validated(tmp_path):
    from frameplan.errors import ImportFormatError
    from frameplan.knowledge.remedies import load_remedies

    shipped = load_remedies()
    assert shipped.of("dirty").for_thing("the cup") == "clean the cup"
    assert shipped.of("Wet").command == "dry {thing}" and shipped.of("purple") is None
    for text, reason in (("dirty\tclean it", "must name {thing} once"),
                         ("dirty\tclean {thing} with {rag}", "nothing else in braces"),
                         ("very dirty\tclean {thing}", "not one lowercase word"),
                         ("dirty\tclean {thing}\ndirty\twash {thing}", "has a remedy already"),
                         ("dirty clean {thing}", "is the separator a tab")):
        path = tmp_path / "remedies.tsv"
        path.write_text(text + "\n", encoding="utf-8")
        with pytest.raises(ImportFormatError, match=reason):
            load_remedies(path)


def test_the_focus_leaves_out_attaching_and_detaching_when_nothing_asks_for_them(
        library, extended):
    from frameplan.planning.focus import focus

    w = world("home")
    give = ground(library.get("give-Giving"), {"Theme": "coke", "Recipient": "emma"}, w)
    names = {a.name for a in focus(give, w, extended, w.initial_state()).robot.actions}
    # letting go and taking hold are put_down's and pick_up's; nothing is attached
    assert {"give", "pick_up", "put_down"} <= names and not {"attach", "detach"} & names
    attach = ground(library.get("attach-Attaching"), {"Item": "coke", "Goal": "fridge"}, w)
    names = {a.name for a in focus(attach, w, extended, w.initial_state()).robot.actions}
    assert "attach" in names
    plan = plan_local(library.get("give-Giving"), {"Theme": "coke", "Recipient": "emma"}, w,
                      extended)
    assert plan.failure is None and plan.actions[-1] == Action("give", ("coke", "emma"))


@pytest.mark.skipif(not hasattr(os, "fork"), reason="batch workers are forked processes")
def test_a_forked_batch_worker_keeps_its_deadlines():
    """The watchdog's thread does not survive a fork: a batch worker starts its own, so a
    search past its deadline is interrupted there too."""
    import select
    import signal
    import time

    import clingo

    from frameplan.planning.watchdog import WATCHDOG

    WATCHDOG.release(WATCHDOG.watch(clingo.Control(["--warn=none"]), time.perf_counter() + 60))
    read, write = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: twelve pigeons in eleven holes, far past a 0.2 s deadline
        answer = b"0"
        try:
            ctl = clingo.Control(["--warn=none"])
            ctl.add("base", [], "p(1..12). h(1..11). 1 { in(P,H) : h(H) } 1 :- p(P). "
                                ":- in(P,H), in(Q,H), P < Q.")
            ctl.ground([("base", [])])
            token = WATCHDOG.watch(ctl, time.perf_counter() + 0.2)
            answer = b"1" if ctl.solve().interrupted else b"2"
            WATCHDOG.release(token)
        finally:
            os.write(write, answer)
            os._exit(0)
    os.close(write)
    try:
        ready, _, _ = select.select([read], [], [], 20)
        got = os.read(read, 1) if ready else b""
    finally:
        if not got:
            os.kill(pid, signal.SIGKILL)
        os.waitpid(pid, 0)
        os.close(read)
    assert got == b"1"
