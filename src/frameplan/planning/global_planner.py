"""The global planner: the paper's SolveTask, SolveHelp and GeneratePlans (Algorithms 1-3).

An instruction is parsed once (SMR). A desire ("I have a headache") is answered by its help
tasks, tried in order until one plans (SolveHelp); each is planned directly, else through
the decompositions of an equivalent task. A task is decomposed through the Tasks/Steps
knowledge when the knowledge has it (SolveTask), else planned clause by clause, each
clause on the world the previous one left. The steps of a decomposition are an instruction
flow, parsed together so that pronouns and missing roles come from earlier steps. A step is
planned by GeneratePlans: grounded in the world, then a primitive action of the robot or a
Re-FrameNet definition solved by the local planner. A step that fails is replaced by a
semantically equivalent task of the knowledge, solved in turn with the step's entities
bound to its words; tasks already on the way down are skipped (the paper's gSeen), so a
task that refers to itself fails instead of looping.

The instruction's own words may leave a choice to the speaker: "the cup" when two cups fit
and nothing said tells them apart, or a role the step needs that nothing filled and no
default gives. Then the plan is a question (status needs_clarification), and ``plan``
called again with the answers (``resolve`` turns an answer into one) plans on with those
entities. Task knowledge never asks: its "the cup" is any cup that works.

Every step records its provenance: the chain of knowledge above it (help entry, task and
step, the task it stood in for), the definition that carried it out and how each role
got its entities (see planning/explain.py).
"""

from __future__ import annotations

import logging
import re
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field, replace
from functools import lru_cache
from pathlib import Path

from frameplan.errors import Errors, KnowledgeError, UnknownNameError
from frameplan.knowledge.action_model import ANY, ActionModel
from frameplan.knowledge.frame_equivalences import FrameEquivalence
from frameplan.knowledge.hypernyms import Hypernyms
from frameplan.knowledge.kb import is_shipped
from frameplan.knowledge.lexicon import Lexicon
from frameplan.knowledge.logic import Literal
from frameplan.knowledge.primitives import PrimitiveTable, PrimitiveVerb
from frameplan.knowledge.records import StoredHelp, StoredStep, StoredTask
from frameplan.knowledge.reframenet import MetaTask, ReFrameNet, normalise_lu
from frameplan.knowledge.remedies import Remedies
from frameplan.knowledge.role_defaults import USER_DEFAULT, RoleDefaults
from frameplan.knowledge.store import KnowledgeStore
from frameplan.knowledge.taxonomy import Taxonomy
from frameplan.knowledge.text import check_text, normalize
from frameplan.knowledge.vocabulary import PLACEMENTS, ROBOT
from frameplan.nlp.smr import SemanticParser
from frameplan.planning.equivalence import (
    IDENTITY,
    Correspondence,
    Equivalence,
    FrameEquivalences,
    TextIndex,
    head_word,
)
from frameplan.planning.explain import (
    ANSWER,
    BOUND,
    CHOSEN,
    DEFAULT,
    PRONOUN,
    RECOVERED,
    SAID,
    Definition,
    Provenance,
    RoleUse,
)
from frameplan.planning.generate import (
    Execution,
    StepPlanner,
    put_to,
    unsupported_failure,
    used_parameters,
)
from frameplan.planning.global_plan import (
    AMBIGUOUS,
    GLOBAL,
    GROUNDING,
    LOCAL,
    NEEDS_CLARIFICATION,
    PARSE,
    RFN,
    UNSPECIFIED,
    Answer,
    Clarification,
    GlobalPlan,
    Option,
    PlanFailure,
    PlannerConfig,
    RoleKey,
    StepResult,
)
from frameplan.planning.grounding import (
    EVERY_THING,
    NOT_READY,
    PRONOUNS,
    Grounder,
    GroundingFailure,
    Referent,
    binding_key,
    holders,
    split_phrase,
    with_parts,
    without_preposition,
)
from frameplan.planning.kept_open import Asked, keep_open
from frameplan.planning.local import Exchange, SolvedProblems
from frameplan.planning.plan import FAILED, PLANNED
from frameplan.planning.semantics import Atom
from frameplan.planning.simulator import simulate
from frameplan.planning.world import World
from frameplan.types import (
    FrameInstance,
    Origin,
    ParsedInstruction,
    RoleFiller,
    parsed_from_json,
    parsed_to_json,
)

log = logging.getLogger(__name__)
#: Joins a flow's texts into one key of the store's parse index.
_FLOW = "\x1f"

_ROBOT_WORDS = frozenset({"you", "yourself", "robot"})
#: Words a desire's statement starts with that are not part of the stored desire.
_SUBJECTS = ("i am ", "i'm ", "im ", "i ", "my ", "we are ", "we ")
#: The elements of a person a task is done for ("make coffee for grandma").
_FOR_WHOM = frozenset({"Recipient", "Beneficiary", "Goal"})
#: Words that begin an occasion or a time a task is done for ("for dinner", "before the
#: guests come"): without it the knowledge's task is the same one.
_OCCASION_WORDS = frozenset({"for", "before", "after", "tonight", "today", "now", "later"})
_DESIRE_STOPWORDS = frozenset({"i", "am", "be", "is", "are", "feel", "feeling", "have", "has",
                               "my", "so", "very", "really", "get", "getting", "you", "we",
                               "a", "an", "the", "to", "of", "and"})


@dataclass
class _Flow:
    """One parsed flow being planned: what its words have denoted so far."""

    parsed: ParsedInstruction
    source: str  # where the flow's text comes from
    bound: dict[str, tuple[str, ...]] = field(default_factory=dict)  # generic word → entities
    asks: bool = False  # the user's own words: a choice they left open is asked about
    memory: list[tuple[int | None, tuple[int, int], tuple[str, ...], bool]] = \
        field(default_factory=list)  # (item, span, entities, plural)

    def text(self, frame: FrameInstance) -> str:
        return self.parsed.texts[frame.item or 0]

    def recall(self, origin: Origin | None, item: int | None
               ) -> tuple[tuple[str, ...], bool] | None:
        if origin is None:
            return None
        where = origin.item if origin.item is not None else item
        for it, (a, b), entities, plural in reversed(self.memory):
            if it == where and a < origin.span[1] and origin.span[0] < b:
                return entities, plural
        return None


#: the actions a definition's literal asks for, on its entities (see GlobalPlanner._asked)
_ASKED_BY = {"opened": ("open", "close"), "closed": ("open", "close"), "at": ("moveto",),
             "near": ("moveto",)}

#: local failures of a step whose definition still says what the step means (the robot
#: could not reach it); a goal that can never hold (E615) is more likely a wrong frame
_UNREACHED = ("E612", "E613", "E614")

#: local failures no action undoes: no primitive of the robot makes a literal of the goal
#: true, and it is false, so it stays false in every state the robot brings about
_STATIC = ("E612",)


@dataclass(frozen=True)
class _Meaning:
    """What one clause of an instruction means: its primitive or its definition (and the
    lexical unit's meta-task), with the entities its roles denote."""

    verb: PrimitiveVerb | None
    meta: MetaTask | None
    grounded: dict[str, Referent]
    unit: str


@dataclass
class _Outcome:
    """The result of planning one thing (a step, a task, a help task)."""

    steps: list[StepResult]
    state: frozenset[Atom]
    failure: PlanFailure | None = None
    grounded: dict[str, Referent] = field(default_factory=dict)
    #: the task (normalised) a loop in the knowledge returns to, until the search is back
    #: at that task; ``loop`` stays true: the failure is a task referring to itself
    cycle: str | None = None
    loop: bool = False
    question: Clarification | None = None  # the user must answer before planning goes on
    #: what a step that failed in local planning meant: what a task standing in for the
    #: step must achieve
    meant: _Meaning | None = None
    #: static failures (``_STATIC``) a step above was seeking a stand-in for when this
    #: attempt needed one again: it failed for where it was tried, so it is neither
    #: remembered as failed nor counted among a step's alternatives
    circles: frozenset[str] = frozenset()

    @property
    def ok(self) -> bool:
        return self.failure is None and self.question is None

    @property
    def progress(self) -> int:
        return sum(1 for s in self.steps if s.failure is None)


class GlobalPlanner:
    """Plans instructions in worlds with the task knowledge of a store (see module doc)."""

    def __init__(self, parser: SemanticParser, store: KnowledgeStore, library: ReFrameNet,
                 robot: ActionModel, world: World, *, lexicon: Lexicon, taxonomy: Taxonomy,
                 hypernyms: Hypernyms, primitives: PrimitiveTable, defaults: RoleDefaults,
                 equivalences: Sequence[FrameEquivalence] = (),
                 config: PlannerConfig | None = None, remedies: Remedies | None = None
                 ) -> None:
        self.parser = parser
        self.store = store
        self.library = library
        self.robot = robot
        self.world = world
        self.lexicon = lexicon
        self.taxonomy = taxonomy
        self.hypernyms = hypernyms
        self.primitives = primitives
        self.defaults = defaults
        self.remedies = remedies if remedies is not None else Remedies({})
        self.config = config or PlannerConfig()
        plannable = {f for f, n in library.by_frame.items()
                     if not library.meta_tasks[n].unsupported}
        plannable |= {f.frame for v in primitives.verbs for f in v.frames
                      if robot.action(v.action) is not None}
        self.frames = FrameEquivalences(lexicon, plannable, equivalences)
        self.equivalence = Equivalence(self.frames, library, hypernyms, taxonomy.classes_of,
                                       primitives=primitives,
                                       frame_synonyms=self.config.frame_synonyms)
        self._parses: dict[tuple[str, ...], ParsedInstruction] = {}
        self._grounders: dict[int, Grounder] = {}
        self._steppers: dict[int, StepPlanner] = {}
        self._solved = SolvedProblems()
        self._tasks: TextIndex | None = None
        self._desires: TextIndex | None = None
        self._revision = None
        self._equivalents: dict[tuple, list] = {}
        self._rows: dict[str, list[StoredTask]] = {}
        self._shipped_titles: frozenset[str] = frozenset()
        self._calls = 0
        self._started = 0.0
        self._active = world
        self._answers: dict[RoleKey, Answer] = {}
        #: static failures (``_STATIC``) whose stand-ins a step above is being searched for
        self._sought: set[str] = set()

    # -- entry points --------------------------------------------------------------------
    def plan(self, text: str, world: World | None = None, *, kind: str | None = None,
             answers: dict[RoleKey, Answer] | None = None) -> GlobalPlan:
        """Plan one instruction (a command of one or more clauses, or a desire) in ``world``
        (default: the planner's). ``kind`` (task or desire) overrides what the parse says,
        for a Help table's desires ("feel thirsty") planned as desires. ``answers`` are the
        entities earlier answers bound roles of the instruction to (see ``resolve``)."""
        if kind not in (None, "task", "desire"):
            raise ValueError(f"kind must be task or desire, not {kind!r}")
        self.refresh()  # before the clock starts: a changed store is indexed once
        started = time.perf_counter()
        world = world or self.world
        self._started = started
        self._calls = 0
        self._failed: dict[tuple, _Outcome] = {}
        self._active = world
        self._answers = dict(answers or {})
        parsed = self._parse((text,))
        kind = kind or parsed.kind
        state = world.initial_state()
        flow = _Flow(parsed, "instruction", asks=self.config.ask)
        if kind == "desire":
            if parsed.kind != "desire":
                parsed = replace(self._parse((_first_person(text),)), kind="desire")
            said = self._requested(parsed, state) or self._where_asked(text, state)
            out = said if said is not None and said.ok else self._solve_help(text, parsed,
                                                                               state)
            if said is not None and not out.ok and out.failure is not None \
                    and out.failure.code == "E706":
                out = said  # no help known: why the request itself failed is the answer
            if out.failure is not None and out.failure.code == "E706":
                out = self._remedied(text, state) or out
        else:
            out = self._solve_command(text, flow, state)
            if out.failure is not None and out.failure.kind == GROUNDING \
                    and NOT_READY in out.failure.message:
                made = self._made_for(text, parsed, state)
                out = made if made is not None and made.ok else out
            if out.ok:
                out = self._respecting(text, flow, out, state)
        return self._finish(text, kind, out, world, started)

    def _respecting(self, text: str, flow: _Flow, out: _Outcome, state: frozenset[Atom]
                    ) -> _Outcome:
        """The outcome, or why it fails: a plan that does what the instruction says not to
        ("bring me the coke but don't open the cupboard", the coke being in the closed
        cupboard) must not be carried out. A said action is the robot's primitive on every
        entity its words may mean."""
        quiet = _Flow(flow.parsed, flow.source, dict(flow.bound))  # no question about it
        done = {a for s in out.steps for a in s.actions}
        for frame in flow.parsed.frames:
            verb = self._primitive(frame) if frame.negated else None
            if verb is None:
                continue
            grounded = self._ground(frame, verb.elements, _locating_of(verb), quiet, state,
                                    self._parameter_types(verb))
            if not isinstance(grounded, dict):
                continue
            args = [next((grounded[e].entities for e in names if e in grounded), ())
                    for _, names in verb.parameters]
            hit = next((a for a in done if a.name == verb.action and len(a.args) == len(args)
                        and all(x in xs for x, xs in zip(a.args, args, strict=True))), None)
            if hit is not None:
                # the verb as its lemma, with the words after it ("opening the cupboard":
                # "open the cupboard")
                end = flow.parsed.clauses[frame.clause].span[1]
                said = frame.lu.rpartition(".")[0] + flow.text(frame)[frame.target[1]:end]
                failure = PlanFailure(GLOBAL, Errors.E715.format(text=text, said=said,
                                                                 action=hit), "E715")
                return _Outcome(out.steps, out.state, failure)
        return out

    def plan_task(self, title: str, steps: Sequence[str], world: World | None = None,
                  source: str = "given") -> GlobalPlan:
        """SolveTask for one given decomposition of ``title`` (an evaluation's task with its
        own steps), whatever the store holds for the title: the steps as one flow, a step
        that fails replaced by an equivalent task of the store. Its own steps have depth 1."""
        self.refresh()  # before the clock starts: a changed store is indexed once
        started = time.perf_counter()
        world = world or self.world
        self._started = started
        self._calls = 0
        self._failed = {}
        self._active = world
        self._answers = {}
        task = StoredTask(0, title, tuple(StoredStep(i, t, "step", None)
                                          for i, t in enumerate(steps)), source, "", None, None)
        out = self._solve_task(task, {}, world.initial_state(), (normalize(title),), 1)
        return self._finish(title, "task", out, world, started)

    def _finish(self, text: str, kind: str, out: _Outcome, world: World,
                started: float) -> GlobalPlan:
        """The GlobalPlan of an outcome, its actions checked again by the simulator."""
        where = Path(world.path).name if world.path else ""
        if out.question is not None:
            return GlobalPlan(text, kind, NEEDS_CLARIFICATION, (), tuple(out.steps), None,
                              where, self.robot.name, self.config.name,
                              time.perf_counter() - started, world.initial_state(),
                              clarification=out.question)
        failure = out.failure
        steps = out.steps if failure else keep_open(out.steps, world, self.robot, self._asked)
        actions = () if failure else tuple(a for s in steps for a in s.actions)
        final = out.state
        if failure is None:
            sim = simulate(actions, world, self.robot)
            if not sim.ok:
                failure = PlanFailure(GLOBAL, f"the plan does not replay in the simulator: "
                                              f"{sim.reason}")
            else:
                final = sim.final
        return GlobalPlan(text, kind, FAILED if failure else PLANNED, actions,
                          tuple(steps), failure, where, self.robot.name, self.config.name,
                          time.perf_counter() - started, final)

    def _asked(self, step: StepResult) -> Asked:
        """What a step's own meaning needs of its actions (see ``keep_open``): a
        primitive, on the entities of its roles; a definition, opening or closing what its
        conditions say is open or closed, and going where they put the robot. None (all of
        them) for a composite definition or one not known here."""
        if step.primitive is not None:
            return frozenset((step.primitive, e) for _, entities in step.bindings
                             for e in entities)
        if step.definition is None or step.definition.kind != "meta_task":
            return None
        try:
            meta = self.library.get(step.definition.name).for_lu(step.definition.lu)
        except UnknownNameError:
            return None
        if meta.steps:
            return None
        roles = dict(step.bindings)
        out: set[tuple[str, str]] = set()
        for lit in (*meta.precondition.literals, *meta.postcondition.literals,
                    *meta.invariant.literals):
            names = _ASKED_BY.get(lit.predicate, ())
            for arg in lit.args if names else ():
                entities = roles.get(arg[1:], ()) if arg.startswith("?") else (arg,)
                out |= {(name, e) for name in names for e in entities}
        return frozenset(out)

    def resolve(self, question: Clarification, answer: str, world: World | None = None
                ) -> Answer | Clarification:
        """What an answer to ``question`` binds the role to; or the question again, with
        fewer options when the answer fits several, or a note when it fits none. Answers
        are grounded like fillers: among the options ("the red one", "the one on the
        table", "the second one", an id), or, for an unsaid role, in the whole world ("on
        the kitchen table"; several sinks make it a question which one)."""
        world = world or self.world
        self._active = world
        grounder = self._grounder(world)
        state = question.state or world.initial_state()
        if question.options:
            ids = [o.id for o in question.options]
            chosen = grounder.choose(ids, answer, question.noun, state)
            if len(chosen) == 1:
                return Answer(chosen, answer)
            if not chosen:
                return replace(question, note=f"'{answer}' is none of the options")
            options = tuple(o for o in question.options if o.id in chosen)
            return replace(question, options=options, question=_which(question.noun, options),
                           note=f"'{answer}' fits {len(options)} of them")
        got = grounder.refer(question.role, answer, None, None, state)
        if isinstance(got, Referent):
            got = self._fitting(got, question.frame, question.role)
        if isinstance(got, GroundingFailure):
            return replace(question, note=f"'{answer}' denotes nothing that fits: {got.reason}")
        if got.choice:
            noun = _noun(answer)
            options = _options(grounder, got.entities, state)
            return replace(question, kind=AMBIGUOUS, filler=answer, noun=noun,
                           question=_which(noun, options), options=options, note="")
        return Answer(got.meant, answer)

    def prepare(self, texts: Sequence[str]) -> None:
        """Parse instructions ahead, in spaCy batches (faster than one by one): planning
        them afterwards finds each parse made. Batch mode parses with this."""
        for text in texts:
            check_text(text)
        self._parse_many(list(texts))

    def exchange_solved(self, exchange: Exchange | None) -> None:
        """Send the local problems this planner solves to the other processes of a forked
        batch, and take theirs (None: stop)."""
        self._solved.exchange = exchange

    # -- knowledge access ----------------------------------------------------------------
    def refresh(self) -> None:
        """Rebuild the indexes when the store changed since they were built (a store's new
        task titles are parsed into its parse index then: ``load_planner`` does it first)."""
        revision = self.store.revision()
        if revision != self._revision:
            self._revision = revision
            self._equivalents, self._rows = {}, {}
            titles = self.store.task_titles()
            self._shipped_titles = frozenset(t for t, source in self.store.task_sources()
                                             if is_shipped(source))
            self._index_titles(titles)
            self._tasks = TextIndex(titles, self._parse_stored, first_word_only=True)
            self._desires = TextIndex(self.store.desires(), lambda ds: self._parse_stored(
                [_first_person(d) for d in ds]), first_word_only=False,
                stopwords=_DESIRE_STOPWORDS)

    def _parse(self, texts: tuple[str, ...]) -> ParsedInstruction:
        """A parse, cached: KB steps and titles are parsed once per planner."""
        parsed = self._parses.get(texts)
        if parsed is None:
            parsed = self.parser.parse_flow(list(texts)) if len(texts) > 1 \
                else self.parser.parse(texts[0])
            if len(self._parses) > 20_000:
                self._parses.clear()
            self._parses[texts] = parsed
        if not self.config.recover_roles:
            parsed = _without_recovery(parsed)
        return parsed

    def _parse_many(self, texts: list[str]) -> list[ParsedInstruction]:
        """Single texts parsed in one spaCy batch (and cached like ``_parse``)."""
        todo = [t for t in dict.fromkeys(texts) if (t,) not in self._parses]
        if todo:
            for text, parsed in zip(todo, self.parser.parse_many(todo), strict=True):
                self._parses[(text,)] = parsed
        return [self._parse((t,)) for t in texts]

    def _index_titles(self, titles: Sequence[str], batch: int = 256) -> None:
        """Parse the task titles the store's parse index lacks, once per store and parser
        (about a millisecond a title): the equivalent-task search reads the titles of a
        verb the first time it fails, and parsing them then made that request slow."""
        if not self.config.frame_synonyms:
            return  # no equivalent-task search reads them
        todo = self.store.unparsed(self.parser.fingerprint, titles)
        for i in range(0, len(todo), batch):
            chunk = [(t,) for t in todo[i:i + batch]]
            if not self._parse_and_save(chunk, self.parser.parse_flows(chunk)):
                return

    def _parse_stored(self, texts: list[str]) -> list[ParsedInstruction]:
        """Single texts of the store (titles, desires) parsed in one spaCy batch, through
        the store's parse index (see ``_parse_kb``)."""
        self._parse_kb([(t,) for t in texts])
        return [self._parse((t,)) for t in texts]

    def _parse_kb(self, flows: list[tuple[str, ...]]) -> list[ParsedInstruction]:
        """Texts of the store (titles, desires, a task's steps as one flow) parsed through
        the store's index of parses: what a planner with the same parser parsed on this
        store before, in any process, is read back; what is new is parsed (in spaCy
        batches) and added. The index only saves time: when the store cannot be written,
        planning goes on without it."""
        todo = [f for f in dict.fromkeys(flows) if f not in self._parses]
        if todo:
            stored = self.store.stored_parses(self.parser.fingerprint,
                                              [_FLOW.join(f) for f in todo])
            fresh = []
            for f in todo:
                try:
                    self._parses[f] = parsed_from_json(stored.get(_FLOW.join(f)))
                except ValueError:  # not stored (None), or not a parse: parsed again
                    fresh.append(f)
            if fresh:
                parses = self.parser.parse_flows(fresh)
                self._parses.update(zip(fresh, parses, strict=True))
                self._parse_and_save(fresh, parses)
        return [self._parse(f) for f in flows]

    def _parse_and_save(self, flows: list[tuple[str, ...]],
                        parses: Sequence[ParsedInstruction]) -> bool:
        """Add the parses to the store's index; False (and a warning) when the store
        cannot be written, as planning goes on without the index."""
        try:
            self.store.save_parses(self.parser.fingerprint, [
                (_FLOW.join(f), parsed_to_json(p)) for f, p in zip(flows, parses, strict=True)])
        except KnowledgeError as exc:
            log.warning("%s (parses stay in this process only)", exc)
            return False
        return True

    def build_index(self, batch: int = 256, progress=None) -> tuple[int, int]:
        """Parse every task title, desire, help task and task's steps of the store into its
        parse index (``frameplan kb index``), so that no planner on this store parses them
        while planning. Returns (texts parsed now, texts already in the index);
        ``progress(n)`` after each batch."""
        flows = [(t,) for t in self.store.task_titles()]
        flows += [(_first_person(d),) for d in self.store.desires()]
        flows += [(t,) for t in self.store.help_tasks()]
        flows += [tuple(s.text for s in task.steps) for task in self.store.all_tasks()
                  if task.steps]
        flows = list(dict.fromkeys(flows))
        stored = self.store.stored_parses(self.parser.fingerprint,
                                          [_FLOW.join(f) for f in flows])
        todo = [f for f in flows if _FLOW.join(f) not in stored]
        for i in range(0, len(todo), batch):
            self._parse_kb(todo[i:i + batch])
            if progress is not None:
                progress(len(todo[i:i + batch]))
        return len(todo), len(stored)

    def _decompositions(self, text: str) -> list[StoredTask]:
        """The Tasks/Steps rows of a task, shipped knowledge first; remembered until the
        store changes (a step's text is looked up on every branch that reaches it)."""
        rows = self._rows.get(text)
        if rows is None:
            if len(self._rows) > 20_000:
                self._rows.clear()
            rows = self._rows[text] = sorted(self.store.find_tasks(text),
                                             key=lambda t: not is_shipped(t.source))
        return rows

    def _help_entries(self, text: str, parsed: ParsedInstruction) -> list[StoredHelp]:
        """Help entries for a desire: by its text, by its text without the subject, then by
        semantically equivalent desires ("I am thirsty" finds "feel thirsty")."""
        found: dict[int, StoredHelp] = {}
        for variant in _variants(text):
            for h in self.store.find_help(variant):
                found.setdefault(h.id, h)
        if self.config.frame_synonyms and parsed.frames and self._desires is not None:
            state = parsed.frames[0]
            words = {state.lu.rpartition(".")[0].lower()}
            for desire in self._desires.candidates(words):
                other = self._desires.parsed(desire)
                if any(f.lu == state.lu and self.equivalence.match(
                        state, parsed.texts[0], f, other.texts[0]) for f in other.frames):
                    for h in self.store.find_help(desire):
                        found.setdefault(h.id, h)
        return sorted(found.values(), key=lambda h: not is_shipped(h.source))

    # -- Algorithm 2 ---------------------------------------------------------------------
    def _solve_help(self, text: str, parsed: ParsedInstruction, state: frozenset[Atom]
                    ) -> _Outcome:
        helps = self._help_entries(text, parsed)
        place = _place_said(text) if not helps else None
        if place is not None:
            # "it is dark in the bathroom": the help of "it is dark", there ("turn on the
            # light in the bathroom"), never a light elsewhere
            plain = text[:place.start()]
            helps = self._help_entries(plain, self._parse((plain,)))
            if helps:
                return self._solve_each(text, helps, state, place.group(1))
        wanted = _wanted_thing(parsed)
        failed = None  # how this desire's own help tasks, or bringing the thing, failed
        if wanted is not None:
            # "I want a coke": the help entries written for this desire first, then the
            # thing brought, before desires only like it ("want something")
            own = {normalize(v) for v in _variants(text)}
            mine = [h for h in helps if normalize(h.desire) in own]
            out = self._solve_each(text, mine, state) if mine else None
            if out is not None and out.ok:
                return out
            brought = self._bring_wanted(text, wanted, state)
            helps = [h for h in helps if h not in mine]
            if brought.ok:
                return brought
            made = self._make_wanted(text, wanted[0], state)
            if made is not None and made.ok:
                return made
            failed = brought if out is None else _best([out, brought])
            if not helps:  # nothing else to try
                return failed
        if not helps:
            return _Outcome([], state, PlanFailure(GLOBAL, Errors.E706.format(text=text),
                                                   "E706"))
        other = self._solve_each(text, helps, state)
        # where desires only like it fail too, the desire's own tasks, or the thing it
        # wants, say best why it is not met
        return other if other.ok or failed is None else failed

    def _bring_wanted(self, text: str, wanted: tuple[str, str], state: frozenset[Atom]
                      ) -> _Outcome:
        """A desire for a thing is met by bringing it to whoever wants it: the speaker,
        or the one the desire names ("grandpa needs his glasses")."""
        thing, who = wanted
        command = f"bring me {thing}" if who == "me" else f"bring {thing} to {who}"
        flow = _Flow(self._parse((command,)), f"desire for a thing: '{command}'")
        return self._solved_for(text, command, flow, state, "(a wanted thing is brought)",
                                path=(normalize(text),), depth=1)

    def _remedied(self, text: str, state: frozenset[Atom]) -> _Outcome | None:
        """A desire that complains of a thing's state and has no help entry ("the cup is
        dirty"): the remedy of that state planned ("clean the cup"); if it fails, the
        desire's failure says so. None when the desire says no such thing."""
        said = _COMPLAINT.match(" ".join(text.lower().rstrip(" .!").split()))
        remedy = self.remedies.of(said.group("state")) if said is not None else None
        if remedy is None:
            return None
        command = remedy.for_thing(said.group("thing"))
        flow = _Flow(self._parse((command,)), f"{_file(self.remedies.path)}:{remedy.line} "
                                              f"remedy '{remedy.state}' → '{command}'")
        out = self._solved_for(text, command, flow, state,
                               f"(the remedy of '{remedy.state}')",
                               path=(normalize(text),), depth=1)
        if out.ok:
            return out
        message = f"{Errors.E706.format(text=text)} Its remedy '{command}' failed: " \
                  f"{out.failure.message if out.failure else 'it asks a question'}"
        return _Outcome(out.steps, state, PlanFailure(GLOBAL, message, "E706"))

    def _solved_for(self, desire: str, command: str, flow: _Flow, state: frozenset[Atom],
                    rule: str, *, path: tuple[str, ...] = (), depth: int = 0) -> _Outcome:
        """``command``, a command the planner made up for ``desire``, planned; its steps
        under a help link that names the ``rule`` which made it."""
        out = self._solve_clauses(command, flow, state, path=path, depth=depth,
                                  decompose_first=False)
        out.steps = _under(Provenance("help", rule, None, command, desire=desire), out.steps)
        return out

    def _requested(self, parsed: ParsedInstruction, state: frozenset[Atom]
                   ) -> _Outcome | None:
        """The request a stated need comes with ("I'm cold, bring me a blanket", "bring me
        a blanket, I'm cold"): the request's clauses planned as a command; None when there
        are none."""
        if len(parsed.frames) < 2 or len(parsed.texts) != 1:
            return None
        text = parsed.texts[0]
        asked = tuple(f for f in parsed.frames if f.lu.endswith(".v")
                      and f.frame not in _WANTING and _opens_request(text, f.target[0])
                      and self._actable(f))
        if not asked or len(asked) == len(parsed.frames):
            return None  # no request, or no need stated besides it
        start, end = asked[0].target[0], len(text)
        # a verb inside what the request names is no need said after it ("bring me
        # something to eat": the eating is the thing's purpose)
        inside = [e.span for f in asked for e in f.elements if e.rule != "recovered"]
        need = min((f.target[0] for f in parsed.frames if f not in asked
                    and f.target[0] > start
                    and not any(a <= f.target[0] < b for a, b in inside)), default=None)
        if need is not None:  # "bring me a blanket, I'm cold": the request ends before it
            end = max(text.rfind(mark, start, need) for mark in (",", ";", ".", "!"))
            if end <= start:
                return None
        command = text[start:end].strip(" .!")
        flow = _Flow(replace(parsed, frames=asked), "instruction", asks=self.config.ask)
        self._note_context([f for f in parsed.frames if f not in asked], flow, state)
        return self._solved_for(text, command, flow, state, "(the request said with the need)")

    def _where_asked(self, text: str, state: frozenset[Atom]) -> _Outcome | None:
        """"Where are my keys?": find them and tell the speaker, or, for a robot that
        cannot tell, find them; "is there milk in the fridge?": look for it there, and
        tell; None for any other question."""
        said = " ".join(text.lower().split())
        asked, there = _WHERE_IS.match(said), _IS_THERE.match(said)
        if asked is not None:
            thing, verb = asked.group("thing").strip(), asked.group("verb") or "is"
            pronoun = "they" if verb == "are" else "it"
            commands = (f"find {thing} and tell me where {pronoun} {verb}", f"find {thing}")
            why = "(a question where a thing is)"
        elif there is not None:
            thing = there.group("thing").strip()
            commands = (f"find {thing} and tell me", f"find {thing}")
            why = "(a question whether a thing is there)"
        else:
            return None
        out = None
        for command in commands:
            flow = _Flow(self._parse((command,)), f"question: '{command}'",
                         asks=self.config.ask)
            out = self._solved_for(text, command, flow, state, why)
            if out.ok or out.question is not None:
                return out
        return out

    def _actable(self, frame: FrameInstance) -> bool:
        """Whether the robot has a primitive or a supported definition for the frame."""
        if self._primitive(frame) is not None:
            return True
        return frame.frame in self.library.by_frame and \
            not self.library.for_frame(frame.frame).unsupported

    def _made_for(self, text: str, parsed: ParsedInstruction, state: frozenset[Atom]
                  ) -> _Outcome | None:
        """A command to serve what is not ready ("bring grandma a cup of tea"): the dish
        or drink made, for whom the command names (the task's "me" is then them); None
        when the knowledge makes no such thing."""
        if len(parsed.frames) != 1:
            return None
        frame = parsed.frames[0]
        thing = frame.role("Theme")
        if thing is None:
            return None
        bound: dict[str, tuple[str, ...]] = {}
        grounder = self._grounder(self._active)
        for name in ("Recipient", "Goal", "Beneficiary"):
            who = frame.role(name)
            if who is None:
                continue
            got = grounder.refer(name, who.text, None, None, state)
            person = self._active.entity(got.entities[0]) \
                if isinstance(got, Referent) and len(got.entities) == 1 else None
            if person is not None and "person" in person.types:
                if got.entities[0] != self._active.user:
                    bound[binding_key("me")] = got.entities
                break
        return self._make_wanted(text, thing.text, state, bound)

    def _make_wanted(self, text: str, thing: str, state: frozenset[Atom],
                     bound: dict[str, tuple[str, ...]] | None = None) -> _Outcome | None:
        """A wanted thing that cannot be brought is made, when the knowledge has a task
        making it ("I would like a cup of tea": "make a cup of tea"); None when it has
        none. ``bound``: whom the task's "me" serves, when not the speaker."""
        for task in (f"make {thing}", f"prepare {thing}"):
            if not self._decompositions(task):
                continue
            out = self._solve_decompositions(task, dict(bound or {}), state,
                                             (normalize(text),), 1)
            if out is not None:
                link = Provenance("help", "(a wanted thing is made)", None, task, desire=text)
                out.steps = _under(link, out.steps)
                return out
        return None

    def _solve_each(self, text: str, helps: list[StoredHelp], state: frozenset[Atom],
                    place: str | None = None) -> _Outcome:
        """The first help task that plans; with ``place``, each done there (the words said
        after the task's own)."""
        tried: list[tuple[StoredHelp, _Outcome]] = []
        for h in helps:
            # every help task meets the desire: all are tried, while time is left
            if tried and time.perf_counter() - self._started > self.config.seconds:
                break
            task = h.task if place is None else f"{h.task} {place}"
            source = f"{_where(h.source, h.line)} help '{h.desire}' → '{h.task}'"
            if place is not None:
                source += f", {place}"
            flow = _Flow(self._help_parse(text, task), source)
            out = self._solve_clauses(task, flow, state, path=(normalize(text),),
                                      depth=1, decompose_first=False)
            link = Provenance("help", _file(h.source), h.line, h.task, desire=h.desire,
                              tried=tuple((t.task, o.failure.kind) for t, o in tried))
            out.steps = _under(link, out.steps)
            if out.ok:
                return out
            tried.append((h, out))
        best = _best([o for _, o in tried])
        listing = "; ".join(f"'{h.task}': {o.failure.kind}" for h, o in tried)
        message = Errors.E709.format(n=len(tried), text=text, tried=listing)
        if best.failure is not None:
            message += f" The best attempt failed so: {best.failure.message}"
        return _Outcome(best.steps, state, PlanFailure(GLOBAL, message, "E709"))

    def _help_parse(self, desire: str, task: str) -> ParsedInstruction:
        """A help task's parse, with what it leaves unsaid recovered from the desire it
        meets ("I left my book in the garden" → "fetch": the book), as from an earlier
        clause of a flow; the desire's own frames are no steps. The task alone when it
        lacks nothing recovery could fill, or the desire fills none of it."""
        [alone] = self._parse_kb([(task,)])
        if not any(f.unspecified for f in alone.frames):
            return alone
        [in_flow] = self._parse_kb([(desire, task)])
        steps = tuple(f for f in in_flow.frames if f.item == 1)
        if not any(e.recovered_from is not None and e.recovered_from.item == 0
                   for f in steps for e in f.elements):
            return alone
        return replace(in_flow, frames=steps)

    # -- commands and Algorithm 1 --------------------------------------------------------
    def _solve_command(self, text: str, flow: _Flow, state: frozenset[Atom]) -> _Outcome:
        """A task-oriented instruction: its decompositions if the knowledge has some, else
        (or when they all fail) its clauses one by one."""
        return self._solve_clauses(text, flow, state, path=(), depth=0, decompose_first=True)

    def _solve_clauses(self, text: str, flow: _Flow, state: frozenset[Atom],
                       path: tuple[str, ...], depth: int, decompose_first: bool) -> _Outcome:
        attempts: list[_Outcome] = []
        if len(flow.parsed.clauses) == 1:
            text = flow.parsed.clauses[0].text  # politeness stripped
        meanings = self._meanings(flow, state) \
            if decompose_first and self._decompositions(text) else None
        # a choice the clause's meaning cannot settle, asked only if a decomposition plans
        # (no question before a failure: "bring a tray to the table" with no tray)
        choice = self._open_choice(flow, state) if meanings is None and decompose_first \
            and flow.asks and self._decompositions(text) else None
        if isinstance(meanings, Clarification):
            # asked before a decomposition's steps bind the words to any one of them
            return _Outcome([], state, question=meanings)
        if meanings is not None and self._holds_already(meanings, state):
            decompose_first = False  # "put the milk in the fridge" when it is there: no steps
        if decompose_first:
            named = self._named_in(flow, state, meanings) if self._decompositions(text) \
                else ()
            out = self._solve_decompositions(text, {}, state, path, depth, named)
            plain = None if out is not None else self._restated(text, flow.parsed)
            if plain is not None:
                out = self._solve_decompositions(plain, {}, state, path, depth,
                                                 self._named_in(flow, state))
            whom = None if out is not None or plain is not None else \
                self._without_extra(flow, state)
            if whom is not None:
                out = self._solve_decompositions(whom[0], whom[1], state, path, depth,
                                                 self._named_in(flow, state))
            if out is not None:
                if out.ok and meanings is not None:
                    out = self._keeping(out, meanings, text)
                if out.ok and choice is not None:
                    return _Outcome([], state, question=choice)
                if out.ok:
                    return out
                attempts.append(out)
        frames = flow.parsed.frames
        if not frames:
            attempts.append(_Outcome([StepResult(text, None, (), flow.source,
                                                 _parse_failure(text), depth)], state,
                                     _parse_failure(text)))
            if not decompose_first:
                out = self._solve_decompositions(text, {}, state, path, depth)
                if out is not None:
                    if out.ok:
                        return out
                    attempts.append(out)
            return _best(attempts)
        acted = _acted(frames, flow.parsed.texts[0] if len(flow.parsed.texts) == 1 else None)
        if not acted and all(f.negated for f in frames):
            failure = PlanFailure(GLOBAL, Errors.E713.format(
                text=text, frames=", ".join(dict.fromkeys(f.frame for f in frames))), "E713")
            return _Outcome([StepResult(text, None, (), flow.source, failure, depth)], state,
                            failure)
        self._note_context([f for f in frames if f not in acted and _of_speaker(f)], flow,
                           state)
        frames = _carried_on(acted)
        steps: list[StepResult] = []
        current = state
        for frame in frames:
            clause = flow.parsed.clauses[frame.clause].text if len(frames) > 1 else text
            out = self._solve_step(frame, clause, flow, current, path, depth,
                                   source=flow.source)
            steps += out.steps
            if out.question is not None:
                return _Outcome(steps, current, question=out.question)
            if not out.ok:
                if not decompose_first and len(frames) > 1:
                    # a help task of several clauses ("get ready to go out"): its steps
                    # stood in for single clauses only, never for the whole task
                    whole = self._solve_decompositions(text, {}, state, path, depth)
                    if whole is not None:
                        if whole.ok:
                            return whole
                        attempts.append(whole)
                # the instruction's own clauses first: on a tie, their failure is reported,
                # unless the task's knowledge refers to itself
                mine = _Outcome(steps, current, out.failure, cycle=out.cycle, loop=out.loop,
                                circles=out.circles)
                if any(a.loop and a.progress >= mine.progress for a in attempts):
                    return next(a for a in attempts if a.loop)
                return _best([mine, *attempts])
            current = out.state
        return _Outcome(steps, current)

    def _meanings(self, flow: _Flow, state: frozenset[Atom]
                  ) -> list[_Meaning] | Clarification | None:
        """What each of the instruction's clauses means, grounded in ``state``: its
        primitive or its definition, with the entities of its roles; the question when the
        user's words leave a choice open ("turn on the light": which of the lights that
        are off); None when some clause has no meaning that can be judged (no frame, no
        definition, an unsaid role to ask about)."""
        frames = _acted(flow.parsed.frames,
                        flow.parsed.texts[0] if len(flow.parsed.texts) == 1 else None)
        if not frames or any(f.negated for f in frames):
            return None
        out: list[_Meaning] = []
        for frame in frames:
            frame = self._as_planned(frame, flow)
            verb = self._primitive(frame)
            if verb is not None:
                grounded = self._ground(frame, verb.elements, _locating_of(verb), flow, state,
                                        self._parameter_types(verb),
                                        self._done_check(verb, None, frame, state))
                if not isinstance(grounded, dict):
                    return grounded if isinstance(grounded, Clarification) else None
                out.append(_Meaning(verb, None, grounded, frame.meta_task))
                continue
            if not self.config.reframenet or frame.frame not in self.library.by_frame:
                return None
            meta = self.library.for_frame(frame.frame).for_lu(frame.lu)
            if meta.unsupported or self._unspecified(frame, meta):
                return None
            grounded = self._ground(frame, used_parameters(meta), _locating_pairs(meta), flow,
                                    state, done=self._done_check(None, meta, frame, state))
            if not isinstance(grounded, dict):
                return grounded if isinstance(grounded, Clarification) else None
            out.append(_Meaning(None, meta, grounded, frame.meta_task))
        return out

    def _open_choice(self, flow: _Flow, state: frozenset[Atom]) -> Clarification | None:
        """The question which entity a definite singular of the user's means, when the
        clause has no meaning to ground it by ("set the table" read as placing the table,
        which is nothing to carry): a decomposition's steps would bind "the table" to
        whichever table the solver likes best."""
        acted = _acted(flow.parsed.frames,
                       flow.parsed.texts[0] if len(flow.parsed.texts) == 1 else None)
        for frame, element, said in _nouns_said(acted, flow):
            if not said.definite or said.plural or said.count is not None:
                continue
            got = self._refer(element, frame, flow, state)
            if isinstance(got, Referent) and got.choice and len(got.entities) > 1:
                return self._ask_which(frame, element, got, flow, state)
        return None

    def _holds_already(self, meanings: list[_Meaning], state: frozenset[Atom]) -> bool:
        """Whether what each clause means holds now (its action's effects, or its
        definition's postcondition), so that a task's decomposition, which would take the
        milk out of the fridge to put it back, is not wanted."""
        stepper = self._stepper(self._active)
        return all(stepper.primitive_done(m.verb, m.grounded, state) if m.verb is not None
                   else stepper.holds_now(m.meta, m.grounded, state, m.unit)
                   for m in meanings)

    def _keeping(self, out: _Outcome, meanings: list[_Meaning], text: str) -> _Outcome:
        """A decomposition's outcome, failed when it leaves a clause's definition unmet
        without acting on its things: VirtualHome's "put toys away" walks them to the one
        cabinet of the house, the bathroom's, while "put away" puts a thing where it is
        kept (the toy box)."""
        title = next((s.via[0].task for s in out.steps if s.via), text)
        for m in meanings:
            if m.meta is not None:
                out = self._left_undone(out, m, title, text)
                if not out.ok:
                    break
        return out

    def _solve_decompositions(self, text: str, bound: dict[str, tuple[str, ...]],
                              state: frozenset[Atom], path: tuple[str, ...], depth: int,
                              named: tuple[tuple[str, ...], ...] = ()) -> _Outcome | None:
        """SolveTask over the rows of the task ``text``; None when it has none. ``named``:
        what the instruction's own definite nouns denote (see ``_named_in``)."""
        tasks = self._decompositions(text)
        if not tasks:
            return None
        key = normalize(text)
        if key in path:
            return _Outcome([], state, self._cycle(text, path), cycle=key, loop=True)
        tried = [self._solve_task(t, bound, state, (*path, key), depth + 1, named)
                 for t in tasks[:1]]
        for task in tasks[1:self.config.max_alternatives]:
            if tried[-1].ok:
                break
            tried.append(self._solve_task(task, bound, state, (*path, key), depth + 1,
                                          named))
        return tried[-1] if tried[-1].ok else _best(tried)

    def _solve_task(self, task: StoredTask, bound: dict[str, tuple[str, ...]],
                    state: frozenset[Atom], path: tuple[str, ...], depth: int,
                    named: tuple[tuple[str, ...], ...] = ()) -> _Outcome:
        """SolveTask (Algorithm 1) for one decomposition: its steps as one flow."""
        memo = (task.id, state, tuple(sorted(bound.items())), named)
        if memo in self._failed:
            return self._failed[memo]  # tried already on another branch, in this state
        out = self._solve_task_once(task, bound, state, path, depth, named)
        if out.cycle == path[-1]:
            out.cycle = None  # the loop closes at this task: above it, a plain failure
        if not out.ok and not out.loop and not out.circles:
            self._failed[memo] = out
        return out

    def _solve_task_once(self, task: StoredTask, bound: dict[str, tuple[str, ...]],
                         state: frozenset[Atom], path: tuple[str, ...], depth: int,
                         named: tuple[tuple[str, ...], ...] = ()) -> _Outcome:
        self._calls += 1
        spent = time.perf_counter() - self._started
        if self._calls > self.config.budget or spent > self.config.seconds:
            return _Outcome([], state, PlanFailure(
                GLOBAL, Errors.E708.format(text=task.title, budget=self.config.budget,
                                           seconds=self.config.seconds), "E708"))
        if depth > self.config.max_depth:
            return _Outcome([], state, PlanFailure(
                GLOBAL, Errors.E707.format(depth=self.config.max_depth, text=task.title),
                "E707"))
        texts = tuple(s.text for s in task.steps)
        parsed = self._parse_kb([texts])[0]
        where = _where(task.source, task.line)
        # the instruction's entities come first in the flow, before anything a step says
        flow = _Flow(parsed, where, dict(bound),
                     memory=[(-1, (0, 0), entities, False) for entities in named])
        steps: list[StepResult] = []
        current = state
        for number, text in enumerate(texts):
            said = [f for f in parsed.frames if f.item == number]
            frames = _acted(said, text)
            if said and not frames and all(f.negated for f in said):
                continue  # a step that says what not to do ("do not open the oven")
            source = f"{where} '{task.title}' step {number + 1}"
            link = Provenance("task", _file(task.source), task.line, task.title, number + 1,
                              text)
            if not frames:
                out = self._unparsed_step(text, flow.bound, current, path, depth, source)
                steps += _under(link, out.steps)
                if not out.ok:
                    return _Outcome(steps, current, out.failure, cycle=out.cycle,
                                    loop=out.loop, circles=out.circles)
                current = out.state
                continue
            for frame in frames:
                clause = parsed.clauses[frame.clause].text if len(frames) > 1 else text
                out = self._solve_step(frame, clause, flow, current, path, depth, source)
                steps += _under(link, out.steps)
                if not out.ok:
                    return _Outcome(steps, current, out.failure, cycle=out.cycle,
                                    loop=out.loop, circles=out.circles)
                current = out.state
        return _Outcome(steps, current)

    def _unparsed_step(self, text: str, bound: dict[str, tuple[str, ...]],
                       state: frozenset[Atom], path: tuple[str, ...], depth: int,
                       source: str) -> _Outcome:
        """A step with no frame: only a task of the same text can stand in for it, its
        words denoting what the enclosing task bound them to."""
        out = self._solve_decompositions(text, bound, state, path, depth)
        if out is not None and out.ok:
            out.steps = [replace(s, via=_standing_in(s.via, text, "same text"))
                         for s in out.steps]
            return out
        failure = _parse_failure(text)
        if out is not None and out.loop:
            failure = out.failure
        return _Outcome([StepResult(text, None, (), source, failure, depth)], state, failure,
                        cycle=out.cycle if out else None, loop=bool(out and out.loop),
                        circles=out.circles if out else frozenset())

    # -- one step: GeneratePlans, then equivalent tasks ----------------------------------
    def _solve_step(self, frame: FrameInstance, text: str, flow: _Flow,
                    state: frozenset[Atom], path: tuple[str, ...], depth: int,
                    source: str) -> _Outcome:
        direct = self._generate(frame, text, flow, state, depth, source)
        if direct.ok or direct.question is not None:
            return direct
        # after a grounding failure an equivalent task would denote the same missing
        # entities, but a decomposition of the step's own text says what its words mean in
        # steps ("make the room cooler": open the window, switch on the fan)
        grounding = direct.failure.kind == GROUNDING
        static = direct.failure.message if direct.failure.code in _STATIC else None
        if static in self._sought:
            # a stand-in for the same failure is being sought above, from an earlier state:
            # one needing it again would go round in a circle. Where the step had stand-ins
            # to try, its failure is one of this circle, not of the step.
            if any(bound is not None for *_, bound in self._candidates(
                    frame, text, flow, state, path, direct, grounding)):
                return replace(direct, circles=frozenset((static,)))
            return direct
        if static is not None:
            self._sought.add(static)
        try:
            out = self._stand_in(frame, text, flow, state, path, depth, direct, grounding)
        finally:
            self._sought.discard(static)
        if static in out.circles:  # the circles close at this step
            out = replace(out, circles=out.circles - {static})
        return out

    def _candidates(self, frame: FrameInstance, text: str, flow: _Flow,
                    state: frozenset[Atom], path: tuple[str, ...], direct: _Outcome,
                    grounding: bool):
        """(task, its key, correspondence, the step's entities bound for it) for each task
        that may stand in for a failed step, in the order to try them; the binding is None
        for a task on the path (a loop). Tasks whose steps the entities do not bind are
        left out."""
        frame = self._as_grounded(frame, direct.grounded)
        found = ((t, None, None, text) for t in self._decompositions(text)) if grounding \
            else self._equivalent_tasks(frame, text, flow)
        for task, corr, title_frame, title_text in found:
            key = normalize(task.title)
            if key in path:
                yield task, key, corr, None
                continue
            bound = self._bind(frame, flow, direct.grounded, corr, title_frame, title_text,
                               state)
            if bound is not None:
                yield task, key, corr, bound

    def _stand_in(self, frame: FrameInstance, text: str, flow: _Flow,
                  state: frozenset[Atom], path: tuple[str, ...], depth: int,
                  direct: _Outcome, grounding: bool) -> _Outcome:
        """The first task that stands in for a step that failed (``direct``), else the
        step's failure naming the tasks tried."""
        tried: list[_Outcome] = []
        titles: list[str] = []
        loop: _Outcome | None = None
        for task, key, corr, bound in self._candidates(frame, text, flow, state, path, direct,
                                                       grounding):
            if bound is None:
                loop = loop or _Outcome(direct.steps, state, self._cycle(task.title, path),
                                        cycle=key, loop=True)
                continue
            out = self._solve_task(task, bound, state, (*path, key), depth + 1)
            if out.ok and corr is not None:  # a decomposition of the step's own text
                out = self._achieving(out, direct, task.title, text)  # is what it means
            if out.ok:
                note = f", for '{text}'"
                match = "same text" if corr is None else "equivalent frame"
                out.steps = [replace(s, source=s.source + note,
                                     via=_standing_in(s.via, text, match)) for s in out.steps]
                return out
            tried.append(out)
            titles.append(task.title)
            if sum(1 for o in tried if not o.circles) >= self.config.max_alternatives:
                break
        # a loop is the reason when the step means nothing plannable by itself; a step the
        # robot could not do ("no primitive achieves opened(fridge)") keeps its own reason
        if all(o.progress == 0 for o in tried) and direct.failure.kind != LOCAL:
            looping = [o for o in tried if o.cycle in path]
            if loop is not None:
                return loop
            if looping:
                return looping[0]
        if not tried:
            return direct
        # the step's own failure is the reason; the equivalent tasks are named with it
        names = ", ".join(f"'{t}'" for t in list(dict.fromkeys(titles))[:3])
        spent = [o for o in tried if o.failure is not None and o.failure.code == "E708"]
        late = f"; {spent[0].failure.message}" if spent else ""
        failure = replace(direct.failure, message=f"{direct.failure.message} (equivalent "
                          f"tasks tried and failed: {names}{late})")
        return _Outcome([replace(direct.steps[0], failure=failure)], state, failure,
                        direct.grounded, circles=frozenset().union(*(o.circles for o in tried)))

    def _achieving(self, out: _Outcome, direct: _Outcome, title: str, text: str
                   ) -> _Outcome:
        """The stand-in's outcome, failed when the step's own definition says what it
        achieves, the task's steps leave that false, and none of their actions takes the
        things it is about (nor do they leave the robot holding them): "turn off all the
        lights" does not stand in for "turn off the kitchen light" by walking to a lamp
        that is off. A task that acts on them is the knowledge's way of doing what the
        robot has no primitive for: "give the coke to Emma" is bringing it to her."""
        return out if direct.meant is None else \
            self._left_undone(out, direct.meant, title, text)

    def _left_undone(self, out: _Outcome, meant: _Meaning, title: str, text: str
                     ) -> _Outcome:
        """``out``, failed (E714) when the task ``title`` leaves what ``meant`` defines
        false and none of its actions takes the things it is about."""
        lit = self._stepper(self._active).unmet_after(meant.meta, meant.grounded, out.state,
                                                      meant.unit)
        if lit is None or _acts_on(out, lit):
            return out
        failure = PlanFailure(LOCAL, Errors.E714.format(title=title, text=text, literal=lit),
                              "E714")
        return _Outcome(out.steps, out.state, failure)

    def _as_grounded(self, frame: FrameInstance, grounded: dict[str, Referent]
                     ) -> FrameInstance:
        """The frame with each element that denotes persons of the world read as a person:
        "give it to Rose" names Rose, not a rosé wine, whatever WordNet's first sense."""
        def persons(ref: Referent | None) -> bool:
            found = [self._active.entity(e) for e in ref.entities] if ref else []
            return bool(found) and all(e is not None and "person" in e.types for e in found)
        changed = tuple(replace(e, cls="Person", synset=None)
                        if e.cls != "Person" and persons(grounded.get(e.name)) else e
                        for e in frame.elements)
        return frame if changed == frame.elements else replace(frame, elements=changed)

    def _equivalent_tasks(self, frame: FrameInstance, text: str, flow: _Flow):
        """Tasks of the knowledge equivalent to the step: the same text first, then (with
        FrameNet) those whose title's frame instance is equivalent. Each with how the step's
        elements read in the title, the title's frame instance and its text. Remembered
        until the store changes: steps recur across a knowledge base's decompositions."""
        key = (frame, flow.text(frame), text)
        found = self._equivalents.get(key)
        if found is None:
            if len(self._equivalents) > 20_000:
                self._equivalents.clear()
            found = self._equivalents[key] = self._search_equivalents(frame, text, flow)
        # a title's decompositions are read only when the search gets that far (a step
        # may have hundreds of equivalent titles, and the first few tried usually decide)
        for title, corr, title_frame, title_text in found:
            for task in self._decompositions(title):
                yield task, corr, title_frame, title_text

    def _search_equivalents(self, frame: FrameInstance, text: str, flow: _Flow):
        """The step's own text, then the equivalent titles: shipped knowledge and the same
        frame first."""
        out: list[tuple[str, Correspondence | None, FrameInstance | None, str]] = [
            (text, None, None, text)]
        seen = {normalize(task.title) for task in self._decompositions(text)}
        if not self.config.frame_synonyms or self._tasks is None:
            return out
        verbs = self.frames.verbs(frame.frame, self.library) | {
            frame.lu.rpartition(".")[0].split()[0].lower()}
        matches = []
        frames = {c.frame for c in self.frames.of(frame.frame)}
        for title in self._tasks.candidates(sorted(verbs)):
            if normalize(title) in seen:
                continue
            parsed = self._tasks.parsed(title)
            if len(parsed.frames) != 1 or parsed.frames[0].frame not in frames:
                continue  # no instance of another frame can be equivalent
            corr = self.equivalence.match(frame, flow.text(frame), parsed.frames[0],
                                          parsed.texts[0])
            if corr is not None:
                seen.add(normalize(title))
                shipped = title in self._shipped_titles
                matches.append(((corr.source != IDENTITY, not shipped), title, corr, parsed))
        for _, title, corr, parsed in sorted(matches, key=lambda m: m[0]):
            out.append((title, corr, parsed.frames[0], parsed.texts[0]))
        return out

    def _bind(self, frame: FrameInstance, flow: _Flow, grounded: dict[str, Referent],
              corr: Correspondence | None, title_frame: FrameInstance | None,
              title_text: str, state: frozenset[Atom]) -> dict[str, tuple[str, ...]] | None:
        """The step's entities under the words of the equivalent task's title ("an object"
        is the aspirin), for that task's steps; None when a step's role denotes nothing."""
        bound = dict(flow.bound)
        if corr is None:
            # the same words: the task's generic ones ("lock door") denote what the step's
            # did ("the door" of "lock the front door" is the front door)
            text = flow.text(frame)
            for element in frame.elements:
                ref = grounded.get(element.name)
                if ref is not None and ref.entities and not _is_robot(element, frame):
                    bound.setdefault(binding_key(head_word(element, text)), ref.meant)
            return bound
        if title_frame is None:
            return bound
        for element in frame.elements:
            ref = grounded.get(element.name)
            if ref is None and not _is_robot(element, frame):
                got = self._refer(element, frame, flow, state)
                if isinstance(got, GroundingFailure):
                    return None
                ref = got
            if ref is None:
                continue
            theirs = title_frame.role(corr.element(element.name))
            if theirs is not None:
                bound[binding_key(head_word(theirs, title_text))] = ref.meant
        return bound

    def _named_in(self, flow: _Flow, state: frozenset[Atom],
                  meanings: list[_Meaning] | None = None) -> tuple[tuple[str, ...], ...]:
        """The entities the instruction's definite singular nouns denote, each one entity:
        a decomposition's steps mean them by the bare noun ("wipe the kitchen table", step
        "wipe the table": the kitchen table, not the counter; see ``_mentioned``). A noun
        several entities fit denotes the one its clause's meaning was grounded to, if one
        ("turn on the light": the one light that is off), and an indefinite one the first
        its meaning was grounded to ("turn on a light": one that is off)."""
        meant = [r.entities for m in meanings or () for r in m.grounded.values()
                 if len(r.entities) == 1 and not r.plural]
        out: list[tuple[str, ...]] = []
        for frame, element, said in _nouns_said(flow.parsed.frames, flow):
            if said.indefinite and not said.plural and said.count is None:
                # "turn on a light": any one, so one the clause was grounded to, which is
                # one it is not done for already (not the light that is on)
                some = next((r.entities[:1] for m in meanings or ()
                             for name, r in m.grounded.items()
                             if name == element.name and r.entities and not r.plural), None)
                if some:
                    out.append(some)
                continue
            if not said.definite or said.plural:
                continue
            got = self._refer(element, frame, flow, state)
            if not isinstance(got, Referent) or got.plural:
                continue
            entities = got.entities
            if len(entities) > 1:
                one = {e for e in meant if e[0] in entities}
                entities = one.pop() if len(one) == 1 else entities
            if len(entities) == 1:
                out.append(entities)
        return tuple(out)

    def _restated(self, text: str, parsed: ParsedInstruction) -> str | None:
        """The task as the knowledge words it, when it has no row for the instruction's
        own words: without "me" ("make me a cup of coffee": "make a cup of coffee"; the
        speaker is whom such tasks serve) or without the verb's particle ("tidy up the kids
        room": "tidy the kids room"), if that text parses to the same frame with the same
        elements (but the "me"). None when no such row exists."""
        words = text.split()
        if len(words) < 3 or len(parsed.frames) != 1:
            return None
        mine = parsed.frames[0]
        second = words[1].lower()
        if second not in ("me", "us") and not mine.lu.startswith(f"{words[0].lower()} "
                                                                 f"{second}."):
            return None  # neither "me" nor the particle of "tidy up.v"
        plain = " ".join([words[0], *words[2:]])
        if not self._decompositions(plain):
            return None
        said = {e.name: normalize(e.text) for e in mine.elements if e.rule != "recovered"
                and normalize(e.text) not in ("me", "us")}
        theirs = self._parse_kb([(plain,)])[0].frames
        same = len(theirs) == 1 and theirs[0].frame == mine.frame and said == {
            e.name: normalize(e.text) for e in theirs[0].elements if e.rule != "recovered"}
        return plain if same else None

    def _without_occasion(self, parsed: ParsedInstruction, frame: FrameInstance
                          ) -> tuple[str, RoleFiller | None] | None:
        """The task without the occasion, time or person it ends with, when the knowledge
        has a row for that and none for the whole ("set the table for dinner": "set the
        table"; "clean the kitchen before the guests come"), and the person the task is
        then for ("make coffee for grandma": its "me" is grandma), else None."""
        if len(parsed.texts) != 1 or len(parsed.clauses) != 1:
            return None
        text, (start, end) = parsed.texts[0], parsed.clauses[0].span
        last = max(frame.elements, key=lambda e: e.span[1], default=None)
        if last is None or last.rule == "recovered" or last.item not in (None, 0) \
                or last.span[1] < len(text[:end].rstrip(" .!?")) \
                or last.text.split()[0].lower() not in _OCCASION_WORDS \
                or len(frame.elements) < 2:
            return None
        person = last if last.cls == "Person" else None
        if person is not None and (last.text.split()[0].lower() != "for"
                                   or last.name not in _FOR_WHOM):
            return None
        plain = text[start:last.span[0]].rstrip(" ,")
        if not self._decompositions(plain):
            return None
        theirs = self._parse_kb([(plain,)])[0].frames
        said = {e.name: normalize(e.text) for e in frame.elements
                if e.rule != "recovered" and e is not last}
        same = len(theirs) == 1 and theirs[0].frame == frame.frame and said == {
            e.name: normalize(e.text) for e in theirs[0].elements if e.rule != "recovered"}
        return (plain, person) if same else None

    def _without_extra(self, flow: _Flow, state: frozenset[Atom]
                       ) -> tuple[str, dict[str, tuple[str, ...]]] | None:
        """The knowledge's task and what it binds, for an instruction that ends with an
        occasion ("set the table for dinner": "set the table") or a person it is for
        ("make coffee for grandma": "make coffee", its "me" bound to grandma); None when
        it ends with neither, or the knowledge has no such task."""
        frames = flow.parsed.frames
        found = self._without_occasion(flow.parsed, frames[0]) if len(frames) == 1 else None
        if found is None:
            return None
        plain, who = found
        if who is None:
            return plain, {}
        got = self._grounder(self._active).refer(who.name, who.text.split(None, 1)[-1],
                                                 None, None, state)
        if not isinstance(got, Referent) or len(got.entities) != 1 or \
                "person" not in self._active.entity(got.entities[0]).types:
            return None
        bound = {} if got.entities[0] == self._active.user else \
            {binding_key("me"): got.entities}
        return plain, bound

    def _unrecovered(self, frame: FrameInstance) -> FrameInstance:
        """The frame without the recovered elements its lexical unit has a default for:
        "put it down" after "close the bin" puts it down where the robot is."""
        own = self.defaults.of_unit(frame.meta_task)
        kept = tuple(e for e in frame.elements if not (e.rule == "recovered" and e.name in own))
        return frame if len(kept) == len(frame.elements) else replace(frame, elements=kept)

    def _cycle(self, title: str, path: tuple[str, ...]) -> PlanFailure:
        key = normalize(title)
        start = path.index(key) if key in path else 0
        loop = " → ".join((*path[start:], key))
        return PlanFailure(GLOBAL, Errors.E705.format(title=title, cycle=loop), "E705")

    # -- Algorithm 3 ---------------------------------------------------------------------
    def _as_planned(self, frame: FrameInstance, flow: _Flow) -> FrameInstance:
        """The frame instance as a step plans it: with the roles the user's answers filled,
        as an equivalent frame's where that reads more of it, a said Beneficiary as the
        Goal, and without the recovered elements its lexical unit has a default for."""
        return self._unrecovered(self._for_whom(
            self._rephrased(self._answered(frame, flow), flow)))

    def _generate(self, frame: FrameInstance, text: str, flow: _Flow, state: frozenset[Atom],
                  depth: int, source: str) -> _Outcome:
        """GeneratePlans: a primitive action, else the Re-FrameNet definition."""
        frame = self._as_planned(frame, flow)
        definition: Definition | None = None

        def failed(failure: PlanFailure, grounded=None) -> _Outcome:
            step = StepResult(text, frame.meta_task, (), source, failure, depth,
                              definition=definition)
            return _Outcome([step], state, failure, grounded or {})

        verb = self._primitive(frame)
        meta: MetaTask | None = None
        if verb is None:
            if not self.config.reframenet:
                return failed(PlanFailure(RFN, Errors.E702.format(
                    text=text, frame=frame.frame, robot=self.robot.name), "E702"))
            if frame.frame not in self.library.by_frame:
                return failed(PlanFailure(RFN, Errors.E703.format(
                    text=text, frame=frame.frame, robot=self.robot.name), "E703"))
            meta = self.library.for_frame(frame.frame).for_lu(frame.lu)
            definition = Definition("meta_task", meta.name, frame.frame, frame.lu,
                                    _file(meta.path), meta.line)
            if meta.unsupported:
                return failed(unsupported_failure(meta))
            elements = used_parameters(meta)  # "that dinner is ready" needs no entity
            if depth == 0:
                elements |= self._default_sources(frame, elements)
            pairs = _locating_pairs(meta)
            missing = self._unspecified(frame, meta) or self._homeless(frame, meta, flow,
                                                                         state)
            if missing:
                # what is said is grounded first: a task standing in for this step then
                # means the same entities by the same words ("lock the door")
                grounded = self._ground(frame, elements, pairs, flow, state,
                                        done=self._done_check(None, meta, frame, state))
                if isinstance(grounded, PlanFailure):
                    return failed(grounded)
                if flow.asks and isinstance(grounded, dict):
                    # no answer would help a goal the robot can never reach ("follow me"
                    # with a robot that cannot follow): that is the failure, not a question
                    blocked = self._stepper(self._active).blocked(meta, grounded, state,
                                                                  frame.meta_task)
                    if blocked is not None:
                        return failed(blocked, grounded)
                if not flow.asks:
                    return failed(PlanFailure(GROUNDING, Errors.E711.format(
                        text=text, role=missing), "E711"),
                        grounded if isinstance(grounded, dict) else None)
                question = grounded if isinstance(grounded, Clarification) else \
                    self._ask_unsaid(frame, missing, flow, state)
                return _Outcome([], state, question=question)
        else:
            definition = Definition("primitive", verb.action, frame.frame, frame.lu,
                                    _file(self.primitives.path) or "primitives.tsv",
                                    verb.line, self.robot.name)
            elements = verb.elements
            pairs = _locating_of(verb)
        grounded = self._ground(frame, elements, pairs, flow, state,
                                None if verb is None else self._parameter_types(verb),
                                self._done_check(verb, meta, frame, state))
        if isinstance(grounded, Clarification):
            return _Outcome([], state, question=grounded)
        if isinstance(grounded, PlanFailure):
            return failed(grounded)
        if meta is not None:
            grounded = {**self._mentioned_too(frame, meta, elements, flow, state), **grounded}
        stepper = self._stepper(self._active)
        tries = self.config.max_candidates
        done = stepper.run_primitive(verb, grounded, state, tries) if verb is not None \
            else stepper.run_meta(meta, grounded, state, tries, frame.meta_task)
        if isinstance(done, PlanFailure):
            out = failed(done, grounded)
            if meta is not None and done.code in _UNREACHED:
                out.meant = _Meaning(None, meta, grounded, frame.meta_task)
            return out
        self._remember(frame, flow, done, grounded)
        step = StepResult(text, meta.name if meta else frame.meta_task, done.actions, source,
                          None, depth, done.bindings, verb.action if verb else None,
                          definition=definition,
                          roles=self._roles(frame, flow, grounded, done))
        return _Outcome([step], done.state, None, grounded)

    def _refused(self, frame: FrameInstance, text: str, element: str) -> bool:
        """Whether the element's filler is of no class the frame's element allows (the
        Theme of Bringing is something holdable, not a person)."""
        allowed = self.taxonomy.allowed(frame.frame, element)
        return bool(allowed) and frame.role(element) is not None and not any(
            self.equivalence.holds(frame, text, element, cls) for cls in allowed)

    def _default_sources(self, frame: FrameInstance, used: frozenset[str]) -> set[str]:
        """The said elements that the default of an unsaid element the definition reads
        is taken from ("pour a glass of water": what is poured from is the water). In the
        user's own instruction they must denote something, or the default would choose
        whatever fits (the milk); a task's step may name what no entity is ("pour the hot
        water into the cup" after "boil water": the full kettle)."""
        said = {e.name for e in frame.elements if not _is_robot(e, frame)}
        defaults = self.defaults.for_frame(frame.frame, frame.meta_task)
        return {d.reads for e, d in defaults.items()
                if e in used and e not in said and d.reads in said}

    def _mentioned_too(self, frame: FrameInstance, meta: MetaTask, used: Iterable[str],
                       flow: _Flow, state: frozenset[Atom]) -> dict[str, Referent]:
        """The entities of elements the definition's conditions do not read, where they
        denote one: the part of the world planned in then has them ("pour the juice into
        a glass" pours the juice, not the nearest thing to pour). One that denotes nothing
        ("the hot water") is left out, as before."""
        out: dict[str, Referent] = {}
        for element in frame.elements:
            if element.name in used or element.name not in meta.parameters \
                    or _is_robot(element, frame):
                continue
            got = self._refer(element, frame, flow, state)
            if isinstance(got, Referent) and got.entities:
                out[element.name] = Referent(got.entities[:1])
        return out

    def _rephrased(self, frame: FrameInstance, flow: _Flow) -> FrameInstance:
        """The instance as an equivalent frame's when it fills an element its own
        definition ignores and a curated equivalence maps that element to one the other
        definition reads, its conditions met: "get me an apple" is Getting, whose
        definition has no Beneficiary to bring it to; as Bringing, "me" is the Goal. Also
        when a filler is of no class its own frame's element allows and the equivalence's
        condition is on that filler: "take Emma to the kitchen" carries no person, it is
        Cotheme, guiding her there."""
        if self._primitive(frame) is not None or frame.frame not in self.library.by_frame:
            return frame
        own = self.library.for_frame(frame.frame).for_lu(frame.lu)
        ignored = {e.name for e in frame.elements
                   if e.name not in own.parameters and not _is_robot(e, frame)}
        text = flow.text(frame)
        refused = {e.name for e in frame.elements
                   if not _is_robot(e, frame) and self._refused(frame, text, e.name)}
        if not ignored and not refused:
            return frame
        for corr in self.frames.of(frame.frame)[1:]:
            if not corr.conditions or corr.frame not in self.library.by_frame:
                continue  # FrameNet's own relations: the parent may mean less
            other = self.library.for_frame(corr.frame)
            mapped = {e.name: corr.element(e.name) for e in frame.elements}
            if refused and _own_unit(frame, text) and {mapped[n] for n in refused} <= {
                    e for f, e, _ in corr.conditions if f == corr.frame}:
                pass  # the conditions say what the refused filler is in the other frame
            elif frame.lu not in other.lexical_units:
                continue  # the verb must evoke the other frame too ("get" brings)
            elif not ignored or not all(mapped[n] in other.for_lu(frame.lu).parameters
                                        for n in ignored):
                continue
            moved = replace(frame, frame=corr.frame,
                            meta_task=f"{frame.lu.rpartition('.')[0]}-{corr.frame}",
                            elements=tuple(replace(e, name=mapped[e.name])
                                           for e in frame.elements))
            if all(self.equivalence.holds(moved, text, element, cls)
                   for _, element, cls in corr.conditions):
                return moved
        return frame

    def _for_whom(self, frame: FrameInstance) -> FrameInstance:
        """The instance with a said Beneficiary its definition ignores as the unsaid Goal
        or Recipient that would otherwise be the speaker: "fetch a pillow for grandpa"
        brings it to grandpa."""
        beneficiary = frame.role("Beneficiary")
        if beneficiary is None or beneficiary.rule == "recovered" \
                or frame.frame not in self.library.by_frame:
            return frame
        own = self.library.for_frame(frame.frame).for_lu(frame.lu)
        if "Beneficiary" in own.parameters:
            return frame
        defaults = self.defaults.for_frame(frame.frame, frame.meta_task)
        role = next((p for p in ("Goal", "Recipient") if p in own.parameters
                     and frame.role(p) is None and p in defaults
                     and defaults[p].default == USER_DEFAULT), None)
        if role is None:
            return frame
        return replace(frame, elements=tuple(replace(e, name=role) if e is beneficiary else e
                                             for e in frame.elements))

    # -- questions -----------------------------------------------------------------------
    def _answered(self, frame: FrameInstance, flow: _Flow) -> FrameInstance:
        """The frame instance with the roles the user's answers filled that its words left
        unsaid."""
        if not flow.asks or not self._answers:
            return frame
        added = tuple(RoleFiller(role, (0, 0), (0, 0), answer.text, None, None, "answer")
                      for (clause, target, role), answer in self._answers.items()
                      if clause == frame.clause and target == frame.target
                      and frame.role(role) is None)
        if not added:
            return frame
        names = {e.name for e in added}
        return replace(frame, elements=(*frame.elements, *added),
                       unspecified=tuple(u for u in frame.unspecified if u not in names))

    def _ask_which(self, frame: FrameInstance, element: RoleFiller, ref: Referent,
                   flow: _Flow, state: frozenset[Atom]) -> Clarification:
        """The question which entity a definite singular means ("Which cup do you
        mean: the red cup on the kitchen table or ...?")."""
        grounder = self._grounder(self._active)
        word = head_word(element, flow.text(frame))
        persons = all("person" in (self._active.entity(e).types) for e in ref.entities)
        noun = "person" if persons and word in PRONOUNS else word
        options = _options(grounder, ref.entities, state)
        return Clarification(AMBIGUOUS, (frame.clause, frame.target, element.name),
                             frame.frame, element.name, element.text, noun,
                             flow.parsed.clauses[frame.clause].text, _which(noun, options),
                             options, state=state)

    def _ask_unsaid(self, frame: FrameInstance, role: str, flow: _Flow,
                    state: frozenset[Atom]) -> Clarification:
        """The question what fills a role the step needs that nothing filled ("Where
        should I put the cup?")."""
        text = flow.text(frame)
        verb = text[frame.target[0]:frame.target[1]].lower() or frame.lu.rpartition(".")[0]
        thing = next((e.text for name in _THING_ROLES for e in frame.elements
                      if e.name == name and e.text), "")
        source = frame.role("Source")
        question, noun = _unsaid_question(role, verb, thing,
                                          without_preposition(source.text) if source else "")
        return Clarification(UNSPECIFIED, (frame.clause, frame.target, role), frame.frame,
                             role, "", noun, flow.parsed.clauses[frame.clause].text,
                             question, state=state)

    # -- provenance of roles -------------------------------------------------------------
    def _roles(self, frame: FrameInstance, flow: _Flow, grounded: dict[str, Referent],
               done: Execution) -> tuple[RoleUse, ...]:
        """How each role of a planned step got its entities."""
        used = dict(done.bindings)
        out = []
        for element in frame.elements:
            if _is_robot(element, frame):
                continue
            entities = used.get(element.name) or (
                grounded[element.name].entities if element.name in grounded else ())
            if not entities:
                continue  # a role the plan does not read
            origin, words, where = self._origin(element, frame, flow)
            out.append(RoleUse(element.name, element.text, tuple(entities), origin, words,
                               where))
        said = {e.name for e in frame.elements}
        defaults = self.defaults.for_frame(frame.frame, frame.meta_task)
        for name, entities in done.extra:
            if name not in said:
                out.append(RoleUse(name, "", entities, DEFAULT if name in defaults else CHOSEN))
        return tuple(out)

    def _origin(self, element: RoleFiller, frame: FrameInstance, flow: _Flow
                ) -> tuple[str, str, str]:
        if flow.asks and (frame.clause, frame.target, element.name) in self._answers:
            return ANSWER, self._answers[(frame.clause, frame.target, element.name)].text, ""
        for origin, kind in ((element.refers_to, PRONOUN), (element.recovered_from, RECOVERED)):
            if origin is not None:
                item = origin.item if origin.item is not None else (frame.item or 0)
                words = flow.parsed.texts[item][origin.span[0]:origin.span[1]]
                if len(flow.parsed.texts) > 1:
                    where = f"step {item + 1} '{flow.parsed.texts[item]}'"
                else:
                    where = f"clause {origin.clause + 1} " \
                            f"'{flow.parsed.clauses[origin.clause].text}'"
                return kind, words, where
        key = binding_key(head_word(element, flow.text(frame)))
        if key in flow.bound:
            return BOUND, key, ""
        return SAID, "", ""

    def _unspecified(self, frame: FrameInstance, meta: MetaTask) -> str | None:
        """An element the definition needs that the parse expected and nothing filled
        (recovery found nothing, or is off), and that has no default."""
        used = used_parameters(meta)
        defaults = self.defaults.for_frame(frame.frame, frame.meta_task)
        filled = {e.name for e in frame.elements}
        # the thing the definition moves or hands over, where the robot must get to, and
        # what it must find or face ("turn left" names no thing to face), are never the
        # planner's to choose; a thing that must only be gone from a place ("wipe the
        # table": no dirt left on it) may stay unsaid
        moved = {lit.args[PLACEMENTS[lit.predicate]][1:]
                 for c in (meta.precondition, meta.postcondition) for lit in c.literals
                 if lit.predicate in PLACEMENTS and lit.positive
                 and lit.args[PLACEMENTS[lit.predicate]].startswith("?")}
        moved |= {lit.args[1][1:] for lit in meta.postcondition.literals
                  if lit.predicate in ("near", "at", "found") and lit.positive
                  and lit.args[1].startswith("?")}
        # nor what a thing is fixed to: "sew the shirt" does not attach it to the bedroom
        moved |= {lit.args[1][1:] for lit in meta.postcondition.literals
                  if lit.predicate == "attached" and lit.positive
                  and lit.args[1].startswith("?")}
        # a default that takes the holder of an unsaid element holds nothing: "clean up"
        # alone asks what to clean, it does not wash the hallway
        applies = {e for e, d in defaults.items() if d.reads is None or d.reads in filled}
        expected = (*frame.unspecified, *sorted(moved))
        return next((e for e in expected if e in used and e not in filled
                     and e not in applies and e not in meta.optional), None)

    def _homeless(self, frame: FrameInstance, meta: MetaTask, flow: _Flow,
                  state: frozenset[Atom]) -> str | None:
        """An unsaid element whose default is where a thing is kept ("put the remote
        back"), when some entity of that thing has no such place (no home; for "back", nor
        a place it was in when the instruction began): then the place must be said, as
        for any other verb."""
        filled = {e.name for e in frame.elements}
        used = used_parameters(meta)
        for element, default in self.defaults.for_frame(frame.frame, frame.meta_task).items():
            thing = frame.role(default.placed) if default.placed else None
            if element in filled or thing is None or element not in used:
                continue
            got = self._refer(thing, frame, flow, state)
            if isinstance(got, Referent) and any(
                    put_to(self._active, default, e) is None for e in got.entities):
                return element
        return None

    def _primitive(self, frame: FrameInstance) -> PrimitiveVerb | None:
        """The robot's action that the frame instance names, if its filled core elements
        are all ones the action reads. A synonym of the action's verb ("put" for "put
        down") names it only when no element the action ignores is expected either."""
        fe = self.lexicon.frames.get(frame.frame)
        for verb in self.primitives.for_frame(frame.frame):
            if self.robot.action(verb.action) is None or not verb.named_by(
                    frame.frame, frame.lu, synonyms=self.config.frame_synonyms):
                continue
            filled = {e.name for e in frame.elements
                      if (fe is None or (fe.element(e.name) and fe.element(e.name).is_core))
                      and not _is_robot(e, frame)}
            if not filled <= verb.elements:
                continue
            own = normalise_lu(frame.lu) in verb.own_units
            if not own and not set(frame.unspecified) <= verb.elements:
                continue
            # the robot ("pick up yourself") is no entity an action's parameter can take
            names = {e.name for e in frame.elements if not _is_robot(e, frame)}
            if all(set(alternatives) & names for _, alternatives in verb.parameters):
                return verb
        return None

    # -- grounding -----------------------------------------------------------------------
    def _parameter_types(self, verb: PrimitiveVerb) -> dict[str, str]:
        """Frame element → the type of the action parameter it fills."""
        types = {p.name: p.type for p in self.robot.action(verb.action).parameters}
        return {e: types.get(param, ANY) for param, names in verb.parameters for e in names}

    def _ground(self, frame: FrameInstance, elements: frozenset[str],
                pairs: list[tuple[str, str]], flow: _Flow, state: frozenset[Atom],
                types: dict[str, str] | None = None,
                done: Callable[[dict[str, Referent]], bool] | None = None
                ) -> dict[str, Referent] | PlanFailure | Clarification:
        """Referents of the frame's elements that the plan reads; locating elements
        ("from the floor") narrow the objects they locate, and each other. A filler must be
        of a class the frame's role allows, or, for a primitive action (``types``), of the
        type of the parameter it fills: the action, not the frame, says what it acts on
        ("wash the toothbrush" washes something that is no container). ``done`` says
        whether the step is done already with given referents: a singular filler means one
        for which it is not, where there are both ("turn on the light": one that is off).
        In the user's own words, a definite singular that several entities still fit is a
        question."""
        roles: dict[str, Referent] = {}
        text = flow.text(frame)
        places = {place for _, place in pairs}
        for element in frame.elements:
            if element.name not in elements:
                continue
            if _is_robot(element, frame):
                # "you" is the robot acting, not an object it acts on ("pick up you")
                allowed = self.taxonomy.allowed(frame.frame, element.name)
                if allowed is not None and "Person" not in allowed:
                    return PlanFailure(GROUNDING, Errors.E704.format(
                        text=text, role=element.name, filler=element.text,
                        reason=f"that is the robot itself, no {' or '.join(allowed)}"), "E704")
                continue
            got = self._refer(element, frame, flow, state)
            if not isinstance(got, GroundingFailure):
                got = self._fitting(got, frame.frame, element.name, element.text, state) \
                    if types is None else self._typed(got, types.get(element.name, ANY))
            if isinstance(got, GroundingFailure) and element.rule == "recovered" and \
                    element.name in places:
                continue  # a place recovered from context that denotes nothing: a guess
            if isinstance(got, GroundingFailure):
                return PlanFailure(GROUNDING, Errors.E704.format(
                    text=text, role=element.name, filler=element.text, reason=got.reason),
                    "E704")
            roles[element.name] = got
        guessed = {e.name for e in frame.elements if e.rule == "recovered"}
        for obj, place in pairs:
            if obj in roles and place in roles:
                narrowed = _located(roles[obj], roles[place], state, self._active.ids) or \
                    self._located_by_class(frame, flow, state, obj, place, types)
                if narrowed is None and (place in guessed or set(
                        roles[obj].entities) & set(roles[place].entities)):
                    # a place recovered from context was a wrong guess; one that is the
                    # object itself ("walk to the couch, find the couch") says nothing
                    del roles[place]
                    continue
                if narrowed is None:
                    filler = frame.role(obj)
                    return PlanFailure(GROUNDING, Errors.E704.format(
                        text=text, role=obj, filler=filler.text if filler else obj,
                        reason=f"none is in or on "
                               f"{without_preposition(frame.role(place).text)!r}"), "E704")
                roles[obj], roles[place] = narrowed
        if done is not None:
            roles = _undone(roles, done)
        if flow.asks:  # the user's own words: a choice they left open is theirs to make
            for element in frame.elements:
                ref = roles.get(element.name)
                if ref is not None and ref.choice and len(ref.entities) > 1:
                    beside = self._beside(element.name, ref, roles, state)
                    if beside is None:
                        return self._ask_which(frame, element, ref, flow, state)
                    roles[element.name] = beside
        return roles

    def _done_check(self, verb: PrimitiveVerb | None, meta: MetaTask | None,
                    frame: FrameInstance, state: frozenset[Atom]
                    ) -> Callable[[dict[str, Referent]], bool]:
        """Whether the step (its primitive's effects, else its definition's postcondition)
        holds in ``state`` already with the given referents."""
        stepper = self._stepper(self._active)
        if verb is not None:
            return lambda roles: stepper.primitive_done(verb, roles, state)
        return lambda roles: stepper.holds_now(meta, roles, state, frame.meta_task)

    def _beside(self, name: str, ref: Referent, roles: dict[str, Referent],
                state: frozenset[Atom]) -> Referent | None:
        """The one candidate place in the room of the things the step moves ("put the dirty
        plate in the sink", the plate in the kitchen: the kitchen sink), else None."""
        if name not in _WHERE:
            return None
        things = {e for other, r in roles.items() if other not in _WHERE for e in r.entities}
        rooms = {self._room(e, state) for e in things}
        if len(rooms) != 1 or None in rooms:
            return None
        kept = [e for e in ref.entities if self._room(e, state) in rooms]
        return Referent((kept[0],), ref.plural) if len(kept) == 1 else None

    def _room(self, entity: str, state: frozenset[Atom]) -> str | None:
        """The room an entity is in (a thing the robot holds: where the robot is)."""
        world = self._active
        if ("grasping", ROBOT, entity) in state:
            entity = next((a[2] for a in state if a[:2] == ("at", ROBOT)), entity)
        for place in (entity, *holders(entity, state)):
            found = world.entity(place)
            if found is not None and "room" in found.types:
                return place
        return None

    def _located_by_class(self, frame: FrameInstance, flow: _Flow, state: frozenset[Atom],
                          obj: str, place: str, types: dict[str, str] | None
                          ) -> tuple[Referent, Referent] | None:
        """The object in the place when an entity named by the bare noun is neither: "take
        the milk from the bag" takes the bought milk from the shopping bag, though the
        world's "milk" is in the fridge and its "bag" in the hallway."""
        wide = {}
        for name in (obj, place):
            element = frame.role(name)
            got = self._refer(element, frame, flow, state, by_id=False) if element else None
            if isinstance(got, Referent):
                got = self._fitting(got, frame.frame, name) if types is None \
                    else self._typed(got, types.get(name, ANY))
            if not isinstance(got, Referent):
                return None
            wide[name] = got
        return _located(wide[obj], wide[place], state, self._active.ids)

    def _typed(self, ref: Referent, kind: str) -> Referent | GroundingFailure:
        """The candidates of the action parameter's type (any entity for ``object``)."""
        if kind == ANY:
            return ref
        static = self._active.static_facts()
        kept = tuple(e for e in ref.entities if (kind, e) in static)
        if not kept:
            return GroundingFailure("", "", f"it is not {kind}")
        # still the speaker's choice ("pick up the cup" of two cups asks which)
        return replace(ref, entities=kept)

    def _fitting(self, ref: Referent, frame: str, element: str, said: str = "",
                 state: frozenset[Atom] | None = None) -> Referent | GroundingFailure:
        """The candidates whose classes may fill the element (the taxonomy's roles: the
        Theme of Bringing is something holdable, not "me"); for a place said as beside a
        thing that is none ("next to the tv"), what holds that thing, as for the speaker
        that "here" is where no person fits ("put the cup here": where the speaker is)."""
        allowed = self.taxonomy.allowed(frame, element)
        if not allowed:
            return ref
        grounder = self._grounder(self._active)
        kept = tuple(e for e in ref.entities
                     if self.taxonomy.fits(grounder.classes(e), allowed))
        if not kept and state is not None and (_BESIDE.match(said.lower())
                                               or said.lower() == "here"):
            near = (next((h for h in holders(e, state)
                          if self.taxonomy.fits(grounder.classes(h), allowed)), None)
                    for e in ref.entities)
            kept = tuple(dict.fromkeys(h for h in near if h is not None))
        if not kept:
            return GroundingFailure(element, "", f"it is no {' or '.join(allowed)}")
        return replace(ref, entities=kept)

    def _refer(self, element: RoleFiller, frame: FrameInstance, flow: _Flow,
               state: frozenset[Atom], by_id: bool = True) -> Referent | GroundingFailure:
        if flow.asks:
            answer = self._answers.get((frame.clause, frame.target, element.name))
            if answer is not None:
                return Referent(answer.entities, len(answer.entities) > 1)
        for origin in (element.refers_to, element.recovered_from):
            known = flow.recall(origin, frame.item)
            if known is not None:
                return Referent(*known)
        text = flow.text(frame)
        word = head_word(element, text)
        if element.refers_to is None and word in PRONOUNS and binding_key(word) in flow.bound:
            return Referent(flow.bound[binding_key(word)])
        phrase = element.text + _continuation(element, frame, flow)
        grounder = self._grounder(self._active)
        got = grounder.refer(element.name, phrase, word, element.synset, state, flow.bound,
                             by_id=by_id)
        if flow.asks and element.refers_to is None and word in _THIRD_PERSONS \
                and isinstance(got, Referent):
            # the speaker's own words: "tell her dinner is ready", with no one mentioned
            # before, is not about the speaker (who says "me") but someone else, asked
            # about where several fit; in a task's steps "them" is whom the task helps
            others = tuple(e for e in got.entities if e != self._active.user)
            if others:
                got = Referent(others, got.plural, len(others) > 1 and not got.plural)
        return _mentioned(_salient(got, flow), phrase, word, flow, grounder, state)

    def _note_context(self, frames: Sequence[FrameInstance], flow: _Flow,
                      state: frozenset[Atom]) -> None:
        """Remember what the clauses that are no steps mention ("I dropped my pen, can
        you get it": the pen), for the pronouns of the steps."""
        for frame in frames:
            for element in frame.elements:
                if _is_robot(element, frame) or element.text.lower() in ("i", "we", "me"):
                    continue
                got = self._refer(element, frame, flow, state)
                if isinstance(got, GroundingFailure):
                    # what the speaker says of it may be wrong ("I left my keys in the
                    # kitchen"); the thing is the noun's
                    said = split_phrase(element.text, head_word(element, flow.text(frame)))
                    got = self._grounder(self._active).refer(
                        element.name, " ".join(("the", *said.modifiers, said.head)),
                        said.head, element.synset, state, flow.bound)
                if isinstance(got, Referent) and got.entities:
                    item = element.item if element.item is not None else frame.item
                    flow.memory.append((item, element.span, got.meant, got.plural))

    def _remember(self, frame: FrameInstance, flow: _Flow, done: Execution,
                  grounded: dict[str, Referent]) -> None:
        used = dict(done.bindings)
        for element in frame.elements:
            entities = used.get(element.name)
            if entities is None and element.name in grounded:
                entities = grounded[element.name].entities[:1]
            if entities:
                plural = element.name in grounded and grounded[element.name].plural
                # a recovered element's span is in the item it was recovered from
                item = element.item if element.item is not None else frame.item
                flow.memory.append((item, element.span, tuple(entities), plural))

    def _grounder(self, world: World) -> Grounder:
        return _per_world(self._grounders, world,
                          lambda: Grounder(world, self.taxonomy, self.hypernyms))

    def _stepper(self, world: World) -> StepPlanner:
        stepper = _per_world(self._steppers, world, lambda: StepPlanner(
            world, self.robot, self.library, self.defaults, horizon=self.config.horizon,
            timeout=self.config.timeout, solved=self._solved))
        stepper.deadline = self._started + self.config.limit
        return stepper


# -- helpers -------------------------------------------------------------------------------

def _acts_on(out: _Outcome, literal: Literal) -> bool:
    """Whether an outcome's actions take each entity of the literal, a thing that holds it
    at the end (taking out the trash bag takes out the trash in it) or a thing in it
    (cleaning the bathroom's sink and toilet cleans the bathroom), or leave the robot
    holding it."""
    acted = {x for step in out.steps for a in step.actions for x in a.args}
    acted |= {a[2] for a in out.state if a[0] == "grasping" and a[1] == ROBOT}
    within = {h for x in acted for h in holders(x, out.state)}
    return all(x in acted or x in within or acted.intersection(holders(x, out.state))
               for x in literal.args if x != ROBOT)


def _nouns_said(frames: Sequence[FrameInstance], flow: _Flow):
    """(frame, element, phrase) for each element the user's words fill with a thing of
    the world: neither the robot itself nor one recovered from context."""
    for frame in frames:
        text = flow.text(frame)
        for element in frame.elements:
            if not (_is_robot(element, frame) or element.rule == "recovered"):
                yield frame, element, split_phrase(element.text, head_word(element, text))


def _salient(got: Referent | GroundingFailure, flow: _Flow) -> Referent | GroundingFailure:
    """A definite singular several entities fit (a choice) means the one of them the flow
    mentioned last ("pour the water into the hot water bottle, close the bottle")."""
    if isinstance(got, GroundingFailure) or not got.choice:
        return got
    fits = set(got.entities)
    for _, _, entities, plural in reversed(flow.memory):
        mentioned = [e for e in entities if e in fits]
        if len(mentioned) == 1 and not plural:
            return Referent((mentioned[0],), False)
    return got


def _mentioned(got: Referent | GroundingFailure, phrase: str, word: str, flow: _Flow,
               grounder: Grounder, state: frozenset[Atom]) -> Referent | GroundingFailure:
    """A bare definite noun ("the bag", or a step's "sink" with no article) after the flow
    mentioned one entity it fits means
    that entity ("take out the trash bag, carry the bag to the garage"), not another the
    noun names by itself (the hallway's bag); else, of the entities it may mean, those in
    the room the flow mentioned last ("clean the bathroom", step "clean the sink")."""
    if isinstance(got, GroundingFailure):
        return got
    said = split_phrase(phrase, word)
    bare = not (said.definite or said.indefinite or said.universal)  # a step's "sink"
    if not (said.definite or bare) or said.modifiers or said.relations:
        return got
    rooms: list[str] = []
    for _, _, entities, plural in reversed(flow.memory):
        if plural:
            continue
        fits = [e for e in entities if grounder.called(e, said.head)]
        if len(fits) == 1 and not (got.plural or said.plural):
            return got if got.entities == fits else Referent((fits[0],), False)
        rooms += [e for e in entities if grounder.is_room(e)]
    for room in rooms[:1]:
        inside = tuple(e for e in got.entities if room in holders(e, state))
        if inside and inside != got.entities:
            return Referent(inside, got.plural and len(inside) > 1)
    return got


def _first_person(desire: str) -> str:
    """A stored desire ("have a headache") as the user would say it ("I have a headache")."""
    return desire if normalize(desire).startswith(("i ", "you ", "we ", "my ")) \
        else f"I {desire}"


def _parse_failure(text: str) -> PlanFailure:
    return PlanFailure(PARSE, Errors.E701.format(text=text), "E701")


def _best(outcomes: list[_Outcome]) -> _Outcome:
    """The failed attempt that got furthest (the first of equals)."""
    return max(outcomes, key=lambda o: o.progress)


def _where(source: str, line: int | None) -> str:
    name = _file(source)
    return f"{name}:{line}" if line else name


@lru_cache(maxsize=1024)
def _file(source: str) -> str:
    """A knowledge source's file name ("shipped:.../paper_tasks.tsv" → paper_tasks.tsv);
    remembered, as every step of every decomposition tried names its source."""
    if not source:
        return ""
    return Path(source.partition(":")[2] if ":" in source else source).name or source


def _under(link: Provenance, steps: list[StepResult]) -> list[StepResult]:
    """The steps with ``link`` above the knowledge they came from."""
    return [replace(s, via=(link, *s.via)) for s in steps]


def _standing_in(via: tuple[Provenance, ...], text: str, match: str
                 ) -> tuple[Provenance, ...]:
    """The chain whose first task was found as standing in for the step ``text``."""
    if not via or via[0].stands_for:
        return via
    return (replace(via[0], stands_for=text, match=match), *via[1:])


#: Roles whose filler is the thing a step is about ("put *the cup*": where?).
_THING_ROLES = ("Theme", "Entity", "Item", "Patient", "Food", "Container", "Device", "Old")
#: Questions for unsaid roles, by frame element: (question, what an answer names).
_WHERE = frozenset({"Goal", "Destination", "Place", "Location", "Area", "Ground",
                    "Container_portal", "Path"})
_WHO = frozenset({"Recipient", "Addressee", "Interlocutor", "Person", "Beneficiary",
                  "Experiencer", "Victim", "Patient", "Cotheme"})
#: Roles an answer names as what the action is done with ("replace the bag with what?").
_WITH = frozenset({"New", "Instrument", "Means", "Tool", "Substance", "Fastener"})


def _unsaid_question(role: str, verb: str, thing: str, source: str = ""
                     ) -> tuple[str, str]:
    """The question for an unsaid role: "Where should I put the cup?"; with nothing to
    move but a place to move from, where to go from it ("leave the kitchen")."""
    if role in _WHERE and not thing and source:
        return f"Where should I go from {source}?", "place"
    thing = f" {thing}" if thing else ""
    if role in _WHERE:
        return f"Where should I {verb}{thing}?", "place"
    if role == "Source":
        return f"Where should I {verb}{thing} from?", "place"
    if role in _WHO:
        to = " to" if role in ("Recipient", "Beneficiary") else ""
        return f"Who should I {verb}{thing}{to}?", "person"
    if role in _THING_ROLES or role in ("Theme", "Phenomenon", "Sought_entity"):
        return f"What should I {verb}?", "thing"
    if role in _WITH:
        return f"What should I {verb}{thing} with?", "thing"
    return f"What is the {role.replace('_', ' ').lower()} of '{verb}{thing}'?", "thing"


def _options(grounder: Grounder, entities: Sequence[str], state: frozenset[Atom]
             ) -> tuple[Option, ...]:
    """The entities as options, each described so that the descriptions differ: by
    colour, class and place, then with their states, then with their ids."""
    described = [grounder.describe(e, state) for e in entities]
    if len(set(described)) < len(described):
        described = [grounder.describe(e, state, states=True) for e in entities]
    return tuple(Option(e, d if described.count(d) == 1 else f"{d} ({e})")
                 for e, d in zip(entities, described, strict=True))


def _which(noun: str, options: Sequence[Option]) -> str:
    """The question which of the options is meant."""
    texts = [o.description for o in options]
    listed = texts[0] if len(texts) == 1 else f"{', '.join(texts[:-1])} or {texts[-1]}"
    return f"Which {noun} do you mean: {listed}?"


def _noun(text: str) -> str:
    """The head noun of an answer ("in the sink" → sink), for the question it raises."""
    return split_phrase(text).head or "one"


#: Worlds whose grounder and step planner are kept: a service is sent a new world with
#: each request that posts one, and must not keep them all.
WORLDS_KEPT = 8


def _per_world(cache: dict, world: World, build):
    """The cached object of ``world``, built on first use; the least recently used world's
    goes when more than WORLDS_KEPT are cached. Keys are ids: each object holds its world,
    so an id is not reused while it is a key."""
    key = id(world)
    if key in cache:
        cache[key] = cache.pop(key)
    else:
        cache[key] = build()
        while len(cache) > WORLDS_KEPT:
            del cache[next(iter(cache))]
    return cache[key]


def _is_robot(element: RoleFiller, frame: FrameInstance) -> bool:
    return element.text.lower().strip() in _ROBOT_WORDS


def _continuation(element: RoleFiller, frame: FrameInstance, flow: _Flow) -> str:
    """A relation phrase that follows the filler in its clause and fills no role ("the
    apple *on the shelf*"), which then describes the filler."""
    if element.recovered_from is not None or element.refers_to is not None:
        return ""
    if element.item != frame.item:
        return ""
    clause = flow.parsed.clauses[frame.clause]
    end = element.span[1]
    if head_word(element, flow.text(frame)) in EVERY_THING:
        # "put everything from the table in the sink": every thing of the place it leaves
        source = next((e for e in frame.elements if e.span[0] >= end and e.item == element.item
                       and e.text.lower().startswith(("from ", "off "))), None)
        if source is not None:
            return f" {source.text}"
    starts = [e.span[0] for e in frame.elements if e.span[0] >= end and e.item == element.item]
    stop = min([clause.span[1], *starts])
    rest = flow.text(frame)[end:stop]
    words = rest.split()
    if words and words[0].lower() in ("on", "in", "inside", "at", "near", "beside", "by",
                                      "next", "under", "behind", "wearing", "with"):
        return rest.rstrip(" ,.;")
    return ""


def _variants(desire: str) -> list[str]:
    """A desire's text, and without its subject ("I am thirsty": "thirsty"); each also
    without a "here" it ends with ("it is too dark in here": "it is too dark")."""
    out = [desire]
    here = _HERE.search(desire)
    if here is not None and here.start() > 0:
        out.append(desire[:here.start()])
    return [v for text in out for v in (text, *(text[len(p):] for p in _SUBJECTS
                                                 if text.lower().strip().startswith(p)))]


def _place_said(desire: str) -> re.Match | None:
    """The place a desire ends with, when it is not where the speaker is ("it is dark in
    the bathroom": "in the bathroom"; "in here" names no other place)."""
    return None if _HERE.search(desire) else _IN_PLACE.search(desire)


#: A place said at a desire's end: "in the bathroom", "in my room".
_IN_PLACE = re.compile(r"\s+((?:in|on|at) (?:the|my|our|this) [a-z][a-z ]*?)\s*[.!]?$",
                       re.IGNORECASE)
#: A desire that complains of a thing's state: "the cup is dirty", "my glass is empty".
_COMPLAINT = re.compile(r"(?P<thing>(?:the|my|our|this|that|these|those) [a-z][a-z' ]*?) "
                        r"(?:is|are|looks|seems|feels|got) (?:too |so |very |a bit |really )?"
                        r"(?P<state>[a-z]+)$")
#: Pronouns for a person other than the speaker and the robot.
_THIRD_PERSONS = frozenset({"him", "her", "he", "she", "them", "they"})
#: Where the speaker is, said at a desire's end: it names no other place.
_HERE = re.compile(r"\s+(in here|here|in this room|around here|in the room)\s*[.!]?$",
                   re.IGNORECASE)
#: Frames of wanting: the element that names what is wanted, and who wants it.
_WANTING = {"Desiring": ("Focal_participant", "Experiencer"),
            "Needing": ("Requirement", "Cognizer")}
#: "where is the remote", "where are my keys", "where's the cat".
_WHERE_IS = re.compile(r"where(?: (?P<verb>is|are)|'s) (?P<thing>[a-z][a-z' ]*?) ?\??$")
_IS_THERE = re.compile(r"(?:is|are) there (?:any |some )?(?P<thing>[a-z][a-z' ]*?) ?\??$")
#: A place said as beside a thing: "next to the tv", "by the door".
_BESIDE = re.compile(r"(next to|beside|by|near|close to) ")
#: A request for a thing: "can I have a glass of juice", "could we please have ...".
_ASKING_FOR = re.compile(r"(can|could|may) (i|we) (please )?have ")
#: Who wants, when it is the speaker (or the speaker's household: "we need some milk").
_SPEAKER = frozenset({"i", "me", "we", "us"})


def _wanted_thing(parsed: ParsedInstruction) -> tuple[str, str] | None:
    """(the thing a desire wants, who wants it: "me" for the speaker) when it is a thing (a
    noun WordNet knows), not an event ("I want to sleep"): "I want a coke", "the plant
    needs water"."""
    if not parsed.frames:
        return None
    first = parsed.frames[0]
    wanting = _WANTING
    if _ASKING_FOR.match(normalize(parsed.texts[0])):
        wanting = {**_WANTING, "Possession": ("Possession", "Owner")}  # "can I have X"
    thing, experiencer = wanting.get(first.frame, ("", ""))
    element = first.role(thing)
    if element is None or element.synset is None or not element.text.strip() \
            or normalize(element.text).startswith("to "):
        return None  # "I need to wake up early": an event (WordNet's "wake" is an island)
    who = first.role(experiencer)
    if who is None or who.rule == "recovered" or normalize(who.text) in _SPEAKER:
        return element.text, "me"
    return element.text, who.text


def _carried_on(frames: list[FrameInstance]) -> list[FrameInstance]:
    """The steps with a thing fetched for no one said taken only, when a later step of the
    instruction puts or hands it on by a pronoun ("fetch my slippers and put them by the
    bed": not brought to the speaker on the way)."""
    out = []
    for f in frames:
        theme = f.role("Theme")
        if f.frame in _FETCHING and theme is not None and not any(
                f.role(r) is not None for r in ("Goal", "Recipient", "Beneficiary")) \
                and any(g.target[0] > f.target[0] and g.frame in _PASSING_ON and any(
                    e.name == "Theme" and e.refers_to is not None
                    and e.refers_to.span[0] < theme.span[1]
                    and theme.span[0] < e.refers_to.span[1]
                    and e.refers_to.item == f.item for e in g.elements) for g in frames):
            f = replace(f, frame="Taking", meta_task="take-Taking", lu="take.v",
                        elements=tuple(e for e in f.elements if e.name in ("Theme", "Source")
                                       or e.rule == "robot"))
        out.append(f)
    return out


_FETCHING = frozenset({"Bringing", "Getting"})
_PASSING_ON = frozenset({"Placing", "Giving", "Bringing", "Cause_motion", "Delivery"})


def _opens_request(text: str, start: int) -> bool:
    """Whether a verb at ``start`` begins a request of its own beside a stated need: first
    in the text ("bring me a blanket, I'm cold"), or after a comma or a full stop, "and",
    "so", "please" ("I'm cold, bring me a blanket"; not "I want to read a book")."""
    before = text[:start].rstrip().lower()
    return before in ("", "please") or before.endswith((",", ";", ".", "!", " and", " so",
                                                         " please"))


def _acted(frames: Sequence[FrameInstance], text: str | None = None
           ) -> list[FrameInstance]:
    """The frame instances to plan as steps, in the order to do them: not one evoked inside
    another's element, which says what that element is ("bring me something to eat": no
    eating to plan), unless it says a step to do first ("after you open the drawer"), nor a
    bare "go" or "come" joined by "and" to the next verb of its text ("go and get the
    newspaper": the going is the getting's), nor, beside others, one the speaker is the
    subject of."""
    def bare_motion(f: FrameInstance) -> bool:
        return (text is not None and f.frame in _MOTION and not f.elements
                and text[f.target[1]:].lstrip().lower().startswith("and ")
                and any(g.item == f.item and g.target[0] > f.target[0] for g in frames))

    def enclosing(f: FrameInstance) -> tuple[FrameInstance, RoleFiller] | None:
        return next(((g, e) for g in frames if g is not f and g.item == f.item
                     for e in g.elements if e.rule != "recovered"
                     and e.span[0] <= f.target[0] and f.target[1] <= e.span[1]), None)

    kept: list[FrameInstance] = []
    for f in frames:
        if bare_motion(f):
            continue
        around = enclosing(f)
        # "after you open the drawer" is a step, done first; "before you leave" says when,
        # and "once you find it" has a pronoun for the later step's thing
        if around is not None and not (_said_first(around[1]) and not any(
                e.text.lower() in PRONOUNS for e in f.elements)):
            continue
        kept.append(f)
    # "put the book on the desk after you open the drawer": the drawer is opened first
    for f in list(kept):
        around = enclosing(f)
        if around is not None and around[0] in kept:
            kept.remove(f)
            kept.insert(kept.index(around[0]), f)
    # what the speaker did or does is what the request is about, not a step of the robot
    # ("I dropped my pen, can you get it"; "I will cook, you set the table")
    theirs = [f for f in kept if not _of_speaker(f)]
    kept = theirs if theirs else kept
    # what the instruction says not to do is no step ("don't open the fridge")
    return [f for f in kept if not f.negated]


def _said_first(element: RoleFiller) -> bool:
    """Whether an element says a step to do before its frame's ("after you open the
    drawer"), not what a role is ("something to eat") or when ("before you leave")."""
    words = element.text.split(None, 1)
    return bool(words) and words[0].lower() in ("after", "once")


def _of_speaker(frame: FrameInstance) -> bool:
    """Whether the frame instance's subject is the speaker ("I", "we")."""
    return any("nsubj" in (e.rule or "") and e.text.lower() in ("i", "we")
               for e in frame.elements)


_MOTION = frozenset({"Motion", "Self_motion", "Arriving"})


def _locating_of(verb: PrimitiveVerb) -> list[tuple[str, str]]:
    """(object, place) element pairs of a primitive: its first parameter's elements, each
    with the elements that say where it is (standup has no parameter: none)."""
    first = verb.parameters[0][1] if verb.parameters else ()
    return [(o, loc) for o in first for loc in verb.locating]


def _locating_pairs(meta: MetaTask) -> list[tuple[str, str]]:
    """(object, place) parameter pairs where the definition says the place holds the object
    now: ``(not (in ?Theme ?Source))`` after, or ``(in ?Theme ?Source)`` before; and a
    Theme's Source, FrameNet's place the Theme starts from ("fetch my glasses from the
    nightstand": the glasses there, not a glass in the cupboard)."""
    pairs = []
    for cond, positive in ((meta.postcondition, False), (meta.precondition, True)):
        for lit in cond.literals:
            if lit.predicate in ("in", "on") and lit.positive == positive \
                    and all(a.startswith("?") for a in lit.args):
                pair = (lit.args[0][1:], lit.args[1][1:])
                if pair not in pairs:
                    pairs.append(pair)
    if {"Theme", "Source"} <= set(meta.parameters) and ("Theme", "Source") not in pairs:
        pairs.append(("Theme", "Source"))
    return pairs


def _own_unit(frame: FrameInstance, text: str) -> bool:
    """Whether the frame's lexical unit is its target word's own, not a related word's
    ("welcome the guests" may be read as Bringing by get.v: no verb of bringing was said)."""
    said = text[frame.target[0]:frame.target[1]].lower().split()
    unit = frame.lu.rpartition(".")[0].lower().split()
    return bool(said) and bool(unit) and said[0] == unit[0]


#: Most candidates of one filler checked for being done already (each check derives a state).
_UNDONE_MAX = 32


def _undone(roles: dict[str, Referent], done: Callable[[dict[str, Referent]], bool]
            ) -> dict[str, Referent]:
    """The roles with each singular filler's candidates for which the step is done already
    left out, where some remain: a request asks for a change ("turn on the light" means a
    light that is off, "open the drawer" a closed one), and the local planner would
    otherwise pick the candidate already done, with an empty plan."""
    out = dict(roles)
    for name, ref in roles.items():
        if ref.plural or not 1 < len(ref.entities) <= _UNDONE_MAX:
            continue
        kept = tuple(e for e in ref.entities
                     if not done({**out, name: replace(ref, entities=(e,), choice=False)}))
        if kept and len(kept) < len(ref.entities):
            out[name] = replace(ref, entities=kept)
    return out

def _located(objects: Referent, places: Referent, state: frozenset[Atom], ids: Iterable[str]
             ) -> tuple[Referent, Referent] | None:
    """Objects narrowed to those in or on one of the places (or their parts: the pen in
    the desk_drawer is "from the desk"), and places to those holding one of them (the
    drawer); None when no object is in any of the places."""
    where = with_parts(ids, places.entities, state)
    kept = [o for o in objects.entities if where & set(holders(o, state))]
    if not kept:
        return None
    holding = {h for o in kept for h in holders(o, state)}
    held_in = [p for p in places.entities if p in holding] or \
        [p for p in sorted(where) if p in holding]
    return (replace(objects, entities=tuple(kept)), replace(places, entities=tuple(held_in)))


def _without_recovery(parsed: ParsedInstruction) -> ParsedInstruction:
    """The parse without the roles recovered from context (the SMR_0 round): they are
    unspecified again."""
    frames = tuple(replace(
        f, elements=tuple(e for e in f.elements if e.rule != "recovered"),
        unspecified=(*f.unspecified, *(e.name for e in f.elements if e.rule == "recovered")))
        for f in parsed.frames)
    return replace(parsed, frames=frames)

