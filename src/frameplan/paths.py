"""Where frameplan keeps its own files on the user's machine.

Nothing here touches the disk at import; each function reads the environment when called,
so tests and services can redirect everything with environment variables.
"""

from __future__ import annotations

import os
from pathlib import Path

#: The repository root when frameplan runs from a source checkout (src layout), else None.
_SOURCE_ROOT = Path(__file__).resolve().parents[2]


def cache_dir() -> Path:
    """Directory for rebuildable caches: ``FRAMEPLAN_CACHE``, else XDG cache, else ~/.cache."""
    if env := os.environ.get("FRAMEPLAN_CACHE"):
        return Path(env).expanduser()
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base).expanduser() / "frameplan"


def data_home() -> Path:
    """Directory for the user's own data (the default knowledge store)."""
    if env := os.environ.get("FRAMEPLAN_HOME"):
        return Path(env).expanduser()
    base = os.environ.get("XDG_DATA_HOME") or Path.home() / ".local" / "share"
    return Path(base).expanduser() / "frameplan"


def default_store_path() -> Path:
    """The knowledge store used when no ``--db`` is given: ``FRAMEPLAN_DB`` or data_home()."""
    if env := os.environ.get("FRAMEPLAN_DB"):
        return Path(env).expanduser()
    return data_home() / "knowledge.sqlite"


def development_shared_data() -> Path | None:
    """``../shared/data`` beside a source checkout, where developers and CI keep the data."""
    if not (_SOURCE_ROOT / "pyproject.toml").is_file():
        return None
    candidate = _SOURCE_ROOT.parent / "shared" / "data"
    return candidate if candidate.is_dir() else None
