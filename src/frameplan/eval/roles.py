"""Role evaluation: the paper's Table 5 rows on frameplan's in-domain dev set.

Rows (precision, recall, F1 over items, micro-averaged):
- verb: target spans found by target identification;
- entities: heads of the role fillers, whatever their role;
- frame: (target, frame) with predicted targets;
- semantic roles: (target, element, head) and (target, element, exact span), end to end;
  and the same with gold targets and frames, which isolates matching from identification.
Recovered roles are not in single-sentence gold; they are scored on the flows corpus.

``evaluate_framenet_roles`` scores the same matcher on FrameNet 1.7's test split: verb
targets with their gold frames, frame elements by exact span and by head word.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass

from spacy.tokens import Doc

from frameplan.eval.conll import ConllTarget
from frameplan.knowledge.annotations import AnnotatedSentence
from frameplan.nlp.dependencies import head_token
from frameplan.nlp.smr import SemanticParser
from frameplan.types import FramePrediction, Span


@dataclass
class PRF:
    tp: int = 0
    fp: int = 0
    fn: int = 0

    def add(self, gold: set, predicted: set) -> None:
        self.tp += len(gold & predicted)
        self.fp += len(predicted - gold)
        self.fn += len(gold - predicted)

    def as_dict(self) -> dict:
        p = self.tp / (self.tp + self.fp) if self.tp + self.fp else 0.0
        r = self.tp / (self.tp + self.fn) if self.tp + self.fn else 0.0
        f = 2 * p * r / (p + r) if p + r else 0.0
        return {"precision": round(100 * p, 2), "recall": round(100 * r, 2),
                "f1": round(100 * f, 2), "tp": self.tp, "fp": self.fp, "fn": self.fn}


def gold_head(doc, span: Span) -> Span:
    """The head word of a gold span, found the way the role matcher finds it."""
    tok = head_token(doc, span)
    return (tok.idx, tok.idx + len(tok)) if tok is not None else span


def gold_predictions(parser: SemanticParser, doc, sentence: AnnotatedSentence
                     ) -> list[FramePrediction]:
    """Gold targets with gold frames, as predictions the parser can take."""
    out = []
    for ann in sentence.frames:
        target = parser.identifier.target_at(doc, ann.target, ann.lu)
        out.append(FramePrediction(target, ann.frame, ann.lu or target.lu, 1.0, ()))
    return out


def evaluate_roles(parser: SemanticParser, sentences: Iterable[AnnotatedSentence]) -> dict:
    rows = {name: PRF() for name in ("verb", "entities", "frame", "roles_head", "roles_exact",
                                     "gold_frames_roles_head", "gold_frames_roles_exact")}
    kinds = [0, 0]
    errors: dict[str, int] = {}
    for s in sentences:
        doc = parser.nlp(s.text)
        gold_heads = {f.target: {(e.name, gold_head(doc, e.span)) for e in f.elements}
                      for f in s.frames}
        gold_exact = {f.target: {(e.name, e.span) for e in f.elements} for f in s.frames}
        parsed = parser.parse_docs([doc], flow=False)
        if s.type is not None:
            kinds[0] += parsed.kind == s.type
            kinds[1] += 1
        rows["verb"].add(set(gold_heads), {f.target for f in parsed.frames})
        rows["frame"].add({(f.target, f.frame) for f in s.frames},
                          {(f.target, f.frame) for f in parsed.frames})
        rows["entities"].add({h for hs in gold_heads.values() for _, h in hs},
                             {e.head for f in parsed.frames for e in f.elements
                              if e.rule != "recovered"})
        _score(parsed.frames, gold_heads, gold_exact, rows["roles_head"], rows["roles_exact"],
               by_frame={(f.target, f.frame) for f in s.frames})
        own = parser.parse_docs([doc], flow=False,
                                predictions=[gold_predictions(parser, doc, s)])
        _score(own.frames, gold_heads, gold_exact, rows["gold_frames_roles_head"],
               rows["gold_frames_roles_exact"], errors=errors, text=s.text)
    out = {name: prf.as_dict() for name, prf in rows.items()}
    out["task_desire_accuracy"] = round(100 * kinds[0] / kinds[1], 2) if kinds[1] else None
    out["task_desire_n"] = kinds[1]
    out["top_role_errors"] = sorted(errors.items(), key=lambda kv: -kv[1])[:15]
    return out


def _score(frames, gold_heads, gold_exact, head_prf: PRF, exact_prf: PRF, *,
           by_frame: set | None = None, errors: dict | None = None, text: str = "") -> None:
    predicted = {f.target: f for f in frames}
    for target in set(gold_heads) | set(predicted):
        frame = predicted.get(target)
        mine = [e for e in frame.elements if e.rule != "recovered"] if frame else []
        if by_frame is not None and frame is not None and (target, frame.frame) not in by_frame:
            mine_heads, mine_exact = set(), set()  # a wrong frame's roles are all wrong
            head_prf.fp += len(mine)
            exact_prf.fp += len(mine)
        else:
            mine_heads = {(e.name, e.head) for e in mine}
            mine_exact = {(e.name, e.span) for e in mine}
        head_prf.add(gold_heads.get(target, set()), mine_heads)
        exact_prf.add(gold_exact.get(target, set()), mine_exact)
        if errors is not None:
            for name, span in gold_exact.get(target, set()) - mine_exact:
                key = f"missed {frame.frame if frame else '?'}.{name}: {text[span[0]:span[1]]}"
                errors[key] = errors.get(key, 0) + 1
            for name, span in mine_exact - gold_exact.get(target, set()):
                key = f"spurious {frame.frame}.{name}: {text[span[0]:span[1]]}"
                errors[key] = errors.get(key, 0) + 1


def evaluate_framenet_roles(parser: SemanticParser, targets: Sequence[ConllTarget], *,
                            pos: str = "v", progress: Callable[[int], None] | None = None
                            ) -> dict:
    """Frame elements of gold-frame targets (of part of speech ``pos``) on CoNLL data."""
    chosen = [t for t in targets if t.pos == pos]
    by_words: dict[tuple[str, ...], list[ConllTarget]] = {}
    for t in chosen:
        by_words.setdefault(t.words, []).append(t)
    nlp = parser.nlp
    head, exact = PRF(), PRF()
    by_element: dict[str, PRF] = {}
    docs = nlp.pipe(Doc(nlp.vocab, words=list(words)) for words in by_words)
    for doc, group in zip(docs, by_words.values(), strict=True):
        for gold in group:
            span = _char_span(doc, min(gold.tokens), max(gold.tokens) + 1)
            target = parser.identifier.target_at(doc, span, gold.lu)
            pred = FramePrediction(target, gold.frame, gold.lu.lower(), 1.0, ())
            frames = parser.parse_docs([doc], flow=False, predictions=[[pred]]).frames
            mine = [e for f in frames if f.target == target.span for e in f.elements
                    if e.rule != "recovered"]
            gold_exact = {(n, _char_span(doc, a, b)) for n, a, b in gold.elements}
            gold_heads = {(n, gold_head(doc, sp)) for n, sp in gold_exact}
            exact.add(gold_exact, {(e.name, e.span) for e in mine})
            head.add(gold_heads, {(e.name, e.head) for e in mine})
            for name in {n for n, _ in gold_heads} | {e.name for e in mine}:
                by_element.setdefault(name, PRF()).add(
                    {g for g in gold_heads if g[0] == name},
                    {(e.name, e.head) for e in mine if e.name == name})
        if progress is not None:
            progress(len(group))
    top = sorted(by_element.items(), key=lambda kv: -(kv[1].tp + kv[1].fn))[:12]
    return {"targets": len(chosen), "sentences": len(by_words), "head": head.as_dict(),
            "exact": exact.as_dict(),
            "by_element_head": {name: prf.as_dict() for name, prf in top}}


def _char_span(doc, start: int, end: int) -> Span:
    return doc[start].idx, doc[end - 1].idx + len(doc[end - 1])
