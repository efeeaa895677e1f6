"""Real predictions of the shipped frame identifier on household commands."""

import json

import numpy as np
import pytest

from frameplan.cli import main
from frameplan.errors import ModelError
from frameplan.nlp.frame_id import FrameIdentifier, shipped_model_path
from frameplan.nlp.frame_model import FrameModel
from frameplan.nlp.pipeline import load_spacy


@pytest.fixture(scope="module")
def identifier(lexicon):
    return FrameIdentifier.load(lexicon)


def frames(identifier, text):
    doc = load_spacy()(text)
    return [(text[p.target.span[0]:p.target.span[1]], p.frame)
            for p in identifier.predict(doc)]


@pytest.mark.parametrize("text, expected", [
    ("put the cup on the table", [("put", "Placing")]),
    ("Take the beer to Alex.", [("Take", "Bringing")]),
    ("Take the beer out of the fridge.", [("Take", "Removing")]),
    ("go to the kitchen and open the fridge", [("go", "Motion"), ("open", "Closure")]),
    ("Could you please pick up the cup?", [("pick up", "Taking")]),
    ("turn on the light in the hallway", [("turn on", "Change_operational_state")]),
    ("I want you to bring me a glass of water", [("bring", "Bringing")]),
    ("I am thirsty", [("thirsty", "Biological_urge")]),
    ("I have a headache", [("headache", "Perception_body")]),
    ("Follow the man in the red jacket.", [("Follow", "Cotheme")]),
])
def test_household_commands(identifier, text, expected):
    assert frames(identifier, text) == expected


def test_prediction_carries_scores_and_ranked_candidates(identifier):
    [pred] = identifier.predict(load_spacy()("Take the beer out of the fridge."))
    assert pred.lu == "take.v" and pred.target.lu == "take.v"
    probs = [p for _, p in pred.candidates]
    assert probs == sorted(probs, reverse=True) and sum(probs) == pytest.approx(1.0, abs=1e-3)
    assert pred.score == pytest.approx(probs[0], abs=1e-5)
    assert {"Removing", "Taking", "Bringing"} <= {f for f, _ in pred.candidates}


def test_given_target_span(identifier):
    doc = load_spacy()("Bring me the cup that is on the table.")
    target = identifier.target_at(doc, (0, 5))
    assert target.lemma == "bring" and identifier.predict_target(doc, target).frame == "Bringing"


def test_model_file_round_trip_and_refusal(tmp_path, identifier):
    model = identifier.model
    path = model.save(tmp_path / "m.npz")
    again = FrameModel.load(path)
    scale = max(1.0, float(abs(model.theta).max()))
    np.testing.assert_allclose(again.theta, model.theta, atol=2e-3 * scale)
    assert again.in_domain == model.in_domain and again.supersenses == model.supersenses
    assert shipped_model_path().stat().st_size < 20e6
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"not a model")
    with pytest.raises(ModelError, match="E402"):
        FrameModel.load(bad)


def test_cli_frames_jsonl(tmp_path, capsys):
    src = tmp_path / "in.jsonl"
    src.write_text(json.dumps({"id": 1, "text": "Put the cup on the table."}) + "\n"
                   + json.dumps({"id": "b", "text": "Take the beer to Alex.",
                                 "target": [0, 4]}) + "\n")
    out = tmp_path / "out.jsonl"
    assert main(["frames", str(src), "-o", str(out)]) == 0
    lines = [json.loads(line) for line in out.read_text().splitlines()]
    assert lines[0]["id"] == 1 and lines[0]["frames"][0]["frame"] == "Placing"
    assert lines[0]["frames"][0]["target"] == [0, 3]
    assert lines[1]["frames"][0]["frame"] == "Bringing" and lines[1]["frames"][0]["lu"] == "take.v"
    assert lines[1]["frames"][0]["candidates"][0][0] == "Bringing"


def test_cli_output_dash_is_stdout(tmp_path, capsys, monkeypatch):
    src = tmp_path / "in.jsonl"
    src.write_text(json.dumps({"id": 7, "text": "Put the cup on the table."}) + "\n")
    monkeypatch.chdir(tmp_path)
    assert main(["frames", str(src), "-o", "-"]) == 0
    line = json.loads(capsys.readouterr().out)
    assert line["id"] == 7 and line["frames"][0]["frame"] == "Placing"
    assert not (tmp_path / "-").exists()


def test_cli_frames_bad_line_writes_nothing(tmp_path, capsys):
    src = tmp_path / "in.jsonl"
    src.write_text(json.dumps({"id": 1, "text": "Put the cup down."}) + "\n{broken\n")
    out = tmp_path / "out.jsonl"
    assert main(["frames", str(src), "-o", str(out)]) == 2
    assert not out.exists()
    err = capsys.readouterr().err
    assert f"[E302] {src}:2:" in err and "Traceback" not in err
    src.write_text(json.dumps({"id": 1, "text": "Put the cup down.", "target": [3, 99]}) + "\n")
    assert main(["frames", str(src), "-o", str(out)]) == 2
    assert "target" in capsys.readouterr().err and not out.exists()
