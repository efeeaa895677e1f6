"""The HTTP service on real models: routes, limits and JSON errors (FastAPI TestClient)."""

import pytest
from fastapi.testclient import TestClient

from frameplan import api, server


@pytest.fixture(scope="module")
def parse_only():
    service = server.Service(api.load_semantic_parser())
    return TestClient(server.create_app(service))


def test_health_and_openapi(parse_only):
    health = parse_only.get("/v1/health").json()
    assert health["status"] == "ok" and health["planning"] is False
    schema = parse_only.get("/openapi.json").json()
    assert schema["openapi"].startswith("3.")
    assert {"/v1/parse", "/v1/plan", "/v1/health"} <= set(schema["paths"])


def test_parse_route_gives_frames_and_roles(parse_only):
    out = parse_only.post("/v1/parse", json={"id": 7, "text": "put the cup on the table"})
    assert out.status_code == 200
    body = out.json()
    assert body["id"] == 7 and body["type"] == "task"
    frame = body["frames"][0]
    assert frame["frame"] == "Placing"
    assert {e["name"] for e in frame["elements"]} == {"Theme", "Goal"}
    flow = parse_only.post("/v1/parse", json={"flow": ["open the fridge", "take the beer"]})
    assert flow.json()["frames"][1]["elements"]


@pytest.mark.parametrize(("body", "status", "kind"), [
    (b"{not json", 400, "json"),
    (b'{"text": ""}', 400, "request"),
    (b'{"text": "hi", "colour": 1}', 400, "request"),
    (b'[1, 2]', 400, "request"),
])
def test_bad_requests_get_json_errors(parse_only, body, status, kind):
    out = parse_only.post("/v1/parse", content=body,
                          headers={"content-type": "application/json"})
    assert out.status_code == status
    assert out.json()["error"]["kind"] == kind and out.json()["error"]["message"]


def test_oversize_and_unknown_routes(parse_only):
    big = parse_only.post("/v1/parse", json={"text": "take the cup " * 100_000})
    assert big.status_code == 413 and big.json()["error"]["kind"] == "size"
    long_text = parse_only.post("/v1/parse", json={"text": "a" * 30_000})
    assert long_text.status_code == 400
    assert "limit" in long_text.json()["error"]["message"]
    assert parse_only.get("/v2/nothing").status_code == 404
    assert parse_only.get("/v2/nothing").json()["error"]["kind"] == "http"
    unknown = parse_only.post("/v1/plan", json={"text": "take the cup", "robot": "r2d2"})
    assert unknown.status_code == 400 and unknown.json()["error"]["kind"] == "robot"


@pytest.fixture(scope="module")
def full():
    return TestClient(server.create_app(server.default_service()))


def test_plan_route_plans_on_a_shipped_world_and_a_posted_one(full):
    out = full.post("/v1/plan", json={"id": "a", "text": "bring me the coke"})
    assert out.status_code == 200, out.text
    body = out.json()
    assert body["status"] == "planned" and body["id"] == "a"
    assert {"name": "pick_up", "args": ["coke"]} in body["actions"]
    assert body["actions"][-1]["name"] == "moveto"  # kejia brings it: ends at the user
    world = {"robot": {"at": "kitchen"}, "user": "alex", "entities": [
        {"id": "kitchen", "class": "room"}, {"id": "living_room", "class": "room"},
        {"id": "fridge", "class": "refrigerator", "in": "kitchen", "state": ["closed"]},
        {"id": "beer", "class": "beer", "in": "fridge"},
        {"id": "alex", "class": "person", "in": "living_room"}]}
    posted = full.post("/v1/plan", json={"text": "take the beer", "world": world}).json()
    assert posted["status"] == "planned"
    assert {"name": "open", "args": ["fridge"]} in posted["actions"]


def test_plan_route_errors(full):
    bad_world = full.post("/v1/plan", json={"text": "take the beer", "world": {"robot": 1}})
    assert bad_world.status_code == 400 and bad_world.json()["error"]["message"]
    missing = full.post("/v1/plan", json={"text": "take the beer", "world": "castle"})
    assert missing.status_code == 400 and "castle" in missing.json()["error"]["message"]
    for path in ("/etc/passwd", "../../../etc/passwd", "home.json"):
        sneaky = full.post("/v1/plan", json={"text": "take the beer", "world": path})
        assert sneaky.status_code == 400 and sneaky.json()["error"]["kind"] == "world"
    nothing = full.post("/v1/plan", json={"text": "take the unicorn"}).json()
    assert nothing["status"] == "failed" and nothing["failure"]["kind"] == "grounding"


def test_plan_route_asks_and_the_same_session_answers(full):
    asked = full.post("/v1/plan", json={"id": 1, "text": "bring me the cup"})
    assert asked.status_code == 200, asked.text
    body = asked.json()
    assert body["status"] == "needs_clarification" and body["id"] == 1
    assert body["question"].startswith("Which cup do you mean")
    assert [o["id"] for o in body["options"]] == ["red_cup", "blue_cup"]
    session = body["session"]
    assert isinstance(session, str) and session
    again = full.post("/v1/plan", json={"text": "the green one", "session": session}).json()
    assert again["status"] == "needs_clarification" and again["session"] == session
    assert again["clarification"]["note"] == "'the green one' is none of the options"
    done = full.post("/v1/plan", json={"id": 2, "text": "the red one", "session": session})
    body = done.json()
    assert body["status"] == "planned" and body["id"] == 2 and body["session"] == session
    assert {"name": "pick_up", "args": ["red_cup"]} in body["actions"]
    theme = next(r for r in body["steps"][0]["roles"] if r["role"] == "Theme")
    assert theme == {"role": "Theme", "text": "the cup", "entities": ["red_cup"],
                     "origin": "answer", "from": "the red one"}
    # a plan that asks nothing opens no session
    assert "session" not in full.post("/v1/plan", json={"text": "open the fridge"}).json()


def test_plan_route_session_errors(full):
    unknown = full.post("/v1/plan", json={"text": "the red one", "session": "nope"})
    assert unknown.status_code == 404
    assert unknown.json()["error"]["kind"] == "session"
    assert "[E712]" in unknown.json()["error"]["message"]
    bad = full.post("/v1/plan", json={"text": "the red one", "session": 5})
    assert bad.status_code == 400 and bad.json()["error"]["kind"] == "session"
    session = full.post("/v1/plan", json={"text": "bring me the cup"}).json()["session"]
    other = full.post("/v1/plan", json={"text": "the red one", "session": session,
                                        "robot": "extended"})
    assert other.status_code == 400 and other.json()["error"]["kind"] == "robot"
