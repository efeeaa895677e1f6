"""Evaluation of frame identification: FrameNet 1.7 dev/test with gold targets, and the
in-domain dev set (frames with gold targets, and target identification)."""

from __future__ import annotations

import json
import os
from collections import Counter
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from frameplan.eval.conll import ConllTarget
from frameplan.eval.report import save_figure
from frameplan.knowledge.annotations import AnnotatedSentence
from frameplan.nlp.featurize import Job, TargetRef, featurize
from frameplan.nlp.frame_id import FrameIdentifier
from frameplan.nlp.pipeline import load_spacy
from frameplan.types import Target

FREQ_BUCKETS = ((0, 0), (1, 5), (6, 20), (21, 50), (51, 100), (101, 10**9))


@dataclass
class Tally:
    n: int = 0
    correct: int = 0
    covered: int = 0

    def add(self, ok: bool, covered: bool) -> None:
        self.n += 1
        self.correct += ok
        self.covered += covered

    def as_dict(self) -> dict:
        return {"n": self.n, "correct": self.correct,
                "accuracy": round(100.0 * self.correct / self.n, 2) if self.n else None,
                "gold_in_candidates": round(100.0 * self.covered / self.n, 2) if self.n else None}


@dataclass
class FrameScores:
    """Accuracy by subset, errors, and accuracy by the LU's training frequency."""

    tallies: dict[str, Tally] = field(default_factory=dict)
    errors: Counter = field(default_factory=Counter)
    by_frequency: dict[str, Tally] = field(default_factory=dict)

    def add(self, gold: str, predicted: str | None, pos: str, n_frames: int,
            covered: bool, frequency: int | None) -> None:
        ok = predicted == gold
        subsets = ["all"]
        if pos == "v":
            subsets.append("verbs")
            if n_frames >= 2:
                subsets.append("ambiguous_verbs")
        if n_frames >= 2:
            subsets.append("ambiguous_all")
        for name in subsets:
            self.tallies.setdefault(name, Tally()).add(ok, covered)
        if not ok:
            self.errors[(gold, predicted or "(no candidate)")] += 1
        if frequency is not None and pos == "v":
            lo, hi = next(b for b in FREQ_BUCKETS if b[0] <= frequency <= b[1])
            label = f"{lo}" if lo == hi else (f"{lo}-{hi}" if hi < 10**9 else f">{lo - 1}")
            self.by_frequency.setdefault(label, Tally()).add(ok, covered)

    def as_dict(self, top: int = 15) -> dict:
        return {
            **{k: v.as_dict() for k, v in sorted(self.tallies.items())},
            "top_errors": [{"gold": g, "predicted": p, "count": c}
                           for (g, p), c in self.errors.most_common(top)],
            "verbs_by_training_frequency": {
                label: self.by_frequency[label].as_dict()
                for label in _bucket_labels() if label in self.by_frequency},
        }


def _bucket_labels() -> list[str]:
    out = []
    for lo, hi in FREQ_BUCKETS:
        out.append(f"{lo}" if lo == hi else (f"{lo}-{hi}" if hi < 10**9 else f">{lo - 1}"))
    return out


def evaluate_conll(identifier: FrameIdentifier, targets: Sequence[ConllTarget], *,
                   processes: int = 1, progress: Callable[[int], None] | None = None
                   ) -> FrameScores:
    """Gold targets (and their LUs' lemma and POS) from the split; frames predicted."""
    by_words: dict[tuple[str, ...], list[ConllTarget]] = {}
    for t in targets:
        by_words.setdefault(t.words, []).append(t)
    jobs = [Job(tuple(TargetRef((min(t.tokens), max(t.tokens) + 1), t.lemma.lower(), t.pos)
                      for t in group), words=words) for words, group in by_words.items()]
    features = featurize(jobs, identifier.model.supersenses, processes=processes,
                         progress=progress)
    counts = identifier.model.meta.get("stats", {}).get("lu_counts", {})
    scores = FrameScores()
    for job, group, feats in zip(jobs, by_words.values(), features, strict=True):
        for ref, gold, context in zip(job.targets, group, feats, strict=True):
            target = Target(ref.span, 0, ref.lemma, ref.pos)  # classify() reads lemma, pos
            pred = identifier.classify(context, target)
            frames = [f for f, _ in pred.candidates]
            scores.add(gold.frame, pred.frame, gold.pos, len(frames), gold.frame in frames,
                       counts.get(gold.lu.lower(), 0))
    return scores


def evaluate_gold(identifier: FrameIdentifier, sentences: Iterable[AnnotatedSentence],
                  nlp=None) -> dict:
    """In-domain: frames with gold targets (gold LU, and LU from target identification),
    and target identification precision/recall/F1 on exact spans."""
    nlp = nlp or load_spacy()
    gold_lu, own_lu = FrameScores(), FrameScores()
    tp = fp = fn = 0
    missed: Counter = Counter()
    spurious: Counter = Counter()
    for s in sentences:
        doc = nlp(s.text)
        predicted = {t.span for t in identifier.targets(doc)}
        gold_spans = {f.target for f in s.frames}
        tp += len(predicted & gold_spans)
        fp += len(predicted - gold_spans)
        fn += len(gold_spans - predicted)
        missed.update(s.text[a:b].lower() for a, b in gold_spans - predicted)
        spurious.update(s.text[a:b].lower() for a, b in predicted - gold_spans)
        for ann in s.frames:
            pos = (ann.lu or "").rpartition(".")[2]
            target = identifier.target_at(doc, ann.target, ann.lu)
            pred = identifier.predict_target(doc, target)
            frames = [f for f, _ in pred.candidates]
            gold_lu.add(ann.frame, pred.frame, pos, len(frames), ann.frame in frames, None)
            mine = identifier.target_at(doc, ann.target)
            pred2 = identifier.predict_target(doc, mine)
            frames2 = [f for f, _ in pred2.candidates]
            own_lu.add(ann.frame, pred2.frame, mine.pos, len(frames2), ann.frame in frames2,
                       None)
    p = tp / (tp + fp) if tp + fp else 0.0
    r = tp / (tp + fn) if tp + fn else 0.0
    return {
        "frames_gold_targets_gold_lu": gold_lu.as_dict(),
        "frames_gold_targets_predicted_lu": own_lu.as_dict(),
        "target_identification": {
            "precision": round(100 * p, 2), "recall": round(100 * r, 2),
            "f1": round(100 * 2 * p * r / (p + r), 2) if p + r else 0.0,
            "tp": tp, "fp": fp, "fn": fn,
            "top_missed": missed.most_common(10), "top_spurious": spurious.most_common(10)},
    }


def write_results(path: str | os.PathLike[str], results: dict) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(results, indent=2) + "\n", encoding="utf-8")
    return path


def plot_by_frequency(scores: dict, path: str | os.PathLike[str], title: str) -> Path:
    """PNG of verb accuracy by the LU's number of training examples."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    buckets = scores["verbs_by_training_frequency"]
    labels = list(buckets)
    acc = [buckets[k]["accuracy"] or 0 for k in labels]
    ns = [buckets[k]["n"] for k in labels]
    fig, ax = plt.subplots(figsize=(6.4, 3.6), dpi=110)
    bars = ax.bar(labels, acc, color="#4C72B0")
    for bar, n in zip(bars, ns, strict=True):
        ax.annotate(f"n={n}", (bar.get_x() + bar.get_width() / 2, bar.get_height()),
                    ha="center", va="bottom", fontsize=8)
    ax.set_ylim(0, 105)
    ax.set_xlabel("training examples of the target's lexical unit")
    ax.set_ylabel("accuracy (%)")
    ax.set_title(title, fontsize=10)
    return save_figure(fig, path)
