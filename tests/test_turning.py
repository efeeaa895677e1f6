"""Turning to face things ("turn to the TV", VirtualHome's [TurnTo]) and standing up: the
frame model's choice, the roles, and plans with the virtualhome robot's own actions."""

from __future__ import annotations

import pytest

from frameplan import api
from frameplan.knowledge.store import KnowledgeStore


@pytest.fixture(scope="module")
def virtualhome(parser, tmp_path_factory):
    store = KnowledgeStore(tmp_path_factory.mktemp("kb") / "kb.sqlite")
    return api.load_planner("home", "virtualhome", store=store, parser=parser,
                            open_knowledge=False)


@pytest.fixture(scope="module")
def kejia(parser, tmp_path_factory):
    store = KnowledgeStore(tmp_path_factory.mktemp("kb") / "kb.sqlite")
    return api.load_planner("home", "kejia", store=store, parser=parser,
                            open_knowledge=False)


def _frame(parser, text, lu):
    return next(f for f in parser.parse(text).frames if f.lu == lu)


@pytest.mark.parametrize(("text", "direction"), [
    ("turn to the TV", "to the TV"),
    ("turn to the television", "to the television"),
    ("Turn towards the front door.", "towards the front door"),
    ("turn to the computer", "to the computer"),
])
def test_turning_to_a_thing_is_change_direction_with_the_thing_as_direction(
        parser, text, direction):
    frame = _frame(parser, text, "turn.v")
    assert frame.frame == "Change_direction"
    assert {e.name: e.text for e in frame.elements}.get("Direction") == direction


@pytest.mark.parametrize(("text", "lu", "frame"), [
    ("turn on the light", "turn on.v", "Change_operational_state"),
    ("Turn the radio off.", "turn off.v", "Change_operational_state"),
    ("Turn left and go to the kitchen.", "turn.v", "Change_direction"),
    ("look at the painting", "look at.v", "Perception_active"),
])
def test_the_other_senses_of_turn_and_look_stay(parser, text, lu, frame):
    assert _frame(parser, text, lu).frame == frame


def test_turn_to_the_tv_plans_to_turnto_after_walking_and_finding_it(virtualhome):
    plan = virtualhome.plan("turn to the TV")
    assert plan.ok, plan
    assert [(a.name, a.args) for a in plan.actions] == [
        ("walk", ("television",)), ("find", ("television",)), ("turnto", ("television",))]


def test_a_robot_without_turnto_faces_a_thing_by_finding_it(kejia):
    """The Re-FrameNet definition of Change_direction: facing is having found the thing."""
    plan = kejia.plan("turn to the television")
    assert plan.ok, plan
    assert plan.actions[-1].name == "find" and plan.actions[-1].args == ("television",)


def test_a_heading_is_no_thing_to_face(kejia):
    """"right" denotes nothing; with no Direction parsed the planner asks, it never picks
    a thing to face itself."""
    plan = kejia.plan("Turn right.")
    assert not plan.ok and plan.failure.kind == "grounding"
    asked = kejia.plan("Please turn left.")
    assert not asked.ok and asked.clarification is not None and not asked.actions


def test_standing_up_is_the_parameterless_standup(virtualhome):
    plan = virtualhome.plan("Sit on the sofa, then stand up.")
    assert plan.ok, plan
    assert [(a.name, a.args) for a in plan.actions][-2:] == [("sit", ("sofa",)),
                                                            ("standup", ())]
