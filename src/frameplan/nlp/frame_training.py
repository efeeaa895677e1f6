"""Training the frame identifier on FrameNet 1.7 and the in-domain corpus.

Data: FrameNet's lexicographic exemplars, the full-text documents outside the dev and test
lists, and the in-domain training sentences (weighted up: they are few and they are the
domain). A target whose lemma has a single candidate frame carries no gradient and is left
out, except for a sample trained as if its lemma were unknown ("LU dropout"), which teaches
the model how far to trust WordNet back-off candidates. Parsing is the slow part; its
output (hashed features) is cached under the user cache directory.
"""

from __future__ import annotations

import hashlib
import logging
import os
import random
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from frameplan.knowledge.annotations import AnnotatedSentence
from frameplan.knowledge.framenet_corpus import FrameNetFiles, exemplars, fulltext
from frameplan.knowledge.lexicon import Lexicon
from frameplan.knowledge.resources import FRAMENET, locate
from frameplan.nlp.candidates import Candidate, CandidateIndex, wordnet_backoff
from frameplan.nlp.featurize import Encoded, Job, TargetRef, featurize
from frameplan.nlp.frame_features import FEATURE_VERSION
from frameplan.nlp.frame_model import PRIOR_SOURCES, FrameModel
from frameplan.nlp.loglinear import TrainingData, train
from frameplan.paths import cache_dir

log = logging.getLogger(__name__)


@dataclass(frozen=True)
class TrainingConfig:
    bits: int = 22
    l2: float = 5.0
    max_iter: int = 250
    in_domain_weight: float = 5.0
    fulltext_weight: float = 20.0
    dropout_fraction: float = 0.08
    dropout_max: int = 12000
    seed: int = 13
    processes: int = 2


@dataclass(frozen=True)
class Instance:
    """One training target: where it is, its gold frame and LU, and how it is trained."""

    job: int
    target: int
    frame: str
    lemma: str
    pos: str
    weight: float
    source: str  # exemplar | fulltext | indomain
    dropout: bool = False


def split_lu(lu: str) -> tuple[str, str]:
    lemma, _, pos = lu.rpartition(".")
    return (lemma.lower(), pos.lower()) if lemma else (lu.lower(), "")


def in_domain_units(sentences: Iterable[AnnotatedSentence]) -> dict[str, list[str]]:
    """LU name → frames it evoked in the in-domain training sentences."""
    table: dict[str, list[str]] = {}
    for s in sentences:
        for f in s.frames:
            if f.lu:
                frames = table.setdefault(f.lu.lower(), [])
                if f.frame not in frames:
                    frames.append(f.frame)
    return table


def noun_supersenses(wn) -> dict[str, str]:
    """Single-word noun lemma → lexicographer file of its first WordNet sense."""
    table = {}
    for name in wn.all_lemma_names(pos="n"):
        if "_" in name or "-" in name:
            continue
        synsets = wn.synsets(name, pos="n")
        if synsets:
            table[name] = synsets[0].lexname()
    return table


def collect(lexicon: Lexicon, index: CandidateIndex, corpora: Sequence[tuple[str, float,
            Iterable[AnnotatedSentence]]], cfg: TrainingConfig
            ) -> tuple[list[Job], list[Instance], dict]:
    """Jobs to parse and the instances to train on, with coverage counts."""
    rng = random.Random(cfg.seed)
    jobs: list[Job] = []
    instances: list[Instance] = []
    stats = {"targets": 0, "covered": 0, "ambiguous": 0, "dropout": 0, "by_source": {},
             "lu_counts": {}, "priors": {s: {} for s in PRIOR_SOURCES}}
    lu_counts: dict[str, int] = stats["lu_counts"]
    dropout_budget = cfg.dropout_max
    for source, weight, sentences in corpora:
        counts = stats["by_source"].setdefault(source, {"targets": 0, "covered": 0,
                                                        "trained": 0})
        for sentence in sentences:
            refs: list[TargetRef] = []
            pending: list[Instance] = []
            for ann in sentence.frames:
                if not ann.lu:
                    continue
                lemma, pos = split_lu(ann.lu)
                lu_counts[f"{lemma}.{pos}"] = lu_counts.get(f"{lemma}.{pos}", 0) + 1
                if source in stats["priors"]:
                    by_frame = stats["priors"][source].setdefault(f"{lemma}.{pos}", {})
                    by_frame[ann.frame] = by_frame.get(ann.frame, 0) + 1
                stats["targets"] += 1
                counts["targets"] += 1
                frames = {c.frame for c in index.candidates(lemma, pos)}
                if ann.frame not in frames:
                    continue
                stats["covered"] += 1
                counts["covered"] += 1
                dropout = False
                if len(frames) < 2:
                    if not (pos == "v" and " " not in lemma and dropout_budget > 0
                            and rng.random() < cfg.dropout_fraction
                            and ann.frame in {c.frame for c in index.related(lemma, pos)}):
                        continue
                    dropout = True
                    dropout_budget -= 1
                    stats["dropout"] += 1
                else:
                    stats["ambiguous"] += 1
                refs.append(TargetRef(ann.target, lemma, pos))
                pending.append(Instance(len(jobs), len(refs) - 1, ann.frame, lemma, pos,
                                        weight, source, dropout))
            if refs:
                counts["trained"] += len(refs)
                jobs.append(Job(tuple(refs), text=sentence.text))
                instances.extend(pending)
    return jobs, instances, stats


def _cache_key(jobs: Sequence[Job], table_size: int) -> str:
    from frameplan.nlp.pipeline import installed_model, load_spacy

    digest = hashlib.sha256(f"{FEATURE_VERSION}|{installed_model()}|"
                            f"{load_spacy().meta.get('version')}|{table_size}".encode())
    for job in jobs:
        digest.update((job.text or "\t".join(job.words or ())).encode("utf-8"))
        for ref in job.targets:
            digest.update(f"|{ref.span}|{ref.lemma}|{ref.pos}".encode())
    return digest.hexdigest()[:24]


def featurize_cached(jobs: Sequence[Job], table: dict[str, str], *, processes: int,
                     progress: Callable[[int], None] | None = None, cache: Path | None = None
                     ) -> list[list[Encoded]]:
    """featurize(), with the result kept under the cache directory by content hash."""
    path = (cache or cache_dir()) / f"frame-features-{_cache_key(jobs, len(table))}.npz"
    if path.is_file():
        with np.load(path, allow_pickle=False) as z:
            hashes, values, offsets, per_job = z["hashes"], z["values"], z["offsets"], \
                z["per_job"]
        rows = [(hashes[offsets[i]:offsets[i + 1]], values[offsets[i]:offsets[i + 1]])
                for i in range(len(offsets) - 1)]
        out, k = [], 0
        for n in per_job:
            out.append(rows[k:k + n])
            k += n
        if progress:
            progress(len(jobs))
        return out
    result = featurize(jobs, table, processes=processes, progress=progress)
    rows = [r for job in result for r in job]
    offsets = np.concatenate([[0], np.cumsum([len(h) for h, _ in rows])]).astype(np.int64)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez(tmp, hashes=np.concatenate([h for h, _ in rows]) if rows else np.zeros(0, np.uint64),
             values=np.concatenate([v for _, v in rows]) if rows else np.zeros(0, np.float32),
             offsets=offsets, per_job=np.array([len(j) for j in result], dtype=np.int64))
    os.replace(tmp, path)
    return result


def build_matrix(model: FrameModel, index: CandidateIndex, instances: Sequence[Instance],
                 features: list[list[Encoded]]) -> TrainingData:
    rows, vals, golds, sizes, weights = [], [], [], [], []
    for inst in instances:
        cands: tuple[Candidate, ...] = (index.related(inst.lemma, inst.pos) if inst.dropout
                                        else index.candidates(inst.lemma, inst.pos))
        held_out = (inst.source, inst.frame) if inst.source in PRIOR_SOURCES else None
        target_lu = None if inst.dropout else f"{inst.lemma}.{inst.pos}"  # unknown: no prior
        r, v = model.rows(features[inst.job][inst.target], cands, target_lu, held_out)
        rows.append(r)
        vals.append(v)
        golds.append(np.array([c.frame == inst.frame for c in cands]))
        sizes.append(len(cands))
        weights.append(inst.weight)
    width = [r.shape[1] for r in rows]
    indptr = np.concatenate([[0], np.cumsum(np.repeat(width, sizes))]).astype(np.int64)
    indices = np.concatenate([r.ravel() for r in rows]).astype(np.int32)
    data = np.concatenate([v.ravel() for v in vals]).astype(np.float64)
    X = sp.csr_matrix((data, indices, indptr),
                      shape=(int(sum(sizes)), 1 << model.bits))
    X.sum_duplicates()
    offsets = np.concatenate([[0], np.cumsum(sizes)]).astype(np.int64)
    return TrainingData(X, offsets, np.concatenate(golds), np.array(weights, dtype=np.float64))


@dataclass(frozen=True)
class TrainingReport:
    model_path: Path
    seconds: dict
    stats: dict
    config: dict


def train_frame_model(lexicon: Lexicon, wn, in_domain: Sequence[AnnotatedSentence],
                      output: str | os.PathLike[str], *, data_dir=None,
                      splits: dict | None = None, cfg: TrainingConfig = TrainingConfig(),
                      progress_factory=None) -> TrainingReport:
    """Train on FrameNet exemplars + full text (minus dev/test) + in-domain; write the model."""
    clock = {}
    started = time.perf_counter()
    supersenses = noun_supersenses(wn)
    domain_lus = in_domain_units(in_domain)
    backoff_all = wordnet_backoff(wn, lexicon)
    index = CandidateIndex(lexicon, domain_lus, backoff_all)
    clock["knowledge"] = time.perf_counter() - started

    t = time.perf_counter()
    files = FrameNetFiles(locate(FRAMENET, data_dir))
    held_out = list((splits or {}).get("dev", [])) + list((splits or {}).get("test", []))
    corpora = [("indomain", cfg.in_domain_weight, in_domain),
               ("fulltext", cfg.fulltext_weight, fulltext(files, exclude=held_out)),
               ("exemplar", 1.0, exemplars(files))]
    jobs, instances, stats = collect(lexicon, index, corpora, cfg)
    files.close()
    clock["read"] = time.perf_counter() - t

    t = time.perf_counter()
    bar = progress_factory(len(jobs), "parsing") if progress_factory else None
    features = featurize_cached(jobs, supersenses, processes=cfg.processes,
                                progress=bar.update if bar else None)
    if bar:
        bar.close()
    clock["parse"] = time.perf_counter() - t

    t = time.perf_counter()
    known = {lu.lemma.lower() + "." + lu.pos for lu in lexicon.lexical_units} | set(domain_lus)
    backoff = {k: v for k, v in backoff_all.items() if k not in known}
    model = FrameModel(np.zeros(1 << cfg.bits), cfg.bits, domain_lus, backoff, supersenses,
                       priors=stats.pop("priors"))
    data = build_matrix(model, index, instances, features)
    clock["matrix"] = time.perf_counter() - t

    t = time.perf_counter()
    bar = progress_factory(cfg.max_iter, "L-BFGS") if progress_factory else None
    theta = train(data, 1 << cfg.bits, l2=cfg.l2, max_iter=cfg.max_iter,
                  callback=(lambda it, loss: (bar.update(1), bar.set_postfix(loss=f"{loss:.1f}")))
                  if bar else None)
    if bar:
        bar.close()
    clock["optimise"] = time.perf_counter() - t
    model.theta = theta.astype(np.float32)
    stats.update(examples=len(instances), rows=int(data.X.shape[0]), nnz=int(data.X.nnz),
                 nonzero_weights=int(np.count_nonzero(np.abs(model.theta) > 1e-6)))
    clock["total"] = time.perf_counter() - started
    model.meta = {
        "provenance": "trained by frameplan on FrameNet 1.7 (exemplars and full-text documents "
                      "outside the dev/test split; FrameNet data, Berkeley FrameNet Project, "
                      "ICSI, CC BY 3.0) and frameplan's in-domain training corpus; WordNet 3.0 "
                      "supersenses and back-off relatives",
        "config": asdict(cfg), "stats": stats, "seconds": clock,
    }
    path = model.save(output)
    return TrainingReport(path, clock, stats, asdict(cfg))
