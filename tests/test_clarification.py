"""Questions and answers on real data: spaCy parses, the shipped KB in SQLite, clingo, the
shipped home (a red cup on the kitchen table, a blue cup in the kitchen sink), sessions."""

import json

import pytest

from frameplan import api
from frameplan.cli import main
from frameplan.errors import SessionError
from frameplan.knowledge.importers import import_file
from frameplan.knowledge.store import KnowledgeStore
from frameplan.planning.dialogue import SessionStore, turn
from frameplan.planning.global_plan import PlannerConfig
from frameplan.planning.simulator import simulate


@pytest.fixture(scope="module")
def planner(parser, tmp_path_factory):
    with KnowledgeStore(tmp_path_factory.mktemp("kb") / "kb.sqlite") as store:
        yield api.load_planner("home", "kejia", store=store, parser=parser,
                               open_knowledge=False)


def names(plan):
    return [str(a) for a in plan.actions]


def test_the_cup_with_two_cups_asks_which_with_both_options(planner):
    plan = planner.plan("bring me the cup")
    assert plan.status == "needs_clarification" and plan.failure is None
    assert plan.actions == () and not plan.ok
    question = plan.clarification
    assert question.kind == "ambiguous" and question.role == "Theme"
    assert [o.id for o in question.options] == ["red_cup", "blue_cup"]
    assert question.question == ("Which cup do you mean: the red cup on the kitchen table "
                                 "or the blue cup in the kitchen sink?")
    out = plan.as_dict(7, "s1")
    assert out["status"] == "needs_clarification" and out["session"] == "s1"
    assert out["options"] == [
        {"id": "red_cup", "description": "the red cup on the kitchen table"},
        {"id": "blue_cup", "description": "the blue cup in the kitchen sink"}]
    assert out["question"] == question.question and out["failure"] is None


@pytest.mark.parametrize("text", ["pick up the cup", "find the cup",
                                  "pick up the cup and bring it to me"])
def test_a_primitive_action_on_the_cup_asks_too(planner, text):
    # a robot's own action took the first cup without asking ("bring me the cup" asked)
    plan = planner.plan(text)
    assert plan.status == "needs_clarification"
    assert [o.id for o in plan.clarification.options] == ["red_cup", "blue_cup"]
    sessions = SessionStore()
    _, session = turn(planner, sessions, text)
    answered, _ = turn(planner, sessions, "the blue one", session=session)
    assert answered.ok and "find(blue_cup)" in names(answered)
    assert "red_cup" not in " ".join(names(answered))


@pytest.mark.parametrize("text", ["bring me a cup", "bring me the red cup",
                                  "bring me the dirty cup", "bring me the cup in the sink",
                                  "bring me the cups"])
def test_words_that_tell_the_cups_apart_or_want_any_or_all_do_not_ask(planner, text):
    plan = planner.plan(text)
    assert plan.status == "planned", plan.explain()


@pytest.mark.parametrize("answer, cup", [
    ("the red one", "red_cup"), ("the one on the table", "red_cup"),
    ("the blue cup", "blue_cup"), ("blue_cup", "blue_cup"), ("the second one", "blue_cup"),
    ("2", "blue_cup"), ("the first", "red_cup"), ("the dirty one", "blue_cup"),
    ("in the sink", "blue_cup"), ("the red one, please", "red_cup"),
])
def test_an_answer_picks_an_option_and_planning_resumes(planner, answer, cup):
    sessions = SessionStore()
    asked, session = turn(planner, sessions, "bring me the cup")
    assert asked.status == "needs_clarification" and session is not None
    plan, same = turn(planner, sessions, answer, session=session)
    assert same == session and plan.status == "planned", plan.explain()
    assert f"pick_up({cup})" in names(plan) and names(plan)[-1] == "moveto(alex)"
    assert simulate(plan.actions, planner.world, planner.robot).ok
    theme = next(r for r in plan.steps[0].roles if r.role == "Theme")
    assert theme.entities == (cup,) and theme.origin == "answer" and theme.source == answer


def test_an_answer_that_fits_no_option_asks_again_and_a_later_one_plans(planner):
    sessions = SessionStore()
    _, session = turn(planner, sessions, "bring me the cup")
    again, _ = turn(planner, sessions, "the green one", session=session)
    assert again.status == "needs_clarification"
    assert again.clarification.note == "'the green one' is none of the options"
    assert len(again.clarification.options) == 2
    assert turn(planner, sessions, "the mug", session=session)[0].clarification.note
    plan, _ = turn(planner, sessions, "the red one", session=session)
    assert plan.ok and "pick_up(red_cup)" in names(plan)
    # nothing pending: the next turn in the session is a new instruction
    nxt, _ = turn(planner, sessions, "open the fridge", session=session)
    assert nxt.ok and names(nxt) == ["moveto(fridge)", "open(fridge)"]


def test_an_answer_that_fits_several_options_narrows_them(planner):
    sessions = SessionStore()
    asked, session = turn(planner, sessions, "bring me the drink")
    assert {o.id for o in asked.clarification.options} == {"milk", "beer", "juice", "coke",
                                                            "coffee"}
    narrowed, _ = turn(planner, sessions, "the one in the fridge", session=session)
    assert [o.id for o in narrowed.clarification.options] == ["milk", "beer", "juice"]
    assert narrowed.clarification.question.startswith("Which drink do you mean: the milk "
                                                      "in the fridge")
    plan, _ = turn(planner, sessions, "the juice", session=session)
    assert plan.ok and "pick_up(juice)" in names(plan)


def test_an_unsaid_place_is_asked_and_an_answer_that_fits_two_sinks_asks_which(planner):
    sessions = SessionStore()
    asked, session = turn(planner, sessions, "put the red cup")
    question = asked.clarification
    assert question.kind == "unspecified" and question.role == "Goal"
    assert question.question == "Where should I put the red cup?" and question.options == ()
    nowhere, _ = turn(planner, sessions, "on the unicorn", session=session)
    assert nowhere.status == "needs_clarification"
    assert "no entity of class unicorn" in nowhere.clarification.note
    sinks, _ = turn(planner, sessions, "in the sink", session=session)
    assert [o.id for o in sinks.clarification.options] == ["kitchen_sink", "bathroom_sink"]
    assert sinks.clarification.question.startswith("Which sink do you mean")
    plan, _ = turn(planner, sessions, "the one in the kitchen", session=session)
    assert plan.ok and names(plan)[-1] == "put_down(red_cup)"
    assert ("in", "red_cup", "kitchen_sink") in plan.final_state


def test_a_person_description_that_fits_two_people_asks_which(planner):
    sessions = SessionStore()
    asked, session = turn(planner, sessions, "go to the sitting person")
    assert [o.id for o in asked.clarification.options] == ["alex", "lucas"]
    assert asked.clarification.options[1].description.startswith("Lucas (sitting, in the "
                                                                 "kids room")
    plan, _ = turn(planner, sessions, "Lucas", session=session)
    assert plan.ok and names(plan) == ["moveto(lucas)"]
    # "the person" with no description is the user, as before: no question
    assert planner.plan("bring the coke to the person").ok


def test_two_questions_in_one_instruction_are_asked_in_turn(planner):
    sessions = SessionStore()
    first, session = turn(planner, sessions, "put the cup")
    assert first.clarification.role == "Theme"
    second, _ = turn(planner, sessions, "the blue one", session=session)
    assert second.clarification.role == "Goal"
    assert second.clarification.question == "Where should I put the cup?"
    plan, _ = turn(planner, sessions, "on the kitchen table", session=session)
    assert plan.ok and ("on", "blue_cup", "kitchen_table") in plan.final_state


def test_knowledge_steps_never_ask(parser, tmp_path):
    """A stored task's "the cup" is any cup that works; only the user's words ask."""
    kb = tmp_path / "cup_tasks.tsv"
    kb.write_text("prepare the tea\tbring me the cup\tput the cup on the table\n",
                  encoding="utf-8")
    with KnowledgeStore(tmp_path / "kb.sqlite") as store:
        import_file(store, kb, "omics", table="tasks")
        planner = api.load_planner("home", store=store, parser=parser, open_knowledge=False)
        plan = planner.plan("prepare the tea")
        assert plan.ok and plan.decomposed and "pick_up(red_cup)" in names(plan)
        assert [s.via[0].task for s in plan.steps] == ["prepare the tea"] * 2


def test_without_asking_the_first_cup_is_taken(parser, planner):
    quiet = api.load_planner("home", store=planner.store, parser=parser,
                             open_knowledge=False, config=PlannerConfig(ask=False))
    plan = quiet.plan("bring me the cup")
    assert plan.ok and "pick_up(red_cup)" in names(plan)


def test_sessions_expire_are_bounded_and_unknown_ones_are_typed_errors(planner):
    now = [0.0]
    sessions = SessionStore(seconds=60, capacity=2, clock=lambda: now[0])
    _, first = turn(planner, sessions, "bring me the cup")
    with pytest.raises(SessionError) as unknown:
        turn(planner, sessions, "the red one", session="no-such-session")
    assert unknown.value.code == "E712" and "no-such-session" in str(unknown.value)
    now[0] = 61.0
    with pytest.raises(SessionError):
        turn(planner, sessions, "the red one", session=first)
    ids = [turn(planner, sessions, "bring me the cup")[1] for _ in range(3)]
    assert len(sessions) == 2 and len(set(ids)) == 3
    with pytest.raises(SessionError):
        sessions.get(ids[0])  # the least recently used went first
    assert sessions.get(ids[2]).pending is not None


def test_cli_answers_and_json(tmp_path, capsys):
    db = str(tmp_path / "kb.sqlite")
    assert main(["--db", db, "plan", "--json", "bring me the cup"]) == 3
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "needs_clarification" and out["session"] is None
    assert [o["id"] for o in out["options"]] == ["red_cup", "blue_cup"]
    assert main(["--db", db, "plan", "--json", "--answer", "the purple one", "--answer",
                 "the red one", "bring me the cup"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["status"] == "planned"
    assert {"name": "pick_up", "args": ["red_cup"]} in out["actions"]
    assert main(["--db", db, "plan", "--answer", "the purple one", "bring me the cup"]) == 3
    printed = capsys.readouterr().out
    assert "'the purple one' is none of the options" in printed
    assert "1. the red cup on the kitchen table [red_cup]" in printed
    assert main(["--db", db, "plan", "--answer", "x", str(tmp_path / "in.jsonl")]) == 2
    assert "--answer" in capsys.readouterr().err


def test_no_question_about_an_unsaid_role_of_a_goal_the_robot_cannot_reach(planner):
    # kejia cannot follow: "Where should I follow?" was asked, and no answer could help
    plan = planner.plan("follow me")
    assert plan.status == "failed" and plan.clarification is None
    assert plan.failure.code == "E612" and "following(robot,alex)" in plan.failure.message
    # a goal it can reach still asks about what was left unsaid
    assert planner.plan("put the cup").status == "needs_clarification"


def test_a_person_pronoun_with_no_one_before_asks_whom(planner):
    # "bring him the apple" with no one mentioned before went to the speaker, who says
    # "me"; in the user's own words "him" is someone else, and the home has three
    plan = planner.plan("bring him the apple")
    assert plan.status == "needs_clarification"
    assert [o.id for o in plan.clarification.options] == ["lucas", "emma", "rose"]
    sessions = SessionStore()
    _, session = turn(planner, sessions, "bring him the apple")
    answered, _ = turn(planner, sessions, "Lucas", session=session)
    assert answered.ok and names(answered)[-1] == "moveto(lucas)", names(answered)
    # said after a name, it is that person, and a task's own "them" is whom it helps
    assert names(planner.plan("find Emma and bring her the apple"))[-1] == "moveto(emma)"
    helped = planner.plan("I have a headache")
    assert helped.ok and "alex" in names(helped)[-1], names(helped)
