"""A trained frame-identification model: weights, candidate tables, and its file format.

The file is a NumPy ``.npz`` archive read with ``allow_pickle=False``: ``meta`` (UTF-8 JSON:
config, versions, provenance, in-domain LUs, WordNet back-off, training summary),
``ss_keys``/``ss_vals`` (noun lemma → WordNet supersense), ``w_index``/``w_value`` (the
non-zero weights). Nothing machine-specific is stored.
"""

from __future__ import annotations

import hashlib
import io
import json
import os
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from frameplan import __version__
from frameplan.errors import ModelError, error
from frameplan.knowledge.lexicon import Lexicon
from frameplan.nlp.candidates import Candidate, CandidateIndex
from frameplan.nlp.featurize import Encoded
from frameplan.nlp.frame_features import (
    FEATURE_VERSION,
    candidate_features,
    conjoin,
    hash_strings,
)
from frameplan.nlp.loglinear import pair_probabilities

MODEL_FORMAT = 2
#: Running-text sources whose (LU, frame) counts give prior features.
PRIOR_SOURCES = ("fulltext", "indomain")
PRUNE = 1e-3


_PRIOR_HASHES = hash_strings([f"PRIOR={s}" for s in PRIOR_SOURCES]).astype(np.int64)


@dataclass
class FrameModel:
    theta: np.ndarray
    bits: int
    in_domain: dict[str, list[str]]
    backoff: dict[str, list[tuple[str, str]]]
    supersenses: dict[str, str]
    meta: dict = field(default_factory=dict)
    #: source → target LU → frame → count, for the prior features (see ``prior_values``)
    priors: dict[str, dict[str, dict[str, int]]] = field(default_factory=dict)
    _frame_hash: dict[str, np.uint64] = field(default_factory=dict, repr=False)

    def index(self, lexicon: Lexicon) -> CandidateIndex:
        return CandidateIndex(lexicon, self.in_domain, self.backoff)

    def _frame_hashes(self, frames: list[str]) -> np.ndarray:
        cache = self._frame_hash
        for f in frames:
            if f not in cache:
                cache[f] = np.uint64(zlib.crc32(("F=" + f).encode("utf-8")))
        return np.array([cache[f] for f in frames], dtype=np.uint64)

    def prior_values(self, target_lu: str | None, candidates: tuple[Candidate, ...],
                     held_out: tuple[str, str] | None = None) -> np.ndarray:
        """Log relative frequency (add-one) of each candidate's frame for the target's LU in
        each annotated running-text source: (candidates, sources). ``held_out`` (source,
        frame) removes the training example's own annotation (leave-one-out)."""
        frames = [c.frame for c in candidates]
        k = len(set(frames))
        out = np.empty((len(candidates), len(PRIOR_SOURCES)), dtype=np.float32)
        for j, source in enumerate(PRIOR_SOURCES):
            counts = dict(self.priors.get(source, {}).get(target_lu or "", {}))
            if held_out is not None and held_out[0] == source and counts.get(held_out[1]):
                counts[held_out[1]] -= 1
            total = sum(counts.values())
            out[:, j] = [np.log((counts.get(f, 0) + 1.0) / (total + k)) for f in frames]
        return out

    def rows(self, context: Encoded, candidates: tuple[Candidate, ...],
             target_lu: str | None = None, held_out: tuple[str, str] | None = None
             ) -> tuple[np.ndarray, np.ndarray]:
        """Feature indices and values of each candidate pair: two (candidates, k) arrays."""
        hashes, values = context
        fh = self._frame_hashes([c.frame for c in candidates])
        ctx = conjoin(hashes, fh, self.bits)
        own = np.stack([conjoin(hash_strings(candidate_features(c.relation, c.lu)),
                                fh[i:i + 1], self.bits)[0]
                        for i, c in enumerate(candidates)])
        prior_index = np.broadcast_to(self._prior_index(), (len(candidates), len(PRIOR_SOURCES)))
        index = np.concatenate([ctx, own, prior_index], axis=1)
        vals = np.concatenate([np.broadcast_to(values, ctx.shape),
                               np.ones(own.shape, dtype=np.float32),
                               self.prior_values(target_lu, candidates, held_out)], axis=1)
        return index, vals

    def _prior_index(self) -> np.ndarray:
        return _PRIOR_HASHES & ((1 << self.bits) - 1)

    def probabilities(self, context: Encoded, candidates: tuple[Candidate, ...],
                      target_lu: str | None = None) -> list[tuple[str, float, str]]:
        """(frame, p(frame), best LU) sorted by probability; p(frame) sums over its LUs."""
        p = pair_probabilities(self.theta, *self.rows(context, candidates, target_lu))
        by_frame: dict[str, list] = {}
        for c, prob in zip(candidates, p, strict=True):
            entry = by_frame.setdefault(c.frame, [0.0, c.lu, -1.0])
            entry[0] += float(prob)
            if prob > entry[2]:
                entry[1], entry[2] = c.lu, float(prob)
        ranked = sorted(by_frame.items(), key=lambda kv: -kv[1][0])
        return [(f, v[0], v[1]) for f, v in ranked]

    # -- file format ---------------------------------------------------------------------

    def save(self, path: str | os.PathLike[str]) -> Path:
        nz = np.flatnonzero(np.abs(self.theta) > PRUNE)  # smaller weights change no decision
        meta = {**self.meta, "format": MODEL_FORMAT, "bits": self.bits,
                "feature_version": FEATURE_VERSION, "frameplan_version": __version__,
                "in_domain": self.in_domain, "backoff": self.backoff, "priors": self.priors}
        keys = sorted(self.supersenses)
        classes = sorted(set(self.supersenses.values()))
        code = {c: i for i, c in enumerate(classes)}
        meta["ss_classes"] = classes
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        buffer = io.BytesIO()
        np.savez_compressed(
            buffer,
            meta=np.frombuffer(json.dumps(meta).encode("utf-8"), dtype=np.uint8),
            ss_keys=np.frombuffer("\n".join(keys).encode("utf-8"), dtype=np.uint8),
            ss_vals=np.array([code[self.supersenses[k]] for k in keys], dtype=np.uint8),
            w_index=nz.astype(np.int32),
            w_value=self.theta[nz].astype(np.float16),
        )
        tmp = path.with_name(path.name + ".tmp")
        tmp.write_bytes(buffer.getvalue())
        os.replace(tmp, path)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> FrameModel:
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                meta = json.loads(z["meta"].tobytes().decode("utf-8"))
                keys = z["ss_keys"].tobytes().decode("utf-8").split("\n")
                vals = z["ss_vals"]
                index, value = z["w_index"], z["w_value"]
        except (OSError, ValueError, KeyError) as exc:
            raise error(ModelError, "E402", path=path, reason=exc) from exc
        if meta.get("format") != MODEL_FORMAT or meta.get("feature_version") != FEATURE_VERSION:
            raise error(ModelError, "E403", path=path,
                        found=f"{meta.get('format')}/features v{meta.get('feature_version')}",
                        expected=f"{MODEL_FORMAT}/features v{FEATURE_VERSION}")
        theta = np.zeros(1 << meta["bits"], dtype=np.float32)
        theta[index] = value.astype(np.float32)
        classes = meta.pop("ss_classes")
        supersenses = {k: classes[v] for k, v in zip(keys, vals, strict=True)} if keys != [""] \
            else {}
        in_domain = meta.pop("in_domain")
        backoff = {k: [tuple(p) for p in v] for k, v in meta.pop("backoff").items()}
        priors = meta.pop("priors", {})
        meta["digest"] = _digest(path)
        return cls(theta, meta["bits"], in_domain, backoff, supersenses, meta, priors)


def _digest(path: Path) -> str:
    """The model file's SHA-256: parses remembered from another model are not reused."""
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()
