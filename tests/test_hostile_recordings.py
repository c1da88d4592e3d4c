"""Hostile recordings (issue 25, item 4): changed on purpose and sealed again (the seal has no key), so only
what comes after the seal can refuse them. Each runs as the real command in its own process and working
folder: exit 2, exactly one stderr line naming the file, no traceback, nothing left behind, under 10 s;
each has a twin that inspects as the intact file does.

* a byte flip that makes Rerun's decoder abort in native code (SIGABRT: it used to kill ``bench inspect``
  with exit 134 and nothing on stderr), found at run time by ``tests/rrd_edits.py``;
* a compression bomb: an ArrowMsg declaring 3.2 GB once decompressed (Rerun allocates what is declared);
* a sparse file of 300 MiB (it used to be read whole before any check).
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
import rrd_edits

from bench.cli.main import main

REPO = Path(__file__).resolve().parents[1]
TINY = ["--samples", "0", "--duration", "0.1", "--rate", "10"]


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("recording") / "elbow_direct.rrd"
    assert main(["record", "elbow_direct", *TINY, "-o", str(path)]) == 0
    return path


def inspect(path: Path, cwd: Path) -> tuple[subprocess.CompletedProcess[str], float]:
    env = {**os.environ, "PYTHONPATH": str(REPO / "src"), "MUJOCO_GL": "disable"}
    cwd.mkdir(exist_ok=True)
    start = time.perf_counter()
    run = subprocess.run([sys.executable, "-m", "bench.cli.main", "inspect", str(path)], capture_output=True,
                         text=True, timeout=60, env=env, cwd=cwd)
    seconds = time.perf_counter() - start
    assert not any(cwd.iterdir()), "a file was left behind"
    return run, seconds


def assert_refused(path: Path, cwd: Path, problem: str) -> None:
    run, seconds = inspect(path, cwd)
    assert run.returncode == 2, (run.returncode, run.stderr)
    assert run.stderr == f"bench: error: {path}: damaged: {problem}\n" and run.stdout == "", run.stderr
    assert seconds < 10, f"{seconds:.1f} s"


def test_a_native_abort_in_the_decoder_is_one_line_of_bad_input(recording: Path, tmp_path: Path) -> None:
    hostile = tmp_path / "aborts.rrd"
    found = subprocess.run([sys.executable, str(REPO / "tests" / "rrd_edits.py"), str(recording), str(hostile)],
                           capture_output=True, timeout=120)
    if found.returncode:
        pytest.skip(f"no flip of {rrd_edits.TRIES} kills this Rerun's decoder any more")
    assert_refused(hostile, tmp_path / "cwd", "Rerun's decoder died reading it (SIGABRT)")
    twin, _ = inspect(recording, tmp_path / "cwd")
    assert twin.returncode == 0 and twin.stderr == "", twin.stderr


def test_a_compression_bomb_is_refused_before_the_decoder_allocates_it(recording: Path, tmp_path: Path) -> None:
    data = recording.read_bytes()
    bomb = tmp_path / "bomb.rrd"
    bomb.write_bytes(rrd_edits.with_declared_size(data, 3, 3_200_000_000))
    assert_refused(bomb, tmp_path / "cwd", "its messages would decompress to over 512 MiB (a compression bomb?)")
    twin = tmp_path / "twin.rrd"  # the same edit, keeping the declared size: byte for byte the recording
    twin.write_bytes(rrd_edits.with_declared_size(data, 3))
    assert twin.read_bytes() == data


def test_a_sparse_file_over_the_budget_is_refused_from_its_size(tmp_path: Path) -> None:
    huge = tmp_path / "huge.rrd"
    with open(huge, "wb") as f:
        f.write(b"RRF2")
        f.truncate(300 << 20)
    run, seconds = inspect(huge, tmp_path / "cwd")
    assert run.returncode == 2 and seconds < 10
    assert run.stderr == f"bench: error: {huge}: over 256 MiB: too large for a bench recording\n", run.stderr


def forged(path: Path, meta: str) -> Path:
    """A recording written by Rerun's SDK as an attacker would: bench's application id, a metadata text with its
    true SHA-256, the end marker, and bench's seal."""
    import hashlib

    import rerun as rr

    from bench.recording.recorder import APPLICATION_ID, END, FORMAT, META
    from bench.recording.seal import seal

    rec = rr.RecordingStream(APPLICATION_ID, recording_id="forged", send_properties=False)
    rec.save(path)
    rec.log(META, rr.AnyValues(format=FORMAT, arm="x", meta=meta, meta_sha256=hashlib.sha256(meta.encode()).hexdigest()),
            static=True)
    rec.log(END, rr.AnyValues(complete="yes"), static=True)
    rec.flush()
    rec.disconnect()
    seal(path)
    return path


@pytest.mark.parametrize("meta, problem", [
    ("[]", "unreadable /bench metadata (a field is missing or of another type)"),
    ('{"format": "bench-recording/2"}', "unreadable /bench metadata (a field is missing or of another type)"),
    ('{"format": "bench-recording/2", "checks": [], "options": 1}', "unreadable /bench metadata (a field"),
    ("[" * 100_000 + "]" * 100_000, "unreadable /bench metadata"),
], ids=["a-list", "no-fields", "fields-of-other-types", "deep-nesting"])
def test_forged_metadata_is_bad_input_not_a_crash(meta: str, problem: str, recording: Path, tmp_path: Path,
                                                  capsys: pytest.CaptureFixture[str]) -> None:
    """Forged metadata with its true digest (it used to end in KeyError, AttributeError or RecursionError, exit 3);
    the twin, the recording bench wrote, is judged."""
    path = forged(tmp_path / "forged.rrd", meta)
    assert main(["inspect", str(path)]) == 2
    err = capsys.readouterr().err
    assert len(err.splitlines()) == 1 and err.startswith(f"bench: error: {path}: damaged: {problem}"), err
    assert main(["inspect", str(recording), "--json"]) == 0
