"""Find FrameNet 1.7, WordNet 3.0 and the open task knowledge, and say where each came from.

Search order for the NLTK corpora (first hit wins):
1. an explicit directory (``--data DIR``), then ``FRAMEPLAN_DATA``;
2. ``NLTK_DATA`` (colon-separated, as NLTK reads it);
3. NLTK's own default paths (``nltk.data.path``: ~/nltk_data, /usr/share/nltk_data, ...);
4. ``../shared/data/nltk_data`` beside a source checkout (development and CI).

Every directory is in NLTK's standard layout: ``corpora/framenet_v17.zip`` or an unpacked
``corpora/framenet_v17/``, and the same for ``wordnet``. NLTK refuses to open files outside
``nltk.data.path``, so the directory that holds a resource is added there before reading.
"""

from __future__ import annotations

import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from frameplan.errors import DataError, DataNotFoundError, error
from frameplan.paths import development_shared_data

if TYPE_CHECKING:
    from nltk.corpus.reader import FramenetCorpusReader, WordNetCorpusReader


@dataclass(frozen=True)
class Corpus:
    """An NLTK corpus frameplan needs: its package name and a file that proves it is whole."""

    key: str
    package: str
    title: str
    probe: str


FRAMENET = Corpus("framenet", "framenet_v17", "FrameNet 1.7", "frameIndex.xml")
WORDNET = Corpus("wordnet", "wordnet", "WordNet 3.0", "data.noun")
CORPORA = {c.key: c for c in (FRAMENET, WORDNET)}

#: The FrameNet index files NLTK's reader is built over (as in nltk.corpus).
_FRAMENET_FILEIDS = ["frRelation.xml", "frameIndex.xml", "fulltextIndex.xml", "luIndex.xml",
                     "semTypes.xml"]


@dataclass(frozen=True)
class Location:
    """Where a resource was found: its file or directory, the data root, and why there."""

    corpus: Corpus
    path: Path
    root: Path
    origin: str

    @property
    def is_zip(self) -> bool:
        return self.path.suffix == ".zip"

    def fingerprint(self) -> str:
        """Identity of the resource's content as the file system sees it (path, size, mtime)."""
        target = self.path if self.is_zip else self.path / self.corpus.probe
        st = target.stat()
        return f"{self.path.resolve()}|{st.st_size}|{st.st_mtime_ns}"


def search_roots(data_dir: str | os.PathLike[str] | None = None) -> list[tuple[Path, str]]:
    """The data roots to search, in order, each with the reason it is searched."""
    roots: list[tuple[Path, str]] = []
    if data_dir is not None:
        path = Path(data_dir).expanduser()
        if not path.is_dir():
            raise error(DataNotFoundError, "E103", path=path)
        roots.append((path, "--data option"))
    if env := os.environ.get("FRAMEPLAN_DATA"):
        roots.append((Path(env).expanduser(), "FRAMEPLAN_DATA"))
    nltk_env = [p for p in os.environ.get("NLTK_DATA", "").split(os.pathsep) if p]
    roots.extend((Path(p).expanduser(), "NLTK_DATA") for p in nltk_env)
    env_set = {str(Path(p).expanduser()) for p in nltk_env}
    roots.extend((p, "NLTK default path") for p in _nltk_default_paths() if str(p) not in env_set)
    if (shared := development_shared_data()) is not None:
        roots.append((shared / "nltk_data", "development data (../shared/data)"))
    seen: set[Path] = set()
    unique = []
    for path, why in roots:
        key = path.resolve() if path.exists() else path
        if key not in seen:
            seen.add(key)
            unique.append((path, why))
    return unique


def _nltk_default_paths() -> list[Path]:
    """NLTK's built-in search path (as ``nltk.data.path`` builds it, minus ``NLTK_DATA``).

    Repeated here because importing NLTK takes ~0.8 s, and the common case (the lexicon
    cache is fresh) must not pay that. Windows locations are read from NLTK itself.
    """
    if sys.platform.startswith("win"):
        import nltk

        return [Path(p) for p in nltk.data.path]
    paths = []
    if os.path.expanduser("~/") != "~/":
        paths.append(Path.home() / "nltk_data")
    prefix = Path(sys.prefix)
    paths += [prefix / "nltk_data", prefix / "share" / "nltk_data", prefix / "lib" / "nltk_data"]
    paths += [Path(p) for p in ("/usr/share/nltk_data", "/usr/local/share/nltk_data",
                                "/usr/lib/nltk_data", "/usr/local/lib/nltk_data")]
    return paths


def locate(corpus: Corpus, data_dir: str | os.PathLike[str] | None = None) -> Location:
    """Find ``corpus`` in the search roots; raise DataNotFoundError listing where it looked."""
    roots = search_roots(data_dir)
    for root, why in roots:
        unpacked = root / "corpora" / corpus.package
        if (unpacked / corpus.probe).is_file():
            return Location(corpus, unpacked, root, why)
        packed = root / "corpora" / f"{corpus.package}.zip"
        if packed.is_file():
            return Location(corpus, packed, root, why)
    searched = ", ".join(f"{root} ({why})" for root, why in roots) or "nothing"
    raise error(DataNotFoundError, "E101", resource=corpus.title, searched=searched)


def _nltk_root(location: Location):
    import nltk

    root = str(location.root)
    if root not in nltk.data.path:
        nltk.data.path.insert(0, root)
    name = f"corpora/{location.corpus.package}"
    if location.is_zip:
        name = f"corpora/{location.corpus.package}.zip/{location.corpus.package}/"
    try:
        return nltk.data.find(name, paths=[root])
    except (LookupError, OSError) as exc:
        raise error(DataError, "E102", resource=location.corpus.title, path=location.path,
                    reason=str(exc).strip().splitlines()[0] if str(exc).strip() else exc) from exc


def open_framenet(location: Location) -> FramenetCorpusReader:
    """NLTK's FrameNet reader over the located copy."""
    from nltk.corpus.reader import FramenetCorpusReader

    return FramenetCorpusReader(_nltk_root(location), list(_FRAMENET_FILEIDS))


def open_wordnet(location: Location) -> WordNetCorpusReader:
    """NLTK's WordNet reader over the located copy (no multilingual extension)."""
    import warnings

    from nltk.corpus.reader import WordNetCorpusReader

    with warnings.catch_warnings():
        # NLTK warns that multilingual functions need OMW, which frameplan does not use.
        warnings.simplefilter("ignore", UserWarning)
        return WordNetCorpusReader(_nltk_root(location), None)


def install(corpus: Corpus, download_dir: str | os.PathLike[str] | None = None) -> Path:
    """Download ``corpus`` with nltk.downloader into ``download_dir`` (NLTK's default if None)."""
    import io
    import warnings

    import nltk

    target = str(download_dir) if download_dir is not None else None
    messages = io.StringIO()
    try:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            ok = nltk.download(corpus.package, download_dir=target, quiet=True,
                               raise_on_error=True, print_error_to=messages)
    except Exception as exc:  # the downloader raises many kinds (URLError, ValueError, ...)
        raise error(DataError, "E104", resource=corpus.title,
                    reason=_download_reason(messages, [], exc)) from exc
    if not ok:
        raise error(DataError, "E104", resource=corpus.title,
                    reason=_download_reason(messages, caught, None))
    return Path(target) if target else Path(nltk.downloader.Downloader().default_download_dir())


def _download_reason(messages, caught, exc: BaseException | None) -> str:
    text = " ".join(line.removeprefix("[nltk_data]").strip()
                    for line in messages.getvalue().splitlines())
    notes = [str(w.message) for w in caught]
    parts = dict.fromkeys(filter(None, [text, *notes, str(exc) if exc else ""]))
    return "; ".join(parts) or "unknown reason"


def knowledge_dir(explicit: str | os.PathLike[str] | None = None) -> Path | None:
    """Directory of open task knowledge: explicit, ``FRAMEPLAN_KNOWLEDGE``, or dev data."""
    if explicit is not None:
        return Path(explicit).expanduser()
    if env := os.environ.get("FRAMEPLAN_KNOWLEDGE"):
        return Path(env).expanduser()
    shared = development_shared_data()
    if shared is not None and (shared / "knowledge").is_dir():
        return shared / "knowledge"
    return None


def framenet_splits(explicit: str | os.PathLike[str] | None = None) -> Path:
    """The FrameNet 1.7 dev/test split directory (splits.json and the CoNLL files)."""
    if explicit is not None:
        path = Path(explicit).expanduser()
    elif env := os.environ.get("FRAMEPLAN_SPLITS"):
        path = Path(env).expanduser()
    elif (shared := development_shared_data()) is not None:
        path = shared / "framenet17-splits"
    else:
        raise error(DataNotFoundError, "E106", searched="--splits, FRAMEPLAN_SPLITS, "
                    "../shared/data/framenet17-splits")
    if not (path / "splits.json").is_file():
        raise error(DataNotFoundError, "E106", searched=str(path))
    return path
