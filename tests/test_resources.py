from pathlib import Path

import pytest

from frameplan.errors import DataNotFoundError
from frameplan.knowledge import resources
from frameplan.knowledge.resources import FRAMENET, WORDNET, locate


def test_both_corpora_are_found_and_say_where_from():
    for corpus in (FRAMENET, WORDNET):
        loc = locate(corpus)
        assert loc.path.exists()
        assert loc.path.name.startswith(corpus.package)
        assert loc.origin  # e.g. "development data (../shared/data)" or "NLTK_DATA"


def test_explicit_data_dir_wins_and_is_reported(monkeypatch):
    root = locate(FRAMENET).root
    monkeypatch.delenv("FRAMEPLAN_DATA", raising=False)
    loc = locate(FRAMENET, root)
    assert loc.origin == "--data option"
    assert loc.root == root


def test_frameplan_data_env_is_searched_before_nltk_paths(monkeypatch):
    root = locate(WORDNET).root
    monkeypatch.setenv("FRAMEPLAN_DATA", str(root))
    assert locate(WORDNET).origin == "FRAMEPLAN_DATA"


def test_missing_data_dir_is_a_clear_error(tmp_path):
    with pytest.raises(DataNotFoundError) as exc:
        locate(FRAMENET, tmp_path / "nope")
    assert "E103" in str(exc.value)


def test_missing_corpus_lists_every_place_searched(tmp_path, monkeypatch):
    empty = tmp_path / "empty"
    empty.mkdir()
    monkeypatch.setenv("FRAMEPLAN_DATA", str(empty))
    monkeypatch.setenv("NLTK_DATA", str(empty))
    monkeypatch.setattr(resources, "_nltk_default_paths", lambda: [tmp_path / "nowhere"])
    monkeypatch.setattr(resources, "development_shared_data", lambda: None)
    with pytest.raises(DataNotFoundError) as exc:
        locate(FRAMENET)
    message = str(exc.value)
    assert "[E101] FrameNet 1.7 not found" in message
    assert str(empty) in message and "frameplan data install" in message


def test_unpacked_corpus_directory_is_found(tmp_path):
    import zipfile

    source = locate(WORDNET).path
    if source.suffix != ".zip":
        pytest.skip("the WordNet copy here is already unpacked")
    with zipfile.ZipFile(source) as zf:
        zf.extractall(tmp_path / "corpora")
    loc = locate(WORDNET, tmp_path)
    assert loc.path == tmp_path / "corpora" / "wordnet" and not loc.is_zip
    assert Path(loc.path / "data.noun").is_file()
