"""The CLI end to end, in-process: real data, real store, errors without tracebacks."""

from frameplan.cli import main


def test_data_check_reports_versions_and_counts(capsys):
    assert main(["data", "check"]) == 0
    out = capsys.readouterr().out
    assert "FrameNet 1.7: 1,221 frames, 13,572 lexical units (5,176 verbs)" in out
    assert "WordNet 3.0: 117,659 synsets" in out
    assert "spaCy 3.8" in out
    assert "frame identifier: " in out and "frameid.npz" in out


def test_data_check_fails_clearly_when_data_is_missing(tmp_path, capsys):
    assert main(["--data", str(tmp_path / "absent"), "data", "check"]) == 1
    err = capsys.readouterr().err
    assert "MISSING: [E103]" in err and "Traceback" not in err


def test_kb_import_stats_show(tmp_path, capsys):
    tasks = tmp_path / "tasks.tsv"
    tasks.write_text("clean up toys\tpick up toys from floor\tput toys in toybox\n")
    db = str(tmp_path / "kb.sqlite")
    assert main(["--db", db, "kb", "import", "--format", "omics", str(tasks)]) == 0
    assert main(["--db", db, "kb", "stats"]) == 0
    assert main(["--db", db, "kb", "show", "Clean", "up", "the", "toys"]) == 0
    out = capsys.readouterr().out
    assert "omics-tasks" in out and "1 tasks" in out
    assert "1. pick up toys from floor" in out and "2. put toys in toybox" in out
    assert main(["--db", db, "kb", "show", "fly to the moon"]) == 1


def test_kb_import_errors_are_typed_messages(tmp_path, capsys):
    bad = tmp_path / "bad.tsv"
    bad.write_text("good task\tstep\nbroken line without tab\n")
    db = str(tmp_path / "kb.sqlite")
    assert main(["--db", db, "kb", "import", "--format", "omics", str(bad)]) == 2
    assert main(["--db", db, "kb", "import", "--format", "csv", str(bad)]) == 2
    err = capsys.readouterr().err
    assert f"[E302] {bad}:2:" in err
    assert "[E301] Unknown import format 'csv'" in err and "Traceback" not in err
    assert main(["--db", db, "kb", "stats"]) == 0
    assert "0 tasks" in capsys.readouterr().out


def test_parse_takes_one_text_and_a_missing_file_is_a_typed_error(tmp_path, capsys):
    import json

    assert main(["parse", "put the cup on the table"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert [f["frame"] for f in out["frames"]] == ["Placing"]
    assert main(["frames", str(tmp_path / "absent.jsonl")]) == 2
    err = capsys.readouterr().err
    assert "cannot read" in err and "absent.jsonl" in err and "Traceback" not in err
