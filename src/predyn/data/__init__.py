"""Published data of predyn: the registry (data/registry.yaml), fetched and verified by hash.

    python -m predyn.data fetch      # every file of the registry into the data directory
    python -m predyn.data path       # the data directory (what the workflow's data_dir gets)
    python -m predyn.data check      # which files are missing or wrong, and what that skips

The data directory is ``$PREDYN_DATA_DIR`` or the user cache (``pooch.os_cache("predyn")/data``);
its layout is the project's data layout (``<dir>/mocap_walking/...``, as config ``data_dir``).
``$PREDYN_DATA_MIRROR`` (a base URL or a local folder in that layout) makes every file come from
``<mirror>/<path>``, still verified by its sha256.
"""
from predyn.data.fetch import (
    DataEntry,
    FetchResult,
    FetchError,
    data_dir,
    fetch,
    fetch_entry,
    load_registry,
    missing,
    mirror_from_env,
    skip_message,
    skipped_stages,
)

__all__ = [
    "DataEntry",
    "FetchResult",
    "FetchError",
    "data_dir",
    "fetch",
    "fetch_entry",
    "load_registry",
    "missing",
    "mirror_from_env",
    "skip_message",
    "skipped_stages",
]
