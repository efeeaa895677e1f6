"""The Python facade: explicit objects in, typed results out (the CLI is a thin shell on it)."""

from __future__ import annotations

import os
import re
import time
from dataclasses import dataclass
from pathlib import Path

from frameplan.errors import FrameplanError, FrameplanInputError
from frameplan.knowledge.annotations import parse_span
from frameplan.knowledge.lexicon import Lexicon, LexiconInfo, load_lexicon
from frameplan.knowledge.resources import WORDNET, locate
from frameplan.knowledge.store import KnowledgeStore
from frameplan.knowledge.text import check_text
from frameplan.knowledge.wordnet import WordNetStats, wordnet_stats
from frameplan.nlp.pipeline import ModelInfo, load_spacy, model_info
from frameplan.paths import default_store_path

PathLike = str | os.PathLike[str]


@dataclass(frozen=True)
class FrameNetReport:
    info: LexiconInfo
    version: str
    frames: int
    lexical_units: int
    verb_units: int
    relations: int
    seconds: float


@dataclass(frozen=True)
class WordNetReport:
    path: Path
    origin: str
    stats: WordNetStats
    seconds: float


@dataclass(frozen=True)
class DataReport:
    """What ``frameplan data check`` found; a section is None when its resource is missing."""

    framenet: FrameNetReport | None
    wordnet: WordNetReport | None
    spacy: ModelInfo | None
    problems: tuple[FrameplanError, ...]

    @property
    def ok(self) -> bool:
        return not self.problems


def framenet_report(data_dir: PathLike | None = None) -> tuple[Lexicon, FrameNetReport]:
    started = time.perf_counter()
    lexicon, info = load_lexicon(data_dir)
    return lexicon, FrameNetReport(
        info=info, version=lexicon.version, frames=len(lexicon.frames),
        lexical_units=len(lexicon.lexical_units), verb_units=lexicon.count_pos("v"),
        relations=len(lexicon.relations), seconds=time.perf_counter() - started)


def check_data(data_dir: PathLike | None = None, *, spacy: bool = True) -> DataReport:
    """Locate and summarise every resource; collect problems instead of stopping at the first."""
    problems: list[FrameplanError] = []
    fn_report = wn_report = model = None
    try:
        _, fn_report = framenet_report(data_dir)
    except FrameplanError as exc:
        problems.append(exc)
    try:
        started = time.perf_counter()
        location = locate(WORDNET, data_dir)
        wn_report = WordNetReport(location.path, location.origin, wordnet_stats(location),
                                  time.perf_counter() - started)
    except FrameplanError as exc:
        problems.append(exc)
    if spacy:
        try:
            model = model_info(load_spacy())
        except FrameplanError as exc:
            problems.append(exc)
    return DataReport(fn_report, wn_report, model, tuple(problems))


def open_store(path: PathLike | None = None) -> KnowledgeStore:
    """The knowledge store at ``path`` (default: FRAMEPLAN_DB or the user data directory)."""
    return KnowledgeStore(path if path is not None else default_store_path())


# -- frame identification ------------------------------------------------------------------


@dataclass(frozen=True)
class FrameRequest:
    """One line of ``frameplan frames`` input: text, and optionally a given target span."""

    id: object
    text: str
    target: tuple[int, int] | None = None


def parse_frame_request(obj: object) -> FrameRequest:
    """Validate one input object; ValueError says what is wrong."""
    if not isinstance(obj, dict):
        raise ValueError("expected a JSON object with 'id' and 'text'")
    text = obj.get("text")
    if not isinstance(text, str) or not text.strip():
        raise ValueError("'text' must be a non-empty string")
    if len(text) > 2000:
        raise ValueError("'text' is longer than 2,000 characters")
    check_text(text)
    target = obj.get("target")
    if target is not None:
        target = parse_span(target, text, "'target'")
    return FrameRequest(obj.get("id"), text, target)


def load_frame_identifier(model: PathLike | None = None, data_dir: PathLike | None = None):
    """The frame identifier (shipped model unless ``model`` is given) over the lexicon."""
    from frameplan.nlp.frame_id import FrameIdentifier

    lexicon, _ = load_lexicon(data_dir)
    return FrameIdentifier.load(lexicon, model)


def identify_frames(identifier, request: FrameRequest, nlp=None) -> dict:
    """The ``frameplan frames`` output object for one request."""
    nlp = nlp or load_spacy()
    doc = nlp(request.text)
    if request.target is not None:
        try:
            targets = [identifier.target_at(doc, request.target)]
        except ValueError as exc:
            raise FrameplanInputError(str(exc)) from exc
    else:
        targets = None
    frames = []
    for p in identifier.predict(doc, targets):
        frames.append({"frame": p.frame, "lu": p.lu or p.target.lu,
                       "score": round(p.score, 4), "target": list(p.target.span),
                       "candidates": [[f, round(s, 4)] for f, s in p.candidates]})
    return {"id": request.id, "frames": frames}


def in_domain_path(split: str) -> Path:
    """The shipped in-domain corpus file for ``split`` (train or dev)."""
    from importlib import resources

    return Path(str(resources.files("frameplan.corpora").joinpath("indomain", f"{split}.jsonl")))


def train_frames(output: PathLike | None = None, *, data_dir: PathLike | None = None,
                 splits_dir: PathLike | None = None, in_domain: PathLike | None = None,
                 overrides: dict | None = None, progress_factory=None):
    """Train the frame identifier on FrameNet 1.7 (minus dev/test) and in-domain data."""
    import json
    from dataclasses import replace

    from frameplan.knowledge.annotations import read_gold
    from frameplan.knowledge.resources import framenet_splits
    from frameplan.knowledge.wordnet import load_wordnet
    from frameplan.nlp.frame_training import TrainingConfig, train_frame_model
    from frameplan.paths import data_home

    splits = json.loads((framenet_splits(splits_dir) / "splits.json").read_text("utf-8"))
    lexicon, _ = load_lexicon(data_dir)
    wn, _ = load_wordnet(data_dir)
    cfg = replace(TrainingConfig(), **(overrides or {}))
    sentences = list(read_gold(in_domain or in_domain_path("train")))
    target = output or data_home() / "models" / "frameid.npz"
    return train_frame_model(lexicon, wn, sentences, target, data_dir=data_dir, splits=splits,
                             cfg=cfg, progress_factory=progress_factory)


def framenet_conll(split: str, splits_dir: PathLike | None = None) -> Path:
    """The CoNLL file of FrameNet 1.7's standard ``split`` (dev or test)."""
    from frameplan.knowledge.resources import framenet_splits

    return framenet_splits(splits_dir) / f"fn1.7.{split}.syntaxnet.conll"


def evaluate_frames(split: str = "dev", *, model: PathLike | None = None,
                    data_dir: PathLike | None = None, splits_dir: PathLike | None = None,
                    processes: int = 2) -> dict:
    """Frame identification on the FrameNet 1.7 ``split`` (gold targets), and on the
    in-domain dev set when ``split`` is dev."""
    from frameplan.eval.conll import read_conll
    from frameplan.eval.frames import evaluate_conll, evaluate_gold
    from frameplan.knowledge.annotations import read_gold

    identifier = load_frame_identifier(model, data_dir)
    conll = framenet_conll(split, splits_dir)
    framenet = evaluate_conll(identifier, list(read_conll(conll)), processes=processes)
    results = {"split": split, "framenet": framenet.as_dict(),
               "model": identifier.model.meta.get("config")}
    if split == "dev":
        results["in_domain_dev"] = evaluate_gold(identifier,
                                                 list(read_gold(in_domain_path("dev"))))
    return results


# -- local planning (issue 5): Re-FrameNet meta-tasks to primitive actions ------------------


@dataclass(frozen=True)
class MetaTaskRequest:
    """A meta-task to plan: by meta-task name or by frame, with its roles bound."""

    meta_task: str | None
    frame: str | None
    roles: tuple[tuple[str, str], ...]
    lu: str | None = None  # the lexical unit that evoked the frame (open.v vs close.v)


def load_library(directory: PathLike | None = None, data_dir: PathLike | None = None):
    """The Re-FrameNet definitions (shipped unless ``directory``), checked against FrameNet."""
    from frameplan.knowledge.reframenet import load_reframenet

    lexicon, _ = load_lexicon(data_dir)
    return load_reframenet(lexicon, directory)


def load_robot(robot: PathLike):
    """A robot's action model: a shipped name (kejia, extended) or an ``.am`` file."""
    from frameplan.knowledge.action_model import load_action_model

    return load_action_model(robot)


def load_world(path: PathLike, taxonomy=None):
    """A world (semantic map) JSON file, validated (classes resolve through ``taxonomy``,
    default: the shipped one)."""
    from frameplan.planning.world import load_world as _load

    return _load(path, taxonomy)


def parse_meta_task_request(obj: object, source: str = "<request>") -> MetaTaskRequest:
    """Validate ``{"meta_task": NAME | "frame": FRAME, "roles": {FE: entity}[, "lu": LU]}``."""
    from frameplan.errors import PlanningInputError, error

    def bad(reason: str):
        return error(PlanningInputError, "E603", path=source, reason=reason)

    if not isinstance(obj, dict):
        raise bad('expected a JSON object {"meta_task": ..., "roles": {...}}')
    unknown = sorted(set(obj) - {"meta_task", "frame", "roles", "lu"})
    if unknown:
        raise bad(f"unknown field {unknown[0]!r}; fields are meta_task, frame, roles, lu")
    name, frame = obj.get("meta_task"), obj.get("frame")
    if (name is None) == (frame is None):
        raise bad("give exactly one of meta_task and frame")
    lu = obj.get("lu")
    for key, value in (("meta_task", name), ("frame", frame), ("lu", lu)):
        if value is not None and (not isinstance(value, str) or not value.strip()):
            raise bad(f"{key} must be a non-empty string")
    roles = obj.get("roles", {})
    if not isinstance(roles, dict) or not all(isinstance(k, str) and isinstance(v, str)
                                              for k, v in roles.items()):
        raise bad("roles must be an object of frame element → entity id strings")
    return MetaTaskRequest(name, frame, tuple(roles.items()), lu)


def read_meta_task_request(path: PathLike) -> MetaTaskRequest:
    """A META-TASK.json file (``-`` reads standard input)."""
    import json
    import sys

    from frameplan.errors import PlanningInputError, error

    source = str(path)
    try:
        text = sys.stdin.read() if source == "-" else Path(path).read_text(encoding="utf-8")
        obj = json.loads(text)
    except (OSError, UnicodeDecodeError) as exc:
        raise error(PlanningInputError, "E603", path=source, reason=str(exc)) from exc
    except json.JSONDecodeError as exc:
        raise error(PlanningInputError, "E603", path=source,
                    reason=f"line {exc.lineno}, column {exc.colno}: not JSON ({exc.msg})"
                    ) from exc
    return parse_meta_task_request(obj, source)


def plan_local(meta_task, roles, world, robot, *, frame: str | None = None,
               lu: str | None = None, library=None, horizon: int | None = None,
               timeout: float | None = None):
    """The shortest plan of ``robot``'s primitive actions for one meta-task in ``world``.

    ``meta_task`` is a meta-task name, a MetaTask, or None with ``frame`` naming the frame;
    ``roles`` maps frame elements to entity ids (``me`` is the world's user); ``world`` is a
    World or a path; ``robot`` an ActionModel, a shipped name or an ``.am`` path; ``lu`` the
    lexical unit that evoked the frame, for definitions whose conditions depend on it. Returns a
    LocalPlan whose ``status`` is planned or failed (with ``failure.kind``/``message``).
    """
    from frameplan.knowledge.action_model import ActionModel
    from frameplan.planning import local
    from frameplan.planning.world import World

    library = library if library is not None else load_library()
    meta = _meta(meta_task, frame, lu, library)
    world = world if isinstance(world, World) else load_world(world)
    robot = robot if isinstance(robot, ActionModel) else load_robot(robot)
    return local.plan_local(
        meta, dict(roles), world, robot, library=library,
        horizon=local.DEFAULT_HORIZON if horizon is None else horizon,
        timeout=local.DEFAULT_TIMEOUT if timeout is None else timeout)


def _meta(meta_task, frame, lu, library):
    from frameplan.knowledge.reframenet import MetaTask

    if isinstance(meta_task, MetaTask):
        meta = meta_task
    elif meta_task is not None:
        meta = library.get(meta_task)
    elif frame is not None:
        meta = library.for_frame(frame)
    else:
        raise ValueError("give a meta-task or a frame")
    return meta.for_lu(lu)


def export_pddl(meta_task, roles, world, robot, *, frame: str | None = None,
                lu: str | None = None, library=None, focused: bool = False):
    """The PDDL domain and problem (a ``PddlTask``) of the local problem ``plan_local``
    solves for the same arguments: the whole world, or with ``focused`` the part of it the
    goal can depend on. Composite and unsupported meta-tasks raise PlanningInputError."""
    from frameplan.errors import PlanningInputError, error
    from frameplan.knowledge.action_model import ActionModel
    from frameplan.planning.focus import focus
    from frameplan.planning.goal import ground
    from frameplan.planning.pddl import export
    from frameplan.planning.world import World

    library = library if library is not None else load_library()
    meta = _meta(meta_task, frame, lu, library)
    if meta.unsupported:
        raise error(PlanningInputError, "E611", frame=meta.frame, reason=meta.unsupported)
    if meta.steps:
        raise error(PlanningInputError, "E621", name=meta.name,
                    steps=", ".join(s.meta_task for s in meta.steps))
    world = world if isinstance(world, World) else load_world(world)
    robot = robot if isinstance(robot, ActionModel) else load_robot(robot)
    goal = ground(meta, dict(roles), world)
    if focused:
        part = focus(goal, world, robot, world.initial_state())
        return export(part.goal, part.robot, part.world, part.state)
    return export(goal, robot, world)


def write_pddl(task, directory: PathLike) -> tuple[Path, Path]:
    """Write ``domain.pddl`` and ``problem.pddl`` into ``directory`` (created if needed);
    each file appears whole or not at all."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    files = (("domain.pddl", task.domain), ("problem.pddl", task.problem))
    scratch = [out / f".{filename}.tmp" for filename, _ in files]
    try:
        for path, (_, text) in zip(scratch, files, strict=True):
            path.write_text(text, encoding="utf-8")
        targets = [out / filename for filename, _ in files]
        for path, target in zip(scratch, targets, strict=True):
            path.replace(target)
    finally:
        for path in scratch:
            path.unlink(missing_ok=True)
    return targets[0], targets[1]


# -- semantic matching and recovering -------------------------------------------------------

#: Longest text accepted in one request (a flow's texts together); longer input is refused
#: with a typed error.
MAX_TEXT_CHARS = 20_000
#: Longest run of characters without a space: spaCy's tokenizer takes time quadratic in the
#: length of a run of punctuation or emoji (20,000 commas take a minute).
MAX_WORD_CHARS = 200
_LONG_WORD = re.compile(rf"\S{{{MAX_WORD_CHARS + 1},}}")


@dataclass(frozen=True)
class ParseRequest:
    """One line of ``frameplan parse`` input: one text, or a flow of texts."""

    id: object
    texts: tuple[str, ...]
    flow: bool


def parse_parse_request(obj: object) -> ParseRequest:
    """Validate one input object; FrameplanInputError says what is wrong."""
    if not isinstance(obj, dict):
        raise FrameplanInputError("expected a JSON object with 'id' and 'text' or 'flow'")
    if "flow" in obj and "text" in obj:
        raise FrameplanInputError("give 'text' or 'flow', not both")
    if "flow" in obj:
        flow = obj["flow"]
        if not isinstance(flow, list) or not flow or not all(isinstance(t, str) for t in flow):
            raise FrameplanInputError("'flow' must be a non-empty list of strings")
        texts, is_flow = tuple(flow), True
    else:
        text = obj.get("text")
        if not isinstance(text, str):
            raise FrameplanInputError("'text' must be a string (or give 'flow': [...])")
        texts, is_flow = (text,), False
    for text in texts:
        check_instruction(text)
    total = sum(len(t) for t in texts)
    if total > MAX_TEXT_CHARS:
        raise FrameplanInputError(f"the flow has {total:,} characters; the limit is "
                                  f"{MAX_TEXT_CHARS:,}")
    return ParseRequest(obj.get("id"), texts, is_flow)


def check_instruction(text: str) -> str:
    """An instruction as a request may give it: not empty, at most MAX_TEXT_CHARS long, no
    word longer than MAX_WORD_CHARS, valid Unicode; FrameplanInputError otherwise."""
    if not text.strip():
        raise FrameplanInputError("the instruction is empty")
    if len(text) > MAX_TEXT_CHARS:
        raise FrameplanInputError(f"the instruction has {len(text):,} characters; the limit "
                                  f"is {MAX_TEXT_CHARS:,}")
    long_word = _LONG_WORD.search(text)
    if long_word:
        raise FrameplanInputError(
            f"the instruction has a run of {len(long_word.group()):,} characters without a "
            f"space at position {long_word.start()}; the limit is {MAX_WORD_CHARS}")
    return check_text(text)


def load_semantic_parser(model: PathLike | None = None, data_dir: PathLike | None = None):
    """spaCy, the frame identifier, the taxonomy and the role rules, loaded once."""
    from frameplan.nlp.smr import SemanticParser

    return SemanticParser.load(model=model, data_dir=data_dir)


def parse_instruction(parser, request: ParseRequest) -> dict:
    """The ``frameplan parse`` output object for one request."""
    if request.flow:
        parsed = parser.parse_flow(list(request.texts))
    else:
        parsed = parser.parse(request.texts[0])
    return {"id": request.id, **instruction_json(parsed)}


def parse_instructions(parser, requests) -> list[dict]:
    """Batch mode of ``frameplan parse``: single texts parsed in spaCy batches, flows one
    by one; the answers in the requests' order."""
    requests = list(requests)
    single = [r.texts[0] for r in requests if not r.flow]
    parsed = iter(parser.parse_many(single))
    return [{"id": r.id, **instruction_json(next(parsed))} if not r.flow
            else parse_instruction(parser, r) for r in requests]


def instruction_json(parsed) -> dict:
    """A ParsedInstruction as the JSON object the CLI and the service return."""
    def origin(o):
        if o is None:
            return None
        out = {"clause": o.clause, "span": list(o.span)}
        if o.item is not None:
            out["item"] = o.item
        return out

    frames = []
    for f in parsed.frames:
        frame = {"frame": f.frame, "meta_task": f.meta_task, "lu": f.lu, "score": f.score,
                 "target": list(f.target), "clause": f.clause}
        if f.item is not None:
            frame["item"] = f.item
        frame["elements"] = [
            {"name": e.name, "text": e.text, "span": list(e.span), "head": list(e.head),
             **({"item": e.item} if e.item is not None else {}),
             "synset": e.synset, "class": e.cls, "rule": e.rule,
             "recovered_from": origin(e.recovered_from),
             **({"refers_to": origin(e.refers_to)} if e.refers_to is not None else {})}
            for e in f.elements]
        frame["unspecified"] = list(f.unspecified)
        if f.negated:
            frame["negated"] = True
        frames.append(frame)
    clauses = [{"clause": c.index, "text": c.text, "span": list(c.span),
                **({"item": c.item} if c.item is not None else {})} for c in parsed.clauses]
    return {"type": parsed.kind, "clauses": clauses, "frames": frames}


# -- global planning (issue 6): instructions to plans -----------------------------------------


def shipped_world(name: str) -> Path:
    """The path of a shipped world (one of ``shipped_worlds()``: ``headache``, ``home``,
    ``household``, ``kitchen``, ``toys``)."""
    from importlib import resources

    return Path(str(resources.files("frameplan.knowledge.data").joinpath("worlds")),
                f"{name}.json")


def shipped_worlds() -> tuple[str, ...]:
    """The names of the shipped worlds."""
    return tuple(sorted(p.stem for p in shipped_world("home").parent.glob("*.json")))


def resolve_world(world: PathLike | None = None, taxonomy=None):
    """A World from a path, a shipped world's name, or None for the shipped home (classes
    resolve through ``taxonomy``, default: the shipped one)."""
    from frameplan.planning.world import World

    if isinstance(world, World):
        return world
    return load_world(world_path("home" if world is None else world), taxonomy)


def world_path(world: PathLike) -> Path:
    """The file of a world given by path or by a shipped world's bare name (which wins
    over a directory of that name, never over a file); E506 when there is none."""
    from frameplan.errors import Errors, KnowledgeFileError

    path = Path(world)
    if not path.is_file() and str(world) == path.name and shipped_world(path.name).is_file():
        path = shipped_world(path.name)
    if not path.is_file():
        names = ", ".join(shipped_worlds())
        raise KnowledgeFileError(Errors.E506.format(path=path, reason="no such world file "
                                                    f"(give a path or a shipped world: "
                                                    f"{names})"),
                                 path=str(path), code="E506")
    return path


def load_planner(world: PathLike | None = None, robot: PathLike = "kejia", *, config=None,
                 store=None, db: PathLike | None = None, parser=None,
                 data_dir: PathLike | None = None, open_knowledge: bool | PathLike = True):
    """The global planner: the semantic parser, Re-FrameNet, the robot, a world (default:
    the shipped home) and the knowledge store (default: the user's) holding the shipped KB
    and, with ``open_knowledge``, the open knowledge directory's files when there is one
    (``../shared/data/knowledge``, FRAMEPLAN_KNOWLEDGE, or the path given). Imports are
    idempotent: an unchanged file is only hashed."""
    from frameplan.knowledge.action_model import ActionModel
    from frameplan.knowledge.frame_equivalences import load_frame_equivalences
    from frameplan.knowledge.hypernyms import Hypernyms
    from frameplan.knowledge.kb import ensure_shipped
    from frameplan.knowledge.primitives import robot_primitives
    from frameplan.knowledge.reframenet import load_reframenet
    from frameplan.knowledge.remedies import load_remedies
    from frameplan.knowledge.role_defaults import load_role_defaults
    from frameplan.planning.global_planner import GlobalPlanner

    parser = parser or load_semantic_parser(data_dir=data_dir)
    lexicon = parser.lexicon
    store = store if store is not None else open_store(db)
    ensure_shipped(store)
    if open_knowledge:
        from frameplan.knowledge.importers import KNOWN_FILES, import_directory
        from frameplan.knowledge.resources import knowledge_dir

        directory = knowledge_dir(None if open_knowledge is True else open_knowledge)
        if directory is not None and any((directory / n).is_file() for n in KNOWN_FILES):
            import_directory(store, directory)
    model = robot if isinstance(robot, ActionModel) else load_robot(robot)
    hypernyms = Hypernyms(data_dir)
    hypernyms.ensure_graph()  # on a new machine: built now, not in the first request
    planner = GlobalPlanner(
        parser, store, load_reframenet(lexicon), model,
        resolve_world(world, parser.taxonomy),
        lexicon=lexicon, taxonomy=parser.taxonomy, hypernyms=hypernyms,
        primitives=robot_primitives(model, lexicon),
        defaults=load_role_defaults(lexicon=lexicon),
        equivalences=load_frame_equivalences(lexicon=lexicon), config=config,
        remedies=load_remedies())
    planner.refresh()  # a new store's titles are parsed now, not in its first request
    _settle()
    return planner


def _settle() -> None:
    """Move what loading made out of the cyclic garbage collector's sight (``gc.freeze``):
    the models and the lexicon live as long as the process, and each full collection
    walked all of them again, a fifth of a batch's time; forked batch workers then also
    share their pages instead of copying them when a collection touches them."""
    import gc

    gc.collect()
    gc.freeze()


@dataclass(frozen=True)
class PlanRequest:
    """One line of ``frameplan plan IN.jsonl``: an instruction and optionally its world."""

    id: object
    text: str
    world: str | None = None


def parse_plan_request(obj: object) -> PlanRequest:
    """Validate ``{"id", "text", "world"?}``; FrameplanInputError says what is wrong."""
    if not isinstance(obj, dict):
        raise FrameplanInputError("expected a JSON object with 'id' and 'text'")
    unknown = sorted(set(obj) - {"id", "text", "world"})
    if unknown:
        raise FrameplanInputError(f"unknown field {unknown[0]!r}; fields are id, text, world")
    text = obj.get("text")
    if not isinstance(text, str) or not text.strip():
        raise FrameplanInputError("'text' must be a non-empty string")
    check_instruction(text)
    world = obj.get("world")
    if world is not None and (not isinstance(world, str) or not world.strip()):
        raise FrameplanInputError("'world' must be a world file path or a shipped world name")
    return PlanRequest(obj.get("id"), text, world)


#: Instructions parsed ahead at a time in batch mode (the planner keeps 20,000 parses).
BATCH_CHUNK = 1000


def plan_instructions(planner, requests, worlds: dict | None = None, *, jobs: int = 1
                      ) -> list[dict]:
    """Batch mode: the ``frameplan plan --json`` objects of ``requests``, in their order,
    their texts parsed in spaCy batches first (a chunk at a time), then planned one by one.

    ``jobs`` > 1 plans in that many forked processes that share the loaded models (where
    the platform forks; else one process). Each takes runs of consecutive requests as it
    becomes free, and passes the local problems it solves to the others (a fifth of a
    batch's problems would otherwise be solved twice). Which process plans a request, and
    what it has been told by then, varies from run to run: a local plan may then be
    replaced by another plan of the same length."""
    requests = list(requests)
    worlds = {} if worlds is None else worlds
    for request in requests:  # a bad world fails the batch before any planning
        if request.world is not None and request.world not in worlds:
            worlds[request.world] = resolve_world(request.world, planner.taxonomy)
    jobs = min(max(1, jobs), max(1, len(requests) // MIN_SHARD))
    if jobs > 1 and _can_fork():
        return _plan_forked(planner, requests, worlds, jobs)
    out = []
    for i in range(0, len(requests), BATCH_CHUNK):
        chunk = requests[i:i + BATCH_CHUNK]
        planner.prepare([r.text for r in chunk])
        out += [plan_instruction(planner, r, worlds) for r in chunk]
    return out


#: Fewest instructions worth a process of their own in batch mode.
MIN_SHARD = 8
#: Fewest consecutive instructions a batch process takes at a time (a spaCy batch).
MIN_RUN = 4


def _can_fork() -> bool:
    import multiprocessing
    import sys

    return sys.platform.startswith("linux") and "fork" in multiprocessing.get_all_start_methods()


class _Runs:
    """The requests of a forked batch not yet taken, in runs of consecutive ones: long
    runs first (a spaCy batch each, and neighbours share the memos of similar problems),
    shorter ones towards the end, so that no process idles while another still has many
    to plan. Shared by the forked processes."""

    def __init__(self, total: int, jobs: int) -> None:
        import multiprocessing

        self.total, self.jobs = total, jobs
        self._next = multiprocessing.get_context("fork").Value("q", 0)

    def take(self) -> range:
        with self._next.get_lock():
            first = self._next.value
            size = max(MIN_RUN, -(-(self.total - first) // (2 * self.jobs)))
            last = min(self.total, first + min(size, BATCH_CHUNK))
            self._next.value = last
        return range(first, last)

    def stop(self) -> None:
        """No process takes more (one failed: the batch fails)."""
        with self._next.get_lock():
            self._next.value = self.total


class _Mailboxes:
    """The local problems the processes of a forked batch solve, passed between them (see
    ``planning.local.Exchange``): each process reads its own pipe and writes to the
    others'. Writes never block and never interleave: an item is one write of at most
    ``PIPE_BUF`` bytes, or not sent (items are a kilobyte or two); a full pipe drops it."""

    def __init__(self, jobs: int) -> None:
        import contextlib
        import fcntl

        self._pipes = [os.pipe() for _ in range(jobs)]
        for read, write in self._pipes:
            os.set_blocking(read, False)
            os.set_blocking(write, False)
            # room for a whole batch's problems (64 KiB by default; Linux only, may refuse)
            with contextlib.suppress(AttributeError, OSError):
                fcntl.fcntl(write, fcntl.F_SETPIPE_SZ, 1 << 20)
        self._me = 0
        self._rest = b""

    def join(self, me: int) -> None:
        """Be process ``me`` (0 for the one that forked the others)."""
        self._me, self._rest = me, b""

    def send(self, item: object) -> None:
        import contextlib
        import pickle
        import select

        data = pickle.dumps(item, protocol=pickle.HIGHEST_PROTOCOL)
        frame = len(data).to_bytes(4, "little") + data
        if len(frame) > select.PIPE_BUF:
            return
        for k, (_, write) in enumerate(self._pipes):
            if k != self._me:
                # a full pipe: that process is behind, and solves the problem itself
                with contextlib.suppress(BlockingIOError):
                    os.write(write, frame)

    def received(self) -> list:
        import pickle

        chunks = [self._rest]
        while True:
            try:
                chunk = os.read(self._pipes[self._me][0], 1 << 16)
            except BlockingIOError:
                break
            if not chunk:
                break
            chunks.append(chunk)
        data, items, at = b"".join(chunks), [], 0
        while len(data) - at >= 4:
            size = int.from_bytes(data[at:at + 4], "little")
            if len(data) - at - 4 < size:
                break
            items.append(pickle.loads(data[at + 4:at + 4 + size]))
            at += 4 + size
        self._rest = data[at:]
        return items

    def close(self) -> None:
        for read, write in self._pipes:
            os.close(read)
            os.close(write)


def _plan_runs(planner, requests: list, worlds: dict, runs: _Runs) -> tuple[str, object]:
    """("ok", [(index, plan), ...]) for the runs this process took, or ("error", (index,
    a FrameplanError that survives pickling))."""
    import pickle

    done: list[tuple[int, dict]] = []
    while True:
        taken = runs.take()
        if not taken:
            return "ok", done
        planner.prepare([requests[i].text for i in taken])
        for i in taken:
            try:
                done.append((i, plan_instruction(planner, requests[i], worlds)))
            except FrameplanError as exc:
                runs.stop()
                try:
                    pickle.loads(pickle.dumps(exc))
                except Exception:  # an error class that cannot cross processes
                    exc = FrameplanError(exc.args[0] if exc.args else repr(exc),
                                         code=exc.code)
                return "error", (i, exc)
            except BaseException:
                runs.stop()
                raise


#: Batch children that have answered and may still be leaving: a process of a few hundred
#: MB takes 10-20 ms to exit, which the batch need not wait for. Reaped when they are gone,
#: at the end of this batch or the next.
_EXITING: list[int] = []


def _reap() -> None:
    for pid in list(_EXITING):
        try:
            gone, _ = os.waitpid(pid, os.WNOHANG)
        except ChildProcessError:  # reaped elsewhere (a caller's own wait)
            gone = pid
        if gone:
            _EXITING.remove(pid)


def _plan_forked(planner, requests: list, worlds: dict, jobs: int) -> list[dict]:
    """Children forked, then this process plans too, all taking runs from one counter: a
    bare fork costs a third of starting a process pool (8 vs 20 ms here, a tenth of a
    short batch), and this process keeps its warm caches. The first failure by request
    order is raised, after every child has answered."""
    import gc
    import pickle

    _reap()
    runs = _Runs(len(requests), jobs)
    mail = _Mailboxes(jobs)
    gc.freeze()  # the children's collections then leave the parent's pages shared
    children = []
    for child in range(1, jobs):
        read, write = os.pipe()
        pid = os.fork()
        if pid == 0:  # the child: plan, send the answer, leave without cleaning up
            code = 0
            try:
                os.close(read)
                planner.store.reopen()  # an SQLite connection does not cross a fork
                mail.join(child)
                planner.exchange_solved(mail)
                answer = _plan_runs(planner, requests, worlds, runs)
            except BaseException as exc:  # anything else is the parent's to raise
                answer, code = ("crash", f"{type(exc).__name__}: {exc}"), 1
            with os.fdopen(write, "wb") as out:
                out.write(pickle.dumps(answer))
            os._exit(code)
        os.close(write)
        children.append((pid, read))
    replies = []
    try:
        planner.exchange_solved(mail)
        answers = [_plan_runs(planner, requests, worlds, runs)]
    finally:  # every child is heard out, whatever happened here
        planner.exchange_solved(None)
        runs.stop()
        for pid, read in children:
            with os.fdopen(read, "rb") as inp:
                replies.append(inp.read())  # to its end: the child is done
            _EXITING.append(pid)
        mail.close()
        _reap()
    answers += [pickle.loads(data) if data else ("crash", "a batch worker died")
                for data in replies]
    crash = next((value for kind, value in answers if kind == "crash"), None)
    errors = sorted((value for kind, value in answers if kind == "error"),
                    key=lambda pair: pair[0])
    if errors:
        raise errors[0][1]
    if crash is not None:
        raise RuntimeError(f"batch worker failed: {crash}")
    plans: dict[int, dict] = {}
    for _, value in answers:
        plans.update(value)
    return [plans[i] for i in range(len(requests))]


def plan_instruction(planner, request: PlanRequest, worlds: dict | None = None) -> dict:
    """The ``frameplan plan --json`` object for one request (worlds are loaded once)."""
    world = None
    if request.world is not None:
        worlds = worlds if worlds is not None else {}
        if request.world not in worlds:
            worlds[request.world] = resolve_world(request.world, planner.taxonomy)
        world = worlds[request.world]
    return planner.plan(request.text, world).as_dict(request.id)


# -- explanations and questions (issue 7): sessions of turns ---------------------------------


def open_sessions(seconds: float | None = None, capacity: int | None = None):
    """An in-memory store of planning sessions (a question pending, the answers so far),
    each forgotten ``seconds`` after its last turn (default 600), at most ``capacity``
    (default 1,000) kept."""
    from frameplan.planning import dialogue

    return dialogue.SessionStore(dialogue.SESSION_SECONDS if seconds is None else seconds,
                                 dialogue.MAX_SESSIONS if capacity is None else capacity)


def plan_turn(planner, sessions, text: str, *, session: str | None = None, world=None,
              worlds: dict | None = None):
    """One turn of a planning conversation: ``text`` is an instruction, or, in a session
    with a question pending, its answer ("the red one"). ``world`` is a World, a path or a
    shipped world's name (loaded once into ``worlds``), for a new instruction; an answer
    plans on in the session's world. Returns (GlobalPlan, session id or None); an unknown
    or expired session raises SessionError (E712)."""
    from frameplan.planning.dialogue import turn

    if isinstance(world, str | os.PathLike):
        worlds = worlds if worlds is not None else {}
        key = str(world)
        if key not in worlds:
            worlds[key] = resolve_world(world)
        world = worlds[key]
    return turn(planner, sessions, text, session=session, world=world)


# -- Test 1 and Test 2 (issue 6): the paper's experiments on open knowledge -----------------


def _experiment_inputs(knowledge: PathLike | None, data_dir: PathLike | None):
    from frameplan.errors import KnowledgeError, error
    from frameplan.knowledge.resources import knowledge_dir

    directory = knowledge_dir(knowledge)
    if directory is None:
        raise error(KnowledgeError, "E306", path=knowledge or "../shared/data/knowledge",
                    opts="the VirtualHome, language-planner and ConceptNet files")
    return directory, load_semantic_parser(data_dir=data_dir), load_library(data_dir=data_dir)


def _known(kind: str, names, allowed) -> list[str]:
    """``names`` (default: all of ``allowed``), each one of ``allowed``."""
    names = list(names or allowed)
    for name in names:
        if name not in allowed:
            raise FrameplanInputError(f"unknown {kind} {name!r}; {kind}s are "
                                      f"{', '.join(allowed)}")
    return names


def evaluate_tasks(knowledge: PathLike | None = None, *, sets=None, rounds=None,
                   splits=("dev", "test"), wording: str = "as-written",
                   limit: int | None = None, data_dir: PathLike | None = None,
                   progress=None) -> dict:
    """Test 1 (``frameplan eval tasks``): see ``frameplan.eval.tasks``."""
    from frameplan.eval import tasks

    sets, rounds = _known("set", sets, tasks.SETS), _known("round", rounds, tasks.ROUNDS)
    directory, parser, library = _experiment_inputs(knowledge, data_dir)
    return tasks.evaluate_tasks(directory, parser, library, resolve_world("household"),
                                sets=sets, rounds=rounds,
                                splits=splits, wording=wording, limit=limit,
                                progress=progress)


def evaluate_desires(knowledge: PathLike | None = None, *, sets=None, rounds=None,
                     splits=("dev", "test"), limit: int | None = None,
                     data_dir: PathLike | None = None, progress=None) -> dict:
    """Test 2 (``frameplan eval desires``): see ``frameplan.eval.desires``."""
    from frameplan.eval import desires

    sets = _known("set", sets, desires.SETS)
    rounds = _known("round", rounds, desires.ROUNDS)
    directory, parser, library = _experiment_inputs(knowledge, data_dir)
    return desires.evaluate_desires(directory, parser, library, resolve_world("household"),
                                    sets=sets, rounds=rounds, splits=splits,
                                    limit=limit, progress=progress)
