"""frameplan inside a spaCy pipeline: nlp.add_pipe("frameplan_frames") sets doc._.frames."""

import pytest
import spacy

from frameplan.nlp.pipeline import installed_model


@pytest.fixture(scope="module")
def nlp():
    nlp = spacy.load(installed_model())
    nlp.add_pipe("frameplan_frames")  # found through the spacy_factories entry point
    return nlp


def test_component_sets_frames_and_roles(nlp):
    doc = nlp("put the cup on the table")
    assert [f.frame for f in doc._.frames] == ["Placing"]
    roles = {e.name: e.text for e in doc._.frames[0].elements}
    assert roles == {"Theme": "the cup", "Goal": "on the table"}
    assert doc._.instruction_type == "task"


def test_component_recovers_across_clauses_and_knows_desires(nlp):
    doc = nlp("go to the kitchen, take the coke and bring it to me")
    assert [f.lu for f in doc._.frames] == ["go.v", "take.v", "bring.v"]
    bring = doc._.frames[2]
    assert bring.frame == "Bringing"
    assert bring.role("Theme").refers_to is not None
    assert nlp("I am thirsty")._.instruction_type == "desire"


def test_component_in_nlp_pipe_and_after_parser_only():
    blank = spacy.blank("en")
    blank.add_pipe("frameplan_frames")
    with pytest.raises(ValueError, match="dependency parse"):
        blank("take the beer")
