"""The ending every benchmark script shares: print its table, write it to parquet."""

from __future__ import annotations

from pathlib import Path


def report(df, out, float_format="{:.6g}"):
    """Print df (floats with `float_format`) and write it to `out` (parquet; folders made)."""
    print(df.to_string(index=False, float_format=float_format.format))
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    df.to_parquet(out, index=False)
    print(f"wrote {out}")
    return out
