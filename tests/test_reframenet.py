"""Re-FrameNet and action-model files: the reader, its error positions, and the shipped data."""

import pytest

from frameplan.errors import KnowledgeFileError, UnknownNameError
from frameplan.knowledge.action_model import load_action_model, parse_action_model
from frameplan.knowledge.reframenet import check_reframenet, load_reframenet, parse_text
from frameplan.knowledge.sexpr import read

TAKING = """; a comment
(define (meta-task take-Taking)
  (:frame Taking)
  (:lexical-units take.v grab.v pick_up.v)
  (:parameters ?Agent ?Theme ?Source)
  (:precondition (conj (disj (near ?Agent ?Theme) (found ?Agent ?Theme))))
  (:postcondition (conj (grasping ?Agent ?Theme) (not (in ?Theme ?Source))))
  (:invariant (disj (conj (opened ?Source)) (conj (closed ?Source)))))
"""


def _error(text, lexicon) -> KnowledgeFileError:
    with pytest.raises(KnowledgeFileError) as info:
        parse_text(text, lexicon, "t.rfn")
    return info.value


def test_a_definition_reads_into_conditions(lexicon):
    (mt,) = parse_text(TAKING, lexicon)
    assert mt.name == "take-Taking" and mt.parameters == ("Agent", "Theme", "Source")
    assert mt.lexical_units == ("take.v", "grab.v", "pick up.v")
    assert mt.added_lexical_units == ("pick up.v",)  # grab.v is in FrameNet's Taking
    (clause,) = mt.precondition.alternatives[0]
    assert [str(lit) for lit in clause] == ["near(?Agent,?Theme)", "found(?Agent,?Theme)"]
    assert str(mt.postcondition) == "grasping(?Agent,?Theme) & not in(?Theme,?Source)"
    assert mt.invariant.is_disjunctive and len(mt.invariant.alternatives) == 2


def _position(text: str, marker: str) -> str:
    """line:col (1-based) where ``marker`` first occurs in ``text``."""
    offset = text.index(marker)
    line = text.count("\n", 0, offset) + 1
    return f"{line}:{offset - (text.rfind(chr(10), 0, offset) + 1) + 1}"


@pytest.mark.parametrize(("old", "new", "marker", "reason"), [
    ("(near ?Agent ?Theme)", "(near ?Agent)", "(near ?Agent)",
     "near takes 2 arguments, found 1"),
    ("(found ?Agent ?Theme)", "(seen ?Agent ?Theme)", "seen", "unknown predicate 'seen'"),
    ("?Agent ?Theme ?Source)", "?Agent ?Thing ?Source)", "?Thing",
     "Thing is not a frame element of Taking; its elements: Agent, Theme, Source"),
    ("(:frame Taking)", "(:frame Takking)", "Takking",
     "unknown FrameNet frame 'Takking'; close names: Taking"),
    ("(not (in ?Theme ?Source))", "(not (in ?Theme ?Goal))", "?Goal",
     "unknown variable ?Goal"),
    ("(closed ?Source)", "(closed Fridge!)", "Fridge!", "'Fridge!' is not a constant"),
    ("(:lexical-units", "(:lexical-unit", "(:lexical-unit", "expected one of the sections"),
    ("(define (meta-task", "(define  (meta-task", "(define", "'(' is never closed"),
])
def test_errors_name_file_line_and_column(lexicon, old, new, marker, reason):
    text = TAKING.replace(old, new, 1)
    if reason == "'(' is never closed":
        text = text.rstrip().removesuffix(")")
    exc = _error(text, lexicon)
    assert str(exc).startswith(f"[E501] t.rfn:{_position(text, marker)}: "), str(exc)
    assert reason in str(exc)
    assert exc.path == "t.rfn" and exc.code == "E501"


def test_reader_reports_stray_parenthesis_and_open_string():
    with pytest.raises(KnowledgeFileError, match=r"x.rfn:2:4: unexpected '\)'"):
        read("(a)\n  b))", "x.rfn")
    with pytest.raises(KnowledgeFileError, match=r"x.rfn:1:5: string is not closed"):
        read('(a  "open', "x.rfn")


def test_one_definition_per_frame(lexicon, tmp_path):
    (tmp_path / "a.rfn").write_text(TAKING)
    (tmp_path / "b.rfn").write_text(TAKING.replace("take-Taking", "grab-Taking"))
    with pytest.raises(KnowledgeFileError, match="frame Taking already has a definition"):
        load_reframenet(lexicon, tmp_path)


def test_shipped_definitions_index_by_frame_and_lu(lexicon):
    library = load_reframenet(lexicon)
    assert len(library.by_frame) >= 80
    taking = library.for_frame("Taking")
    assert taking in library.for_lu("take.v")
    assert library.for_frame("Ingestion").unsupported
    with pytest.raises(UnknownNameError, match=r"\[E504\]"):
        library.for_frame("Nonexistent_frame")
    assert check_reframenet(lexicon) == []


def test_action_models_ship_kejia_and_extended():
    kejia = load_action_model("kejia")
    assert [a.name for a in kejia.actions] == ["moveto", "find", "pick_up", "put_down",
                                               "open", "close"]
    extended = load_action_model("extended")
    assert {"give", "tell", "switch_on", "follow"} <= {a.name for a in extended.actions}
    with pytest.raises(UnknownNameError, match=r"\[E502\] Unknown robot 'walle'"):
        load_action_model("walle")


def test_action_model_errors_point_into_the_file():
    text = "(define (robot r)\n  (:action go (:parameters (?x thing)) (:effect (at robot ?x))))"
    with pytest.raises(KnowledgeFileError, match=r"r.am:2:28: unknown type 'thing'"):
        parse_action_model(text, "r.am")
    text = "(define (robot r)\n  (:action go (:parameters ?x) (:effect (near robot ?x))))"
    with pytest.raises(KnowledgeFileError, match=r"r.am:2:41: near is derived"):
        parse_action_model(text, "r.am")
