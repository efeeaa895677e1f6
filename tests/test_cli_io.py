"""The CLI's files and addresses, in-process: a batch line that is not UTF-8, an output
that cannot be written, a world named beside a directory of that name, an address in use;
each a typed error (exit status 2), nothing half-written, never a traceback."""

import json
import socket

import pytest

from frameplan import server
from frameplan.cli import main
from frameplan.errors import FrameplanInputError


@pytest.mark.parametrize("command", ["plan", "parse", "frames"])
def test_a_batch_line_that_is_not_utf8_is_named(tmp_path, capsys, command):
    batch = tmp_path / "in.jsonl"
    batch.write_bytes(b'{"id": 1, "text": "open the fridge"}\n\xff\xfe{"id": 2}\n')
    assert main([command, str(batch)]) == 2
    err = capsys.readouterr().err
    assert f"[E302] {batch}:2: not valid UTF-8" in err and "Traceback" not in err


def test_an_output_that_cannot_be_written_leaves_nothing(tmp_path, capsys):
    batch = tmp_path / "in.jsonl"
    batch.write_text('{"id": 1, "text": "open the fridge"}\n')
    assert main(["parse", str(batch), "-o", str(tmp_path / "absent" / "out.jsonl")]) == 2
    assert "[E622] Cannot write" in capsys.readouterr().err
    folder = tmp_path / "out"
    folder.mkdir()
    assert main(["parse", str(batch), "-o", str(folder)]) == 2
    assert "[E622]" in capsys.readouterr().err
    assert list(folder.iterdir()) == [] and sorted(p.name for p in tmp_path.iterdir()) == \
        ["in.jsonl", "out"]
    assert main(["parse", str(batch), "-o", str(tmp_path / "ok.jsonl")]) == 0
    assert json.loads((tmp_path / "ok.jsonl").read_text())["id"] == 1


def test_a_shipped_world_is_found_beside_a_directory_of_its_name(tmp_path, monkeypatch,
                                                                   capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "home").mkdir()
    assert main(["plan", "--world", "home", "--json", "open the fridge"]) == 0
    plan = json.loads(capsys.readouterr().out)
    assert plan["status"] == "planned" and plan["world"] == "home.json"
    # a path is a path: ./home is the directory, not the shipped world
    assert main(["plan", "--world", "./home", "open the fridge"]) == 2
    err = capsys.readouterr().err
    assert "[E506]" in err and "household" in err and "Traceback" not in err


def test_a_batch_line_naming_no_world_is_named_before_any_model_loads(tmp_path, capsys):
    batch = tmp_path / "in.jsonl"
    batch.write_text('{"id": 1, "text": "open the fridge", "world": "home"}\n'
                     '{"id": 2, "text": "open the fridge", "world": "nowhere"}\n')
    out = tmp_path / "out.jsonl"
    assert main(["plan", str(batch), "-o", str(out)]) == 2
    err = capsys.readouterr().err
    assert f"[E302] {batch}:2: nowhere could not be read: no such world file" in err
    assert not out.exists()


@pytest.mark.parametrize("argv, says", [
    (["plan", "open the fridge", "-o", "out.jsonl"], "-o/--output goes with a batch file"),
    (["plan", "   "], "the instruction is empty"),
    (["kb", "show", " "], "kb show needs a task"),
])
def test_misused_commands_say_how_to_use_them(tmp_path, monkeypatch, capsys, argv, says):
    monkeypatch.chdir(tmp_path)
    assert main(["--db", str(tmp_path / "kb.sqlite"), *argv]) == 2
    err = capsys.readouterr().err
    assert says in err and "Traceback" not in err
    assert not (tmp_path / "out.jsonl").exists()


def test_an_address_in_use_is_refused_before_the_models_load():
    taken = server.listening_socket("127.0.0.1", 0)
    try:
        port = taken.getsockname()[1]
        with pytest.raises(FrameplanInputError) as caught:
            server.listening_socket("127.0.0.1", port)
        assert caught.value.code == "E801" and f"127.0.0.1:{port}" in str(caught.value)
        assert "Traceback" not in str(caught.value)
    finally:
        taken.close()
    with pytest.raises(FrameplanInputError, match=r"\[E801\] Cannot listen on no\.such\."):
        server.listening_socket("no.such.host.invalid", 8080)
    free = server.listening_socket("127.0.0.1", 0)
    assert free.type == socket.SOCK_STREAM
    free.close()
