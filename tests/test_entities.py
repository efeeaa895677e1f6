"""The named-entity recognizer runs only where its labels can change a parse, and a parse
is then the full pipeline's."""

import pytest

from frameplan.nlp.entities import NER, Annotator, may_label


@pytest.mark.parametrize("text, labels", [
    ("bring me the coke", False),
    ("put the apple in the fridge", False),
    ("clean up the toys", False),
    ("give the cup to Rose", True),         # a capital letter
    ("give lucas a cup", True),             # a noun WordNet does not know
    ("wake me up at 7", True),              # a number
    ("water the plants on sunday", True),   # a day
])
def test_the_recognizer_runs_where_a_label_can_matter(parser, text, labels):
    doc = parser.nlp(text, disable=[NER])
    assert may_label(doc, parser._is_noun) is labels


def test_a_name_is_labelled_as_in_the_full_pipeline(parser):
    annotate = Annotator(parser.nlp, parser._is_noun)
    for text in ("give lucas a cup", "bring the coke to Emma in the evening"):
        lazy, full = annotate(text), parser.nlp(text)
        assert [t.ent_type_ for t in lazy] == [t.ent_type_ for t in full]
        assert [t.ent_type_ for t in next(annotate.pipe([text]))] == \
            [t.ent_type_ for t in full]
    assert "PERSON" in [t.ent_type_ for t in annotate("bring the coke to Emma in the evening")]
    assert [t.ent_type_ for t in annotate("bring me the coke")] == [""] * 4


@pytest.mark.parametrize("text", [
    "bring me the coke", "give lucas a cup", "give the cup to Rose",
    "put the mug in the sink and bring me the newspaper", "soak the shirt in the sink",
    "come back in the evening", "take the towel to Emma on monday",
])
def test_parses_are_the_full_pipelines(parser, text):
    assert parser.parse(text) == parser.parse_docs([parser.nlp(text)], flow=False)
    assert parser.parse_many([text])[0] == parser.parse(text)


def test_a_pipeline_with_components_after_the_recognizer_runs_whole(parser):
    import spacy

    nlp = spacy.blank("en")
    nlp.add_pipe("sentencizer")
    assert not Annotator(nlp, parser._is_noun)._lazy
    assert Annotator(parser.nlp, parser._is_noun)._lazy
