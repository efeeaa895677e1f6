import os
import shutil

import pytest

from frameplan.errors import UnknownNameError
from frameplan.knowledge.lexicon import Lexicon, load_lexicon
from frameplan.knowledge.resources import FRAMENET, locate


def test_counts_are_framenet_17(lexicon):
    assert lexicon.version == "1.7"
    assert len(lexicon.frames) == 1221
    assert len(lexicon.lexical_units) == 13572
    assert lexicon.count_pos("v") == 5176


def test_placing_has_theme_and_goal_as_core(lexicon):
    placing = lexicon.frame("Placing")
    core = {fe.name for fe in placing.core_elements}
    assert {"Theme", "Goal", "Agent"} <= core
    assert placing.element("Source").core_type == "Peripheral"
    assert placing.element("Theme").sem_type == "Physical_object"


def test_take_evokes_removing_and_bringing_among_others(lexicon):
    frames = lexicon.frames_for("take")
    assert {"Removing", "Bringing", "Taking"} <= set(frames)
    assert len(frames) > 3


def test_multiword_verbs_are_lexical_units(lexicon):
    assert "Becoming_aware" in lexicon.frames_for("pick up")
    assert lexicon.units("put together")


def test_frame_relations_with_element_maps(lexicon):
    parents = {r.parent for r in lexicon.relations_of("Placing", "Inheritance")
               if r.child == "Placing"}
    assert parents == {"Transitive_action"}
    using_motion = [r for r in lexicon.relations_of("Placing", "Using") if r.parent == "Motion"]
    assert using_motion and using_motion[0].element_map


def test_unknown_frame_suggests_close_names(lexicon):
    with pytest.raises(UnknownNameError) as exc:
        lexicon.frame("Placng")
    assert "E201" in str(exc.value) and "Placing" in str(exc.value)


def test_serialisation_round_trip(lexicon):
    again = Lexicon.from_dict(lexicon.to_dict())
    assert again.frames == lexicon.frames
    assert again.lexical_units == lexicon.lexical_units
    assert again.relations == lexicon.relations


def test_cache_is_built_once_then_rebuilt_when_the_source_changes(tmp_path):
    """A private copy of FrameNet: first load builds, second loads, a changed copy rebuilds."""
    source = locate(FRAMENET).path
    if source.suffix != ".zip":
        pytest.skip("the FrameNet copy here is unpacked; the zip case is the one tested")
    data = tmp_path / "nltk_data"
    (data / "corpora").mkdir(parents=True)
    copy = data / "corpora" / source.name
    shutil.copyfile(source, copy)
    cache = tmp_path / "cache"

    first, info1 = load_lexicon(data, cache=cache)
    second, info2 = load_lexicon(data, cache=cache)
    assert info1.built and not info2.built
    assert info1.cache_path == info2.cache_path and second.frames == first.frames

    st = copy.stat()
    os.utime(copy, ns=(st.st_atime_ns, st.st_mtime_ns + 10**9))
    third, info3 = load_lexicon(data, cache=cache)
    assert info3.built and info3.cache_path != info1.cache_path
    assert info1.cache_path.exists(), "another checkout may still use the older cache"
    assert len(third.frames) == 1221


def test_only_the_newest_caches_are_kept(tmp_path):
    from frameplan.knowledge.cache import KEEP_CACHES, remove_siblings

    paths = [tmp_path / f"lexicon-{i}.json.gz" for i in range(KEEP_CACHES + 3)]
    for i, path in enumerate(paths):
        path.write_bytes(b"x")
        os.utime(path, (1_000_000 + i, 1_000_000 + i))
    remove_siblings(paths[-1], "lexicon-*.json.gz")
    assert [p.exists() for p in paths] == [False] * 3 + [True] * KEEP_CACHES


def test_corrupt_cache_is_rebuilt(tmp_path):
    _, info = load_lexicon(cache=tmp_path)
    info.cache_path.write_bytes(b"not gzip")
    lexicon, again = load_lexicon(cache=tmp_path)
    assert again.built and len(lexicon.frames) == 1221
