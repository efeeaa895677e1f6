"""``frameplan plan-local`` and ``check-reframenet`` in-process, on the shipped data."""

import json
from importlib import resources
from pathlib import Path

from frameplan.cli import main

WORLDS = Path(str(resources.files("frameplan.knowledge.data").joinpath("worlds")))
KITCHEN = str(WORLDS / "kitchen.json")


def _request(tmp_path, obj) -> str:
    path = tmp_path / "mt.json"
    path.write_text(obj if isinstance(obj, str) else json.dumps(obj))
    return str(path)


def test_plan_local_prints_the_plan(tmp_path, capsys):
    req = _request(tmp_path, {"meta_task": "take-Taking",
                              "roles": {"Theme": "food", "Source": "fridge"}})
    assert main(["plan-local", "--world", KITCHEN, "--robot", "kejia", req]) == 0
    out = capsys.readouterr().out
    assert "take-Taking (Theme=food, Source=fridge, Agent=robot) with robot kejia: 5 actions" \
        in out
    assert "   1. moveto(fridge)\n   2. open(fridge)\n   3. find(food)\n   4. pick_up(food)\n" \
           "   5. close(fridge)\n" in out


def test_plan_local_json_by_frame(tmp_path, capsys):
    req = _request(tmp_path, {"frame": "Giving", "roles": {"Recipient": "me",
                                                           "Theme": "beer"}})
    assert main(["plan-local", "--json", "--world", KITCHEN, "--robot", "extended", req]) == 0
    result = json.loads(capsys.readouterr().out)
    assert result["status"] == "planned" and result["failure"] is None
    assert result["actions"][-1] == {"name": "give", "args": ["beer", "alex"]}
    assert main(["plan-local", "--json", "--world", KITCHEN, req]) == 1
    result = json.loads(capsys.readouterr().out)
    assert result["status"] == "failed" and result["actions"] == []
    assert result["failure"]["kind"] == "unachievable"


def test_plan_local_bad_input_is_a_typed_error(tmp_path, capsys):
    cases = [
        ({"frame": "Taking", "roles": {"Theme": "put it in the box). :- a."}}, "[E601]"),
        ({"meta_task": "take-Taking", "frame": "Taking"}, "[E603]"),
        ("{not json", "[E603]"),
        ({"meta_task": "teleport-Teleporting"}, "[E503]"),
        ({"frame": "Taking", "roles": {"Goal": "fridge"}}, "[E602]"),
    ]
    for obj, code in cases:
        assert main(["plan-local", "--world", KITCHEN, _request(tmp_path, obj)]) == 2
        err = capsys.readouterr().err
        assert err.startswith(f"frameplan: error: {code}") and "Traceback" not in err, err
    req = _request(tmp_path, {"frame": "Taking"})
    assert main(["plan-local", "--world", KITCHEN, "--robot", "walle", req]) == 2
    assert "[E502] Unknown robot 'walle'" in capsys.readouterr().err
    assert main(["plan-local", "--world", str(tmp_path / "absent.json"), req]) == 2
    assert "[E506]" in capsys.readouterr().err


def test_check_reframenet_reports_in_domain_lexical_units(capsys):
    assert main(["check-reframenet"]) == 0
    out = capsys.readouterr().out
    assert "meta-tasks for" in out and "in-domain LUs of Taking: pick up.v" in out
