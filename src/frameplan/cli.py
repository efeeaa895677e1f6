"""The ``frameplan`` command line: argument parsing and printing only; the work is in api."""

from __future__ import annotations

import argparse
import logging
import sys
import time
from collections.abc import Sequence

from frameplan import __version__, api
from frameplan.errors import FrameplanError
from frameplan.knowledge.importers import IMPORTERS, import_directory, import_file
from frameplan.knowledge.importers.omics import TABLES
from frameplan.knowledge.resources import CORPORA, install, knowledge_dir

log = logging.getLogger("frameplan")

DEMO_SENTENCE = "Go to the kitchen, take the coke and bring it to me."


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="frameplan",
        description="Understand a service robot's instructions with FrameNet and open knowledge.")
    p.add_argument("--version", action="version", version=f"frameplan {__version__}")
    p.add_argument("--data", metavar="DIR",
                   help="NLTK data directory holding FrameNet 1.7 and WordNet (else "
                        "FRAMEPLAN_DATA, NLTK_DATA, NLTK's paths, ../shared/data/nltk_data)")
    p.add_argument("--db", metavar="PATH",
                   help="knowledge store file (else FRAMEPLAN_DB, else the user data dir)")
    p.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    data = sub.add_parser("data", help="find, check and install FrameNet and WordNet")
    dsub = data.add_subparsers(dest="action", required=True, metavar="ACTION")
    dsub.add_parser("check", help="report what was found, with versions and counts")
    inst = dsub.add_parser("install", help="download the corpora with nltk.downloader")
    inst.add_argument("--dir", help="download directory (default: NLTK's)")
    inst.add_argument("corpus", nargs="*", metavar="CORPUS",
                      help=f"which corpora: {', '.join(CORPORA)} (default: all)")

    kb = sub.add_parser("kb", help="the knowledge store of tasks, steps and help entries")
    ksub = kb.add_subparsers(dest="action", required=True, metavar="ACTION")
    imp = ksub.add_parser("import", help="import knowledge files of one format")
    imp.add_argument("--format", required=True, metavar="FORMAT",
                     help=f"one of: {', '.join(IMPORTERS)}")
    imp.add_argument("--table", metavar="TABLE",
                     help=f"for --format omics: {' or '.join(TABLES)} (default tasks)")
    imp.add_argument("files", nargs="+", metavar="FILE")
    imp_dir = ksub.add_parser("import-dir",
                              help="import the known open-knowledge files of a directory")
    imp_dir.add_argument("directory", nargs="?", metavar="DIR",
                         help="default: FRAMEPLAN_KNOWLEDGE or ../shared/data/knowledge")
    ksub.add_parser("stats", help="counts per source")
    ksub.add_parser("index", help="parse the store's task titles, steps, desires and help "
                                  "tasks once, into its parse index")
    show = ksub.add_parser("show", help="a task's decompositions and help entries")
    show.add_argument("task", nargs="+", help="task or desire text")

    frames = sub.add_parser("frames", help="identify targets and frames (JSONL in and out)")
    frames.add_argument("input", metavar="IN.jsonl",
                        help='lines {"id", "text"[, "target": [start, end]]}; - for stdin')
    frames.add_argument("-o", "--output", metavar="OUT.jsonl", help="- or omitted: stdout")
    frames.add_argument("--model", metavar="PATH", help="frame model (default: shipped)")

    parse = sub.add_parser("parse", help="frames with their roles, recovered from context "
                           "(one text, or JSONL in; JSONL out)")
    parse.add_argument("input", metavar="TEXT|IN.jsonl",
                       help='one instruction, or a file of lines {"id", "text"} or {"id", '
                            '"flow": [text, ...]}; - for stdin')
    parse.add_argument("-o", "--output", metavar="OUT.jsonl", help="- or omitted: stdout")
    parse.add_argument("--model", metavar="PATH", help="frame model (default: shipped)")

    train = sub.add_parser("train", help="train a model")
    tsub = train.add_subparsers(dest="action", required=True, metavar="MODEL")
    tf = tsub.add_parser("frames", help="the frame identifier (FrameNet 1.7 + in-domain)")
    tf.add_argument("-o", "--output", metavar="PATH",
                    help="model file (default: the user data dir, models/frameid.npz)")
    tf.add_argument("--splits", metavar="DIR", help="FrameNet dev/test split directory")
    tf.add_argument("--in-domain", metavar="JSONL", help="in-domain training sentences "
                    "(default: the shipped corpus's train.jsonl)")
    tf.add_argument("--max-iter", type=int, default=None)
    tf.add_argument("--l2", type=float, default=None)
    tf.add_argument("--in-domain-weight", type=float, default=None)
    tf.add_argument("--processes", type=int, default=None)

    ev = sub.add_parser("eval", help="evaluate against held-out data")
    esub = ev.add_subparsers(dest="action", required=True, metavar="WHAT")
    ef = esub.add_parser("frames", help="frame identification on FrameNet 1.7 and in-domain")
    ef.add_argument("--split", choices=["dev", "test"], default="dev")
    ef.add_argument("--model", metavar="PATH")
    ef.add_argument("--splits", metavar="DIR")
    ef.add_argument("--json", metavar="PATH", help="write all results as JSON")
    ef.add_argument("--png", metavar="PATH", help="plot accuracy by LU training frequency")
    ef.add_argument("--markdown", metavar="PATH",
                    help="update this split's section of a Markdown file (docs/results.md)")

    er = esub.add_parser("roles", help="roles, recovery and pronouns on frameplan's corpora")
    er.add_argument("--model", metavar="PATH")
    er.add_argument("--json", metavar="PATH", help="write all results as JSON")
    er.add_argument("--framenet-split", choices=("test", "dev", "none"), default="test",
                    help="FrameNet 1.7 split for frame-element P/R/F1 with gold frames "
                         "(default test; none to skip)")

    for name, what in (("tasks", "Test 1: tasks planned from their steps in the rounds AM, "
                                 "FN, SMR_0, SMR_1 (VirtualHome, ConceptNet)"),
                       ("desires", "Test 2: desires met through help tasks in the four rounds "
                                   "(household ConceptNet subset, curated desires)")):
        e = esub.add_parser(name, help=what)
        e.add_argument("--set", action="append", dest="sets", metavar="SET",
                       help="virtualhome, conceptnet (tasks); conceptnet, curated (desires); "
                            "repeatable (default: all)")
        e.add_argument("--round", action="append", dest="rounds", metavar="ROUND",
                       help="AM, FN, SMR_0, SMR_1; repeatable (default: all four)")
        e.add_argument("--split", choices=["dev", "test", "all"], default="all")
        e.add_argument("--limit", type=int, metavar="N", help="first N items of each set")
        e.add_argument("--knowledge", metavar="DIR",
                       help="open knowledge directory (default: FRAMEPLAN_KNOWLEDGE or "
                            "../shared/data/knowledge)")
        e.add_argument("--json", metavar="PATH", help="write all results and outcomes as JSON")
        e.add_argument("--markdown", metavar="PATH",
                       help="update the test split's section of a Markdown file "
                            "(docs/results.md)")
        if name == "tasks":
            e.add_argument("--wording", choices=["as-written", "articles"],
                           default="as-written",
                           help="VirtualHome steps as the language-planner file writes them "
                                "(default) or re-rendered from the script with articles")
            e.add_argument("--png", metavar="PATH",
                           help="plot planned tasks against Re-FrameNet frames added")

    sub.add_parser("demo", help="the paper's case studies: plans for 'clean up toys' and "
                                "'I have a headache' on shipped worlds")
    _add_planning_commands(sub)
    sv = sub.add_parser("serve", help="the HTTP service (FastAPI): /v1/parse, /v1/plan, "
                                      "/v1/health, /openapi.json")
    sv.add_argument("--host", default="127.0.0.1",
                    help="address to bind (default 127.0.0.1: this machine only)")
    sv.add_argument("--port", type=int, default=8080, help="port (default 8080)")
    sv.add_argument("--no-planning", action="store_true",
                    help="serve /v1/parse only (no planner is loaded)")
    return p


def cmd_serve(args) -> int:
    from frameplan.server import serve

    if not 0 < args.port < 65536:
        raise api.FrameplanInputError(f"--port must be 1-65535, not {args.port}")
    serve(args.host, args.port, planning=not args.no_planning,
          ready=lambda: print(f"frameplan serving on http://{args.host}:{args.port} "
                              f"(Ctrl-C stops)", file=sys.stderr))
    return 0


def _print_import(report) -> None:
    c = report.counts
    state = "unchanged (already imported)" if report.unchanged else (
        "replaced earlier import" if report.replaced else "imported")
    parts = [f"{c.get('tasks', 0):,} tasks ({c.get('titles', 0):,} titles, "
             f"{c.get('steps', 0):,} steps)", f"{c.get('help', 0):,} help entries"]
    rel = [f"{k.split(':', 1)[1]} {v:,}" for k, v in c.items() if k.startswith("help:")]
    if rel:
        parts[-1] += f" [{', '.join(rel)}]"
    if not report.unchanged:
        parts.append(f"{report.read:,} records read, {report.duplicates:,} duplicates skipped")
    print(f"{report.format:<17} {state}: {'; '.join(parts)} in {report.seconds:.2f} s")
    print(f"{'':<17} {report.path}")


def cmd_data_check(args) -> int:
    report = api.check_data(args.data)
    fn, wn, model = report.framenet, report.wordnet, report.spacy
    if fn is not None:
        how = "built the lexicon cache" if fn.info.built else "loaded the lexicon cache"
        print(f"FrameNet {fn.version}: {fn.frames:,} frames, {fn.lexical_units:,} lexical units "
              f"({fn.verb_units:,} verbs), {fn.relations:,} frame relations")
        print(f"  from  {fn.info.location.path}  [{fn.info.location.origin}]")
        print(f"  cache {fn.info.cache_path}  ({how} in {fn.seconds:.2f} s)")
    if wn is not None:
        by_pos = ", ".join(f"{pos} {n:,}" for pos, n in sorted(wn.stats.synsets.items()))
        print(f"WordNet {wn.stats.version}: {wn.stats.total:,} synsets ({by_pos})")
        print(f"  from  {wn.path}  [{wn.origin}]")
    if model is not None:
        print(f"spaCy {model.spacy_version}: model {model.package} {model.version} "
              f"({', '.join(model.pipes)})")
    from frameplan.nlp.frame_id import shipped_model_path

    frame_model = shipped_model_path()
    if frame_model.is_file():
        print(f"frame identifier: {frame_model} ({frame_model.stat().st_size / 1e6:.1f} MB)")
    for problem in report.problems:
        print(f"MISSING: {problem}", file=sys.stderr)
    return 0 if report.ok else 1


def cmd_data_install(args) -> int:
    unknown = [key for key in args.corpus if key not in CORPORA]
    if unknown:
        print(f"frameplan: error: unknown corpus {', '.join(unknown)}; known: "
              f"{', '.join(CORPORA)}", file=sys.stderr)
        return 2
    for key in args.corpus or list(CORPORA):
        path = install(CORPORA[key], args.dir)
        print(f"installed {CORPORA[key].title} into {path}")
    return cmd_data_check(args)


def cmd_kb(args) -> int:
    with api.open_store(args.db) as store:
        if args.action == "import":
            for path in args.files:
                _print_import(import_file(store, path, args.format, table=args.table))
        elif args.action == "import-dir":
            directory = knowledge_dir(args.directory)
            if directory is None:
                print("no knowledge directory: pass DIR or set FRAMEPLAN_KNOWLEDGE",
                      file=sys.stderr)
                return 2
            for report in import_directory(store, directory):
                _print_import(report)
        elif args.action == "stats":
            _print_stats(store.stats())
        elif args.action == "index":
            return _build_index(store, args)
        elif args.action == "show":
            task = " ".join(args.task).strip()
            if not task:
                raise api.FrameplanInputError("kb show needs a task or a desire, e.g. "
                                              "frameplan kb show 'clean up toys'")
            return _print_show(store, task)
    return 0


def _build_index(store, args) -> int:
    from tqdm import tqdm

    started = time.perf_counter()
    planner = api.load_planner(store=store, data_dir=args.data, open_knowledge=False)
    with tqdm(desc="parsing the store's texts", unit="text", file=sys.stderr,
              disable=not sys.stderr.isatty()) as bar:
        parsed, known = planner.build_index(progress=bar.update)
    print(f"parse index of {store.path}: {parsed:,} texts parsed now, {known:,} already "
          f"indexed ({time.perf_counter() - started:.1f} s)")
    return 0


def _print_stats(stats) -> None:
    print(f"knowledge store {stats.path}")
    print(f"  {stats.tasks:,} tasks ({stats.titles:,} distinct titles, {stats.steps:,} steps); "
          f"{stats.help:,} help entries ({stats.desires:,} desires)")
    for rel, n in stats.help_by_relation.items():
        print(f"  help via {rel or 'OMICS Help'}: {n:,}")
    for s in stats.sources:
        print(f"  [{s.id}] {s.format:<16} {s.tasks:>6,} tasks {s.help:>6,} help  {s.path}")
        print(f"       licence: {s.licence}; imported {s.imported_at}")
    if not stats.sources:
        print("  (empty: import knowledge with `frameplan kb import-dir` or `kb import`)")


def _print_show(store, text: str) -> int:
    tasks = store.find_tasks(text)
    helps = store.find_help(text)
    meets = store.help_for_task(text)
    for task in tasks:
        print(f"task {task.title!r}  ({task.source}, line {task.line})")
        for step in task.steps:
            kind = "" if step.kind == "step" else f"  [{step.kind}]"
            print(f"  {step.position + 1:>2}. {step.text}{kind}")
    for h in helps:
        print(f"desire {h.desire!r} -> task {h.task!r}  ({h.relation or 'help'}, {h.source})")
    for h in meets:
        print(f"task {h.task!r} meets desire {h.desire!r}  ({h.relation or 'help'})")
    if not (tasks or helps or meets):
        print(f"nothing known about {text!r}", file=sys.stderr)
        return 1
    return 0


#: The paper's two case studies and a multi-clause command: (instruction, world, what the
#: plan must bring about, for the printed simulator check).
CASE_STUDIES = (
    ("clean up toys", "toys", "every toy ends up in the toybox"),
    ("I have a headache", "headache", "the robot brings the user an aspirin"),
    (DEMO_SENTENCE, "home", "the robot brings the user the coke"),
)


def cmd_demo(args) -> int:
    print("== data")
    status = cmd_data_check(args)
    if status:
        return status
    print("\n== knowledge store")
    with api.open_store(args.db) as store:
        from frameplan.knowledge.kb import ensure_shipped

        for report in ensure_shipped(store):
            _print_import(report)
        directory = knowledge_dir()
        if directory is not None:
            for report in import_directory(store, directory):
                _print_import(report)
        _print_stats(store.stats())
        planner = api.load_planner(store=store, data_dir=args.data)
        for number, (text, world_name, claim) in enumerate(CASE_STUDIES, start=1):
            world = api.resolve_world(world_name)
            print(f"\n== case study {number}: {text!r} in {world_name}.json (robot kejia)")
            plan = planner.plan(text, world)
            print_plan(plan, "  ")
            if plan.ok:
                print(f"  simulator: all {len(plan.actions)} actions replay from the start "
                      f"state; {_outcome(plan, world)} ({claim})")
            else:
                status = 1
    return status


def _outcome(plan, world) -> str:
    """What the plan changed about where things are: the facts the demo claims."""
    start = world.initial_state()
    placed = sorted(a for a in plan.final_state - start
                    if a[0] in ("in", "on", "has", "grasping", "at"))
    return ", ".join(f"{a[0]}({','.join(a[1:])})" for a in placed) or "no object moved"


def _jsonl_batch(args, answer, kind: str) -> int:
    """Answer each JSON line of ``args.input``; write all answers, or nothing on an error."""
    return _write_results(args, _read_requests(args.input, answer), kind)


def _read_requests(path: str, check=lambda obj: obj) -> list:
    """The JSON lines of ``path`` (``-``: stdin), each passed through ``check``; a bad line
    (also one that is not UTF-8) raises E302 naming it."""
    import json

    from frameplan.errors import Errors, ImportFormatError

    def bad(number: int, reason: object) -> ImportFormatError:
        return ImportFormatError(Errors.E302.format(path=path, line=number, reason=reason),
                                 path=path, line=number)

    try:  # bytes, decoded line by line: a line that is not UTF-8 is named like the others
        source = getattr(sys.stdin, "buffer", sys.stdin) if path == "-" else \
            open(path, "rb")  # noqa: SIM115
    except OSError as exc:
        raise api.FrameplanInputError(f"cannot read {path!r}: {exc.strerror or exc}; give "
                                      "a JSON-lines file, or - for standard input") from None
    out = []
    with source:
        for number, raw in enumerate(source, start=1):
            try:
                line = raw if isinstance(raw, str) else raw.decode("utf-8")
            except UnicodeDecodeError as exc:
                raise bad(number, f"not valid UTF-8 ({exc.reason} at byte {exc.start})") \
                    from None
            if not line.strip():
                continue
            try:
                out.append(check(json.loads(line)))
            except (ValueError, api.FrameplanInputError) as exc:
                raise bad(number, exc.args[0] if exc.args else exc) from exc
    return out


def _write_results(args, results: list, kind: str) -> int:
    import json
    import os
    import tempfile

    text = "".join(json.dumps(r, ensure_ascii=False) + "\n" for r in results)
    if not args.output or args.output == "-":
        sys.stdout.write(text)
        return 0
    from frameplan.errors import error

    directory = os.path.dirname(os.path.abspath(args.output))
    tmp = None
    try:  # a whole file or none: written beside the output, then renamed over it
        fd, tmp = tempfile.mkstemp(dir=directory, prefix=f".{kind}-", suffix=".tmp")
        with os.fdopen(fd, "w", encoding="utf-8") as fh:
            fh.write(text)
        os.replace(tmp, args.output)
    except OSError as exc:
        if tmp is not None and os.path.exists(tmp):
            os.unlink(tmp)
        raise error(api.FrameplanInputError, "E622", path=args.output,
                    reason=exc.strerror or exc) from None
    print(f"{len(results)} lines written to {args.output}", file=sys.stderr)
    return 0


def cmd_frames(args) -> int:
    from frameplan.nlp.pipeline import load_spacy

    identifier = api.load_frame_identifier(args.model, args.data)
    nlp = load_spacy()
    return _jsonl_batch(args, lambda obj: api.identify_frames(
        identifier, api.parse_frame_request(obj), nlp), "frames")


def cmd_parse(args) -> int:
    requests = _read_requests(args.input, api.parse_parse_request) \
        if _is_batch(args.input) else [api.parse_parse_request({"id": None, "text": args.input})]
    parser = api.load_semantic_parser(args.model, args.data)
    return _write_results(args, api.parse_instructions(parser, requests), "parse")


def cmd_train_frames(args) -> int:
    from tqdm import tqdm

    overrides = {k: v for k, v in (("max_iter", args.max_iter), ("l2", args.l2),
                                   ("in_domain_weight", args.in_domain_weight),
                                   ("processes", args.processes)) if v is not None}
    report = api.train_frames(
        args.output, data_dir=args.data, splits_dir=args.splits, in_domain=args.in_domain,
        overrides=overrides,
        progress_factory=lambda n, desc: tqdm(total=n, desc=desc, unit="it", leave=False))
    s = report.stats
    print(f"model written to {report.model_path} "
          f"({report.model_path.stat().st_size / 1e6:.1f} MB)")
    print(f"  {s['targets']:,} annotated targets, {s['covered']:,} with the gold frame among "
          f"the candidates; trained on {s['examples']:,} ({s['ambiguous']:,} ambiguous, "
          f"{s['dropout']:,} as unknown lemmas)")
    print("  seconds: " + ", ".join(f"{k} {v:.1f}" for k, v in report.seconds.items()))
    return 0


def cmd_eval_frames(args) -> int:
    from frameplan.eval.frames import plot_by_frequency, write_results

    results = api.evaluate_frames(args.split, model=args.model, data_dir=args.data,
                                  splits_dir=args.splits)
    framenet = results["framenet"]
    print(f"FrameNet 1.7 {args.split}, gold targets:")
    for key in ("verbs", "ambiguous_verbs", "all", "ambiguous_all"):
        t = framenet[key]
        print(f"  {key:<16} {t['accuracy']:6.2f} %  ({t['correct']:,}/{t['n']:,}; gold among "
              f"candidates {t['gold_in_candidates']:.2f} %)")
    if "in_domain_dev" in results:
        d = results["in_domain_dev"]
        for key in ("frames_gold_targets_gold_lu", "frames_gold_targets_predicted_lu"):
            t = d[key]["all"]
            print(f"in-domain dev {key[7:]:<30} {t['accuracy']:6.2f} % ({t['correct']}/{t['n']})")
        ti = d["target_identification"]
        print(f"in-domain dev target identification  P {ti['precision']:.2f}  "
              f"R {ti['recall']:.2f}  F1 {ti['f1']:.2f}")
    print("most frequent errors (gold -> predicted):")
    for e in framenet["top_errors"][:8]:
        print(f"  {e['count']:>3}  {e['gold']} -> {e['predicted']}")
    if args.json:
        write_results(args.json, results)
    if args.png:
        plot_by_frequency(framenet, args.png,
                          f"FrameNet 1.7 {args.split}: verb targets by LU training frequency")
    if args.markdown:
        from frameplan.eval.report import frames_markdown, replace_section

        replace_section(args.markdown, f"frames-{args.split}", frames_markdown(results))
    return 0


def cmd_eval_roles(args) -> int:
    from frameplan.eval.flows import evaluate_flows, read_flows
    from frameplan.eval.frames import write_results
    from frameplan.eval.roles import evaluate_roles
    from frameplan.knowledge.annotations import read_gold

    parser = api.load_semantic_parser(args.model, args.data)
    roles = evaluate_roles(parser, read_gold(api.in_domain_path("dev")))
    print("in-domain dev (the paper's Table 5 rows; P / R / F1):")
    for key in ("verb", "entities", "frame", "roles_head", "roles_exact",
                "gold_frames_roles_head", "gold_frames_roles_exact"):
        t = roles[key]
        print(f"  {key:<24} {t['precision']:6.2f} {t['recall']:6.2f} {t['f1']:6.2f}")
    print(f"  task/desire accuracy     {roles['task_desire_accuracy']:6.2f} % "
          f"({roles['task_desire_n']} sentences)")
    results = {"in_domain_dev": roles}
    for split in ("dev", "test"):
        flows = evaluate_flows(parser, read_flows(split=split))
        results[f"flows_{split}"] = flows
        print(f"flows {split}: recovery {flows['recovery']['accuracy']} % "
              f"({flows['recovery']['right']}/{flows['recovery']['n']}), pronouns "
              f"{flows['pronouns']['accuracy']} % ({flows['pronouns']['right']}/"
              f"{flows['pronouns']['n']}), task/desire {flows['task_desire']['accuracy']} %")
    if args.framenet_split != "none":
        from frameplan.eval.conll import read_conll
        from frameplan.eval.roles import evaluate_framenet_roles

        targets = list(read_conll(api.framenet_conll(args.framenet_split)))
        fn = evaluate_framenet_roles(parser, targets)
        results[f"framenet_{args.framenet_split}_verbs_gold_frames"] = fn
        print(f"FrameNet 1.7 {args.framenet_split}, {fn['targets']} verb targets, gold frames, "
              "frame elements (P / R / F1):")
        for key in ("head", "exact"):
            t = fn[key]
            print(f"  {key:<24} {t['precision']:6.2f} {t['recall']:6.2f} {t['f1']:6.2f}")
    if args.json:
        write_results(args.json, results)
    return 0


def _progress():
    from tqdm import tqdm

    return lambda items, **kw: tqdm(items, file=sys.stderr, leave=False, **kw)


def _splits(args) -> tuple[str, ...]:
    return ("dev", "test") if args.split == "all" else (args.split,)


def cmd_eval_tasks(args) -> int:
    from frameplan.eval.tasks import plot_curves, tasks_markdown

    results = api.evaluate_tasks(args.knowledge, sets=args.sets, rounds=args.rounds,
                                 splits=_splits(args), wording=args.wording,
                                 limit=args.limit, data_dir=args.data, progress=_progress())
    _report_evaluation(args, results, tasks_markdown, f"tasks-{args.wording}")
    if args.png:
        plot_curves([(args.wording, results)], args.png, _reported_split(args))
    return 0


def _reported_split(args) -> str:
    return "test" if "test" in _splits(args) else "dev"


def _report_evaluation(args, results: dict, markdown, section: str) -> None:
    """Print each split's tables and the time; write --json and the --markdown section
    (the test split's, else dev's)."""
    from frameplan.eval.report import replace_section
    from frameplan.eval.tasks import write_json

    for split in _splits(args):
        print(markdown(results, split))
    print(f"seconds: {results['seconds']['total']:.1f} in all")
    if args.json:
        write_json(args.json, results)
    if args.markdown:
        replace_section(args.markdown, section, markdown(results, _reported_split(args)))


def cmd_eval_desires(args) -> int:
    from frameplan.eval.desires import desires_markdown

    results = api.evaluate_desires(args.knowledge, sets=args.sets, rounds=args.rounds,
                                   splits=_splits(args), limit=args.limit, data_dir=args.data,
                                   progress=_progress())
    subset = results["household_subset"]
    if subset:
        print(f"household CausesDesire subset: {subset['household_pairs']} of "
              f"{subset['pairs']} pairs, {subset['household_states']} of {subset['states']} "
              "states")
    _report_evaluation(args, results, desires_markdown, "desires")
    return 0


# -- local planning (issue 5) --------------------------------------------------------------


def _add_planning_commands(sub) -> None:
    pl = sub.add_parser("plan-local", help="plan one meta-task with a robot's primitive actions")
    pl.add_argument("request", metavar="META-TASK.json",
                    help='{"meta_task": NAME or "frame": FRAME, "roles": {FE: entity}, '
                         '"lu": LU (optional)}; - for stdin')
    pl.add_argument("--world", required=True, metavar="W.json", help="the world (semantic map)")
    pl.add_argument("--robot", default="kejia", metavar="NAME|PATH",
                    help="action model: kejia (default), extended, or an .am file")
    pl.add_argument("--horizon", type=int, default=None, metavar="N",
                    help="most actions to try (default 12)")
    pl.add_argument("--timeout", type=float, default=None, metavar="S",
                    help="seconds before giving up (default 20)")
    pl.add_argument("--reframenet", metavar="DIR",
                    help="directory of .rfn definitions (default: shipped)")
    pl.add_argument("--json", action="store_true", help="print the result as JSON")
    gp = sub.add_parser("plan", help="plan an instruction (or a JSONL file of them) end to end")
    gp.add_argument("input", metavar="TEXT|IN.jsonl",
                    help='an instruction, or a JSONL file of {"id", "text", "world"?} lines '
                         "(- for stdin)")
    gp.add_argument("-o", "--output", metavar="OUT.jsonl",
                    help="batch output (- or omitted: stdout)")
    gp.add_argument("--world", metavar="W.json|NAME",
                    help="world file or shipped world (home, household, kitchen, toys, "
                         "headache); "
                         "default home")
    gp.add_argument("--robot", default="kejia", metavar="NAME|PATH",
                    help="action model: kejia (default), extended, or an .am file")
    gp.add_argument("--round", default="SMR_1", choices=["AM", "FN", "SMR_0", "SMR_1"],
                    help="what the planner may use (the paper's Table 6 rounds; default SMR_1)")
    gp.add_argument("--json", action="store_true", help="print the result as JSON")
    gp.add_argument("--jobs", type=int, default=1, metavar="N",
                    help="batch: plan in N processes sharing the loaded models (default 1)")
    gp.add_argument("--explain", action="store_true",
                    help="print where each step came from: knowledge, definition, roles")
    gp.add_argument("--answer", action="append", default=[], metavar="TEXT",
                    help="answer to a question the planner asks (\"the red one\"); repeat "
                         "for several questions. Without it the terminal is asked")
    pd = sub.add_parser("pddl", help="write domain.pddl and problem.pddl of a local problem")
    pd.add_argument("request", metavar="META-TASK.json", help="as for plan-local")
    pd.add_argument("--world", required=True, metavar="W.json", help="the world (semantic map)")
    pd.add_argument("--robot", default="kejia", metavar="NAME|PATH",
                    help="action model: kejia (default), extended, or an .am file")
    pd.add_argument("--reframenet", metavar="DIR",
                    help="directory of .rfn definitions (default: shipped)")
    pd.add_argument("--focus", action="store_true",
                    help="only the part of the world the goal can depend on (what "
                         "plan-local solves); default: the whole world")
    pd.add_argument("-o", "--output", required=True, metavar="DIR",
                    help="directory for domain.pddl and problem.pddl")
    rc = sub.add_parser("check-reframenet",
                        help="check the Re-FrameNet definitions and list in-domain LUs")
    rc.add_argument("directory", nargs="?", metavar="DIR", help="default: shipped definitions")


def cmd_plan_local(args) -> int:
    import json

    if args.timeout is not None and not args.timeout > 0:
        raise api.FrameplanInputError(f"--timeout must be more than 0 seconds, not "
                                      f"{args.timeout:g}")
    request = api.read_meta_task_request(args.request)
    library = api.load_library(args.reframenet, args.data)
    world = api.load_world(args.world)
    robot = api.load_robot(args.robot)
    plan = api.plan_local(request.meta_task, dict(request.roles), world, robot,
                          frame=request.frame, lu=request.lu, library=library,
                          horizon=args.horizon,
                          timeout=args.timeout)
    if args.json:
        print(json.dumps(plan.as_dict(), ensure_ascii=False))
        return 0 if plan.failure is None else 1
    roles = ", ".join(f"{k}={v}" for k, v in plan.bindings)
    head = f"{plan.meta_task} ({roles}) with robot {plan.robot}"
    if plan.failure is not None:
        print(f"{head}: failed ({plan.failure.kind})")
        print(f"  [{plan.failure.code}] {plan.failure.message}" if plan.failure.code
              else f"  {plan.failure.message}")
        return 1
    print(f"{head}: {len(plan.actions)} action{'s' if len(plan.actions) != 1 else ''} "
          f"({plan.seconds:.2f} s)")
    for i, action in enumerate(plan.actions, start=1):
        print(f"  {i:>2}. {action}")
    if not plan.actions:
        print("  (nothing to do: the goal already holds)")
    return 0


def _is_batch(value: str) -> bool:
    import os

    return value == "-" or value.endswith(".jsonl") or (
        os.path.isfile(value) and "\n" not in value)


def _plan_request(obj):
    """A batch line's request, its world found (not read yet: a line naming no world file
    is reported with its line number)."""
    request = api.parse_plan_request(obj)
    if request.world is not None:
        api.world_path(request.world)
    return request


def cmd_plan(args) -> int:
    import json

    from frameplan.planning.global_plan import PlannerConfig

    batch = _is_batch(args.input)
    if batch and args.answer:
        raise api.FrameplanInputError("--answer goes with one instruction, not a batch file")
    if not batch and args.output:
        raise api.FrameplanInputError("-o/--output goes with a batch file (IN.jsonl); the "
                                      "plan of one instruction is printed (--json for JSON)")
    if not batch and not args.input.strip():
        raise api.FrameplanInputError("the instruction is empty: give its text, e.g. "
                                      "frameplan plan \"bring me the coke\"")
    if args.jobs < 1:
        raise api.FrameplanInputError(f"--jobs must be 1 or more, not {args.jobs}")
    requests = _read_requests(args.input, _plan_request) if batch else \
        [api.parse_plan_request({"id": None, "text": args.input})]
    planner = api.load_planner(args.world, args.robot, config=PlannerConfig.round(args.round),
                               db=args.db, data_dir=args.data)
    if batch:
        worlds: dict = {}
        return _write_results(args, api.plan_instructions(planner, requests, worlds,
                                                          jobs=args.jobs), "plan")
    sessions = api.open_sessions()
    plan, session = api.plan_turn(planner, sessions, requests[0].text)
    answers = list(args.answer)
    ask = not args.json and sys.stdin.isatty()
    while plan.clarification is not None and (answers or ask):
        if answers:
            answer = answers.pop(0)
        else:
            _print_question(plan.clarification)
            try:
                answer = input("> ").strip()
            except EOFError:
                break
            if not answer:
                continue
        plan, session = api.plan_turn(planner, sessions, answer, session=session)
    if args.json:
        print(json.dumps(plan.as_dict(), ensure_ascii=False))
    elif args.explain:
        print(plan.explain())
    else:
        print_plan(plan)
    return 0 if plan.ok else 3 if plan.clarification is not None else 1


def _print_question(question) -> None:
    if question.note:
        print(f"({question.note})")
    print(question.question)
    for number, option in enumerate(question.options, start=1):
        print(f"  {number}. {option.description} [{option.id}]")


def print_plan(plan, indent: str = "") -> None:
    """A plan for people: the instruction, its steps with their knowledge, the actions."""
    head = f"{indent}{plan.text!r} ({plan.kind}, robot {plan.robot}, world {plan.world}, " \
           f"round {plan.config})"
    if plan.failure is not None:
        print(f"{head}: failed ({plan.failure.kind})")
    elif plan.clarification is not None:
        print(f"{head}: needs an answer")
    else:
        n = len(plan.actions)
        print(f"{head}: {n} action{'' if n == 1 else 's'} in {plan.seconds * 1000:.0f} ms")
    for step in plan.steps:
        mark = "x" if step.failure else "-"
        how = f"primitive {step.primitive}" if step.primitive else step.meta_task or "no frame"
        print(f"{indent}  {mark} {step.text!r}  [{how}; {step.source}]")
        if step.actions:
            print(f"{indent}      {', '.join(map(str, step.actions))}")
    if plan.failure is not None:
        code = f"[{plan.failure.code}] " if plan.failure.code else ""
        print(f"{indent}  {code}{plan.failure.message}")
    if plan.clarification is not None:
        question = plan.clarification
        if question.note:
            print(f"{indent}  ({question.note})")
        print(f"{indent}  {question.question}")
        for number, option in enumerate(question.options, start=1):
            print(f"{indent}    {number}. {option.description} [{option.id}]")


def cmd_pddl(args) -> int:
    from frameplan.errors import PlanningInputError, error

    request = api.read_meta_task_request(args.request)
    task = api.export_pddl(request.meta_task, dict(request.roles), api.load_world(args.world),
                           api.load_robot(args.robot), frame=request.frame, lu=request.lu,
                           library=api.load_library(args.reframenet, args.data),
                           focused=args.focus)
    try:
        domain, problem = api.write_pddl(task, args.output)
    except OSError as exc:
        raise error(PlanningInputError, "E622", path=args.output, reason=exc) from exc
    print(f"wrote {domain} and {problem} (domain {task.domain_name}, problem "
          f"{task.problem_name})")
    return 0


def cmd_check_reframenet(args) -> int:
    from frameplan.knowledge.lexicon import load_lexicon
    from frameplan.knowledge.reframenet import check_reframenet, load_reframenet

    lexicon, _ = load_lexicon(args.data)
    problems = check_reframenet(lexicon, args.directory)
    for problem in problems:
        print(problem, file=sys.stderr)
    if problems:
        return 1
    library = load_reframenet(lexicon, args.directory)
    unsupported = sum(1 for mt in library.meta_tasks.values() if mt.unsupported)
    print(f"{len(library.meta_tasks)} meta-tasks for {len(library.by_frame)} frames "
          f"({unsupported} unsupported), {len(library.by_lu)} lexical units")
    for frame, lus in sorted(library.added_lexical_units.items()):
        print(f"  in-domain LUs of {frame}: {', '.join(lus)}")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    handlers = {"data": {"check": cmd_data_check, "install": cmd_data_install},
                "kb": cmd_kb, "demo": cmd_demo, "frames": cmd_frames, "parse": cmd_parse,
                "train": {"frames": cmd_train_frames},
                "eval": {"frames": cmd_eval_frames, "roles": cmd_eval_roles,
                         "tasks": cmd_eval_tasks, "desires": cmd_eval_desires},
                "plan-local": cmd_plan_local, "pddl": cmd_pddl,
                "check-reframenet": cmd_check_reframenet,
                "plan": cmd_plan, "serve": cmd_serve}
    handler = handlers[args.command]
    if isinstance(handler, dict):
        handler = handler[args.action]
    try:
        return handler(args)
    except FrameplanError as exc:
        print(f"frameplan: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("frameplan: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        return 0


if __name__ == "__main__":
    sys.exit(main())
