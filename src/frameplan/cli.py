"""The ``frameplan`` command line: argument parsing and printing only; the work is in api."""

from __future__ import annotations

import argparse
import logging
import sys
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
    show = ksub.add_parser("show", help="a task's decompositions and help entries")
    show.add_argument("task", nargs="+", help="task or desire text")

    sub.add_parser("demo", help="show what frameplan finds and a parsed example")
    return p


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
        elif args.action == "show":
            return _print_show(store, " ".join(args.task))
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


def cmd_demo(args) -> int:
    print("== data")
    status = cmd_data_check(args)
    if status:
        return status
    print("\n== knowledge store")
    with api.open_store(args.db) as store:
        directory = knowledge_dir()
        if directory is not None:
            for report in import_directory(store, directory):
                _print_import(report)
        _print_stats(store.stats())
        for text in ("Watch TV", "be thirsty"):
            print(f"\n$ frameplan kb show {text!r}  (first entry)")
            tasks, helps = store.find_tasks(text)[:1], store.find_help(text)[:3]
            for task in tasks:
                steps = "; ".join(s.text for s in task.steps)
                print(f"  task {task.title!r}: {steps}")
            for h in helps:
                print(f"  desire {h.desire!r} -> {h.task!r} ({h.relation})")
    print(f"\n== parsed example: {DEMO_SENTENCE!r}")
    from frameplan.nlp.pipeline import load_spacy

    lexicon, _ = api.framenet_report(args.data)
    doc = load_spacy()(DEMO_SENTENCE)
    for tok in doc:
        line = f"  {tok.i:>2} {tok.text:<8} {tok.lemma_:<8} {tok.pos_:<6} {tok.dep_:<7} <- "
        line += f"{tok.head.text}"
        if tok.pos_ == "VERB":
            frames = lexicon.frames_for(tok.lemma_)
            line += f"   FrameNet frames of {tok.lemma_}.v: {', '.join(frames) or '-'}"
        print(line)
    print("  (candidate frames only: the trained frame identifier comes with the NLP issues)")
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = _parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING,
                        format="%(levelname)s %(name)s: %(message)s")
    handlers = {"data": {"check": cmd_data_check, "install": cmd_data_install},
                "kb": cmd_kb, "demo": cmd_demo}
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
