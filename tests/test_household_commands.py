"""frameplan's own household commands, planned end to end on real data: spaCy, the shipped
KB in SQLite, the household world, the extended robot and clingo. Each test names the
general cause it checks; the plans are replayed in the simulator."""

from contextlib import contextmanager

import pytest

from frameplan import api
from frameplan.knowledge.action_model import load_action_model
from frameplan.knowledge.importers import import_file
from frameplan.knowledge.store import KnowledgeStore
from frameplan.planning.global_plan import PlannerConfig
from frameplan.planning.plan import Action
from frameplan.planning.simulator import simulate


@pytest.fixture(scope="module")
def household():
    return api.resolve_world("household")


@contextmanager
def shipped_planner(parser, directory, world="household", robot="extended"):
    """A planner on a fresh store with the shipped KB only, round SMR_1."""
    with KnowledgeStore(directory / "kb.sqlite") as store:
        yield api.load_planner(world, robot, store=store, parser=parser,
                               open_knowledge=False,
                               config=PlannerConfig.round("SMR_1", timeout=5.0))


@pytest.fixture(scope="module")
def planner(parser, tmp_path_factory):
    with shipped_planner(parser, tmp_path_factory.mktemp("kb")) as planner:
        yield planner


def planned(planner, world, text):
    plan = planner.plan(text, world)
    assert plan.ok, (text, plan.status, plan.failure)
    sim = simulate(plan.actions, world, load_action_model("extended"))
    assert sim.ok and sim.final == plan.final_state, (text, sim.reason)
    return [str(a) for a in plan.actions]


def test_a_named_recipient_is_not_traded_for_an_unnamed_goal(planner, household):
    # Delivery: the Recipient has it, or it is in or on the Goal; mom was named
    actions = planned(planner, household, "deliver the package to mom")
    assert actions[-1] == "give(package,mom)"


def test_the_door_is_none_of_the_windows(planner, household):
    plan = planner.plan("go to the door", household)
    assert plan.status == "needs_clarification"
    options = {o.id for o in plan.clarification.options}
    assert options and all(o.endswith("door") for o in options), options


def test_the_same_words_of_a_stand_in_task_keep_their_entities(parser, shared_knowledge,
                                                             tmp_path, household):
    # "lock the front door" has the step "lock the door"; the open knowledge's tasks that
    # stand in for it ("lock door": close door ...) must mean the front door
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        planner = api.load_planner("household", "extended", store=store, parser=parser,
                                   config=PlannerConfig.round("SMR_1", timeout=5.0))
        actions = planned(planner, household, "lock the front door")
    assert "moveto(front_door)" in actions
    assert not any("kitchen_door" in a or "window" in a for a in actions), actions


def test_the_noun_as_said_beats_its_singular(planner, household):
    # the world has eyeglasses (glasses) and a drinking glass (glass)
    assert planned(planner, household, "find my glasses") == \
        ["moveto(glasses)", "find(glasses)"]


def test_coordinated_objects_are_all_brought(planner, household):
    actions = planned(planner, household, "bring me an orange and a banana")
    assert {"pick_up(orange)", "pick_up(banana)"} <= set(actions)
    assert actions[-1] == "moveto(alex)"


def test_a_name_before_a_thing_noun_is_a_modifier(planner, household):
    # the baby is a person of the world, the baby bottle a thing in the cupboard
    actions = planned(planner, household, "bring the baby bottle to mom")
    assert "pick_up(baby_bottle)" in actions and actions[-1] == "moveto(mom)"


def test_a_compound_said_as_one_word(planner, household):
    actions = planned(planner, household, "put the puzzle in the toybox")
    assert "put_down(puzzle)" in actions and "moveto(toy_box)" in actions


def test_a_bare_definite_noun_means_what_the_flow_mentioned(planner, household):
    # "take out the trash": ... take out the trash bag ..., carry the bag to the garage
    actions = planned(planner, household, "take out the trash")
    assert "pick_up(trash_bag)" in actions and "pick_up(bag)" not in actions
    assert actions[-2:] == ["moveto(garage)", "put_down(trash_bag)"]


def test_put_it_down_is_not_put_back_where_it_was_mentioned(planner, household):
    actions = planned(planner, household,
                      "take the trash bag to the garage and put it down")
    assert actions[-2:] == ["moveto(garage)", "put_down(trash_bag)"]


def test_over_to_is_one_path(parser, planner, household):
    frame = parser.parse("walk over to the sofa").frames[0]
    assert [(e.name, e.text) for e in frame.elements] == [("Goal", "over to the sofa")]
    assert planned(planner, household, "walk over to the sofa") == ["moveto(sofa)"]


def test_of_two_objects_the_first_is_the_dative(parser):
    # spaCy labels both "grandpa" and "glass" dobj
    frame = parser.parse("bring grandpa a glass of juice").frames[0]
    assert frame.role("Goal").text == "grandpa"
    assert frame.role("Theme").text == "a glass of juice"


def test_pouring_fills_the_goal_from_a_thing_poured(planner, household):
    actions = planned(planner, household, "pour the juice into a glass")
    assert "pour(juice,glass)" in actions and not any(a.startswith("wash") for a in actions)


def test_a_particle_verb_finds_the_task_worded_without_it(planner, household):
    # the KB has "tidy the kids room"; "tidy up the kids room" is the same frame instance
    plan = planner.plan("tidy up the kids room", household)
    assert plan.ok and "'tidy the kids room'" in plan.steps[0].source
    assert "put_down(toys)" in [str(a) for a in plan.actions]


def test_make_me_finds_the_task_make(planner, household):
    plan = planner.plan("make me a cup of coffee", household)
    assert plan.ok and "'make coffee'" in plan.steps[0].source


def test_the_simulator_refuses_to_put_a_thing_in_itself(household):
    robot = load_action_model("extended")
    state = household.initial_state()
    steps = [Action("moveto", ("kitchen",)), Action("moveto", ("bin",)),
             Action("open", ("bin",)), Action("find", ("trash_bag",)),
             Action("pick_up", ("trash_bag",)), Action("open", ("trash_bag",)),
             Action("moveto", ("trash_bag",)), Action("put_down", ("trash_bag",))]
    sim = simulate(steps, household, robot, state)
    assert not sim.ok and sim.failed == len(steps) - 1 and "itself" in sim.reason


def test_the_kettle_the_instruction_filled_is_poured(planner, household):
    # "make tea": boil water (fill the kettle ...), ..., pour the hot water into the cup
    actions = planned(planner, household, "make tea")
    assert "pour(kettle,cups)" in actions
    assert not any(a.startswith("pour(") and "kettle" not in a for a in actions)


def test_back_is_where_a_thing_without_a_home_was(planner, household):
    actions = planned(planner, household,
                      "take the watering jug, go to the kitchen and put the watering jug back")
    assert actions[-2:] == ["moveto(living_room)", "put_down(watering_jug)"]
    # "away" needs the home the hot water bottle does not have: the planner asks where
    assert planner.plan("put away the hot water bottle", household).status == \
        "needs_clarification"


def test_an_indefinite_thing_the_robot_holds_comes_first(planner, household):
    plan = planner.plan("feed the fish", household)
    assert plan.ok
    step = next(s for s in plan.steps if s.text == "put a little food in the tank")
    assert [str(a) for a in step.actions] == ["moveto(fish_tank)", "put_down(fish_food)"]


def test_heating_happens_in_a_heater_and_in_the_one_said(planner, household):
    # the fridge is switched on and holds the soup: it heats nothing; the device said is
    # an optional role that binds the goal only when the instruction names it
    actions = planned(planner, household, "heat the soup in the microwave")
    assert actions[-1] == "heat(soup,microwave)", actions
    heats = [a for a in planned(planner, household, "warm up the milk")
             if a.startswith("heat(")]
    assert len(heats) == 1 and heats[0].split(",")[1].rstrip(")") in {
        "microwave", "oven", "stove"}, heats


def test_a_goal_said_for_removing_is_where_the_thing_ends_up(planner, household):
    # Removing's Goal is optional: said, the trash bag is carried to the garage; unsaid
    # ("take the toys off the floor"), holding the toys is enough and nothing is asked
    actions = planned(planner, household, "take the trash bag out to the garage")
    assert "pick_up(trash_bag)" in actions and actions[-1] == "moveto(garage)", actions
    assert planned(planner, household, "take the toys off the floor")[-1] == "pick_up(toys)"


def test_the_steps_of_a_task_mean_what_the_instruction_named(planner, household):
    # "wipe the kitchen table" has the step "wipe the table": the kitchen table, not the
    # counter; "clean the bathroom" has "clean the sink": the one in the bathroom
    actions = planned(planner, household, "wipe the kitchen table")
    assert "wipe(kitchen_table)" in actions, actions
    actions = planned(planner, household, "clean the bathroom")
    assert "wash(bathroom_sink)" in actions and "wash(kitchen_sink)" not in actions, actions


def test_a_thing_poured_from_is_put_down_not_attached(planner, household):
    # attaching also lets go of a thing: after pouring from the water bottle the robot
    # used to tie it to the fridge, a plan of the same length as putting it down
    actions = planned(planner, household, "bring me a glass of water")
    assert "pour(water_bottle,glass)" in actions, actions
    assert not any(a.startswith("attach(") for a in actions), actions


def test_all_of_a_class_is_every_entity_of_it(planner, household):
    # the world has an entity called "curtains"; "all the curtains" are every curtain
    actions = planned(planner, household, "close all the curtains")
    assert {"close(curtains)", "close(bedroom_curtains)"} <= set(actions), actions
    assert planned(planner, household, "close the curtains in the living room") == [
        "moveto(curtains)", "close(curtains)"]


def test_a_wanted_thing_is_brought_to_whoever_wants_it(planner, household):
    # the thing was always brought to the speaker, also for "grandpa needs his glasses"
    assert planned(planner, household, "grandpa needs his glasses")[-1] == "moveto(grandpa)"
    assert planned(planner, household, "I need an aspirin")[-1] == "moveto(alex)"


def test_hangers_are_things_and_him_is_grandpa(planner, household):
    # WordNet's first sense of "hanger" is a worker who hangs things: the wardrobe's
    # hangers were a person, and "ask him" asked them
    assert planned(planner, household, "go to grandpa and ask him what he wants") == [
        "moveto(grandpa)", "tell(grandpa)"]


def test_people_by_what_they_do_and_wear(parser, tmp_path):
    # "the person raising their left arm" was the user (the words after "person" were
    # dropped); "in green pyjamas" was a place to look in
    home = api.resolve_world("home")
    with shipped_planner(parser, tmp_path, "home", "extended") as planner:
        assert planned(planner, home, "bring a drink to the person raising their left arm"
                       )[-1] == "moveto(emma)"
        actions = planned(planner, home, "find the person in green pyjamas and give him "
                                         "the toy car")
        assert actions[0] == "moveto(lucas)" and actions[-1] == "give(toy_car,lucas)"
        assert "find(milk)" in planned(planner, home,
                                       "bring me something to drink from the kitchen")


def test_a_glass_of_milk_is_the_milk(parser, tmp_path):
    # kejia cannot pour: "bring me a glass of milk" brought an empty glass
    home = api.resolve_world("home")
    with shipped_planner(parser, tmp_path, "home", "kejia") as planner:
        plan = planner.plan("bring me a glass of milk", home)
        assert plan.ok and "pick_up(milk)" in [str(a) for a in plan.actions], plan.actions
        # a full vessel named for the drink serves it: the headache world's water bottle
        plan = planner.plan("bring me a glass of water", api.resolve_world("headache"))
        assert plan.ok and "pick_up(water_bottle)" in [str(a) for a in plan.actions], plan


def test_go_and_get_and_can_i_have(planner, household):
    # "go and get the newspaper" asked where to go; "can I have X" had no help task
    assert planned(planner, household, "please go and get the newspaper")[-1] == \
        "pick_up(newspaper)"
    actions = planned(planner, household, "can I have a glass of juice")
    assert "pick_up(juice)" in actions and actions[-1] == "moveto(alex)", actions


def test_things_too_many_to_plan_together_are_planned_in_turn(parser, tmp_path):
    # five toys on the floor: picked up together and put in the box, the plan passes the
    # horizon; one by one it does not ("clean up toys" still plans them together)
    toys = api.resolve_world("toys")
    with shipped_planner(parser, tmp_path, "toys", "kejia") as planner:
        plan = planner.plan("put the toys in the toybox", toys)
        assert plan.ok, plan.failure
        puts = [a.args[0] for a in plan.actions if a.name == "put_down"]
        assert sorted(puts) == ["ball", "blocks", "doll", "teddy", "toy_car"], puts
        assert len(planner.plan("clean up toys", toys).actions) == 19


def test_a_thing_fetched_for_someone_is_brought_to_them(planner, household):
    # "for grandpa" was read as a Beneficiary Bringing ignores: it went to the speaker
    assert planned(planner, household, "fetch a pillow for grandpa")[-1] == "moveto(grandpa)"
    assert planned(planner, household, "bring a blanket for grandma")[-1] == "moveto(grandma)"


def test_a_cup_of_tea_is_made_when_there_is_none(planner, household):
    # "a cup of tea" was the tea bags (or an empty cup): with no tea to serve, the
    # knowledge's "make a cup of tea" is planned
    actions = planned(planner, household, "I would like a cup of tea")
    assert "switch_on(kettle)" in actions and "pick_up(tea_bags)" in actions, actions


def test_a_need_said_with_its_request_plans_the_request(planner, household):
    # "I am cold, bring me a blanket" is a desire; no help entry has its words, and the
    # request it comes with says what helps
    plan = planner.plan("I am cold, bring me a blanket", household)
    assert plan.ok and plan.kind == "desire", plan.failure
    assert [str(a) for a in plan.actions][-2:] == ["pick_up(blanket_on_bed)", "moveto(alex)"]


def test_next_to_a_thing_that_holds_nothing_is_where_it_stands(planner, household):
    # the television is no support: "next to the tv" was refused as a place
    actions = planned(planner, household, "put the remote next to the tv")
    assert actions[-2:] == ["moveto(living_room)", "put_down(remote)"], actions


def test_a_thing_fetched_and_put_elsewhere_is_not_brought_to_me_first(planner, household):
    actions = planned(planner, household, "fetch my slippers and put them by the bed")
    assert "moveto(alex)" not in actions and actions[-1] == "put_down(slippers)", actions


def test_where_is_a_thing_finds_it_and_tells(planner, household):
    # "where are my keys" was a desire with no help entry
    assert planned(planner, household, "Where are my keys?") == [
        "moveto(keys)", "find(keys)", "moveto(alex)", "tell(alex)"]


def test_is_there_a_thing_looks_for_it_there_and_tells(home_planner):
    # "is there milk in the fridge" was a desire with no help entry (E706)
    home = api.resolve_world("home")
    assert planned(home_planner, home, "is there any milk in the fridge?") == [
        "moveto(fridge)", "open(fridge)", "find(milk)", "close(fridge)", "moveto(alex)",
        "tell(alex)"]
    plan = home_planner.plan("is there beer in the cupboard", home)
    assert not plan.ok and "none is in or on 'the cupboard'" in plan.failure.message


@pytest.mark.parametrize("text, person, place", [
    ("guide Emma to the bathroom", "emma", "bathroom"),
    ("follow me to the kitchen", "alex", "kitchen"),
    ("escort Rose to the office", "rose", "office"),
    ("take Emma to the living room", "emma", "living_room"),
    ("bring Lucas to the kitchen", "lucas", "kitchen"),
])
def test_a_person_followed_or_guided_goes_along(home_planner, text, person, place):
    # Cotheme: near the person and at the Goal; the person was left behind (E613) before.
    # Bringing a person is guiding them (frame_equivalences.tsv): no person is carried
    # ("take Emma to the living room" failed with E704, Emma is no Holdable_Obj)
    home = api.resolve_world("home")
    assert planned(home_planner, home, text) == [
        f"moveto({person})", f"follow({person})", f"moveto({place})"]
    kejia = api.load_planner("home", "kejia").plan(text)
    assert kejia.failure is not None and kejia.failure.code == "E612"
    assert f"achieves following(robot,{person})" in kejia.failure.message


def test_the_person_told_is_who_the_pronoun_means(home_planner):
    # "her dinner" was the Addressee: no entity of class dinner (E704)
    home = api.resolve_world("home")
    assert planned(home_planner, home, "go to the bedroom, find Rose and tell her dinner "
                   "is ready")[-2:] == ["find(rose)", "tell(rose)"]


def test_a_request_means_a_thing_it_would_change(home_planner):
    # of several that fit, the ones for which the step is done already are not meant: the
    # solver took them before, with an empty plan ("it is dark": the kitchen light is on)
    home = api.resolve_world("home")
    state = home.initial_state()
    actions = planned(home_planner, home, "it is dark in here")
    assert actions and actions[-1].startswith("switch_on("), actions
    assert ("switched_off", actions[-1][10:-1]) in state
    assert planned(home_planner, home, "switch off the lamp")[-1] == "switch_off(floor_lamp)"
    assert planned(home_planner, home, "wash the cup")[-1].endswith("(blue_cup)")  # dirty
    assert "pick_up(red_cup)" in planned(home_planner, home, "put the cup in the sink")
    plan = home_planner.plan("turn on the lamp", home)  # two lamps are off: which one?
    assert plan.status == "needs_clarification"
    assert [o.id for o in plan.clarification.options] == ["bedside_lamp", "desk_lamp"]


def test_a_choice_left_open_is_asked_before_a_decomposition_binds_it(parser, shared_knowledge,
                                                                   tmp_path):
    # "turn on the light" is a VirtualHome task whose steps ("walk to light") took the first
    # light, the kitchen light, which is on; now the lights that are off are the options
    from frameplan.planning.dialogue import SessionStore, turn

    home = api.resolve_world("home")
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        planner = api.load_planner("home", "extended", store=store, parser=parser)
        sessions = SessionStore()
        plan, session = turn(planner, sessions, "turn on the light")
        assert plan.status == "needs_clarification"
        assert [o.id for o in plan.clarification.options] == ["bathroom_light",
                                                               "hallway_light"]
        plan, _ = turn(planner, sessions, "the one in the hallway", session=session)
        # "a light" is any one, so one that is off, with no question: the decomposition
        # had found the kitchen light, on already, and switched nothing on
        some = planner.plan("turn on a light", home)
    assert plan.ok and [str(a) for a in plan.actions][-1] == "switch_on(hallway_light)"
    assert any(s.via for s in plan.steps), "planned through the task's decomposition"
    assert simulate(plan.actions, home, load_action_model("extended")).ok
    assert some.ok and any(s.via for s in some.steps)
    assert [str(a) for a in some.actions][-1] in ("switch_on(bathroom_light)",
                                                  "switch_on(hallway_light)"), some.actions


@pytest.fixture(scope="module")
def home_planner(parser, tmp_path_factory):
    with shipped_planner(parser, tmp_path_factory.mktemp("kb"), world="home") as planner:
        yield planner


def test_cleaning_verbs_want_a_clean_thing_not_an_empty_one(home_planner):
    # Emptying: an empty mug already met "empty or clean"; clean.v and wash.v mean clean
    home = api.resolve_world("home")
    assert ("dirty", "mug") in home.initial_state() and ("empty", "mug") in \
        home.initial_state()
    for text in ("clean the mug", "wash the mug"):
        actions = planned(home_planner, home, text)
        assert actions and actions[-1] in ("wash(mug)", "wipe(mug)"), (text, actions)
    assert planned(home_planner, home, "empty the mug") == []  # it is empty


def test_a_general_object_is_what_its_words_after_it_say(home_planner):
    # "something cold to drink": the parser hung "to drink" on "get" once "cold" stood
    # between; "to drink from" asks for a vessel, not a drink
    home = api.resolve_world("home")
    state = home.initial_state()
    grounding = home_planner._grounder(home)
    taken = planned(home_planner, home, "get me something cold to drink")
    thing = next(a.split("(")[1].rstrip(")") for a in taken if a.startswith("pick_up"))
    assert "Drink" in grounding._classes[thing] and ("cold", thing) in state
    taken = planned(home_planner, home, "bring me something clean to drink from")
    vessel = next(a.split("(")[1].rstrip(")") for a in taken if a.startswith("pick_up"))
    assert "Drinking_vessel" in grounding._classes[vessel] and ("clean", vessel) in state
    assert "Drink" not in grounding._classes[vessel]


def test_a_request_said_before_its_need_is_planned(planner, household):
    # "bring me a blanket, I'm cold" was read as one desire no help entry knows
    for text in ("bring me a blanket, I am cold", "I am cold, bring me a blanket"):
        actions = planned(planner, household, text)
        assert actions[-1] == "moveto(alex)" and any("blanket" in a for a in actions), text


def test_a_package_named_for_its_food_is_that_food(planner, household):
    # "the cereal box" was the recycling box; a compound an entity is called by stays one
    actions = planned(planner, household, "bring me the cereal box")
    assert "pick_up(cereal)" in actions
    assert "pick_up(water_bottle)" in planned(planner, household, "bring me the water bottle")
    plan = planner.plan("bring me the empty milk carton", household)  # the milk is full
    assert plan.status == "failed" and plan.failure.kind == "grounding"


def test_what_the_speaker_did_is_no_step_but_says_what_it_means(planner, household):
    # "I dropped my pen" is no gesture to plan; its pen is what "it" of the request is
    actions = planned(planner, household, "I dropped my pen, can you get it")
    assert "pick_up(pen)" in actions and not any("alex" in a for a in actions)
    # a place the speaker misremembers still names the thing
    actions = planned(planner, household, "I left my keys in the kitchen, bring them to me")
    assert "pick_up(keys)" in actions and actions[-1] == "moveto(alex)"


def test_everything_is_every_thing_of_the_place_said(planner, household):
    state = household.initial_state()
    holdable = household.by_type["holdable"]
    there = {a[1] for a in state if a[0] in ("on", "in") and a[2] == "nightstand"
             and a[1] in holdable}  # not the bedside lamp
    actions = planned(planner, household, "bring me everything on the nightstand")
    taken = {a.split("(")[1].rstrip(")") for a in actions if a.startswith("pick_up")}
    assert len(there) > 1 and taken == there
    plan = planner.plan("clean everything", household)  # every thing of the house: no
    assert plan.status == "failed" and "needs a place" in plan.failure.message


@pytest.mark.parametrize(("text", "kind"), [
    ("bring me something to write with", "Writing_implement"),
    ("I need something to cut with", "Cutting_implement"),
    ("give me something to eat with", "Cutlery"),
    ("bring me something to read", "Reading_matter"),
    ("give me something to play with", "Toy"),
])
def test_a_purpose_says_what_kind_of_thing_is_wanted(planner, household, text, kind):
    # "to cut with" was read as the state "cut"; "to write with" gave the coffee
    actions = planned(planner, household, text)
    thing = next(a.split("(")[1].rstrip(")") for a in actions if a.startswith("pick_up"))
    assert kind in planner._grounder(household)._classes[thing], (text, thing)


def test_a_package_said_with_what_it_holds_is_that_thing(planner, household):
    # "find the box of tissues" found the lunch box (a box), and "it" then meant the box;
    # WordNet's first tissue is body tissue
    for text in ("bring me the box of tissues", "bring me a tissue"):
        actions = planned(planner, household, text)
        assert "pick_up(tissues)" in actions and not any("lunch_box" in a for a in actions)


def test_a_drink_asked_for_that_is_not_ready_is_made_for_whom_it_is_for(planner, household):
    # "bring grandma a cup of tea" failed: no tea was ready to serve
    actions = planned(planner, household, "bring grandma a cup of tea")
    assert any(a.startswith("pour(") and a.endswith(",cups)") for a in actions)
    assert actions[-1] == "moveto(grandma)" and "moveto(alex)" not in actions


def test_a_room_is_cleaned_by_its_steps_not_washed(planner, household):
    # the extended robot washed or wiped a room in one action ("clean the kitchen":
    # wash(kitchen)); a room is cleaned by the steps of cleaning it, and the toilet is the
    # plumbing fixture in the bathroom, not a room
    plan = planner.plan("clean the kitchen", household)
    assert plan.ok, plan.failure
    rooms = {e.id for e in household.entities if "room" in e.types}
    assert rooms and not any(a.name in ("wash", "wipe") and a.args[0] in rooms
                             for a in plan.actions), plan.actions
    assert all(s.source.startswith("household_tasks.tsv") for s in plan.steps), plan.steps
    assert "toilet" not in rooms
    actions = planned(planner, household, "clean the bathroom")
    assert {"wash(toilet)", "wipe(toilet)"} & set(actions), actions


def test_emptying_or_clearing_takes_out_what_is_in_or_on_it(planner, household):
    # "empty the trash can" wanted the bin empty, a state only pouring gives: the search
    # ran out of time; emptying or clearing a place takes away whatever is in or on it
    for text, place in (("empty the trash can", "bin"), ("clear the coffee table",
                                                         "coffee_table")):
        inside = {a[1] for a in household.initial_state()
                  if a[0] in ("in", "on") and a[2] == place}
        plan = planner.plan(text, household)
        assert plan.ok and inside, (text, plan.failure)
        left = {a[1] for a in plan.final_state if a[0] in ("in", "on") and a[2] == place}
        assert not left and {f"pick_up({x})" for x in inside} <= {str(a) for a in
                                                                   plan.actions}, text


def test_a_task_for_an_occasion_or_a_person_is_the_task(planner, household):
    # the knowledge words tasks without their occasion: "set the table for dinner" is
    # "set the table" ("the table" was read as a thing to put somewhere), and "make coffee
    # for grandma" is "make coffee" with grandma as its "me"
    plan = planner.plan("set the table for dinner", household)
    assert plan.ok and plan.steps[0].source.startswith("household_tasks.tsv"), plan.failure
    assert all("'set the table' step" in s.source for s in plan.steps)
    coffee = planned(planner, household, "make coffee for grandma")
    assert coffee[-1] == "moveto(grandma)", coffee


def test_filling_without_saying_with_what_fills_with_water(planner, household):
    # "fill the watering can" poured the coke into it: the unsaid Theme of Filling was
    # the solver's choice; a thing default names water (the full water bottle here)
    actions = planned(planner, household, "fill the watering can")
    assert "pour(water_bottle,watering_jug)" in actions, actions
    said = planned(planner, household, "fill the glass with juice")  # said: not water
    assert "pour(juice,glass)" in said, said


def test_what_is_poured_is_what_was_said(planner, household):
    # pouring filled the Goal with whatever full thing came first; what is poured from is
    # the Fluid said (the role default same:Fluid), which was full and is emptied
    actions = planned(planner, household, "pour the juice into the glass")
    assert "pour(juice,glass)" in actions and sum(a.startswith("pour(") for a in actions) == 1
    actions = planned(planner, household, "pour some water into the glass")
    assert "pour(water_bottle,glass)" in actions, actions
    # a bar of soap cannot be poured: no full thing stands in for it
    plan = planner.plan("pour the soap into the kitchen sink", household)
    assert not plan.ok and "soap" in plan.failure.message


def test_a_decomposition_that_undoes_the_instructions_meaning_is_not_taken(parser, tmp_path,
                                                                           household):
    # a task's steps written for another house put the toys in "the cabinet" (here the
    # bathroom's medicine cabinet); "put away" puts a thing where it is kept
    kb = tmp_path / "away_tasks.tsv"
    kb.write_text("put the toys away\twalk to the toys\tgrab the toys\twalk to the cabinet\t"
                  "put the toys in the cabinet\n", encoding="utf-8")
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        import_file(store, kb, "omics", table="tasks")
        planner = api.load_planner("household", "extended", store=store, parser=parser,
                                   open_knowledge=False)
        plan = planner.plan("put the toys away", household)
        assert plan.ok and ("in", "toys", "toy_box") in plan.final_state, \
            [str(a) for a in plan.actions]
        assert not any("medicine_cabinet" in str(a) for a in plan.actions)
        # a decomposition that moves the container moves what is in it: kept
        plan = planner.plan("take out the trash", household)
        assert plan.ok


def test_coffee_made_in_the_machine_is_brought_in_its_cup(planner, household):
    # the world has no brewing: the KB's last step brought the coffee beans' package from
    # the cupboard; the cup put under the machine is what is brought
    actions = planned(planner, household, "make me a coffee")
    assert actions[-2:] == ["pick_up(cups)", "moveto(alex)"], actions
    assert "pick_up(coffee)" not in actions


def test_a_glass_of_a_drink_poured_is_the_glass_filled_with_it(planner, household):
    # "pour a glass of milk" poured the milk into whatever container the solver took (the
    # fridge), and "pour me a glass of milk" wanted the speaker filled (E612)
    for text, drink in (("pour a glass of milk", "milk"), ("pour me a glass of milk", "milk"),
                        ("pour Emma a glass of juice", "juice")):
        actions = planned(planner, household, text)
        assert f"pour({drink},glass)" in actions, (text, actions)
        assert sum(a.startswith("pour(") for a in actions) == 1, (text, actions)


def test_a_drink_to_pour_that_the_world_lacks_is_said(planner, household):
    # the Fluid that the Source's default is taken from had been left out when it denoted
    # nothing: "pour a glass of water" in the home poured the milk
    plan = planner.plan("pour a glass of lemonade", household)
    assert plan.failure is not None and plan.failure.code == "E704", plan.failure
    assert "lemonade" in plan.failure.message


def test_a_thing_returned_to_a_person_is_given_back(planner, household):
    # "return" is Placing, whose Goal is a place: "to Emma" failed (E704, no Supportable_Obj
    # or Containable_Obj or Room); the curated row Placing -> Giving reads her as the
    # Recipient
    actions = planned(planner, household, "return the remote to Emma")
    assert actions[-1] == "give(remote,emma)", actions


def test_a_drink_poured_with_no_place_said_goes_into_a_glass(planner, household):
    # the unsaid Goal was the solver's pick, the fridge the milk stood in; a person the
    # verb serves ("pour me some juice") had been the Goal, to be filled (E612)
    for text, drink in (("pour the milk", "milk"), ("pour me some juice", "juice")):
        actions = planned(planner, household, text)
        assert f"pour({drink},glass)" in actions, (text, actions)


def test_a_plural_too_large_to_plan_names_its_entities(planner, household):
    # "the dishes" are every piece of tableware in the house: no plan of twelve actions
    # moves them all, and more than eight are not planned one by one. The failure had been
    # E613 "No plan of at most 12 actions", which said nothing of why
    plan = planner.plan("put the dishes in the dishwasher", household)
    assert plan.failure is not None and plan.failure.code == "E617", plan.failure
    assert "Theme" in plan.failure.message and "glass" in plan.failure.message


def test_a_desire_said_of_a_place_is_helped_there(planner, household):
    # "it is dark in the bedroom" had no help entry of its own (E706); the help of "it is
    # dark" is planned there, not with whichever light is off first (the kitchen's)
    for room in ("bedroom", "kitchen"):
        actions = planned(planner, household, f"it is dark in the {room}")
        assert actions[-1] == f"switch_on({room}_light)", (room, actions)


def test_a_state_complained_of_is_remedied(home_planner):
    # "the cup is dirty" had no help entry (E706); its remedy "clean the cup" (remedies.tsv)
    # is planned, on the cup that is dirty; one that fails says why
    home = api.resolve_world("home")
    assert planned(home_planner, home, "the cup is dirty")[-1].endswith("(blue_cup)")
    assert planned(home_planner, home, "the towel is wet")[-1].endswith("(towel)")
    plan = home_planner.plan("the room is cold", home)
    assert plan.failure is not None and plan.failure.code == "E706"
    assert "remedy 'heat the room' failed" in plan.failure.message, plan.failure.message
    assert home_planner.plan("the cup is purple", home).failure.code == "E706"


@pytest.mark.parametrize("text, tail", [
    # a support or a container said as the Goal: the thing ends up on or in it
    ("bring the plates to the dining table", ["moveto(dining_table)", "put_down(plates)"]),
    ("carry the book to the desk", ["moveto(desk)", "put_down(book)"]),
    ("bring the apple to the fridge", ["put_down(apple)", "close(fridge)"]),
    # a room: the robot is there with the thing held
    ("bring the book to the kitchen", ["pick_up(book)", "moveto(kitchen)"]),
])
def test_a_thing_brought_to_a_table_is_put_on_it(planner, household, text, tail):
    actions = planned(planner, household, text)
    assert actions[-len(tail):] == tail, actions


@pytest.mark.parametrize("text", ["wash a cup", "wash the dirty cup, turn off the tap and dry it"])
def test_what_is_dried_is_not_the_tap_turned_off_before(planner, household, text):
    # "dry it" after "turn off the tap": the tap is nothing one dries (the taxonomy's
    # recover_classes of Cause_to_be_dry), the cup washed before is
    actions = planned(planner, household, text)
    assert actions[-1] == "wipe(dirty_cup)", actions


def test_things_washed_are_the_dirty_ones_not_all_of_the_class(planner, household):
    # of the clothes, three are said to be dirty: those, not every shirt, shoe and coat
    # whose state the world does not say; and a towel or a pillbox is no piece of clothing
    state = household.initial_state()
    actions = planned(planner, household, "wash the clothes")
    washed = {a.partition("(")[2].rstrip(")") for a in actions
              if a.startswith(("wash(", "wipe("))}
    assert washed and all(("dirty", e) in state for e in washed), actions
    assert not washed & {"dirty_towels", "pill_box", "shoes"}


def test_the_table_to_set_is_asked_and_the_steps_use_the_answer(planner):
    # "set the table" is read as placing the table, which means nothing to ground; the
    # steps' "the table" took the counter. The user's "the table" is theirs to choose
    from frameplan.planning.dialogue import SessionStore, turn

    sessions = SessionStore()
    plan, session = turn(planner, sessions, "set the table")
    assert plan.status == "needs_clarification"
    options = [o.id for o in plan.clarification.options]
    assert "dining_table" in options and "kitchen_table" in options
    plan, _ = turn(planner, sessions, "the dining table", session=session)
    assert plan.ok, plan.failure
    assert "put_down(plates)" in [str(a) for a in plan.actions]
    placed = [str(a) for a in plan.actions]
    assert placed[placed.index("put_down(plates)") - 1] == "moveto(dining_table)", placed


def test_leaving_a_room_asks_where_to_go_and_goes_there(planner):
    from frameplan.planning.dialogue import SessionStore, turn

    sessions = SessionStore()
    plan, session = turn(planner, sessions, "leave the kitchen")
    assert plan.status == "needs_clarification"
    assert plan.clarification.question == "Where should I go from the kitchen?"
    plan, _ = turn(planner, sessions, "to the living room", session=session)
    assert plan.ok and [str(a) for a in plan.actions][-1] == "moveto(living_room)", plan.failure


def test_a_device_too_loud_is_turned_off(home_planner):
    # remedies.tsv: "loud" is undone by turning the thing off (had no help entry: E706)
    import json
    from importlib import resources

    from frameplan.planning.world import world_from_dict

    data = json.loads(resources.files("frameplan.knowledge.data").joinpath(
        "worlds/home.json").read_text("utf-8"))
    for entity in data["entities"]:
        if entity["id"] == "television":
            entity["state"] = ["on"]
    home = world_from_dict(data, "home-tv-on.json", home_planner.taxonomy)
    assert planned(home_planner, home, "the tv is too loud")[-1] == "switch_off(television)"


def test_no_question_comes_before_a_failure(home_planner):
    # "the table" is open, but the home has no tray: the failure, not "Which table?"
    plan = home_planner.plan("bring a tray to the table", api.resolve_world("home"))
    assert plan.status == "failed" and plan.failure.code == "E704", plan.status
    assert "tray" in plan.failure.message


@pytest.mark.parametrize("text, action", [
    ("wash the dirty cup", "wash(dirty_cup)"), ("rinse the dirty plate", "wash(dirty_plate)"),
    ("wipe the dirty cup", "wipe(dirty_cup)")])
def test_a_verb_that_names_an_action_is_done_with_it(planner, household, text, action):
    # washing and wiping both make the cup clean; between plans of one length the solver
    # picked either: the verb's own action is the one done
    actions = planned(planner, household, text)
    assert actions[-1] == action, actions
    washed = planned(planner, household, "wash the clothes")
    assert not [a for a in washed if a.startswith("wipe(")], washed


def test_a_thing_moved_to_what_holds_nothing_says_why_it_cannot(planner, household):
    # a window is neither a support nor a container: "No plan of at most 12 actions"
    # (E613) after the whole search; now the definition's precondition says why, at once
    plan = planner.plan("move the chair to the window", household)
    assert plan.failure is not None and plan.failure.code == "E615", plan.failure
    assert "support(bedroom_window)" in plan.failure.message
    assert planned(planner, household, "move the chair to the kitchen")[-1] == \
        "put_down(chair)"
