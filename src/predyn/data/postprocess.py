"""Post-processors of DERIVED registry files: each makes one file of the data layout from the
original its registry entry names (``postprocess: {name, args}``), reproducibly: the result is
then checked against the entry's sha256 like any fetched file.

A post-processor is ``f(source: Path, dest: Path, **args)``; it writes ``dest`` (the caller gives a
temporary name and moves it into place only if the hash matches).
"""
from __future__ import annotations

import re
from pathlib import Path

SCHWARTZ_GROUPS = ("VerySlow", "Slow", "Free", "Fast", "VeryFast")


def _number(x) -> str:
    """A cell as pandas' xlrd reader gives it: integral floats as int, else repr(float)."""
    x = float(x)
    return str(int(x)) if x == int(x) else repr(x)


def schwartz2008_sheet(source: Path, dest: Path, sheet: str) -> None:
    """One sheet of Schwartz, Rozumalski & Trost 2008's workbook (``Original- Schwartz2008.xls``)
    as a long CSV, values unchanged. Curve sheets: ``variable, pct_gait_cycle (0, 2, ..., 100),
    speed_group, minus1sd, mean, plus1sd`` (the sheet's fraction of cycle x 100); the
    ``Cycle Events`` sheet: ``parameter, speed_group, mean, sd``. CRLF line ends (as the team's
    conversion wrote them, so the result has the registry's sha256)."""
    try:
        import xlrd
    except ImportError as e:  # pragma: no cover - xlrd is a dependency
        raise RuntimeError(
            f"{dest.name}: reading the .xls original needs the package xlrd (pip install xlrd): {e}"
        ) from None
    book = xlrd.open_workbook(str(source))
    try:
        s = book.sheet_by_name(sheet)
    except xlrd.biffh.XLRDError:
        raise RuntimeError(
            f"{source.name}: no sheet {sheet!r} (sheets: {', '.join(book.sheet_names())})"
        ) from None
    if sheet == "Cycle Events":
        rows = ["parameter,speed_group,mean,sd"]
        for r in range(2, s.nrows):
            name = s.cell_value(r, 0)
            if name == "":
                continue
            for g, group in enumerate(SCHWARTZ_GROUPS):
                rows.append(",".join([name, group, _number(s.cell_value(r, 1 + 2 * g)),
                                      _number(s.cell_value(r, 2 + 2 * g))]))
    else:
        rows = ["variable,pct_gait_cycle,speed_group,minus1sd,mean,plus1sd"]
        for r in range(2, s.nrows):
            name = s.cell_value(r, 0)
            if name == "":
                continue
            pct = round(float(s.cell_value(r, 1)) * 100.0, 6)
            for g, group in enumerate(SCHWARTZ_GROUPS):
                vals = [_number(s.cell_value(r, 2 + 3 * g + k)) for k in range(3)]
                rows.append(",".join([name, repr(pct), group, *vals]))
    dest.write_bytes(("\r\n".join(rows) + "\r\n").encode("utf-8"))


_FRAME = re.compile(r'\{name\s*=\s*"([^"]+)"')
_JOINT = re.compile(r"joint\s*=\s*\{(.*?)\},\s*\}", re.S)
_ROW = re.compile(r"\{([^{}]*)\}")


def rbdl_lua_column_names(source: Path, dest: Path) -> None:
    """Column index -> DOF name of the qIK files of Millard et al. 2017, from the joint
    definitions of the RBDL Lua model (``vuaHuman3d.lua``): column 0 is time, then each frame's
    joint rows in model order, a row ``[wx, wy, wz, vx, vy, vz]`` naming a rotation about x/y/z
    (``<frame>_rot<axis>_rad``) or a translation along x/y/z (``<frame>_trans<axis>_m``)."""
    text = source.read_text()
    names = ["time_s"]
    starts = [(m.start(), m.group(1)) for m in _FRAME.finditer(text)]
    for k, (pos, frame) in enumerate(starts):
        end = starts[k + 1][0] if k + 1 < len(starts) else len(text)
        m = _JOINT.search(text, pos, end)
        if m is None:
            continue  # a fixed frame
        for row in _ROW.findall(m.group(1) + "}"):
            v = [float(x) for x in row.replace(",", " ").split()]
            if len(v) != 6 or sorted(v) != [0, 0, 0, 0, 0, 1]:
                raise RuntimeError(f"{source.name}: frame {frame}: joint row {row.strip()!r} is not a unit axis")
            i = v.index(1.0)
            axis = "xyz"[i % 3]
            names.append(f"{frame}_rot{axis}_rad" if i < 3 else f"{frame}_trans{axis}_m")
    if len(names) < 2:
        raise RuntimeError(f"{source.name}: no joint rows found")
    dest.write_text("column_index,name\n" + "".join(f"{i},{n}\n" for i, n in enumerate(names)))


POSTPROCESSORS = {
    "schwartz2008_sheet": schwartz2008_sheet,
    "rbdl_lua_column_names": rbdl_lua_column_names,
}
