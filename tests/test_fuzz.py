"""Fuzzing the knowledge-file readers and the planner's inputs (hypothesis).

Random and mutated versions of the shipped Re-FrameNet, action-model and world files must
either load or fail with a KnowledgeFileError that names the file, the line and the
column; no other exception may escape. Arbitrary strings given as role values or entity
ids never reach the ASP program or a PDDL file: they are refused, or, when they are
identifiers, written quoted.
"""

import json
import re
from importlib import resources
from pathlib import Path

import clingo
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from frameplan.errors import KnowledgeFileError, PlanningInputError
from frameplan.knowledge.action_model import parse_action_model, robots_directory
from frameplan.knowledge.logic import IDENTIFIER
from frameplan.knowledge.reframenet import parse_text, shipped_directory
from frameplan.knowledge.sexpr import read
from frameplan.planning.asp import const, translate
from frameplan.planning.goal import ground
from frameplan.planning.pddl import export, name
from frameplan.planning.world import load_world

WORLDS = Path(str(resources.files("frameplan.knowledge.data").joinpath("worlds")))
RFN = {p.name: p.read_text(encoding="utf-8") for p in sorted(shipped_directory().glob("*.rfn"))}
AM = {p.name: p.read_text(encoding="utf-8") for p in sorted(robots_directory().glob("*.am"))}
JSON = {p.name: p.read_text(encoding="utf-8") for p in sorted(WORLDS.glob("*.json"))}
FUZZ = settings(max_examples=200, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture,
                                       HealthCheck.too_slow])
# characters that matter to the readers, and anything else
NOISE = st.one_of(st.sampled_from(list('()?;"\\ \n\t:.-_{}[],0aZ~')), st.characters())
POSITION = re.compile(r"\[E50[15]\] (?P<path>[^:]+):(?P<line>\d+):(?P<col>\d+): ")


@st.composite
def mutated(draw, texts: dict[str, str]):
    """A shipped file with a few characters deleted, inserted, swapped or duplicated."""
    filename = draw(st.sampled_from(sorted(texts)))
    text = texts[filename]
    for _ in range(draw(st.integers(1, 4))):
        i = draw(st.integers(0, len(text)))
        j = min(len(text), i + draw(st.integers(0, 12)))
        kind = draw(st.sampled_from(["delete", "insert", "swap", "duplicate"]))
        if kind == "delete":
            text = text[:i] + text[j:]
        elif kind == "insert":
            text = text[:i] + draw(st.text(NOISE, min_size=1, max_size=6)) + text[i:]
        elif kind == "swap":
            tokens = re.split(r"(\s+)", text)
            a = draw(st.integers(0, len(tokens) - 1))
            b = draw(st.integers(0, len(tokens) - 1))
            tokens[a], tokens[b] = tokens[b], tokens[a]
            text = "".join(tokens)
        else:
            text = text[:j] + text[i:j] + text[j:]
    return text


def _points_into(exc: KnowledgeFileError, path: str, text: str) -> None:
    match = POSITION.match(str(exc))
    assert match, str(exc)
    assert match["path"] == path == exc.path
    line, col = int(match["line"]), int(match["col"])
    assert (exc.line, exc.col) == (line, col)
    assert 1 <= line <= text.count("\n") + 1 and col >= 1, str(exc)


@FUZZ
@given(text=st.one_of(mutated(RFN), st.text(NOISE, max_size=200)))
def test_reframenet_reader_fails_only_with_a_position(lexicon, text):
    try:
        parse_text(text, lexicon, "fuzz.rfn")
    except KnowledgeFileError as exc:
        _points_into(exc, "fuzz.rfn", text)


@FUZZ
@given(text=st.one_of(mutated(AM), st.text(NOISE, max_size=200)))
def test_action_model_reader_fails_only_with_a_position(text):
    try:
        parse_action_model(text, "fuzz.am")
    except KnowledgeFileError as exc:
        _points_into(exc, "fuzz.am", text)


def _json_values():
    leaves = st.one_of(st.none(), st.booleans(), st.integers(), st.text(NOISE, max_size=8))
    return st.recursive(leaves, lambda kids: st.lists(kids, max_size=3)
                        | st.dictionaries(st.text(NOISE, max_size=6), kids, max_size=3),
                        max_leaves=6)


@st.composite
def world_texts(draw):
    """A shipped world mutated as text, or with one value replaced by a random one."""
    if draw(st.booleans()):
        return draw(mutated(JSON))
    data = json.loads(JSON[draw(st.sampled_from(sorted(JSON)))])
    node, key = data, None
    for _ in range(4):
        keys = list(node) if isinstance(node, dict) else list(range(len(node)))
        if not keys:
            key = None
            break
        key = draw(st.sampled_from(keys))
        child = node[key]
        if not (isinstance(child, dict | list) and child and draw(st.booleans())):
            break
        node, key = child, None
    if key is not None:
        node[key] = draw(_json_values())
    return json.dumps(data, indent=draw(st.sampled_from([None, 1, 2])))


@pytest.fixture(scope="module")
def taxonomy():
    from frameplan.knowledge.taxonomy import load_taxonomy

    return load_taxonomy()


@FUZZ
@given(text=world_texts())
def test_world_loader_fails_only_with_a_position(tmp_path_factory, taxonomy, text):
    assume(not any("\ud800" <= c <= "\udfff" for c in text))  # no UTF-8 file holds one
    path = tmp_path_factory.mktemp("w") / "fuzz.json"
    path.write_text(text, encoding="utf-8")
    try:
        load_world(path, taxonomy)
    except KnowledgeFileError as exc:
        _points_into(exc, str(path), text)


@pytest.fixture(scope="module")
def kitchen():
    return load_world(WORLDS / "kitchen.json")


@FUZZ
@given(value=st.one_of(st.text(NOISE, max_size=30), st.from_regex(IDENTIFIER, fullmatch=True)))
def test_role_values_never_become_code(library_fixture, kejia_fixture, kitchen, value):
    """A role value is an entity id, robot or the user, or the request is refused."""
    meta = library_fixture.for_frame("Taking")
    try:
        goal = ground(meta, {"Theme": value}, kitchen)
    except PlanningInputError as exc:
        assert exc.code == "E601"
        assert kitchen.entity(value.strip()) is None
        return
    assert goal.binding[0][1] in {*kitchen.ids, "robot", "alex"}
    program = translate(goal, kejia_fixture, kitchen).text()
    ctl = clingo.Control(["--warn=none"])
    ctl.add("base", [], program)  # parses: nothing of the value is ASP syntax
    assert export(goal, kejia_fixture, kitchen).problem


@FUZZ
@given(value=st.text(NOISE, max_size=30))
def test_constants_are_quoted_identifiers_or_refused(value):
    if IDENTIFIER.match(value):
        assert const(value) == f'"{value}"'
        assert clingo.parse_term(const(value)).string == value
        assert name(value) in (value, f"frameplan_{value}")
        return
    with pytest.raises(ValueError):
        const(value)
    with pytest.raises(ValueError):
        name(value)


@FUZZ
@given(value=st.text(NOISE, min_size=1, max_size=30))
def test_entity_ids_in_worlds_are_identifiers(tmp_path_factory, taxonomy, value):
    data = json.loads(JSON["kitchen.json"])
    data["entities"][3]["id"] = value
    data["robot"]["at"] = value
    path = tmp_path_factory.mktemp("w") / "ids.json"
    path.write_text(json.dumps(data), encoding="utf-8")
    if IDENTIFIER.match(value) and value not in ("robot", "user") and \
            value not in {e["id"] for e in data["entities"][:3] + data["entities"][4:]}:
        world = load_world(path, taxonomy)
        assert value in world.ids
        return
    with pytest.raises(KnowledgeFileError) as info:
        load_world(path, taxonomy)
    _points_into(info.value, str(path), path.read_text())


def test_a_shipped_file_reads_unchanged(lexicon):
    """The mutation strategies start from files that load."""
    for filename, text in RFN.items():
        assert parse_text(text, lexicon, filename)
    for filename, text in AM.items():
        assert parse_action_model(text, filename).actions
    for filename in JSON:
        assert load_world(WORLDS / filename).entities
    assert read("(a)", "x")


@pytest.fixture(scope="module")
def library_fixture(lexicon):
    from frameplan.knowledge.reframenet import load_reframenet

    return load_reframenet(lexicon)


@pytest.fixture(scope="module")
def kejia_fixture():
    from frameplan.knowledge.action_model import load_action_model

    return load_action_model("kejia")


# -- end to end: bench/fuzz.py's targets, 1,000 cases in all ------------------------------------

def _fuzz_module():
    """bench/fuzz.py, which is a script, not part of the package."""
    import importlib.util
    import sys

    path = Path(__file__).resolve().parent.parent / "bench" / "fuzz.py"
    spec = importlib.util.spec_from_file_location("frameplan_bench_fuzz", path)
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module  # its dataclasses look their module up
    spec.loader.exec_module(module)
    return module


def test_a_thousand_fuzzed_inputs_end_in_results_or_typed_errors():
    """Texts through parse and plan, mutated worlds, knowledge files (OMICS, role rules,
    taxonomy, tables, .rfn, .am) behind a parser or planner, and HTTP requests: no case
    raises anything but a FrameplanError, gets a 5xx or non-JSON answer, or takes more than
    10 s (the 100,000-case run is `bench/fuzz.py`; docs/results.md)."""
    fuzz = _fuzz_module()
    ctx = fuzz.Context(limit=10.0)
    crashes, stats = [], {}
    for i, (target, n) in enumerate(fuzz.shares(1000, list(fuzz.TARGETS)).items()):
        stats[target] = fuzz.fuzz(ctx, target, n, i, crashes)
    report = fuzz.report(stats, crashes, 0.0)
    assert not crashes, report
    assert sum(s.cases for s in stats.values()) == 1000, report
    for target in ("parse", "plan", "world", "http"):
        assert stats[target].results > 0, report
    for target in ("world", "omics", "rules", "taxonomy", "tables", "rfn", "am"):
        assert stats[target].errors > 0 and stats[target].results > 0, report
