"""Household help tasks and chores on real data: spaCy, the shipped KB in SQLite, the
household world, the extended robot and clingo (the causes behind Test 2's failures)."""

from contextlib import contextmanager

import pytest

from frameplan import api
from frameplan.knowledge.hypernyms import Hypernyms
from frameplan.knowledge.importers import import_file
from frameplan.knowledge.kb import kb_directory
from frameplan.knowledge.reframenet import load_reframenet
from frameplan.knowledge.store import KnowledgeStore
from frameplan.knowledge.taxonomy import load_taxonomy
from frameplan.planning.global_plan import PlannerConfig
from frameplan.planning.goal import ground
from frameplan.planning.grounding import Grounder, GroundingFailure
from frameplan.planning.local import diagnose
from frameplan.planning.simulator import simulate


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    with KnowledgeStore(tmp_path_factory.mktemp("kb") / "kb.sqlite") as s:
        yield s


@pytest.fixture(scope="module")
def household():
    return api.resolve_world("household")


@pytest.fixture(scope="module")
def planner(parser, store):
    # the limits of the desires evaluation: 2 s per local plan, 40 sub-tasks per desire
    return api.load_planner("household", "extended", store=store, parser=parser,
                            open_knowledge=False,
                            config=PlannerConfig.round("SMR_1", timeout=2.0, budget=40))


def replays(plan, world):
    sim = simulate(plan.actions, world, api.load_robot("extended"))
    return sim.ok and sim.final == plan.final_state


def test_a_command_spacy_reads_as_a_noun_compound(parser):
    parsed = parser.parse("boil water")  # spaCy: the compound noun "boil water"
    frame = parsed.frames[0]
    assert frame.frame == "Apply_heat" and frame.role("Food").text == "water"
    assert parsed.clauses[0].text == "boil water"


def test_a_plural_pronoun_refers_to_a_mass_noun(parser):
    parsed = parser.parse_flow(["pick up the lego", "put them in the box"])
    theme = parsed.frames[1].role("Theme")
    assert theme.refers_to is not None and theme.cls == "Holdable_Obj"
    assert parsed.texts[0][slice(*theme.refers_to.span)] == "the lego"


def test_a_word_wordnet_lacks_denotes_its_kind(household):
    # ConceptNet lemmatises "clothes" to "clothe", which only the taxonomy's words know
    grounder = Grounder(household, load_taxonomy(), Hypernyms())
    ref = grounder.refer("Theme", "clothe", None, None, household.initial_state())
    assert not isinstance(ref, GroundingFailure)
    assert {"shirts", "socks", "coat"} <= set(ref.entities)


def test_a_free_parameter_only_negated_fluents_mention_is_not_chosen(lexicon, household):
    fill = load_reframenet(lexicon).for_frame("Filling")
    goal = ground(fill, {"Goal": "kettle"}, household)
    assert goal.free == ()  # "not grasping ?Theme" holds for some entity at any time
    assert "filled(kettle)" in str(goal.postcondition)


def test_a_bound_argument_that_no_effect_fits_is_diagnosed(lexicon, household):
    attach = load_reframenet(lexicon).for_frame("Attaching")
    goal = ground(attach, {"Item": "computer"}, household)  # the Goal is left free
    robot = api.load_robot("extended")
    assert diagnose(goal, robot, household, household.initial_state())[1].args[0] == \
        "computer"  # attach needs a holdable thing: no plan can exist


def test_cleaning_a_window_and_waiting_for_the_kettle(planner, household):
    window = planner.plan("the window is dirty", kind="desire")
    assert window.ok and replays(window, household)
    assert any(a.name in ("wipe", "wash") and "window" in a.args[0] for a in window.actions)
    tea = planner.plan("boil water", household)
    assert tea.ok and replays(tea, household)
    wait = next(s for s in tea.steps if s.text == "wait")
    assert wait.failure is None and wait.actions == ()  # the robot waits where it is
    assert [a.name for a in tea.actions][-1] == "switch_off"


def test_a_help_task_of_several_clauses_uses_its_decomposition(planner, household):
    plan = planner.plan("I am going out", kind="desire")  # → "get ready to go out"
    assert plan.ok and replays(plan, household)
    assert all("'get ready to go out'" in s.source for s in plan.steps)


def test_a_pronoun_after_a_recovered_place_refers_to_the_thing(planner, household):
    plan = planner.plan_task("bring me an aspirin", [
        "go to the bathroom", "open the medicine cabinet", "take out the aspirin",
        "close it", "bring it to me"], household)
    assert plan.ok and replays(plan, household)
    assert ("grasping", "robot", "aspirin") in plan.final_state


def test_tasks_are_found_by_normalised_title_after_exact_ones(tmp_path):
    other = tmp_path / "tasks.tsv"
    other.write_text("take bath\tfill the bathtub\n", encoding="utf-8")
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        import_file(store, kb_directory() / "household_tasks.tsv", "omics", table="tasks")
        import_file(store, other, "omics", table="tasks")
        # the exact title first, then the curated one its words normalise to
        assert [t.title for t in store.find_tasks("take bath")] == ["take bath",
                                                                   "take a bath"]


def test_chores_the_world_has_the_things_for(planner, household):
    text = (kb_directory() / "household_tasks.tsv").read_text(encoding="utf-8")
    rows = [line.split("\t") for line in text.splitlines()
            if line.strip() and not line.startswith("#")]
    chosen = {"change the bed linen", "do the laundry", "prepare a bath", "make tea"}
    for title, *steps in (r for r in rows if r[0] in chosen):
        plan = planner.plan_task(title, steps, household)
        assert plan.ok and replays(plan, household), (title, plan.failure)


def test_a_recovered_place_that_denotes_nothing_is_a_wrong_guess(parser, planner, household):
    steps = ["check the picnic basket", "take the apple"]
    assert parser.parse_flow(steps).frames[1].role("Source").rule == "recovered"
    plan = planner.plan_task("get an apple", steps, household)  # no basket in this home
    assert plan.ok and replays(plan, household)
    assert ("grasping", "robot", "apple") in plan.final_state


def test_dishes_are_tableware_and_plural_goals_that_hold_need_nothing(planner, household):
    grounder = Grounder(household, load_taxonomy(), Hypernyms())
    state = household.initial_state()
    dirty = grounder.refer("Theme", "the dirty dishes", None, None, state)
    assert {"dirty_plate", "dirty_cup", "pan"} == set(dirty.entities)
    assert grounder.refer("Theme", "the plates", None, None, state).entities == ("plates",)
    # twenty dishes, three dirty and three holding things: the rest are left out of the
    # problem, and more than three instances are planned in turn (12 actions, past the
    # horizon of one joint plan of ten)
    plan = planner.plan("wash the dishes", household)
    assert plan.ok and replays(plan, household)
    assert {("dirty", e) for e in ("dirty_plate", "dirty_cup", "pan")}.isdisjoint(
        plan.final_state)
    put = planner.plan("put the dirty dishes in the kitchen sink", household)
    assert put.ok and replays(put, household)


def test_things_in_a_car_are_reached_by_opening_it(planner, household):
    # a car and a first-aid kit were closed but not openable: what was in them was out of
    # reach, which the world loader now refuses
    plan = planner.plan("give me a hand with the bags", household)
    assert plan.ok and replays(plan, household)
    assert ("open", ("car",)) in [(a.name, a.args) for a in plan.actions]
    assert ("on", "shopping_bags", "counter") in plan.final_state or \
        any(f[0] == "on" and f[1] == "shopping_bags" for f in plan.final_state)


def test_a_virtualhome_name_written_as_one_word_is_grounded(planner, household):
    asked = planner.plan("find the cookingpot", household)  # a kettle is a pot too
    assert asked.status == "needs_clarification"
    assert {o.id for o in asked.clarification.options} == {"pot", "kettle"}
    plan = planner.plan("find the cookingpot on the stove", household)
    assert plan.ok and plan.actions[-1].args == ("pot",)


def test_a_word_of_a_name_is_no_state_and_the_bottle_is_the_one_just_mentioned(
        planner, household):
    grounder = Grounder(household, load_taxonomy(), Hypernyms())
    state = household.initial_state()
    # "hot" of the hot water bottle names it; it is not hot
    got = grounder.refer("Goal", "the hot water bottle", None, None, state)
    assert got.entities == ("hot_water_bottle",)
    # ... but not of "the hot water", which nothing in this world is
    assert isinstance(grounder.refer("Fluid", "the hot water", None, None, state),
                      GroundingFailure)
    # a class noun with the modifier names more than an id of the head alone
    assert grounder.refer("Theme", "a tea bag", None, None, state).entities == ("tea_bags",)
    assert grounder.refer("Theme", "the trash bag", None, None, state).entities == (
        "trash_bag",)  # an id over a class noun of as many words (the trash_bags)
    assert len(grounder.refer("Theme", "the bottle", None, None, state).entities) > 1
    plan = planner.plan("bring me a hot water bottle", household)
    assert plan.ok and replays(plan, household)
    close, bring = plan.steps[-2:]
    # "close the bottle" after "... into the hot water bottle" closes that bottle
    assert dict(close.bindings)["Containing_object"] == ("hot_water_bottle",)
    assert ("grasping", "robot", "hot_water_bottle") in plan.final_state
    assert str(bring.actions[-1]) == "moveto(alex)"


def test_put_away_and_put_back_put_a_thing_where_the_world_keeps_it(planner, household):
    plan = planner.plan("put away the puzzle", household)
    assert plan.ok and replays(plan, household)
    assert ("in", "puzzle", "toy_box") in plan.final_state
    (step,) = plan.steps
    assert [(r.role, r.entities, r.origin) for r in step.roles if r.role == "Goal"] == [
        ("Goal", ("toy_box",), "default")]
    # the remote is kept on the coffee table, where it is: nothing to do
    back = planner.plan("put the remote back", household)
    assert back.ok and back.actions == ()
    # "put" alone does not say where; nor does "put away" for a thing kept nowhere
    for text in ("put the puzzle", "put away the hot water bottle"):
        asked = planner.plan(text, household)
        assert asked.status == "needs_clarification", text
        assert asked.clarification.question.startswith("Where should I put"), text


def test_the_thing_in_the_place_said_when_the_bare_noun_names_another(planner, household):
    # the world's "milk" is in the fridge and its "bag" in the hallway; the bought milk is
    # in the shopping bag on the counter
    steps = ["take the milk from the bag", "put it in the fridge", "take the bread from the bag",
             "put it in the cupboard"]
    plan = planner.plan_task("put the groceries away", steps, household)
    assert plan.ok and replays(plan, household)
    assert {("in", "bought_milk", "fridge"), ("in", "bought_bread", "cupboard")} <= \
        plan.final_state
    # with nothing said about where, the bare noun's entity is the one meant
    take = planner.plan("take the milk", household)
    assert take.ok and ("grasping", "robot", "milk") in take.final_state


@pytest.mark.parametrize(("text", "role", "entities"), [
    # the world's "curtains" hang in the living room
    ("please close the curtains in the bedroom", "Container_portal", ("bedroom_curtains",)),
    # a Source says where the Theme is: the glasses on the nightstand, not also a glass
    ("could you fetch my glasses from the nightstand", "Theme", ("glasses",)),
    # spaCy tags "bear" a verb after "teddy" when a "to" PP follows
    ("take the teddy bear to the kids room", "Theme", ("teddy_bear",)),
])
def test_commands_of_our_own_ground_as_said(planner, household, text, role, entities):
    plan = planner.plan(text, household)
    assert plan.ok and replays(plan, household), plan.failure
    (step,) = plan.steps
    assert dict(step.bindings)[role] == entities


def test_moving_a_thing_where_it_already_is_needs_nothing(planner, household):
    plan = planner.plan("throw the empty bottles in the recycling box", household)
    assert plan.ok and plan.actions == ()
    moved = planner.plan("move the teddy bear to the bed", household)
    assert moved.ok and replays(moved, household)
    assert ("on", "teddy_bear", "bed") in moved.final_state



@contextmanager
def help_planner(parser, directory, help_rows):
    """A planner on a fresh store whose only help entries are ``help_rows``."""
    help_file = directory / "help.tsv"
    help_file.write_text("".join(f"{d}\t{t}\n" for d, t in help_rows), encoding="utf-8")
    with KnowledgeStore(directory / "kb.sqlite") as store:
        import_file(store, help_file, "omics", table="help")
        yield api.load_planner("household", "extended", store=store, parser=parser,
                               open_knowledge=False,
                               config=PlannerConfig.round("SMR_1", timeout=2.0))


def test_a_help_task_takes_what_it_leaves_unsaid_from_the_desire(parser, tmp_path, household):
    # "fetch" alone names nothing; the desire it meets names the book, as an earlier
    # clause of a flow would
    with help_planner(parser, tmp_path, [("I left my book in the garden", "fetch")]) as p:
        plan = p.plan("I left my book in the garden", household, kind="desire")
    assert plan.ok and replays(plan, household), plan.failure
    assert [str(a) for a in plan.actions][-2:] == ["pick_up(book)", "moveto(alex)"]
    [theme] = [r for r in plan.steps[-1].roles if r.role == "Theme"]
    assert theme.origin == "recovered" and "I left my book" in theme.where


def test_what_to_clean_or_to_fix_a_thing_to_is_never_the_planners_choice(parser, tmp_path,
                                                                        household):
    # "clean up" once washed the hallway (a holder default of an unsaid Theme counted as
    # its Source), and "sew" (recovering the shirt from the desire) attached the shirt
    # to the bedroom
    with help_planner(parser, tmp_path, [("tear in my shirt", "sew")]) as p:
        asked = p.plan("clean up", household)
        sewn = p.plan("tear in my shirt", household, kind="desire")
    assert asked.status == "needs_clarification" and not asked.actions
    assert "clean up" in asked.clarification.question
    assert not sewn.ok and "Goal is unspecified" in sewn.failure.message


def test_a_request_after_its_need_is_planned_and_food_is_no_drink(planner, household):
    # "to eat" inside "something to eat" was taken for a need said after the request, so
    # "I'm hungry, bring me something to eat" served a whole meal; juice was food
    plan = planner.plan("I'm hungry, bring me something to eat", household)
    assert plan.ok and replays(plan, household), plan.failure
    brought = next(a.args[0] for a in plan.actions if a.name == "pick_up")
    grounder = planner._grounder(household)
    assert "Food" in grounder.classes(brought) and "Drink" not in grounder.classes(brought)
    assert plan.actions[-1].args == (household.user,)
    assert "Drink" in grounder.classes("juice") and "Food" not in grounder.classes("juice")
    # a request that cannot be met says why, not that no help is known for the desire
    failed = planner.plan("bring me a unicorn, I am bored", household)
    assert failed.status == "failed" and "unicorn" in failed.failure.message
    assert failed.failure.code != "E706"


def test_a_desire_said_here_is_the_desire(planner, household):
    # "it is too dark in here" found no help entry: "it is too dark" has them
    plan = planner.plan("it is too dark in here", household)
    assert plan.ok and any(a.name == "switch_on" for a in plan.actions), plan.failure


def test_a_desire_the_world_already_meets_is_counted_apart(planner):
    """"the tv is still on", in a household world whose television is off: its help task
    needs no action. Test 2 counts it as met, and says how many of the met need none."""
    from frameplan.eval import desires as ds

    quiet = ds.plan_desire(planner, "the tv is still on", "curated", "SMR_1")
    assert quiet.planned and quiet.actions == 0 and quiet.help_task == "turn off the tv"
    thirsty = ds.plan_desire(planner, "I am thirsty", "curated", "SMR_1")
    assert thirsty.planned and thirsty.actions > 0
    rows = ds.summarize([quiet, thirsty])["sets"]["curated"]
    counts = next(iter(rows.values()))["rounds"]["SMR_1"]
    assert counts["help_tasksteps"] == 2 and counts["no_action"] == 1
    results = {"sets": {"curated": {quiet.split: {"rounds": {"SMR_1": counts}}}}}
    assert "1 need no action" in ds.desires_markdown(results, quiet.split)
