"""Regression tests of the crashes and hangs bench/fuzz.py found, one or more each, on the
real parser, planner, store and HTTP app."""

import json
import time

import pytest
from fastapi.testclient import TestClient

from frameplan import api, server
from frameplan.errors import FrameplanInputError, ImportFormatError, KnowledgeFileError
from frameplan.knowledge.store import KnowledgeStore
from frameplan.nlp.role_rules import read_rules
from frameplan.planning import global_planner
from frameplan.planning.world import world_from_dict

WORLD = {"robot": {"at": "kitchen"}, "user": "alex", "entities": [
    {"id": "kitchen", "class": "room"}, {"id": "living_room", "class": "room"},
    {"id": "table", "class": "table", "in": "kitchen"},
    {"id": "cup", "class": "cup", "on": "table"},
    {"id": "alex", "class": "person", "in": "living_room"}]}


@pytest.fixture(scope="module")
def parser():
    return api.load_semantic_parser()


@pytest.fixture(scope="module")
def planner(parser, tmp_path_factory):
    store = KnowledgeStore(tmp_path_factory.mktemp("kb") / "kb.sqlite")
    return api.load_planner("home", "kejia", store=store, parser=parser, open_knowledge=False)


@pytest.fixture(scope="module")
def client(parser, tmp_path_factory):
    """The app around the shared parser; planners are built in its model thread."""
    root = tmp_path_factory.mktemp("service")

    def planner_for(robot):
        store = KnowledgeStore(root / f"{robot}.sqlite")
        return api.load_planner(robot=robot, parser=parser, store=store, open_knowledge=False)

    return TestClient(server.create_app(server.Service(parser, planner_for)))


# -- a lone surrogate (JSON "\ud800") reached spaCy: UnicodeEncodeError -------------------------

@pytest.mark.parametrize("text", ["\ud800", "bring \udfff cup", "take the cup\udbff"])
def test_a_lone_surrogate_is_a_typed_error(parser, planner, text):
    with pytest.raises(FrameplanInputError) as info:
        parser.parse(text)
    assert info.value.code == "E404" and "U+D" in str(info.value)
    with pytest.raises(FrameplanInputError):
        parser.parse_flow(["open the fridge", text])
    with pytest.raises(FrameplanInputError):
        planner.plan(text)
    with pytest.raises(FrameplanInputError):
        api.parse_plan_request({"text": text})


def test_a_lone_surrogate_over_http_is_a_400(client):
    for route in ("/v1/parse", "/v1/plan"):
        out = client.post(route, content=b'{"text": "bring \\ud800 cup"}',
                          headers={"content-type": "application/json"})
        assert out.status_code == 400, out.text
        assert out.json()["error"]["kind"] == "request"
        assert "E404" in out.json()["error"]["message"]


# -- a role-rule file that is not UTF-8: UnicodeDecodeError --------------------------------------

def test_a_rule_file_that_is_not_utf8_names_its_line(tmp_path):
    bad = tmp_path / "rules.tsv"
    bad.write_bytes(b"Placing\tdobj\tTheme\n\xff\tdobj\tTheme\n")
    with pytest.raises(ImportFormatError, match=r"rules.tsv:2: not valid UTF-8") as info:
        read_rules(bad)
    assert info.value.line == 2
    bom = tmp_path / "bom.tsv"
    bom.write_bytes("\ufeffPlacing\tdobj\tTheme\n".encode())
    assert read_rules(bom)[0].frame == "Placing"


# -- "pick up you": a primitive whose only filler was the robot, StopIteration --------------------

@pytest.mark.parametrize("text", ["pick up you", "Pick up you near some dirty blue desk please",
                                  "take yourself"])
def test_the_robot_as_the_object_of_its_own_action_is_a_grounding_failure(planner, text):
    plan = planner.plan(text)
    assert not plan.ok and plan.failure.kind == "grounding" and plan.failure.code == "E704"
    assert "robot itself" in plan.failure.message


@pytest.mark.parametrize("text, count", [("bring me \u00b2 cups", None),
                                         ("bring me " + "9" * 5000 + " cups", None),
                                         ("bring me \u0662 cups", 2)])
def test_a_number_that_is_no_numeral_is_no_count(planner, text, count):
    # "²" is a digit to str.isdigit but not to int(): ValueError, a traceback
    from frameplan.planning.grounding import split_phrase

    assert split_phrase(text.removeprefix("bring me ")).count == count
    plan = planner.plan(text)  # the cups (home has two), no traceback
    assert plan.ok and {a.args[0] for a in plan.actions if a.name == "pick_up"} == {
        "red_cup", "blue_cup"}


def test_the_robot_as_the_agent_is_still_the_robot(planner):
    assert planner.plan("you go to the kitchen").actions[-1].args == ("kitchen",)
    assert planner.plan("can you bring me the coke").ok


# -- a clause the parser marks as punctuation only: IndexError ------------------------------------

def test_a_clause_is_never_empty(parser):
    parsed = parser.parse("Bring kitchen table for me before get")
    assert parsed.frames[0].frame == "Bringing"
    for clause, frame in zip(parsed.clauses, parsed.frames, strict=True):
        assert clause.span[0] < clause.span[1] and clause.text
        assert clause.span[0] <= frame.target[0] < frame.target[1] <= clause.span[1]


@pytest.mark.parametrize("texts", [["Turn to clothes dress"],
                                   ["Walk to bedroom", "Turn to clothes dress"]])
def test_a_step_naming_a_two_word_virtualhome_object_parses_and_plans(parser, planner, texts):
    """"Turn to clothes dress" (a VirtualHome step as written) raised IndexError in
    smr.parse_docs: a clause ran one token past the end of its doc."""
    parsed = parser.parse_flow(texts)
    assert any(f.lu == "turn.v" for f in parsed.frames)
    for clause in parsed.clauses:
        doc_text = texts[clause.item]
        assert 0 <= clause.span[0] < clause.span[1] <= len(doc_text)
        assert doc_text[clause.span[0]:clause.span[1]] == clause.text
    planner.plan(texts[-1])  # any outcome but a crash

# -- long input: quadratic parsing, spaCy's tokenizer on long runs, flows without a limit --------

def test_a_long_instruction_parses_and_plans_clause_by_clause(parser, planner):
    """19,000 characters of commands (1,000 clauses) took minutes before the features of a
    target stopped walking the whole text; the bound here is far above today's time."""
    text = "go to the kitchen. " * 1000
    started = time.perf_counter()
    parsed = parser.parse(text)
    assert len(parsed.frames) == len(parsed.clauses) == 1000
    assert {c.text for c in parsed.clauses} == {"go to the kitchen"}
    plan = planner.plan(text)
    assert plan.ok and len(plan.steps) == len(parsed.frames)
    assert time.perf_counter() - started < 60


def test_a_verb_with_thousands_of_dependents_parses(parser):
    """'is is is ...' (19,000 characters) hangs 6,000 dependents on one verb: asking each
    for the verb's subject took 60 s; the bound here is far above today's time."""
    started = time.perf_counter()
    parsed = parser.parse("is " * 6000)
    assert parsed.frames == () or all(f.frame for f in parsed.frames)
    assert time.perf_counter() - started < 30


def test_what_holds_a_thing_at_the_bottom_of_a_long_stack():
    from frameplan.planning.grounding import holders

    state = frozenset({("on", f"box{i}", f"box{i + 1}") for i in range(5000)})
    chain = holders("box0", state)
    assert len(chain) == 5000 and chain[0] == "box1" and chain[-1] == "box5000"
    looped = frozenset({("in", "a", "b"), ("in", "b", "a")})
    assert holders("a", looped) == ("b", "a")


@pytest.mark.parametrize("text", ["🙂" * 10_000, "," * 300, "take the " + "x" * 201])
def test_a_word_longer_than_the_limit_is_a_typed_error(text):
    with pytest.raises(FrameplanInputError, match="without a space"):
        api.parse_parse_request({"text": text})
    with pytest.raises(FrameplanInputError, match="without a space"):
        api.parse_plan_request({"text": text})
    assert api.check_instruction("take the " + "x" * api.MAX_WORD_CHARS)


def test_a_flow_is_limited_as_a_whole():
    half = "take the cup and put it on the table " * 400
    assert len(half) < api.MAX_TEXT_CHARS < 2 * len(half)
    api.parse_parse_request({"flow": [half]})
    with pytest.raises(FrameplanInputError, match="the flow has"):
        api.parse_parse_request({"flow": [half, half]})


# -- HTTP: JSON nested thousands deep, a world named by a server path ----------------------------

def test_deeply_nested_json_is_a_400_not_a_500(client):
    body = b'{"text": "take the cup", "id": ' + b"[" * 5000 + b"]" * 5000 + b"}"
    out = client.post("/v1/parse", content=body, headers={"content-type": "application/json"})
    assert out.status_code == 400 and out.json()["error"]["kind"] == "json"


@pytest.mark.parametrize("body", [b'{"id": [0.0, Infinity], "text": "take the cup"}',
                                  b'{"id": NaN, "text": "take the cup"}',
                                  b'{"id": -1e999, "text": "take the cup"}'])
def test_nan_and_infinity_are_no_json(client, body):
    """Python's json reads them; the answer, which echoes the id, could not be written."""
    for route in ("/v1/parse", "/v1/plan"):
        out = client.post(route, content=body, headers={"content-type": "application/json"})
        assert out.status_code == 400 and out.json()["error"]["kind"] == "json", out.text
    fine = client.post("/v1/parse", content=b'{"id": 1.5e300, "text": "take the cup"}',
                       headers={"content-type": "application/json"})
    assert fine.status_code == 200 and fine.json()["id"] == 1.5e300


@pytest.mark.parametrize("name", ["/etc/passwd", "../../../etc/hostname", "home.json",
                                  "worlds/home", ""])
def test_a_world_is_named_only_from_the_shipped_ones(client, name):
    out = client.post("/v1/plan", json={"text": "take the cup", "world": name})
    assert out.status_code == 400 and out.json()["error"]["kind"] in ("world", "request")


def test_shipped_and_posted_worlds_over_http(client):
    assert {"headache", "home", "kitchen", "toys", "household"} <= set(api.shipped_worlds())
    named = client.post("/v1/plan", json={"text": "open the fridge", "world": "kitchen"})
    assert named.status_code == 200 and named.json()["status"] == "planned"
    posted = client.post("/v1/plan", json={"text": "bring me the cup", "world": WORLD})
    assert posted.status_code == 200 and posted.json()["status"] == "planned"


# -- worlds: a long chain of places was checked in quadratic time; caches grew per request -------

def test_a_world_of_a_20000_entity_stack_loads(planner):
    data = json.loads(json.dumps(WORLD))
    data["entities"] += [{"id": f"box{i}", "class": "box",
                          **({"on": f"box{i - 1}"} if i else {"in": "kitchen"})}
                         for i in range(20_000)]
    started = time.perf_counter()
    world = world_from_dict(data, "<stack>", planner.taxonomy)
    assert len(world.entities) == 20_005 and world.entity("box19999").on == "box19998"
    assert time.perf_counter() - started < 10  # it took 26 s
    data["entities"][5]["on"] = "box19999"  # box0 on the top box: a loop
    del data["entities"][5]["in"]
    with pytest.raises(KnowledgeFileError, match=r"'box0' is \(indirectly\) in or on itself"):
        world_from_dict(data, "<loop>", planner.taxonomy)


def test_the_planner_keeps_the_caches_of_a_few_worlds_only(planner):
    worlds = [world_from_dict(WORLD, f"<w{i}>", planner.taxonomy) for i in range(20)]
    for world in worlds:
        assert planner.plan("take the cup", world).ok
    assert len(planner._grounders) <= global_planner.WORLDS_KEPT
    assert len(planner._steppers) <= global_planner.WORLDS_KEPT
    assert planner.plan("take the cup", worlds[-1]).ok  # the newest is still cached
    assert id(worlds[-1]) in planner._steppers


# -- requests the QA pass of session 20 found answered loosely -----------------------------------

def test_a_parse_request_gives_a_text_or_a_flow_not_both(client):
    out = client.post("/v1/parse", json={"text": "open the fridge", "flow": ["take the beer"]})
    assert out.status_code == 400 and "not both" in out.json()["error"]["message"]


def test_a_posted_world_that_is_wrong_is_an_error_of_kind_world(client):
    bad = {**WORLD, "robot": {"at": "kitchen", "battery": 5}}
    out = client.post("/v1/plan", json={"text": "bring me the cup", "world": bad})
    assert out.status_code == 400 and out.json()["error"]["kind"] == "world"


# -- a zero-width space inside a word split it in two: "no entity of class ke" ---------------------

def test_a_character_that_hides_within_a_word_does_not_split_it(planner):
    plan = planner.plan("bring me the co\u200bke")
    assert plan.ok and "coke" in {a.args[0] for a in plan.actions if a.name == "pick_up"}


def test_words_are_letters_of_any_script():
    from frameplan.planning.grounding import words_of
    assert words_of("the Café\u00ad table") == ("the", "café", "table")
