"""Target identification on commands: phrasal verbs, coordination, politeness, desires."""

import pytest

from frameplan.nlp.frame_id import FrameIdentifier
from frameplan.nlp.pipeline import load_spacy


@pytest.fixture(scope="module")
def identifier(lexicon):
    return FrameIdentifier.load(lexicon)


def targets(identifier, text):
    doc = load_spacy()(text)
    return [(text[t.span[0]:t.span[1]], t.lu) for t in identifier.targets(doc)]


@pytest.mark.parametrize("text, expected", [
    ("go to the kitchen and open the fridge", [("go", "go.v"), ("open", "open.v")]),
    ("Pick up the cup.", [("Pick up", "pick up.v")]),
    ("Pick the cup up.", [("Pick", "pick up.v")]),
    ("Turn off the light and put down the book.",
     [("Turn off", "turn off.v"), ("put down", "put down.v")]),
    ("Could you please bring me a towel?", [("bring", "bring.v")]),
    ("I want you to close the window.", [("close", "close.v")]),
    ("Would you mind opening the door?", [("opening", "open.v")]),
    ("I am thirsty.", [("thirsty", "thirsty.a")]),
    ("I have a headache.", [("headache", "headache.n")]),
    ("I feel sick, can you call my daughter?", [("sick", "sick.a"), ("call", "call.v")]),
    ("Wash the frying pan.", [("Wash", "wash.v")]),
    ("Check the fridge and let me know.", [("Check", "check.v"), ("let", "let know.v")]),
    ("Is there any milk in the fridge?", [("Is", "there be.v")]),
    # a clause-final particle that spaCy labels a preposition (it was Cause_change, turn.v)
    ("open the dishwasher and turn it on", [("open", "open.v"), ("turn", "turn on.v")]),
    # one-word how-to steps the tagger makes nouns of; a noun that is no verb stays none
    ("Slice.", [("Slice", "slice.v")]),
    ("Toast.", [("Toast", "toast.v")]),
    ("Coffee.", []),
])
def test_targets_of_commands(identifier, text, expected):
    assert targets(identifier, text) == expected
