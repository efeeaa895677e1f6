"""The global planner end to end on real data: spaCy parses, the shipped KB in SQLite,
Re-FrameNet definitions solved with clingo, the shipped worlds and robots.

Every planned result is checked again here in the simulator from the world's start state.
"""

import json
import time
from contextlib import contextmanager

import pytest

from frameplan import api
from frameplan.cli import main
from frameplan.knowledge.importers import import_file
from frameplan.knowledge.store import KnowledgeStore
from frameplan.planning.global_plan import PlannerConfig
from frameplan.planning.simulator import simulate


@pytest.fixture(scope="module")
def store(tmp_path_factory):
    with KnowledgeStore(tmp_path_factory.mktemp("kb") / "kb.sqlite") as s:
        yield s


@pytest.fixture(scope="module")
def planner(parser, store):
    return api.load_planner("home", "kejia", store=store, parser=parser, open_knowledge=False)


def world(name):
    return api.resolve_world(name)


@contextmanager
def planner_with_tasks(parser, path, name, rows, world_name="home"):
    """A planner on the shipped knowledge and the tasks ``rows`` (an OMICS file ``name``)."""
    kb = path / name
    kb.write_text("".join(f"{row}\n" for row in rows), encoding="utf-8")
    with KnowledgeStore(path / "kb.sqlite") as store:
        import_file(store, kb, "omics", table="tasks")
        yield api.load_planner(world_name, store=store, parser=parser, open_knowledge=False)


def names(plan):
    return [str(a) for a in plan.actions]


def replays(plan, w, robot="kejia"):
    """The plan runs in the simulator from the start state and ends in its final state."""
    sim = simulate(plan.actions, w, api.load_robot(robot))
    return sim.ok and sim.final == plan.final_state


def test_clean_up_toys_is_the_papers_first_case_study(planner):
    w = world("toys")
    plan = planner.plan("clean up toys", w)
    assert plan.ok and plan.kind == "task" and replays(plan, w)
    first, second = plan.steps
    assert first.text == "pick up toys from the floor" and first.primitive == "pick_up"
    assert second.text == "put toys in the toybox" and second.meta_task == "put-Placing"
    assert all("paper_tasks.tsv" in s.source and "'clean up toys'" in s.source
               for s in plan.steps)
    toys = {"ball", "blocks", "doll", "teddy", "toy_car"}  # toy blocks are toys too
    assert {a.args[0] for a in first.actions if a.name == "pick_up"} == toys
    assert {("in", t, "toybox") for t in toys} <= plan.final_state
    assert names(plan)[-1] == "close(toybox)"  # the toybox was closed at the start


def test_cleaning_up_a_floor_picks_up_what_lies_on_it(planner):
    # kejia cannot wash: "clean up the floor" failed (no primitive achieves
    # empty(kids_room_floor)); cleaning up a floor is clearing it of what lies there
    w = world("toys")
    plan = planner.plan("clean up the floor", w)
    assert plan.ok and replays(plan, w), plan.failure
    lying = {a[1] for a in w.initial_state() if a[0] == "on" and a[2] == "kids_room_floor"}
    assert lying and {a.args[0] for a in plan.actions if a.name == "pick_up"} == lying
    assert not any(a[0] == "on" and a[2] == "kids_room_floor" for a in plan.final_state)


def test_a_person_named_like_a_thing_is_the_person_for_equivalent_tasks(planner):
    # WordNet's "Rose" is a rose wine: giving it to Rose found no equivalent task for
    # kejia (which cannot hand things over), though giving it to Lucas did
    w = world("home")
    for name in ("rose", "lucas"):
        plan = planner.plan(f"take the ball and give it to {name.title()}", w)
        assert plan.ok and replays(plan, w), (name, plan.failure)
        assert str(plan.actions[-1]) == f"moveto({name})"


def test_what_an_instruction_says_not_to_do_is_not_done(planner):
    # "don't open the fridge" opened the fridge, "do not bring me the coke" brought it
    w = world("home")
    for text in ("don't open the fridge", "do not bring me the coke",
                 "never open the front door"):
        plan = planner.plan(text, w)
        assert plan.status == "failed" and not plan.actions, (text, plan.actions)
        assert plan.failure.code == "E713" and "not to do" in plan.failure.message
    plan = planner.plan("go to the kitchen and don't open the fridge", w)
    assert plan.ok and [str(a) for a in plan.actions] == ["moveto(kitchen)"], plan.actions
    assert planner.parser.parse("don't open the fridge").frames[0].negated
    assert not planner.parser.parse("open the fridge").frames[0].negated


def test_a_plan_that_does_what_the_instruction_forbids_fails(planner):
    # "bring me the coke but do not open the cupboard" opened the cupboard the coke is in:
    # a negated clause was only left out of the steps, never checked against the plan
    w = world("home")
    plan = planner.plan("bring me the coke but do not open the cupboard", w)
    assert plan.status == "failed" and not plan.actions
    assert plan.failure.code == "E715" and "open(cupboard)" in plan.failure.message
    # what the plan does not need is no obstacle
    plan = planner.plan("bring me the coke but don't open the fridge", w)
    assert plan.ok and "open(cupboard)" in [str(a) for a in plan.actions]
    # "without" says it too: the cupboard had been opened again after the coke was brought
    plan = planner.plan("bring me the coke without opening the cupboard", w)
    assert plan.failure is not None and plan.failure.code == "E715"
    assert "not to open the cupboard" in plan.failure.message
    plan = planner.plan("go to the kitchen without waking Emma", w)
    assert plan.ok and [str(a) for a in plan.actions] == ["moveto(kitchen)"], plan.actions


def test_i_have_a_headache_is_the_papers_second_case_study(planner):
    w = world("headache")
    plan = planner.plan("I have a headache", w)
    assert plan.ok and plan.kind == "desire" and replays(plan, w)
    # the first help task ("with pain medication") evokes no frame; the second ("give them
    # an aspirin") needs a give action kejia lacks, so an equivalent task plans it
    assert all("give them an aspirin" in s.source for s in plan.steps)
    assert all("give someone an object" in s.source for s in plan.steps)
    assert names(plan)[:4] == ["moveto(medicine_cabinet)", "open(medicine_cabinet)",
                               "find(aspirin)", "pick_up(aspirin)"]
    assert {("grasping", "robot", "aspirin"), ("at", "robot", "alex")} <= plan.final_state


def test_a_robot_that_can_give_gives_the_aspirin_itself(parser, store):
    extended = api.load_planner("headache", "extended", store=store, parser=parser,
                               open_knowledge=False)
    plan = extended.plan("I have a headache")
    assert plan.ok and replays(plan, extended.world, "extended")
    assert plan.steps[-1].primitive == "give" and names(plan)[-1] == "give(aspirin,alex)"
    assert ("has", "alex", "aspirin") in plan.final_state


def test_multi_clause_command_runs_as_a_flow(planner):
    w = world("home")
    plan = planner.plan("go to the kitchen, take the coke and bring it to me", w)
    assert plan.ok and replays(plan, w)
    assert [s.text for s in plan.steps] == ["go to the kitchen", "take the coke",
                                            "bring it to me"]
    assert names(plan)[0] == "moveto(kitchen)"
    assert plan.steps[2].bindings == (("Theme", ("coke",)), ("Goal", ("alex",)))
    assert {("grasping", "robot", "coke"), ("at", "robot", "alex")} <= plan.final_state
    assert ("closed", "cupboard") in plan.final_state  # taken from the cupboard, closed again


@pytest.mark.parametrize("text, person", [
    ("bring Lucas a coke", "lucas"),
    ("go to the sitting person in the kids room", "lucas"),
    ("bring the coke to the person in the red jacket", "emma"),
    ("go to the lying person", "rose"),
])
def test_persons_are_grounded_by_name_pose_and_clothes(planner, text, person):
    plan = planner.plan(text, world("home"))
    assert plan.ok and names(plan)[-1] == f"moveto({person})"


@pytest.mark.parametrize("text, expected", [
    ("bring me a drink", "milk"),  # any entity whose class is a drink
    ("bring me the apple on the counter", "apple"),
    ("pick up the dirty cup", "blue_cup"),
])
def test_objects_are_grounded_by_class_relation_and_state(planner, text, expected):
    plan = planner.plan(text, world("home"))
    assert plan.ok and f"pick_up({expected})" in names(plan)


@pytest.mark.parametrize("text, goal", [
    ("put the teddy on the kids bed", "kids_bed"),  # not also the bed: the longest name
    ("put the toy car on the kids shelf", "kids_shelf"),  # spaCy: shelf an npadvmod
    ("put the keys on the coat rack", "coat_rack"),  # spaCy: rack a verb conjunct
])
def test_a_noun_compound_the_tagger_splits_is_one_place(planner, text, goal):
    plan = planner.plan(text, world("home"))
    assert plan.ok and names(plan)[-2:][0] == f"moveto({goal})"


@pytest.mark.parametrize("text, role, words", [
    ("take the apple on the shelf", "Theme", "none is on 'the shelf'"),
    ("bring me the green cup", "Theme", "no 'cup' is green"),
    ("give the coke to the dancing person", "Recipient", "no person"),
])
def test_a_role_that_denotes_nothing_is_a_grounding_failure(planner, text, role, words):
    plan = planner.plan(text, world("home"))
    assert plan.status == "failed" and plan.failure.kind == "grounding"
    assert f"{role} '" in plan.failure.message and words in plan.failure.message
    assert plan.actions == ()


def test_a_failing_step_is_replaced_by_an_equivalent_task(parser, store, planner):
    w = world("home")
    plan = planner.plan("give the coke to Emma", w)  # kejia cannot give
    assert plan.ok and replays(plan, w)
    assert all("'give someone an object'" in s.source and "for 'give the coke to Emma'"
               in s.source for s in plan.steps)
    assert names(plan)[-1] == "moveto(emma)" and ("grasping", "robot", "coke") in \
        plan.final_state
    # without FrameNet (the AM round) no equivalent task is found
    am = api.load_planner("home", "kejia", store=store, parser=parser, open_knowledge=False,
                          config=PlannerConfig.round("AM"))
    failed = am.plan("give the coke to Emma", w)
    assert failed.status == "failed" and failed.failure.kind == "rfn"


def test_semantic_equivalence_of_the_papers_example(planner, parser):
    se = planner.equivalence

    def frame(text):
        parsed = parser.parse(text)
        return parsed.frames[0], parsed.texts[0]

    give, take = frame("give someone an object"), frame("take an object to someone")
    corr = se.match(*give, *take)
    assert corr is not None and corr.element("Recipient") == "Goal"
    assert se.match(*take, *give) is not None
    assert se.match(*frame("give them an aspirin"), *give) is not None
    assert se.match(*frame("give Lucas the glass"), *frame("give Emma the glass")) is None
    assert se.match(*frame("open the fridge"), *frame("close the fridge")) is None
    assert se.match(*frame("take the cup"), *frame("take the aspirin")) is None
    assert se.match(*frame("walk to the kitchen"), *frame("go to the kitchen")) is not None


def test_a_resolved_pronoun_is_equivalent_by_its_antecedent(planner, parser):
    se = planner.equivalence
    flow = parser.parse_flow(["go to the kettle", "switch it on"])
    step = next(f for f in flow.frames if f.item == 1)
    assert step.role("Device").rule == "pronoun"

    def title(text):
        parsed = parser.parse(text)
        return parsed.frames[0], parsed.texts[0]

    assert se.match(step, flow.texts[1], *title("switch on the kettle")) is not None
    assert se.match(step, flow.texts[1], *title("turn on the light")) is None
    assert se.match(step, flow.texts[1], *title("switch on the computer")) is None
    # an unresolved "it" (a title of the knowledge) is still any thing
    assert se.match(*title("switch on the computer"), *title("switch it on")) is not None


def test_a_step_that_cannot_be_done_does_not_try_tasks_about_other_things(planner):
    w = world("home")
    plan = planner.plan("turn on the kettle", w)  # kejia cannot switch things on
    assert plan.status == "failed" and plan.failure.code == "E612"
    assert "'switch on the kettle'" in plan.failure.message
    # the knowledge's "switch on the kettle" (go to the kettle, switch it on) is tried, but
    # no task about a light stands in for its "switch it on"
    assert planner._calls == 1  # tasks solved for this instruction


def test_a_step_no_action_can_do_is_not_sought_again_inside_its_stand_ins(parser, tmp_path):
    rows = ("turn off the light\tgo to the light\tswitch off the light",
            "switch off the light\twalk to the light\tturn off the light",
            "turn the light off\tfind the light\tswitch off the light")
    with planner_with_tasks(parser, tmp_path, "lights_tasks.tsv", rows) as planner:
        plan = planner.plan("turn off the kitchen light")  # kejia cannot switch things off
        assert plan.status == "failed" and plan.failure.code == "E612"
        assert plan.failure.message.startswith(
            "No primitive of robot kejia achieves switched_off(kitchen_light). (equivalent "
            "tasks tried and failed: 'turn off the light'")
        # each stand-in ends in switching the light off, which no state the robot can bring
        # about makes possible: the five decompositions (two shipped) are each tried once,
        # for the instruction, and not again for the same step inside one another (18)
        assert planner._calls == 5


def test_the_se_index_parses_only_titles_a_step_could_match(parser, tmp_path):
    kb = tmp_path / "chores_tasks.tsv"
    # verbs that evoke none of the frames the plan looks up (dust.v is Placing's, and
    # Placing with a person as its Goal is Giving)
    chores = [f"{verb} the {thing}" for verb in ("water", "paint", "iron", "fold", "sweep",
                                                 "mow", "polish", "wash")
              for thing in ("plants", "fence", "shirts")]
    kb.write_text("".join(f"{c}\tfind the {c.split()[-1]}\n" for c in chores),
                  encoding="utf-8")
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        import_file(store, kb, "omics", table="tasks")
        planner = api.load_planner("home", store=store, parser=parser, open_knowledge=False)
        plan = planner.plan("give the coke to Emma")
        index = planner._tasks
        assert plan.ok and index.size > len(chores)
        # only titles whose verb could evoke Giving or an equivalent frame were parsed
        assert index.parsed_texts and not index.parsed_texts & set(chores)
        assert "give someone an object" in index.parsed_texts


def test_a_task_that_refers_to_itself_terminates_with_a_global_failure(parser, tmp_path):
    rows = ("tidy the house\ttidy the house", "prepare the party\tget ready for the party",
            "get ready for the party\tprepare the party")
    with planner_with_tasks(parser, tmp_path, "loops_tasks.tsv", rows) as planner:
        for text, loop in (("tidy the house", "tidy house → tidy house"),
                           ("prepare the party", "prepare party → get ready for party → "
                                                 "prepare party")):
            plan = planner.plan(text)
            assert plan.status == "failed" and plan.failure.kind == "global"
            assert plan.failure.code == "E705" and loop in plan.failure.message


def test_roles_recovered_from_the_step_flow_need_smr_1(parser, tmp_path):
    kb = tmp_path / "doll_tasks.tsv"
    kb.write_text("store the doll\topen the toybox\tput the doll\n", encoding="utf-8")
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        import_file(store, kb, "omics", table="tasks")
        full = api.load_planner("toys", store=store, parser=parser, open_knowledge=False)
        plan = full.plan("store the doll")
        assert plan.ok and ("in", "doll", "toybox") in plan.final_state
        # the explanation names where the recovered role came from
        goal = next(r for r in plan.steps[1].roles if r.role == "Goal")
        assert (goal.text, goal.entities, goal.origin, goal.source, goal.where) == (
            "the toybox", ("toybox",), "recovered", "the toybox", "step 1 'open the toybox'")
        assert plan.steps[0].via[0].file == "doll_tasks.tsv"
        smr0 = api.load_planner("toys", store=store, parser=parser, open_knowledge=False,
                                config=PlannerConfig.round("SMR_0", ask=False))
        failed = smr0.plan("store the doll")
        assert failed.failure.kind == "grounding" and "Goal is unspecified" in \
            failed.failure.message
        # asking (the default), the instruction's own unsaid place is a question instead
        asking = api.load_planner("toys", store=store, parser=parser, open_knowledge=False,
                                  config=PlannerConfig.round("SMR_0"))
        question = asking.plan("store the doll")
        assert question.status == "needs_clarification" and question.actions == ()
        assert question.clarification.question == "Where should I store the doll?"


@pytest.mark.parametrize("round_name, kind", [("AM", "rfn"), ("FN", "rfn"),
                                              ("SMR_0", None), ("SMR_1", None)])
def test_rounds_switch_what_the_planner_may_use(parser, store, round_name, kind):
    planner = api.load_planner("toys", store=store, parser=parser, open_knowledge=False,
                               config=PlannerConfig.round(round_name))
    plan = planner.plan("clean up toys")
    assert (plan.failure.kind if plan.failure else None) == kind
    # "go to" is no verb of the action model, but a FrameNet synonym of its "move"
    go = planner.plan("go to the kids room")
    assert go.ok == (round_name != "AM")


def test_no_help_task_known_is_a_global_failure(planner):
    plan = planner.plan("I feel sad about the weather", world("home"))
    assert plan.kind == "desire" and plan.failure.kind == "global"


def test_a_help_tables_desire_is_planned_as_a_desire(planner):
    w = world("kitchen")
    as_desire = planner.plan("feel thirsty", w, kind="desire")
    assert as_desire.ok and as_desire.kind == "desire" and as_desire.decomposed
    assert ("grasping", "robot", "beer") in as_desire.final_state
    assert not planner.plan("go to the kitchen", w).decomposed


def test_cli_plan_text_and_batch(tmp_path, capsys):
    db = str(tmp_path / "kb.sqlite")
    assert main(["--db", db, "plan", "--world", "toys", "--json", "clean up toys"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "planned" and out["type"] == "task" and out["failure"] is None
    assert out["actions"][0] == {"name": "moveto", "args": ["ball"]}
    assert {"text", "meta_task", "actions", "source"} <= set(out["steps"][0])
    src = tmp_path / "in.jsonl"
    src.write_text('{"id": 1, "text": "I have a headache", "world": "headache"}\n'
                   '{"id": 2, "text": "count the apples"}\n'
                   '{"id": 3, "text": "bring me the cup"}\n', encoding="utf-8")
    dst = tmp_path / "out.jsonl"
    assert main(["--db", db, "plan", str(src), "-o", str(dst)]) == 0
    lines = [json.loads(x) for x in dst.read_text(encoding="utf-8").splitlines()]
    assert [x["id"] for x in lines] == [1, 2, 3]
    assert lines[0]["status"] == "planned" and lines[0]["type"] == "desire"
    assert lines[1]["status"] == "failed" and lines[1]["failure"]["kind"] == "rfn"
    # a batch cannot answer: the question is the line's result
    assert lines[2]["status"] == "needs_clarification" and lines[2]["actions"] == []
    assert [o["id"] for o in lines[2]["options"]] == ["red_cup", "blue_cup"]
    bad = tmp_path / "bad.jsonl"
    bad.write_text('{"id": 1, "text": ""}\n', encoding="utf-8")
    assert main(["--db", db, "plan", str(bad), "-o", str(tmp_path / "x.jsonl")]) == 2
    assert "E302" in capsys.readouterr().err and not (tmp_path / "x.jsonl").exists()


def test_a_batch_in_two_processes_plans_as_one_process_does(planner):
    texts = ["go to the kitchen", "bring me the coke", "open the fridge",
             "put the beer in the fridge", "count the apples", "pick up the beer",
             "take the coke to the sofa", "close the fridge", "find the beer",
             "go to the sofa", "bring me the cup", "walk to the table",
             "grab the coke", "get the beer from the fridge", "go to the door",
             "put the coke on the table"]
    requests = [api.parse_plan_request({"id": i, "text": t, "world": "kitchen"})
                for i, t in enumerate(texts)]
    one = api.plan_instructions(planner, requests)
    two = api.plan_instructions(planner, requests, jobs=2)
    assert [x["id"] for x in two] == list(range(len(texts)))
    assert [(x["status"], len(x["actions"])) for x in two] == \
        [(x["status"], len(x["actions"])) for x in one]
    assert sum(x["status"] == "planned" for x in two) >= 10
    # the child answered before it finished leaving; it is reaped once gone
    for _ in range(200):
        api._reap()
        if not api._EXITING:
            break
        time.sleep(0.01)
    assert not api._EXITING
    bad = [*requests, api.parse_plan_request({"id": 99, "text": "go", "world": "nowhere"})]
    with pytest.raises(api.FrameplanError):
        api.plan_instructions(planner, bad, jobs=2)


def test_batch_processes_take_long_runs_first_and_every_request_once():
    runs = api._Runs(155, 2)
    taken = []
    while run := runs.take():
        taken.append(run)
    assert [i for r in taken for i in r] == list(range(155))
    sizes = [len(r) for r in taken]
    assert sizes == sorted(sizes, reverse=True) and sizes[0] == 39
    assert min(sizes[:-1]) >= api.MIN_RUN
    runs = api._Runs(40, 2)
    runs.take()
    runs.stop()  # a failed process stops the others taking more
    assert not runs.take()


def test_an_error_in_a_batch_worker_reaches_the_caller(planner, monkeypatch):
    # the request is planned in a forked child or in this process: its typed error, or
    # any other exception, is raised here after every child was waited for
    requests = [api.parse_plan_request({"id": i, "text": "go to the sofa", "world": "kitchen"})
                for i in range(16)]
    real = api.plan_instruction

    def failing(planner, request, worlds=None):
        if request.id == 12:
            raise api.FrameplanError("line 12 is bad", code="E999")
        return real(planner, request, worlds)

    monkeypatch.setattr(api, "plan_instruction", failing)
    with pytest.raises(api.FrameplanError, match="line 12 is bad"):
        api.plan_instructions(planner, requests, jobs=2)

    def crashing(planner, request, worlds=None):
        if request.id == 12:
            raise ZeroDivisionError("boom")
        return real(planner, request, worlds)

    monkeypatch.setattr(api, "plan_instruction", crashing)
    with pytest.raises((RuntimeError, ZeroDivisionError), match="boom"):
        api.plan_instructions(planner, requests, jobs=2)


def test_case_studies_still_plan_with_the_open_knowledge_imported(parser, tmp_path,
                                                                  shared_knowledge):
    """The default knowledge: the shipped KB and the open knowledge files in one store."""
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        planner = api.load_planner("toys", store=store, parser=parser,
                                   open_knowledge=shared_knowledge)
        assert store.stats().tasks > 1000
        toys = planner.plan("clean up toys")
        headache = planner.plan("I have a headache", world("headache"))
        assert toys.ok and headache.ok
        assert "paper_tasks.tsv" in toys.steps[0].source
        assert ("grasping", "robot", "aspirin") in headache.final_state


def test_what_the_robot_cannot_do_fails_and_a_capable_robot_plans(parser, store, planner):
    w = world("home")
    kejia = planner.plan("turn on the television", w)
    assert kejia.failure.kind == "local" and "switched_on(television)" in kejia.failure.message
    extended = api.load_planner("home", "extended", store=store, parser=parser,
                                open_knowledge=False)
    on = extended.plan("turn on the television")
    assert on.ok and names(on)[-1] == "switch_on(television)" and replays(on, w, "extended")
    # only the elements the definition reads are grounded: the message is no entity
    told = extended.plan("tell Emma that dinner is ready")
    assert told.ok and names(told)[-1] == "tell(emma)"


def test_a_destination_left_unsaid_is_a_question_or_a_grounding_failure(parser, store,
                                                                        planner):
    asked = planner.plan("walk", world("home"))
    assert asked.status == "needs_clarification" and asked.clarification.role == "Goal"
    assert asked.clarification.question == "Where should I walk?"
    quiet = api.load_planner("home", "kejia", store=store, parser=parser,
                             open_knowledge=False, config=PlannerConfig(ask=False))
    plan = quiet.plan("walk")
    assert plan.failure.kind == "grounding" and plan.failure.code == "E711"
    assert "Goal is unspecified" in plan.failure.message


def test_a_step_already_done_needs_no_action(planner):
    plan = planner.plan("close the cupboard", world("home"))  # it is closed
    assert plan.ok and plan.actions == ()


@pytest.mark.parametrize(("text", "thing"), [
    ("could you get me an apple", "apple"),  # Getting has no Beneficiary: as Bringing
    ("I want a coke", "coke"),  # a wanted thing is brought
    ("I would like a banana", "banana"),
    ("bring me something to eat", None),  # "to eat" says what it is: no eating to plan
])
def test_what_the_speaker_wants_is_brought_to_them(planner, text, thing):
    w = world("home")
    plan = planner.plan(text, w)
    assert plan.ok and replays(plan, w), plan.failure
    assert names(plan)[-1] == "moveto(alex)"
    held = {a[2] for a in plan.final_state if a[:2] == ("grasping", "robot")}
    if thing is not None:
        assert held == {thing}
    else:
        (food,) = held
        classes = planner._grounder(w).classes(food)
        assert "Food" in classes and "Drink" not in classes


def test_what_a_general_word_is_said_to_be_like_is_no_other_thing(planner, parser):
    # "something sweet" is no beer: the desire's own help tasks (chocolate, cake) fail in
    # the home world, and their failure is the answer, not a desire only like it
    plan = planner.plan("I want something sweet", world("home"))
    assert not plan.ok and plan.failure.code == "E709"
    assert "chocolate" in plan.failure.message and "beer" not in plan.failure.message
    assert not plan.actions
    sweet, beer, food = (parser.parse(t).frames[0] for t in
                         ("I want something sweet", "I want a beer", "I want something"))
    match = planner.equivalence.match
    assert match(sweet, "I want something sweet", beer, "I want a beer") is None
    assert match(food, "I want something", beer, "I want a beer") is not None
    assert match(food, "I want something", sweet, "I want something sweet") is not None
    hot = parser.parse("I want something hot to drink").frames[0]
    assert match(hot, "I want something hot to drink", sweet, "I want something sweet") \
        is None
    # with no help task of its own, the thing it wants is what it fails on
    plan = planner.plan("I want something hot to drink", world("home"))
    assert not plan.ok and plan.failure.code == "E704"
    assert "nothing is hot" in plan.failure.message


def test_a_desire_to_do_something_wants_no_thing(parser):
    from frameplan.planning.global_planner import _wanted_thing

    # WordNet has a noun "wake" (an island): the infinitive is still an event
    assert _wanted_thing(parser.parse("I need to wake up early tomorrow")) is None
    assert _wanted_thing(parser.parse("I need a pen")) == ("a pen", "me")


def test_a_general_word_with_a_colour_is_a_thing_of_that_colour(planner):
    w = world("home")
    plan = planner.plan("give me something red", w)
    assert plan.ok and replays(plan, w), plan.failure
    assert ("grasping", "robot", "red_cup") in plan.final_state


def test_a_place_the_thing_moved_shares_a_room_with_needs_no_question(planner):
    w = world("home")
    # the plate is in the kitchen: of the two sinks, the kitchen's
    plan = planner.plan("pick up the dirty plate and put it in the sink", w)
    assert plan.ok and replays(plan, w)
    assert ("in", "dirty_plate", "kitchen_sink") in plan.final_state
    # with nothing moved the choice is the user's, and two tables of the kitchen still ask
    for text in ("go to the sink", "put the apple on the table"):
        assert planner.plan(text, w).status == "needs_clarification", text


def test_a_stand_in_that_leaves_the_step_undone_and_untouched_fails(parser, tmp_path):
    # kejia has no switch primitive. A task of the light in general, whose steps walk to
    # a lamp that is off already, stood in for "turn off the kitchen light" and left the
    # kitchen light on; the step's own definition now says what a stand-in must achieve
    rows = ("turn off the light\twalk to the bedroom\twalk to the lamp\tswitch off the lamp",)
    with planner_with_tasks(parser, tmp_path, "lights_tasks.tsv", rows) as planner:
        plan = planner.plan("turn off the kitchen light")
        assert not plan.ok and plan.failure.code == "E612"
        assert "switched_off(kitchen_light)" in plan.failure.message
        assert "'turn off the light'" in plan.failure.message  # tried, and named
        # the same task still plans what it says itself
        plan = planner.plan("turn off the light")
        assert plan.ok and names(plan) == ["moveto(bedroom)", "moveto(bedside_lamp)"]


def test_a_stand_in_that_acts_on_the_things_is_kept(planner):
    # kejia cannot hand over (has(emma,coke) is no effect of its primitives): the KB's
    # "give someone an object" brings the coke to her, which is what was meant
    w = world("home")
    plan = planner.plan("give the coke to Emma", w)
    assert plan.ok and replays(plan, w)
    assert names(plan)[-1] == "moveto(emma)" and ("grasping", "robot", "coke") in \
        plan.final_state
    # also when the robot holds it already, from the clause before
    plan = planner.plan("take the book from the bookcase and give it to Rose", w)
    assert plan.ok and names(plan)[-1] == "moveto(rose)"


def test_a_room_said_before_the_noun_is_where_the_thing_is(planner):
    w = world("home")
    # the only cabinet is the bathroom's medicine cabinet: not "the kitchen cabinet"
    plan = planner.plan("open the kitchen cabinet", w)
    assert plan.failure.code == "E704" and "no cabinet is in the kitchen" in \
        plan.failure.message
    plan = planner.plan("open the bathroom cabinet", w)
    assert plan.ok and names(plan) == ["moveto(medicine_cabinet)", "open(medicine_cabinet)"]
    # a room word of the entity's own name still names it
    plan = planner.plan("go to the kitchen table", w)
    assert plan.ok and names(plan) == ["moveto(kitchen_table)"]


def test_something_to_eat_is_eaten_as_it_is_and_at_hand(planner):
    # the raw eggs in the fridge were "something to eat"; an ingredient is not, and of the
    # rest what lies in the open comes before what is shut in the cupboard
    w = world("home")
    plan = planner.plan("bring me something to eat", w)
    assert plan.ok and replays(plan, w)
    assert len(plan.actions) == 4 and names(plan)[1:] == ["find(apple)", "pick_up(apple)",
                                                          "moveto(alex)"]
    # "a snack" where no entity is one: something to eat
    plan = planner.plan("get me a snack", w)
    assert plan.ok and any(a.name == "pick_up" and a.args[0] in ("apple", "banana", "bread")
                           for a in plan.actions)
    assert "pick_up(eggs)" not in names(plan)


def test_an_instruction_whose_meaning_holds_already_takes_no_steps(planner):
    # the KB's "put the milk in the fridge" takes it out to put it back; "close the door"
    # walks to the closed door: what the clause means holds, so nothing is to be done
    w = world("home")
    for text in ("put the milk in the fridge", "close the fridge"):
        plan = planner.plan(text, w)
        assert plan.ok and plan.actions == (), (text, names(plan))
    # when it does not hold, the knowledge's steps are followed as before
    plan = planner.plan("put the apple in the fridge", w)
    assert plan.ok and replays(plan, w) and ("in", "apple", "fridge") in plan.final_state


def test_a_thing_named_after_another_beside_it_is_part_of_it(planner):
    # the pen is in the desk_drawer, which the world keeps in the office beside the desk:
    # "the pen from the desk" denoted nothing ("none is in or on 'from the desk'")
    w = world("home")
    plan = planner.plan("could you get me the pen from the desk", w)
    assert plan.ok and replays(plan, w)
    assert "pick_up(pen)" in names(plan)
    assert names(plan)[-2:] == ["close(desk_drawer)", "moveto(alex)"]
    # a thing of the same prefix elsewhere is not a part: the coffee is no coffee table's
    plan = planner.plan("take the remote from the coffee", w)
    assert not plan.ok
    # where the speaker is wrong about the place, the reason names the place as said
    plan = planner.plan("take the coke out of the fridge", w)
    assert plan.failure.code == "E704"
    assert plan.failure.message.endswith("none is in or on 'the fridge'.")


def test_a_cupboard_is_left_open_between_steps_that_reach_into_it(planner):
    """Each step's local plan closes again what it opened; three steps into the same
    cupboard then opened it three times. It is opened once and closed once, the walk back
    to close it in between is gone, and the plan ends in the same state."""
    w = world("home")
    plan = planner.plan_task("get a plate", ["walk to the plate", "find the plate",
                                             "grab the plate"], w)
    assert plan.status == "planned", plan.failure
    acts = names(plan)
    assert acts.count("open(cupboard)") == 1 and acts.count("close(cupboard)") == 1, acts
    assert acts == ["moveto(cupboard)", "open(cupboard)", "moveto(plates)", "find(plates)",
                    "pick_up(plates)", "close(cupboard)"]
    assert replays(plan, w)
    assert [str(a) for s in plan.steps for a in s.actions] == acts  # each step shows its own


def test_what_a_step_asks_for_is_never_dropped(planner):
    """"open the fridge, close the fridge, open the fridge": closing and opening again is
    what was asked, though the plan would end the same without it."""
    w = world("home")
    plan = planner.plan_task("air the fridge", ["open the fridge", "close the fridge",
                                                "open the fridge"], w)
    assert plan.status == "planned", plan.failure
    assert [a for a in names(plan) if a.endswith("(fridge)") and "move" not in a] == [
        "open(fridge)", "close(fridge)", "open(fridge)"]


def test_things_put_in_turn_leave_the_box_open_until_the_last(planner):
    """"put all the toys in the toy box", one toy at a time: each toy's plan closed the box
    that the next one opened again; now it is opened once and closed at the end."""
    w = world("toys")
    plan = planner.plan("put all the toys in the toy box", w)
    assert plan.status == "planned", plan.failure
    toys = {"ball", "blocks", "doll", "teddy", "toy_car"}
    assert {("in", t, "toybox") for t in toys} <= plan.final_state and replays(plan, w)
    acts = names(plan)
    assert acts.count("open(toybox)") == 1 and acts.count("close(toybox)") == 1
    assert acts[-1] == "close(toybox)" and len(acts) == 27  # 35 when closed after each


def test_what_is_thrown_away_goes_in_the_trash_can(planner):
    """"throw away" and "discard": the Goal left unsaid is the trash can, and the thing ends
    up in it, the can closed again. A world with no trash can only has it taken."""
    w = world("home")
    plan = planner.plan("throw away the banana", w)
    assert plan.status == "planned", plan.failure
    assert names(plan)[-4:] == ["moveto(trash_can)", "open(trash_can)", "put_down(banana)",
                                "close(trash_can)"]
    assert ("in", "banana", "trash_can") in plan.final_state and replays(plan, w)
    assert names(planner.plan("discard the newspaper", w))[-2:] == [
        "put_down(newspaper)", "close(trash_can)"]
    toys = world("toys")
    held = planner.plan("throw away the ball", toys)
    assert held.status == "planned" and names(held)[-1] == "pick_up(ball)"
    assert ("grasping", "robot", "ball") in held.final_state


@pytest.mark.parametrize("text, ending", [
    ("come here", ["moveto(alex)"]),
    ("go to the kitchen and come back here", ["moveto(kitchen)", "moveto(alex)"]),
    ("go to the kitchen, take the coke and bring it here", ["pick_up(coke)", "moveto(alex)"]),
    # unsaid, where one comes back to is the speaker (it asked "Where should I come back?")
    ("come back", ["moveto(alex)"]),
    ("go to the bedroom then come back", ["moveto(bedroom)", "moveto(alex)"]),
    ("go to the kitchen, take the coke and come back", ["pick_up(coke)", "moveto(alex)"]),
])
def test_here_is_where_the_speaker_is(planner, text, ending):
    # the robot starts in the hallway, Alex is in the living room: "here" is Alex's place,
    # not wherever the robot stands when it reaches that clause
    w = world("home")
    plan = planner.plan(text, w)
    assert plan.ok and replays(plan, w)
    got = names(plan)
    assert [a for a in got if a in ending] == ending and got[-1] == ending[-1]


@pytest.mark.parametrize("text, thing, place", [
    ("move the apple to the kitchen table", "apple", "kitchen_table"),
    ("move the remote onto the counter", "remote", "counter"),
])
def test_moving_a_thing_puts_it_there(planner, text, thing, place):
    # read as Motion, "move the apple ..." failed: no plan moves the robot as the apple
    w = world("home")
    plan = planner.plan(text, w)
    assert plan.ok and replays(plan, w)
    assert names(plan)[-2:] == [f"moveto({place})", f"put_down({thing})"]
    assert ("on", thing, place) in plan.final_state


def test_a_place_phrase_wins_over_back(planner):
    # "place" has no particle "back" (as "put back" has): the adverb had taken the Goal,
    # and "back" denoted nothing; the mug is on the desk, the cupboard is closed
    w = world("home")
    plan = planner.plan("place the mug back in the cupboard", w)
    assert plan.ok and replays(plan, w)
    assert names(plan)[-3:] == ["open(cupboard)", "put_down(mug)", "close(cupboard)"]


@pytest.mark.parametrize("text, place", [
    ("take the novel to the kitchen and put it back where it belongs", "bookcase"),
    ("take the novel to the kitchen and place it back", "bookcase"),
    ("take the remote to the kitchen, then put it back where you found it", "coffee_table"),
])
def test_back_where_it_belongs_is_its_place(planner, parser, text, place):
    # "where it belongs" was a Goal that denotes nothing (and "belongs" a step of its own,
    # Possession); "place it back" had the Goal "back"
    assert [f.frame for f in parser.parse(text).frames] == ["Bringing", "Placing"]
    w = world("home")
    plan = planner.plan(text, w)
    assert plan.ok and replays(plan, w)
    thing = plan.actions[0].args[0]
    assert names(plan)[-2:] == [f"moveto({place})", f"put_down({thing})"]


def test_here_as_a_place_is_the_speakers_place(planner):
    w = world("home")
    plan = planner.plan("put the red cup here", w)
    assert plan.ok and replays(plan, w)
    assert names(plan)[-2:] == ["moveto(living_room)", "put_down(red_cup)"]


def test_a_compound_noun_is_not_whatever_shares_its_head_word(planner):
    # home has a coffee machine and no washing machine: the socks do not go in the coffee
    # machine, and the failure names the washing machine
    plan = planner.plan("put the socks in the washing machine", world("home"))
    assert not plan.ok and plan.failure.code == "E704"
    assert "no entity of class washing machine" in plan.failure.message
    # the trash is still the trash can's (no compound said)
    assert planner.plan("open the trash", world("home")).actions[-1].args == ("trash_can",)


@pytest.mark.parametrize("text, name", [("give the cup to Zorblax", "Zorblax"),
                                        ("bring the red cup to George", "George")])
def test_a_name_no_one_of_the_world_has_is_no_one(planner, text, name):
    # a name the tagger takes for a person's is not whichever person comes first (the
    # user): the cup is not given to Alex
    plan = planner.plan(text, world("home"))
    assert not plan.ok and plan.failure.code == "E704"
    assert f"nothing called {name} in the world" in plan.failure.message
    assert planner.plan("bring the red cup to Emma", world("home")).actions[-1].args == ("emma",)


def test_a_goal_after_conjoined_objects_is_the_verbs(planner, parser):
    # spaCy hangs "to the kitchen" on "the remote": read so, it was Taking of one thing
    # ("the newspaper and the remote to the kitchen"), and the remote was dropped
    text = "take the newspaper and the remote to the kitchen"
    frame = parser.parse(text).frames[0]
    assert frame.frame == "Bringing"
    assert {e.name: e.text for e in frame.elements}["Goal"] == "to the kitchen"
    w = world("home")
    plan = planner.plan(text, w)
    assert plan.ok and replays(plan, w)
    got = names(plan)
    assert {"pick_up(newspaper)", "pick_up(remote)"} <= set(got) and got[-1] == "moveto(kitchen)"


def test_a_goal_on_the_object_is_the_verbs(planner, parser):
    # spaCy hangs "to the kitchen table" on "the cookbook": the robot picked the cookbook
    # up and stopped (Taking, Theme "the cookbook to the kitchen table")
    text = "take the cookbook to the kitchen table"
    frame = parser.parse(text).frames[0]
    assert frame.frame == "Bringing"
    assert {e.name: e.text for e in frame.elements} == {"Theme": "the cookbook",
                                                        "Goal": "to the kitchen table"}
    w = world("home")
    plan = planner.plan(text, w)
    assert plan.ok and replays(plan, w)
    # Bringing to a thing one puts things on: the cookbook ends up on it (manipulation.rfn)
    assert names(plan)[-2:] == ["moveto(kitchen_table)", "put_down(cookbook)"]
    # a "to" PP that completes its noun stays with it
    frame = parser.parse("bring me the key to the car").frames[0]
    assert {e.name: e.text for e in frame.elements}["Theme"] == "the key to the car"


def test_a_number_says_how_many(planner):
    # home has one apple, two cups and five toys: "two apples" brought the one apple
    w = world("home")
    plan = planner.plan("bring me two apples", w)
    assert not plan.ok and plan.failure.code == "E704"
    assert "2 are asked for and only 1 is in the world" in plan.failure.message
    plan = planner.plan("take two toys to the hallway", world("toys"))
    assert plan.ok and replays(plan, world("toys"))
    assert len([a for a in plan.actions if a.name == "pick_up"]) == 2
    plan = planner.plan("bring me 2 cups", w)
    assert plan.ok and {a.args[0] for a in plan.actions if a.name == "pick_up"} == {
        "red_cup", "blue_cup"}


def test_each_thing_of_a_list_is_grounded(planner):
    w = world("home")
    plan = planner.plan("bring the ball, the doll and the teddy to the kitchen", w)
    assert plan.ok and replays(plan, w)
    assert {a.args[0] for a in plan.actions if a.name == "pick_up"} == {"ball", "doll", "teddy"}


def test_a_pronoun_for_things_is_no_person_in_the_equivalence_search(planner):
    # "them" may stand for people, but here it is the keys: the KB's "give someone an
    # object" stands in for it as for "give the keys to me" (it failed with E612 has(...))
    w = world("home")
    plan = planner.plan("find the keys and give them to me", w)
    assert plan.ok and replays(plan, w)
    assert names(plan)[-2:] == ["pick_up(keys)", "moveto(alex)"]


def test_a_step_said_after_another_is_done_first(planner):
    # "after you open the desk drawer" was the Time of Placing, and the opening inside it
    # was left out as part of what the element says; it is a step, and the one done first
    w = world("home")
    plan = planner.plan("put the novel on the desk after you open the desk drawer", w)
    names = [str(a) for a in plan.actions]
    assert plan.ok and replays(plan, w), plan.failure
    assert names[:2] == ["moveto(desk_drawer)", "open(desk_drawer)"], names
    assert names[-1] == "put_down(novel)", names
    # its pronoun is the later step's thing: no step of its own
    plan = planner.plan("bring me the apple once you find it", w)
    assert plan.ok and [str(a) for a in plan.actions].count("find(apple)") == 1
