"""Gzipped JSON cache files: written atomically, read back or reported unreadable.

Knowledge built from FrameNet or WordNet is expensive to build and cheap to load; caches are
named by a fingerprint of their sources, so a changed source never meets a stale cache.
"""

from __future__ import annotations

import gzip
import json
import logging
import os
import tempfile
from pathlib import Path

log = logging.getLogger(__name__)


def read_json_gz(path: Path):
    """The cached object, or None when the file is missing or unreadable (then it is rebuilt)."""
    if not path.is_file():
        return None
    try:
        with gzip.open(path, "rt", encoding="utf-8") as fh:
            return json.load(fh)
    except (OSError, ValueError) as exc:
        log.warning("cache %s unreadable (%s); rebuilding", path, exc)
        return None


def write_json_gz(path: Path, data) -> None:
    """Write ``data`` so that readers see either the old file or the whole new one."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}-", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as raw, gzip.GzipFile(fileobj=raw, mode="wb", mtime=0) as gz:
            gz.write(json.dumps(data, separators=(",", ":")).encode("utf-8"))
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


#: Caches of one kind kept side by side: several checkouts or versions of frameplan on one
#: machine each keep theirs instead of rebuilding over one another's.
KEEP_CACHES = 4


def remove_siblings(current: Path, pattern: str, keep: int = KEEP_CACHES) -> None:
    """Delete the oldest caches of ``pattern`` beyond the ``keep`` most recent ones."""
    others = [p for p in current.parent.glob(pattern) if p != current]
    others.sort(key=_mtime, reverse=True)
    for other in others[keep - 1:]:
        other.unlink(missing_ok=True)


def _mtime(path: Path) -> float:
    try:
        return path.stat().st_mtime
    except OSError:  # removed meanwhile by another process
        return 0.0
