"""Re-FrameNet: functional definitions of frames (meta-tasks) read from ``.rfn`` files.

A meta-task gives a FrameNet frame the precondition, postcondition and invariant a plan
must respect, over the frame's elements as parameters. Definitions are data
(``knowledge/data/reframenet/*.rfn``); this module reads them, checks them against
FrameNet (frame, frame elements, lexical units) and the predicate vocabulary, and indexes
them by lexical unit and by frame. The syntax is in docs/formats.md.
"""

from __future__ import annotations

import difflib
import logging
import os
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path

from frameplan.errors import Errors, KnowledgeFileError, UnknownNameError, error
from frameplan.knowledge.lexicon import Lexicon
from frameplan.knowledge.logic import TRUE, Condition, fail, read_condition, read_term
from frameplan.knowledge.sexpr import Atom, Node, SList, String, read

log = logging.getLogger(__name__)

_SECTIONS = (":frame", ":lexical-units", ":parameters", ":optional", ":precondition",
             ":postcondition", ":invariant", ":steps", ":unsupported", ":for-lexical-units")
_CONDITIONS = (":precondition", ":postcondition", ":invariant")


@dataclass(frozen=True)
class Step:
    """A sub-meta-task of a composite definition, with its roles bound to parent terms."""

    meta_task: str
    roles: tuple[tuple[str, str], ...]  # (frame element, ?Param of the parent or constant)


@dataclass(frozen=True)
class LexicalVariant:
    """Conditions that replace the definition's own when one of ``lexical_units`` evoked the
    frame: open.v and close.v both evoke Closure, with opposite postconditions."""

    lexical_units: tuple[str, ...]
    precondition: Condition | None = None
    postcondition: Condition | None = None
    invariant: Condition | None = None


@dataclass(frozen=True)
class MetaTask:
    """One Re-FrameNet definition. ``parameters`` are FE names without the ``?``."""

    name: str
    frame: str
    lexical_units: tuple[str, ...]
    parameters: tuple[str, ...]
    precondition: Condition = TRUE
    postcondition: Condition = TRUE
    invariant: Condition = TRUE
    steps: tuple[Step, ...] = ()
    unsupported: str | None = None
    #: Parameters that only narrow the goal when the instruction names them: a literal of
    #: one left unbound is dropped from its clause ("heat the soup" in any heater).
    optional: tuple[str, ...] = ()
    added_lexical_units: tuple[str, ...] = ()  # in-domain LUs FrameNet lacks for the frame
    variants: tuple[LexicalVariant, ...] = ()
    path: str = ""
    line: int = 0

    def for_lu(self, lu: str | None) -> MetaTask:
        """The definition as lexical unit ``lu`` means it (itself when no variant names it)."""
        if lu is None:
            return self
        lu = normalise_lu(lu)
        variant = next((v for v in self.variants if lu in v.lexical_units), None)
        if variant is None:
            return self
        return replace(self, variants=(), **{
            key: getattr(variant, key) for key in ("precondition", "postcondition", "invariant")
            if getattr(variant, key) is not None})


@dataclass(frozen=True)
class ReFrameNet:
    """All meta-tasks, indexed by name, by frame and by lexical unit."""

    meta_tasks: dict[str, MetaTask]
    by_frame: dict[str, str] = field(init=False, compare=False, repr=False)
    by_lu: dict[str, tuple[str, ...]] = field(init=False, compare=False, repr=False)

    def __post_init__(self) -> None:
        by_lu: dict[str, list[str]] = {}
        for mt in self.meta_tasks.values():
            for lu in mt.lexical_units:
                by_lu.setdefault(lu, []).append(mt.name)
        object.__setattr__(self, "by_frame", {mt.frame: mt.name
                                              for mt in self.meta_tasks.values()})
        object.__setattr__(self, "by_lu", {k: tuple(v) for k, v in by_lu.items()})

    def get(self, name: str) -> MetaTask:
        """The meta-task called ``name``; unknown names raise with the closest ones."""
        try:
            return self.meta_tasks[name]
        except KeyError:
            close = difflib.get_close_matches(name, self.meta_tasks, n=5)
            raise error(UnknownNameError, "E503", name=name,
                        opts=", ".join(close) or "none") from None

    def for_frame(self, frame: str) -> MetaTask:
        """The meta-task defining ``frame`` (one per frame)."""
        if frame not in self.by_frame:
            close = difflib.get_close_matches(frame, self.by_frame, n=8)
            raise error(UnknownNameError, "E504", frame=frame,
                        opts=", ".join(close) or ", ".join(sorted(self.by_frame)[:8]))
        return self.meta_tasks[self.by_frame[frame]]

    def for_lu(self, lu: str) -> tuple[MetaTask, ...]:
        """Meta-tasks whose lexical units include ``lu`` (e.g. ``take.v``)."""
        return tuple(self.meta_tasks[n] for n in self.by_lu.get(lu, ()))

    @property
    def added_lexical_units(self) -> dict[str, tuple[str, ...]]:
        """In-domain additions: frame → the LUs its definition adds to FrameNet's."""
        return {mt.frame: mt.added_lexical_units for mt in self.meta_tasks.values()
                if mt.added_lexical_units}


def shipped_directory() -> Path:
    """The package directory of shipped definitions (``knowledge/data/reframenet``)."""
    return Path(str(resources.files("frameplan.knowledge.data").joinpath("reframenet")))


def rfn_files(directory: str | os.PathLike[str] | None = None) -> list[Path]:
    """The ``.rfn`` files of ``directory`` (default: shipped), in name order."""
    root = Path(directory) if directory is not None else shipped_directory()
    return sorted(root.glob("*.rfn")) if root.is_dir() else []


def load_reframenet(lexicon: Lexicon, directory: str | os.PathLike[str] | None = None,
                    ) -> ReFrameNet:
    """Read and check every ``.rfn`` file; the first problem raises KnowledgeFileError."""
    tasks: dict[str, MetaTask] = {}
    for path in rfn_files(directory):
        for mt in parse_file(path, lexicon):
            _add(tasks, mt)
    _check_steps(tasks)
    return ReFrameNet(tasks)


def check_reframenet(lexicon: Lexicon, directory: str | os.PathLike[str] | None = None,
                     ) -> list[KnowledgeFileError]:
    """Every problem of every file (one per file at most for syntax), without stopping."""
    problems: list[KnowledgeFileError] = []
    tasks: dict[str, MetaTask] = {}
    for path in rfn_files(directory):
        text = _read_text(path)
        try:
            nodes = read(text, str(path))
        except KnowledgeFileError as exc:
            problems.append(exc)
            continue
        for node in nodes:
            try:
                _add(tasks, parse_definition(node, str(path), lexicon))
            except KnowledgeFileError as exc:
                problems.append(exc)
    try:
        _check_steps(tasks)
    except KnowledgeFileError as exc:
        problems.append(exc)
    return problems


def _read_text(path: Path) -> str:
    try:
        return path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise KnowledgeFileError(Errors.E506.format(path=path, reason=exc), path=str(path),
                                 code="E506") from exc


def _add(tasks: dict[str, MetaTask], mt: MetaTask) -> None:
    where = f"{mt.path}:{mt.line}"
    if mt.name in tasks:
        raise KnowledgeFileError.at(mt.path, mt.line, 1, f"meta-task {mt.name} is defined "
                                    f"twice (first at {tasks[mt.name].path}:"
                                    f"{tasks[mt.name].line})")
    other = next((t for t in tasks.values() if t.frame == mt.frame), None)
    if other is not None:
        raise KnowledgeFileError.at(mt.path, mt.line, 1, f"frame {mt.frame} already has a "
                                    f"definition, {other.name} at {other.path}:{other.line} "
                                    f"(one definition per frame; this one is at {where})")
    tasks[mt.name] = mt


def _check_steps(tasks: dict[str, MetaTask]) -> None:
    for mt in tasks.values():
        for step in mt.steps:
            sub = tasks.get(step.meta_task)
            if sub is None:
                raise KnowledgeFileError.at(mt.path, mt.line, 1, f"step {step.meta_task} of "
                                            f"{mt.name} is not a defined meta-task")
            for fe, _ in step.roles:
                if fe not in sub.parameters:
                    raise KnowledgeFileError.at(
                        mt.path, mt.line, 1, f"step {step.meta_task} of {mt.name} binds "
                        f"{fe}, which is not among its parameters {', '.join(sub.parameters)}")


def parse_file(path: str | os.PathLike[str], lexicon: Lexicon) -> list[MetaTask]:
    """The definitions of one ``.rfn`` file."""
    path = Path(path)
    return [parse_definition(node, str(path), lexicon) for node in read(_read_text(path),
                                                                         str(path))]


def parse_text(text: str, lexicon: Lexicon, path: str = "<string>") -> list[MetaTask]:
    """The definitions in ``text`` (``path`` is only used in messages)."""
    return [parse_definition(node, path, lexicon) for node in read(text, path)]


def parse_definition(node: Node, path: str, lexicon: Lexicon) -> MetaTask:
    """One ``(define (meta-task NAME) (:frame F) ...)`` form, checked."""
    if not (isinstance(node, SList) and node.head == "define" and len(node.items) >= 2):
        raise fail(path, node, "expected (define (meta-task NAME) ...)")
    header = node.items[1]
    if not (isinstance(header, SList) and header.head == "meta-task" and len(header.items) == 2
            and isinstance(header.items[1], Atom)):
        raise fail(path, header, "expected (meta-task NAME) after define")
    name = header.items[1].text
    sections: dict[str, SList] = {}
    variant_nodes: list[SList] = []
    for item in node.items[2:]:
        if not (isinstance(item, SList) and item.head in _SECTIONS):
            raise fail(path, item, f"expected one of the sections {', '.join(_SECTIONS)}")
        if item.head == ":for-lexical-units":
            variant_nodes.append(item)
            continue
        if item.head in sections:
            raise fail(path, item, f"section {item.head} appears twice")
        sections[item.head] = item
    for required in (":frame", ":parameters"):
        if required not in sections:
            raise fail(path, node, f"meta-task {name} has no {required} section")
    frame_node = sections[":frame"]
    if len(frame_node.items) != 2 or not isinstance(frame_node.items[1], Atom):
        raise fail(path, frame_node, "(:frame NAME) takes one frame name")
    frame_name = frame_node.items[1].text
    if frame_name not in lexicon.frames:
        close = difflib.get_close_matches(frame_name, lexicon.frames, n=4)
        raise fail(path, frame_node.items[1], f"unknown FrameNet frame '{frame_name}'; "
                                              f"close names: {', '.join(close) or 'none'}")
    frame = lexicon.frames[frame_name]
    params = _parameters(sections[":parameters"], path, frame)
    variables = frozenset(f"?{p}" for p in params)
    optional = _optional(sections.get(":optional"), path, params)
    lus, added = _lexical_units(sections.get(":lexical-units"), path, frame)
    if added:
        log.info("%s: %s adds lexical units FrameNet lacks for %s: %s", path, name,
                 frame_name, ", ".join(added))

    def read_section(sec: SList) -> Condition:
        if len(sec.items) != 2:
            raise fail(path, sec, f"({sec.head} ...) takes one condition, e.g. (conj ...)")
        return read_condition(sec.items[1], path, variables)

    def condition(key: str) -> Condition:
        sec = sections.get(key)
        return TRUE if sec is None else read_section(sec)

    variants = tuple(_variant(v, path, lus, read_section) for v in variant_nodes)
    seen: dict[str, int] = {}
    for v, vn in zip(variants, variant_nodes, strict=True):
        for lu in v.lexical_units:
            if lu in seen:
                raise fail(path, vn, f"{lu} already has conditions of its own (line {seen[lu]})")
            seen[lu] = vn.line

    unsupported = None
    if ":unsupported" in sections:
        sec = sections[":unsupported"]
        if len(sec.items) != 2 or not isinstance(sec.items[1], String):
            raise fail(path, sec, '(:unsupported "reason") takes one quoted reason')
        unsupported = sec.items[1].text.strip() or "not supported"
    return MetaTask(
        name=name, frame=frame_name, lexical_units=lus, parameters=params,
        precondition=condition(":precondition"), postcondition=condition(":postcondition"),
        invariant=condition(":invariant"),
        steps=_steps(sections.get(":steps"), path, variables), unsupported=unsupported,
        optional=optional, added_lexical_units=added, variants=variants, path=path, line=node.line)


def _variant(node: SList, path: str, lus: tuple[str, ...], read_section) -> LexicalVariant:
    """``(:for-lexical-units (lu...) (:postcondition ...) ...)``."""
    if len(node.items) < 3 or not isinstance(node.items[1], SList):
        raise fail(path, node, "(:for-lexical-units (lu ...) (:postcondition ...) ...)")
    names = []
    for item in node.items[1].items:
        if not isinstance(item, Atom | String):
            raise fail(path, item, "a lexical unit is lemma.pos, e.g. open.v")
        lu = normalise_lu(item.text)
        if lu not in lus:
            raise fail(path, item, f"{lu} is not among the definition's :lexical-units")
        names.append(lu)
    found: dict[str, Condition] = {}
    for sec in node.items[2:]:
        if not (isinstance(sec, SList) and sec.head in _CONDITIONS):
            raise fail(path, sec, f"expected one of {', '.join(_CONDITIONS)}")
        if sec.head in found:
            raise fail(path, sec, f"section {sec.head} appears twice")
        found[sec.head] = read_section(sec)
    return LexicalVariant(tuple(names), found.get(":precondition"),
                          found.get(":postcondition"), found.get(":invariant"))


def _parameters(sec: SList, path: str, frame) -> tuple[str, ...]:
    names: list[str] = []
    fes = [fe.name for fe in frame.elements]
    for item in sec.items[1:]:
        if not (isinstance(item, Atom) and item.text.startswith("?") and len(item.text) > 1):
            raise fail(path, item, "parameters are ?FrameElement names, e.g. ?Theme")
        fe = item.text[1:]
        if fe not in fes:
            raise fail(path, item, f"{fe} is not a frame element of {frame.name}; its "
                                   f"elements: {', '.join(fes)}")
        if fe in names:
            raise fail(path, item, f"parameter ?{fe} is listed twice")
        names.append(fe)
    return tuple(names)


def _optional(sec: SList | None, path: str, params: tuple[str, ...]) -> tuple[str, ...]:
    if sec is None:
        return ()
    names: list[str] = []
    for item in sec.items[1:]:
        if not (isinstance(item, Atom) and item.text[1:] in params
                and item.text.startswith("?")):
            raise fail(path, item, f"(:optional ?P ...) names declared parameters; "
                                   f"they are {', '.join('?' + p for p in params)}")
        names.append(item.text[1:])
    return tuple(names)


def normalise_lu(text: str) -> str:
    """FrameNet's LU spelling: ``pick_up.v`` and ``pick up.v`` both mean ``pick up.v``."""
    return text.replace("_", " ")


def _lexical_units(sec: SList | None, path: str, frame) -> tuple[tuple[str, ...],
                                                                  tuple[str, ...]]:
    if sec is None:
        return (), ()
    lus: list[str] = []
    for item in sec.items[1:]:
        if not isinstance(item, Atom | String):
            raise fail(path, item, "a lexical unit is lemma.pos, e.g. take.v")
        lu = normalise_lu(item.text)
        lemma, dot, pos = lu.rpartition(".")
        if not dot or not lemma or not pos.isalpha():
            raise fail(path, item, f"'{item.text}' is not a lexical unit lemma.pos, "
                                   "e.g. take.v or \"pick up.v\"")
        if lu not in lus:
            lus.append(lu)
    known = set(frame.lexical_units)
    return tuple(lus), tuple(lu for lu in lus if lu not in known)


def _steps(sec: SList | None, path: str, variables: frozenset[str]) -> tuple[Step, ...]:
    if sec is None:
        return ()
    steps = []
    for item in sec.items[1:]:
        if not (isinstance(item, SList) and item.head is not None):
            raise fail(path, item, "a step is (META-TASK (FrameElement ?Param) ...)")
        roles = []
        for pair in item.items[1:]:
            if not (isinstance(pair, SList) and len(pair.items) == 2
                    and isinstance(pair.items[0], Atom)):
                raise fail(path, pair, "a step's role is (FrameElement ?Param-or-constant)")
            roles.append((pair.items[0].text, read_term(pair.items[1], path, variables)))
        steps.append(Step(item.head, tuple(roles)))
    return tuple(steps)
