"""Fetch the registry's files (data/registry.yaml) into the data directory, verified by sha256.

Where a file comes from, in order:

- ``$PREDYN_DATA_MIRROR`` set (a base URL ``http(s)://...`` or a local folder in the project's data
  layout): ``<mirror>/<path>`` for every file, DERIVED ones included (served as they are);
- else a TRANSCRIBED file: its copy in this repository (``source.vendored``);
- else ``source.url`` (a raw file of a pinned commit); a DERIVED file: its original is fetched
  (verified by ``source.sha256``) into ``<data dir>/.sources/`` and the post-processor named in the
  entry (predyn.data.postprocess) makes the file.

Every file is written to a temporary name beside its place and moved there only when its sha256
matches the registry (pooch does this for downloads), so a wrong or half-written file is never
left in the data directory. A failure is one line naming the file, its URL and where to put a
copy by hand.
"""
from __future__ import annotations

import hashlib
import os
import re
import shutil
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from urllib.parse import quote

import yaml

# the repository (an editable install: src/predyn/data/ -> the root), else the working
# directory (the workflow runs from the project root)
_ROOT = Path(__file__).resolve().parents[3]
REPO_ROOT = _ROOT if (_ROOT / "data" / "registry.yaml").is_file() else Path.cwd()
REGISTRY = REPO_ROOT / "data" / "registry.yaml"
ENV_DIR = "PREDYN_DATA_DIR"
ENV_MIRROR = "PREDYN_DATA_MIRROR"
STATUSES = ("COPIED", "DERIVED", "TRANSCRIBED")


class FetchError(RuntimeError):
    """A registry that cannot be read (file, field, expectation in the message)."""


@dataclass(frozen=True)
class DataEntry:
    path: str  # in the data layout
    status: str
    sha256: str
    size: int
    source: dict
    licence: str
    citation: str
    used_by: tuple = ()
    postprocess: dict | None = None

    @property
    def url(self) -> str | None:
        """The public source (the original's URL for a DERIVED file); None for a vendored one."""
        return self.source.get("url")


@dataclass
class FetchResult:
    entry: DataEntry
    state: str  # present | fetched | failed
    origin: str = ""  # URL or path it came from
    message: str = ""

    @property
    def ok(self) -> bool:
        return self.state in ("present", "fetched")


@dataclass
class _Plan:
    origin: str
    local: bool
    derived: bool = False
    extra: dict = field(default_factory=dict)


def load_registry(path: str | Path | None = None) -> list[DataEntry]:
    """The registry's entries; a malformed one raises FetchError naming file, entry and field."""
    path = Path(path) if path else REGISTRY
    if not path.is_file():
        raise FetchError(f"{path}: data registry not found (expected data/registry.yaml in the predyn repository)")
    doc = yaml.safe_load(path.read_text()) or {}
    files = doc.get("files")
    if not isinstance(files, list) or not files:
        raise FetchError(f"{path}: field 'files': expected a non-empty list, found {type(files).__name__}")
    out, seen = [], set()
    for i, f in enumerate(files):
        where = f"{path}: files[{i}]"
        for key in ("path", "status", "sha256", "size", "source", "licence", "citation"):
            if key not in f:
                raise FetchError(f"{where}: field '{key}' missing")
        p = f["path"]
        where = f"{path}: {p}"
        if p in seen:
            raise FetchError(f"{where}: listed twice")
        seen.add(p)
        if p.startswith("/") or ".." in Path(p).parts:
            raise FetchError(f"{where}: field 'path': expected a relative path in the data layout")
        if f["status"] not in STATUSES:
            raise FetchError(f"{where}: field 'status': expected one of {STATUSES}, found {f['status']!r}")
        if not re.fullmatch(r"[0-9a-f]{64}", str(f["sha256"])):
            raise FetchError(f"{where}: field 'sha256': expected 64 hex digits, found {f['sha256']!r}")
        src = f["source"]
        if f["status"] == "TRANSCRIBED":
            if "vendored" not in src:
                raise FetchError(f"{where}: field 'source.vendored' missing (a TRANSCRIBED file is kept in the repository)")
        else:
            for key in ("repo", "commit", "path", "url"):
                if key not in src:
                    raise FetchError(f"{where}: field 'source.{key}' missing")
            if not re.fullmatch(r"[0-9a-f]{40}", str(src["commit"])):
                raise FetchError(f"{where}: field 'source.commit': expected a pinned 40-hex commit, found {src['commit']!r}")
        pp = f.get("postprocess")
        if f["status"] == "DERIVED":
            from predyn.data.postprocess import POSTPROCESSORS

            if not pp or pp.get("name") not in POSTPROCESSORS:
                raise FetchError(f"{where}: field 'postprocess.name': expected one of {sorted(POSTPROCESSORS)}, "
                                 f"found {(pp or {}).get('name')!r}")
            if "sha256" not in src:
                raise FetchError(f"{where}: field 'source.sha256' missing (the original's hash)")
        out.append(DataEntry(path=p, status=f["status"], sha256=f["sha256"], size=int(f["size"]), source=dict(src),
                             licence=f["licence"], citation=f["citation"], used_by=tuple(f.get("used_by") or ()),
                             postprocess=pp))
    return out


def data_dir() -> Path:
    """``$PREDYN_DATA_DIR``, else the user cache ``pooch.os_cache("predyn")/data``."""
    env = os.environ.get(ENV_DIR)
    if env:
        return Path(env).expanduser().resolve()
    import pooch

    return Path(pooch.os_cache("predyn")) / "data"


def mirror_from_env() -> str | None:
    return os.environ.get(ENV_MIRROR) or None


def sha256_of(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _is_url(s: str) -> bool:
    return bool(re.match(r"^(https?|ftp)://", s))


def _plan(entry: DataEntry, mirror: str | None) -> _Plan:
    if mirror:
        if _is_url(mirror):
            return _Plan(mirror.rstrip("/") + "/" + quote(entry.path), local=False)
        base = Path(mirror.removeprefix("file://")).expanduser()
        return _Plan(str((base / entry.path).resolve()), local=True)
    if entry.status == "TRANSCRIBED":
        return _Plan(str(REPO_ROOT / entry.source["vendored"]), local=True)
    return _Plan(entry.url, local=False, derived=entry.status == "DERIVED")


def _copy(url, output_file, pooch_obj):
    """A pooch downloader for a local file (a mirror folder, or the repository's vendored copy)."""
    src = Path(url)
    if not src.is_file():
        raise FileNotFoundError(f"no such file {src}")
    shutil.copyfile(src, output_file)


def _pooch(root: Path, name: str, url: str, sha: str, retries: int):
    import pooch

    pooch.get_logger().setLevel("WARNING")
    return pooch.create(path=root, base_url="", registry={name: f"sha256:{sha}"}, urls={name: url},
                        retry_if_failed=retries, allow_updates=True)


class _Rejected(ValueError):
    """A made file whose hash is wrong (the message is the reason as it is)."""


def _reason(exc: BaseException) -> str:
    msg = str(exc)
    if isinstance(exc, _Rejected):
        return msg
    hexes = re.findall(r"\b[0-9a-f]{64}\b", msg) if "hash" in msg.lower() else []
    if len(hexes) >= 2:  # pooch's and our message: the expected hash, then the one found
        return f"sha256 mismatch (expected {hexes[0]}, got {hexes[1]}): rejected, nothing kept"
    name = type(exc).__name__
    first = msg.strip().splitlines()[0] if msg.strip() else ""
    if "ConnectionError" in name or "Max retries" in msg or "Failed to establish" in msg:
        return f"unreachable ({name})"
    return f"{name}: {first}"[:300]


def _host(origin: str) -> str | None:
    from urllib.parse import urlparse

    return urlparse(origin).netloc or None if _is_url(origin) else None


def _hand_hint(entry: DataEntry, dest: Path) -> str:
    return f"put a copy (sha256 {entry.sha256}) by hand at {dest}"


def fetch_entry(entry: DataEntry, root: Path, mirror: str | None = None, retries: int = 1) -> FetchResult:
    """Make ``root/entry.path`` present and verified; never leaves a file with a wrong hash."""
    dest = root / entry.path
    if dest.is_file() and dest.stat().st_size == entry.size and sha256_of(dest) == entry.sha256:
        return FetchResult(entry, "present", str(dest))
    plan = _plan(entry, mirror)
    try:
        if plan.derived:
            _fetch_derived(entry, root, plan.origin, retries)
        else:
            p = _pooch(root, entry.path, plan.origin, entry.sha256, 0 if plan.local else retries)
            p.fetch(entry.path, downloader=_copy if plan.local else None)
    except Exception as exc:  # noqa: BLE001 - every failure becomes one line
        if dest.is_file() and sha256_of(dest) != entry.sha256:
            dest.unlink()  # a stale wrong copy: not kept either
        what = "original of " if plan.derived else ""
        return FetchResult(entry, "failed", plan.origin,
                           f"{entry.path}: {_reason(exc)}; from {what}{plan.origin}; {_hand_hint(entry, dest)}")
    return FetchResult(entry, "fetched", plan.origin)


def _fetch_derived(entry: DataEntry, root: Path, url: str, retries: int) -> None:
    """The original (cached under root/.sources/<repo>/<commit>/<path>, verified), then the
    post-processor into a temporary file beside the destination, moved there if its hash matches."""
    from predyn.data.postprocess import POSTPROCESSORS

    src = entry.source
    name = f".sources/{src['repo']}/{src['commit']}/{src['path']}"
    original = Path(_pooch(root, name, url, src["sha256"], retries).fetch(name))
    dest = root / entry.path
    dest.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=dest.parent, prefix=f".{dest.name}.", suffix=".tmp")
    os.close(fd)
    try:
        POSTPROCESSORS[entry.postprocess["name"]](original, Path(tmp), **(entry.postprocess.get("args") or {}))
        got = sha256_of(Path(tmp))
        if got != entry.sha256:
            raise _Rejected(f"sha256 mismatch of what post-processor {entry.postprocess['name']} made "
                            f"(expected {entry.sha256}, got {got}): rejected, nothing kept")
        os.replace(tmp, dest)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def fetch(root: str | Path | None = None, mirror: str | None = None, entries=None, progress=None,
          retries: int = 1) -> list[FetchResult]:
    """Fetch every entry (default: the registry) into ``root`` (default data_dir()); ``mirror``
    default ``$PREDYN_DATA_MIRROR``. ``progress(result, k, n)`` is called after each file."""
    root = Path(root) if root else data_dir()
    mirror = mirror_from_env() if mirror is None else mirror
    entries = load_registry() if entries is None else entries
    out, down = [], set()  # hosts found unreachable: not asked again in this call
    for k, e in enumerate(entries, 1):
        host = _host(_plan(e, mirror).origin)
        if host in down and not (root / e.path).is_file():
            r = FetchResult(e, "failed", _plan(e, mirror).origin,
                            f"{e.path}: not tried ({host} unreachable); from {_plan(e, mirror).origin}; "
                            f"{_hand_hint(e, root / e.path)}")
        else:
            r = fetch_entry(e, root, mirror, retries)
            if r.state == "failed" and ": unreachable (" in r.message and host:
                down.add(host)
        out.append(r)
        if progress:
            progress(r, k, len(entries))
    return out


def missing(root: str | Path, entries=None, verify: bool = False) -> list[DataEntry]:
    """Entries absent under ``root`` (wrong size, or with ``verify`` a wrong sha256, counts as absent)."""
    root = Path(root)
    entries = load_registry() if entries is None else entries
    out = []
    for e in entries:
        p = root / e.path
        if not p.is_file() or p.stat().st_size != e.size or (verify and sha256_of(p) != e.sha256):
            out.append(e)
    return out


def skipped_stages(absent) -> list[str]:
    """What the workflow skips without these entries (their used_by, in registry order, once each)."""
    seen = []
    for e in absent:
        for s in e.used_by:
            if s not in seen:
                seen.append(s)
    return seen


def skip_message(root, absent, total: int) -> str:
    """One message: how many registry files are absent under ``root`` and what is skipped."""
    if not absent:
        return f"[predyn] data: all {total} files of data/registry.yaml present in {root}"
    stages = skipped_stages(absent)
    return (f"[predyn] data: {len(absent)} of {total} files of data/registry.yaml absent in {root} "
            f"(`python -m predyn.data fetch` gets them); skipped: " + ("; ".join(stages) or "nothing"))

