"""predyn.data: the registry against the data, fetching through a mirror served over HTTP
(python -m http.server on 127.0.0.1), hash rejection, an unreachable mirror, the DERIVED
post-processor hook, and a data stage (TRC reader, fatigue tables) on what was fetched."""
import hashlib
import os
import shutil
import socket
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest
import yaml

from predyn.data import fetch, load_registry, missing
from predyn.data.fetch import REGISTRY, REPO_ROOT, DataEntry, fetch_entry
from predyn.data.postprocess import rbdl_lua_column_names

SHARED = (REPO_ROOT / ".." / "shared" / "data").resolve()
FEW = [
    "mocap_walking/opensim_subject01/subject01_walk1.trc",
    "normative/schwartz2008/schwartz2008_cycle_events_pct.csv",  # DERIVED: served as it is
    "fatigue/three_compartment_model_constants.csv",
    "fatigue/endurance_time_power_model_FreyLawAvin2010.csv",
]
need_shared = pytest.mark.skipif(not SHARED.is_dir(), reason=f"no shared data at {SHARED}")


def sha(p):
    return hashlib.sha256(Path(p).read_bytes()).hexdigest()


def files_under(root):
    return sorted(str(p.relative_to(root)) for p in Path(root).rglob("*") if p.is_file())


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class Server:
    """python -m http.server serving `root` on 127.0.0.1:<free port>."""

    def __init__(self, root):
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.proc = subprocess.Popen([sys.executable, "-m", "http.server", str(self.port), "--bind", "127.0.0.1",
                                      "--directory", str(root)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(100):
            try:
                urllib.request.urlopen(self.url + "/", timeout=1).close()
                return
            except OSError:
                time.sleep(0.05)
        self.stop()
        raise RuntimeError(f"http.server on {self.url} did not start")

    def stop(self):
        self.proc.terminate()
        self.proc.wait(timeout=10)


@pytest.fixture
def mirror(tmp_path):
    """A copy of a few files of the shared data in the layout, served over HTTP."""
    if not SHARED.is_dir():
        pytest.skip(f"no shared data at {SHARED}")
    root = tmp_path / "mirror"
    for rel in FEW:
        (root / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(SHARED / rel, root / rel)
    srv = Server(root)
    yield root, srv.url
    srv.stop()


@pytest.fixture
def few_registry(tmp_path):
    """data/registry.yaml restricted to FEW (same entries, same hashes)."""
    doc = yaml.safe_load(REGISTRY.read_text())
    doc["files"] = [f for f in doc["files"] if f["path"] in FEW]
    assert [f["path"] for f in doc["files"]] == FEW
    p = tmp_path / "registry.yaml"
    p.write_text(yaml.safe_dump(doc, sort_keys=False))
    return p


def run_cli(args, env_extra):
    env = {k: v for k, v in os.environ.items() if not k.startswith("PREDYN_DATA")}
    env.update(env_extra)
    return subprocess.run([sys.executable, "-m", "predyn.data", *args], capture_output=True, text=True, env=env,
                          timeout=300)


# -- the registry -----------------------------------------------------------------------
def test_registry_entries_are_complete_and_pinned():
    entries = load_registry()
    assert len(entries) == 39
    by = {e.path: e for e in entries}
    walk = by["mocap_walking/opensim_subject01/subject01_walk1.trc"]
    assert walk.status == "COPIED" and walk.size == 209181
    assert walk.url == ("https://raw.githubusercontent.com/opensim-org/opensim-models/"
                        "20a888b9655e73fb84963d6e03eee3752cf6074b/Pipelines/Gait2354_Simbody/subject01_walk1.trc")
    rot = by["normative/schwartz2008/schwartz2008_joint_rotations_deg.csv"]
    assert rot.status == "DERIVED" and rot.postprocess == {"name": "schwartz2008_sheet", "args": {"sheet": "Joint Rotations"}}
    assert rot.url.endswith("/schwartz%202008/Original-%20Schwartz2008.xls") and "CC BY-SA 4.0" in rot.licence
    assert rot.source["sha256"] == "ce6def379932a78161df20758864450240dae3226a52acb5102a444890b53671"
    for e in entries:
        assert e.licence and e.citation, e.path
        if e.status == "TRANSCRIBED":  # vendored in the repository, byte for byte
            assert sha(REPO_ROOT / e.source["vendored"]) == e.sha256, e.path
    # the anderson table is the project copy the strength stage reads
    assert by["strength/anderson2007_table3_params.csv"].source["vendored"] == "config/strength/anderson2007_table3.csv"


@need_shared
def test_registry_lists_every_shared_file_with_its_hash_and_size():
    listed = {e.path: e for e in load_registry()}
    assert set(files_under(SHARED)) - {"MANIFEST.md"} == set(listed)
    for p, e in listed.items():
        assert (SHARED / p).stat().st_size == e.size, p
        assert sha(SHARED / p) == e.sha256, p
    assert missing(SHARED, verify=True) == []


def test_bad_registry_names_file_entry_and_field(tmp_path):
    doc = yaml.safe_load(REGISTRY.read_text())
    doc["files"][0]["source"]["commit"] = "main"
    p = tmp_path / "r.yaml"
    p.write_text(yaml.safe_dump(doc))
    with pytest.raises(Exception, match=r"r\.yaml: mocap_walking/opensim_subject01/subject01_walk1\.trc: field "
                                        r"'source\.commit': expected a pinned 40-hex commit, found 'main'"):
        load_registry(p)


# -- fetching through a mirror over HTTP --------------------------------------------------
def test_fetch_over_http_mirror_verifies_then_a_data_stage_runs(mirror, few_registry, tmp_path):
    root, url = mirror
    cache = tmp_path / "cache"
    env = {"PREDYN_DATA_DIR": str(cache), "PREDYN_DATA_MIRROR": url}
    proc = run_cli(["fetch", "--registry", str(few_registry)], env)
    assert proc.returncode == 0, proc.stderr
    for k, rel in enumerate(FEW, 1):
        size = (SHARED / rel).stat().st_size
        assert f"[ {k}/4] {rel}: fetched, verified ({size} B)" in proc.stderr
        assert sha(cache / rel) == sha(SHARED / rel)
    assert "4 fetched, 0 already present, 0 failed" in proc.stderr
    assert files_under(cache) == sorted(FEW)  # nothing else (no temporary files)
    # again: present, verified, nothing downloaded
    again = run_cli(["fetch", "--registry", str(few_registry)], env)
    assert again.returncode == 0 and "0 fetched, 4 already present, 0 failed" in again.stderr
    assert f"[ 1/4] {FEW[0]}: present, verified" in again.stderr

    # a data stage on the fetched files: the TRC reader and the fatigue tables
    from predyn.fatigue import shared_rows
    from predyn.mocap import readers as R

    tr = R.read_trc(cache / FEW[0])
    assert tr.n_frames == 151 and len(tr.marker_names) == 41 and tr.rate_hz == 60.0 and tr.units_source == "mm"
    assert tr.time[-1] == pytest.approx(2.5, abs=1e-12)
    assert 0.9 < np.nanmean(tr.markers["R.ASIS"][:, 1]) < 1.2  # Y up, m
    rows = shared_rows(cache)
    elbow_f = [r["value"] for r in rows["three_compartment"] if r["parameter"] == "F" and r["joint_region"] == "elbow"]
    assert elbow_f == [0.00912]
    assert len(rows["endurance_power_model"]) >= 7


def test_corrupted_copy_is_rejected_and_nothing_is_kept(mirror, tmp_path):
    root, url = mirror
    rel = FEW[2]
    data = bytearray((root / rel).read_bytes())
    data[100] ^= 0x01  # one bit
    (root / rel).write_bytes(bytes(data))
    entry = next(e for e in load_registry() if e.path == rel)
    cache = tmp_path / "cache"
    r = fetch_entry(entry, cache, mirror=url)
    assert r.state == "failed"
    assert r.message.startswith(f"{rel}: sha256 mismatch (expected {entry.sha256}, got {sha_bytes(data)}): rejected")
    assert f"from {url}/{rel}" in r.message and f"by hand at {cache / rel}" in r.message
    assert files_under(cache) == []
    # a wrong copy already in the cache is not kept either
    (cache / rel).write_bytes(bytes(data))
    assert fetch_entry(entry, cache, mirror=url).state == "failed"
    assert files_under(cache) == []
    # the other files of the mirror are fetched as usual
    results = fetch(cache, url, [e for e in load_registry() if e.path in FEW])
    assert [r.state for r in results] == ["fetched", "fetched", "failed", "fetched"]


def sha_bytes(b):
    return hashlib.sha256(bytes(b)).hexdigest()


def test_unreachable_mirror_one_line_per_file_and_the_stages_skipped(few_registry, tmp_path):
    port = free_port()  # nothing listens there
    cache = tmp_path / "cache"
    url = f"http://127.0.0.1:{port}"
    proc = run_cli(["fetch", "--registry", str(few_registry)], {"PREDYN_DATA_DIR": str(cache), "PREDYN_DATA_MIRROR": url})
    assert proc.returncode == 1
    failed = [ln for ln in proc.stderr.splitlines() if "FAILED" in ln]
    assert len(failed) == 4
    assert f"FAILED {FEW[0]}: unreachable (ConnectionError); from {url}/{FEW[0]}; put a copy (sha256 " in failed[0]
    assert f"by hand at {cache / FEW[0]}" in failed[0]
    assert f"FAILED {FEW[1]}: not tried (127.0.0.1:{port} unreachable)" in failed[1]
    summary = [ln for ln in proc.stderr.splitlines() if ln.startswith("[predyn] data: 4 of 4 files")]
    assert len(summary) == 1
    assert "skipped: mocap trial subject01_walk1 (IK, events, cycles, GRF, inverse dynamics)" in summary[0]
    assert "validate_walking" in summary[0]
    assert files_under(cache) == []


def test_unreachable_mirror_quiet_one_failure_line_for_the_files_not_tried(few_registry, tmp_path):
    """tools/run.sh fetches with --quiet: the first file's failure names it, its URL and where
    to put it; the rest, not tried once the host was down, are one line."""
    port = free_port()  # nothing listens there
    cache = tmp_path / "cache"
    url = f"http://127.0.0.1:{port}"
    proc = run_cli(["fetch", "--quiet", "--registry", str(few_registry)],
                   {"PREDYN_DATA_DIR": str(cache), "PREDYN_DATA_MIRROR": url})
    assert proc.returncode == 1
    failed = [ln for ln in proc.stderr.splitlines() if "FAILED" in ln]
    assert len(failed) == 2, proc.stderr
    assert f"FAILED {FEW[0]}: unreachable (ConnectionError); from {url}/{FEW[0]}; put a copy (sha256 " in failed[0]
    assert f"FAILED 3 more files not tried (127.0.0.1:{port} unreachable): put copies by hand under {cache}/" in failed[1]
    assert len([ln for ln in proc.stderr.splitlines() if ln.startswith("[predyn] data: 4 of 4 files")]) == 1
    assert files_under(cache) == []


def test_local_folder_mirror_and_check(tmp_path):
    if not SHARED.is_dir():
        pytest.skip(f"no shared data at {SHARED}")
    cache = tmp_path / "cache"
    entries = [e for e in load_registry() if e.path in FEW]
    assert [r.state for r in fetch(cache, str(SHARED), entries)] == ["fetched"] * 4
    assert missing(cache, entries, verify=True) == []
    (cache / FEW[0]).write_bytes(b"x" * entries[0].size)  # right size, wrong content
    assert [e.path for e in missing(cache, entries, verify=True)] == [FEW[0]]


# -- DERIVED: the post-processor hook from a "public source" -------------------------------
LUA = """return {
frames = {
\t{name   = "Pelvis",
\tparent = "ROOT",
\tjoint=
\t\t{{ 0.000000, 0.000000, 0.000000, 1.000000, 0.000000, 0.000000,},
\t\t{ 0.000000, 0.000000, 1.000000, 0.000000, 0.000000, 0.000000,},},
\tmarkers = {
\t\tLASI = \t{ 0.047794, 0.118180, 0.070908,},},
\t},
\t{name   = "Thigh_R",
\tparent = "Pelvis",
\tjoint=
\t\t{{ 0.000000, 1.000000, 0.000000, 0.000000, 0.000000, 0.000000,},},
\t},
},
}
"""
LUA_COLUMNS = "column_index,name\n0,time_s\n1,Pelvis_transx_m\n2,Pelvis_rotz_rad\n3,Thigh_R_roty_rad\n"


def test_derived_file_is_made_from_its_original_by_the_post_processor(tmp_path):
    src = tmp_path / "src"
    src.mkdir()
    (src / "model.lua").write_text(LUA)
    srv = Server(src)
    try:
        def entry(out_sha):
            return DataEntry(path="derived/columns.csv", status="DERIVED", sha256=out_sha, size=len(LUA_COLUMNS),
                             source={"repo": "o/r", "commit": "0" * 40, "path": "model.lua", "url": srv.url + "/model.lua",
                                     "sha256": sha(src / "model.lua")},
                             licence="test", citation="test", postprocess={"name": "rbdl_lua_column_names", "args": {}})

        cache = tmp_path / "cache"
        good = entry(hashlib.sha256(LUA_COLUMNS.encode()).hexdigest())
        r = fetch_entry(good, cache, mirror="")  # no mirror: from the source, then post-processed
        assert r.state == "fetched", r.message
        assert (cache / "derived/columns.csv").read_text() == LUA_COLUMNS
        assert (cache / ".sources/o/r" / ("0" * 40) / "model.lua").read_text() == LUA  # the original, verified
        # a post-processor whose result does not match the registry: rejected, not kept
        bad = entry("f" * 64)
        (cache / "derived/columns.csv").unlink()
        r = fetch_entry(bad, cache, mirror="")
        assert r.state == "failed" and "sha256 mismatch of what post-processor rbdl_lua_column_names made" in r.message
        assert f"expected {'f' * 64}" in r.message and "from original of " + srv.url + "/model.lua" in r.message
        assert not (cache / "derived").exists() or files_under(cache / "derived") == []
    finally:
        srv.stop()


def test_rbdl_columns_of_a_bad_joint_row_name_the_frame(tmp_path):
    (tmp_path / "m.lua").write_text(LUA.replace("{ 0.000000, 1.000000, 0.000000, 0.000000, 0.000000, 0.000000,}",
                                                "{ 0.000000, 0.500000, 0.500000, 0.000000, 0.000000, 0.000000,}"))
    with pytest.raises(RuntimeError, match=r"m\.lua: frame Thigh_R: joint row .* is not a unit axis"):
        rbdl_lua_column_names(tmp_path / "m.lua", tmp_path / "out.csv")
