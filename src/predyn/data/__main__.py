"""``python -m predyn.data fetch|check|path`` (see predyn.data).

fetch: every registry file into the data directory (a progress line per file on stderr, then a
summary); exit 0 when all are present and verified, 1 when some are missing (each named with its
URL and where to put it by hand; the stages that need them listed), 2 for a bad registry.
check: the same summary without fetching (sha256 of each file). path: print the data directory.
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

from predyn.data.fetch import FetchError, data_dir, fetch, load_registry, mirror_from_env, missing, skip_message

TAG = "[predyn.data]"


def _summary(n, absent, root, out, list_files=True):
    if not absent:
        print(f"{TAG} all {n} files present and verified in {root}", file=out)
        return
    if list_files:
        print(f"{TAG} missing ({len(absent)} of {n}): {', '.join(e.path for e in absent)}", file=out)
    print(skip_message(root, absent, n), file=out)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(prog="python -m predyn.data", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    for name in ("fetch", "check"):
        p = sub.add_parser(name)
        p.add_argument("--dir", help="data directory (default $PREDYN_DATA_DIR or the user cache)")
        p.add_argument("--registry", help="registry file (default data/registry.yaml of the repository)")
        if name == "fetch":
            p.add_argument("--mirror", help="base URL or folder in the data layout (default $PREDYN_DATA_MIRROR)")
            p.add_argument("--quiet", action="store_true",
                           help="no line for files already present; files not tried after their host was "
                                "found unreachable in one line, not one each")
    sub.add_parser("path")
    a = ap.parse_args(argv)
    if a.cmd == "path":
        print(data_dir())
        return 0
    root = Path(a.dir).resolve() if a.dir else data_dir()
    err = sys.stderr
    try:
        entries = load_registry(a.registry)
    except FetchError as e:
        print(f"{TAG} {e}", file=err)
        return 2
    if a.cmd == "check":
        absent = missing(root, entries, verify=True)
        _summary(len(entries), absent, root, err)
        return 1 if absent else 0
    mirror = a.mirror if a.mirror is not None else mirror_from_env()
    print(f"{TAG} {len(entries)} files into {root} from "
          f"{'mirror ' + mirror if mirror else 'their sources (data/registry.yaml)'}", file=err)

    not_tried = {}  # --quiet: host -> files not tried once it was found unreachable

    def progress(r, k, n):
        if r.state == "present" and a.quiet:
            return
        if a.quiet and r.state == "failed" and f"{r.entry.path}: not tried (" in r.message:
            host = r.message.split(": not tried (", 1)[1].split(" unreachable)", 1)[0]
            not_tried.setdefault(host, []).append(r.entry.path)
            return
        line = f"{TAG} [{k:>2}/{n}] {r.entry.path}: "
        line += {"present": "present, verified", "fetched": f"fetched, verified ({r.entry.size} B)"}.get(r.state, "")
        print(r.message and f"{TAG} [{k:>2}/{n}] FAILED {r.message}" or line, file=err, flush=True)

    results = fetch(root, mirror, entries, progress)
    for host, paths in not_tried.items():
        print(f"{TAG} FAILED {len(paths)} more files not tried ({host} unreachable): put copies by hand under "
              f"{root}/ at their paths, sha256 in data/registry.yaml (`python -m predyn.data fetch` names each)",
              file=err)
    absent = [r.entry for r in results if not r.ok]
    fetched = sum(r.state == "fetched" for r in results)
    print(f"{TAG} {fetched} fetched, {sum(r.state == 'present' for r in results)} already present, "
          f"{len(absent)} failed", file=err)
    _summary(len(entries), absent, root, err, list_files=False)  # each named above
    return 1 if absent else 0


if __name__ == "__main__":
    sys.exit(main())
