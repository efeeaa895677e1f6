"""Features of a frame-evoking target in its parsed sentence, and their hashing.

``context_features`` describes the target alone (lemma, tag, dependents, prepositions and
their objects with WordNet supersenses, head, subcategorisation, nearby words); the model
conjoins each with every candidate frame, and adds features of the candidate LU's relation
to the target (its own LU, an in-domain LU, a WordNet synonym's...). The same function runs
at training and prediction time, so the two cannot drift apart.
"""

from __future__ import annotations

import zlib
from collections.abc import Mapping, Sequence

import numpy as np

#: Bump when the features change: trained models and feature caches record it.
FEATURE_VERSION = 3

_CONTENT = frozenset({"NOUN", "PROPN", "VERB", "ADJ"})
_ARG_DEPS = frozenset({"dobj", "obj", "nsubj", "nsubjpass", "dative", "iobj", "attr", "oprd",
                       "pobj", "npadvmod", "acomp"})
_SUBCAT_SKIP = frozenset({"punct", "cc", "det", "aux", "auxpass", "neg", "intj", "dep",
                          "mark", "discourse", "case"})


def supersense(token, table: Mapping[str, str]) -> str:
    """WordNet lexicographer class of a noun ("noun.food"), a pronoun class, or "-"."""
    if token.pos_ == "PRON":
        return "pron." + token.lower_
    if token.pos_ == "PROPN" or token.ent_type_ == "PERSON":
        return table.get(token.lemma_.lower(), "noun.person")
    return table.get(token.lemma_.lower(), "-")


def _prep_object(prep):
    return next((c for c in prep.children if c.dep_ in ("pobj", "pcomp")), None)


def context_features(doc, head: int, lemma: str, pos: str,
                     table: Mapping[str, str]) -> list[str]:
    """String features of the target whose syntactic head is ``doc[head]``."""
    tok = doc[head]
    feats = ["b", f"L={lemma}", f"LP={lemma}.{pos}", f"T={tok.tag_}", f"W={tok.lower_}"]
    deps = []
    for child in tok.children:
        dep = child.dep_
        if dep == "punct":
            continue
        deps.append(dep)
        feats.append(f"D={dep}")
        feats.append(f"DL={dep}:{child.lemma_.lower()}")
        if dep in _ARG_DEPS:
            feats.append(f"DS={dep}:{supersense(child, table)}")
        if dep in ("prep", "agent", "dative"):
            obj = _prep_object(child)
            prep = child.lower_
            feats.append(f"P={prep}")
            if obj is not None:
                feats.append(f"PO={prep}:{obj.lemma_.lower()}")
                feats.append(f"PS={prep}:{supersense(obj, table)}")
        elif dep == "prt":
            feats.append(f"PRT={child.lower_}")
        elif dep in ("xcomp", "ccomp", "advcl", "acl", "relcl"):
            feats.append(f"DC={dep}:{child.tag_}")
    subcat = sorted(d for d in set(deps) if d not in _SUBCAT_SKIP)
    feats.append("SC=" + "_".join(subcat))
    # the same evidence specific to this lemma: what separates "take X" from "take X to Y"
    feats.append(f"LSC={lemma}:" + "_".join(subcat))
    feats += [f"{lemma}|{f}" for f in feats
              if f.startswith(("P=", "PRT=", "DS=", "PS=", "DL=", "PO=", "H=", "HL=", "NOOBJ"))]
    if not any(d in ("dobj", "obj") for d in deps):
        feats.append("NOOBJ")
    feats.append(f"H={tok.dep_}")
    if tok.head.i != tok.i:
        feats.append(f"HL={tok.dep_}:{tok.head.lemma_.lower()}")
        feats.append(f"HT={tok.dep_}:{tok.head.tag_}")
    for offset in (-2, -1, 1, 2):
        j = head + offset
        word = doc[j].lower_ if 0 <= j < len(doc) else ("<s>" if j < 0 else "</s>")
        feats.append(f"W{offset:+d}={word}")
    seen = set()
    for i, lem in _content_lemmas(doc):
        if i != head and lem not in seen:
            seen.add(lem)
            feats.append(f"BOW={lem}")
            feats.append(f"{lemma}|BOW={lem}")
            if len(seen) == 30:
                break
    return feats


_LEMMAS_KEY = "frameplan.content_lemmas"


def _content_lemmas(doc) -> list[tuple[int, str]]:
    """(index, lower-case lemma) of the doc's content words in order, each lemma's first two
    occurrences only: enough for the bag of words of any target (its own token left out),
    computed once per doc instead of once per target."""
    found = doc.user_data.get(_LEMMAS_KEY)
    if found is None:
        counts: dict[str, int] = {}
        found = []
        for t in doc:
            if t.pos_ in _CONTENT:
                lem = t.lemma_.lower()
                if counts.get(lem, 0) < 2:
                    counts[lem] = counts.get(lem, 0) + 1
                    found.append((t.i, lem))
        doc.user_data[_LEMMAS_KEY] = found
    return found


#: Dense features: the parser's contextual vector of the target's head token.
def dense_features(doc, head: int) -> np.ndarray:
    tensor = getattr(doc, "tensor", None)
    if tensor is None or len(tensor) <= head or tensor.ndim != 2:
        return np.zeros(0, dtype=np.float32)
    return np.asarray(tensor[head], dtype=np.float32)


def encode(strings: Sequence[str], dense: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Hashed features with values: each string feature is 1, dense feature k is its value."""
    hashes = np.concatenate([hash_strings(strings), _dense_hashes(len(dense))])
    values = np.concatenate([np.ones(len(strings), dtype=np.float32), dense])
    return hashes, values


_DENSE: dict[int, np.ndarray] = {}


def _dense_hashes(n: int) -> np.ndarray:
    if n not in _DENSE:
        _DENSE[n] = hash_strings([f"E{k}" for k in range(n)])
    return _DENSE[n]


def candidate_features(relation: str, lu: str) -> list[str]:
    """Features of a candidate LU's relation to the target (conjoined with its frame)."""
    return [f"R={relation}", f"RL={relation}:{lu}"]


def hash_strings(strings: Sequence[str]) -> np.ndarray:
    """Stable 32-bit hashes (crc32) of feature strings."""
    return np.fromiter((zlib.crc32(s.encode("utf-8")) for s in strings), dtype=np.uint64,
                       count=len(strings))


_MIX = np.uint64(0x9E3779B97F4A7C15)


def conjoin(context: np.ndarray, frame_hashes: np.ndarray, bits: int) -> np.ndarray:
    """Indices of (feature, frame) conjunctions: shape (frames, features), in [0, 2**bits)."""
    mask = np.uint64((1 << bits) - 1)
    with np.errstate(over="ignore"):
        mixed = (frame_hashes[:, None] * _MIX) ^ context[None, :]
        mixed = (mixed ^ (mixed >> np.uint64(29))) * _MIX
    return ((mixed >> np.uint64(17)) & mask).astype(np.int64)
