"""Rerun's decoder run in a child process, so that nothing it does to a file can kill the command.

On rerun 0.41 some altered files abort the decoder in native code (a Rust panic in a thread that
cannot unwind: SIGABRT, nothing on stderr), and the seal cannot rule them out: it has no key, so a
file changed on purpose can be sealed again. So :func:`decode` starts a fresh interpreter (``spawn``),
which reads the chunks with :class:`rerun.chunk.RrdReader` (its stderr, Rust's log and panic messages
included, captured into a temporary file) and sends back the plain values
:mod:`bench.recording.inspection` judges. The child's death, a decoder working past ``seconds``, or
past ``MAX_DECODER_RSS`` of memory (checked every 50 ms; killed then) is :class:`DecodeError`, which
the inspection turns into one line of bad input.

The child imports ``rerun``, ``numpy`` and ``pyarrow`` only (no MuJoCo): it starts in about a second.
"""

from __future__ import annotations

import multiprocessing
import os
import re
import signal
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

MAX_DECODER_RSS = 2 << 30
POLL_SECONDS = 0.05
_ANSI = re.compile(r"\x1b\[[0-9;]*m")


class DecodeError(Exception):
    """The decoder failed, died, or ran past its time or memory (the message says which)."""


@dataclass(frozen=True)
class Names:
    """The entities and timelines of a bench recording (``bench.recording.recorder``'s, passed in so the
    child does not import the recorder, hence MuJoCo)."""

    meta: str
    end: str
    verdict: str
    errors: str
    timelines: tuple[str, ...]


@dataclass
class Contents:
    """What the first recording of a file holds, as plain values."""

    application_id: str | None = None  # None: the file holds no recording
    entities: set[str] = field(default_factory=set)
    meta_text: str | None = None
    meta_digest: str | None = None
    verdict: str | None = None
    complete: bool = False
    errors: dict[tuple[str, str], list[tuple[np.ndarray, np.ndarray]]] = field(default_factory=dict)
    ranges: dict[str, list[float]] = field(default_factory=dict)  # timeline -> [first, last]
    log: list[str] = field(default_factory=list)  # what Rerun logged at WARN or ERROR


def _text(batch: object, component: str) -> str | None:
    if component not in batch.schema.names:  # type: ignore[attr-defined]
        return None
    values = batch.column(component).to_pylist()  # type: ignore[attr-defined]
    return values[-1][0] if values and values[-1] else None


def _index_values(column: object) -> np.ndarray:
    """A timeline column as int64: ns for a duration timeline, the number for a sequence."""
    import pyarrow as pa

    if pa.types.is_duration(column.type):  # type: ignore[attr-defined]
        return column.cast(pa.int64()).to_numpy(zero_copy_only=False)  # type: ignore[attr-defined]
    return column.to_numpy(zero_copy_only=False).astype(np.int64)  # type: ignore[attr-defined]


def _add_chunk(contents: Contents, chunk: object, names: Names) -> None:
    batch = chunk.to_record_batch()  # type: ignore[attr-defined]
    entity = (batch.schema.metadata or {}).get(b"rerun:entity_path", b"").decode()
    contents.entities.add(entity)
    if entity == names.meta:
        contents.meta_text = _text(batch, "meta") or contents.meta_text
        contents.meta_digest = _text(batch, "meta_sha256") or contents.meta_digest
    elif entity == names.end:
        contents.complete = _text(batch, "complete") == "yes"
    elif entity == names.verdict:
        contents.verdict = _text(batch, "TextDocument:text") or contents.verdict
    if not entity.startswith(names.errors + "/"):
        return
    for timeline in set(chunk.timeline_names) & set(names.timelines):  # type: ignore[attr-defined]
        values = _index_values(batch.column(timeline))
        if len(values):  # the states recorded (tolerance lines run wider)
            scale = 1e9 if timeline == "time" else 1
            span = contents.ranges.setdefault(timeline, [np.inf, -np.inf])
            span[:] = [min(span[0], values.min() / scale), max(span[1], values.max() / scale)]
        if "Scalars:scalars" in batch.schema.names:
            column = batch.column("Scalars:scalars")
            rows = np.asarray(column.flatten().to_numpy(zero_copy_only=False), dtype=float).reshape(len(column), 2)
            contents.errors.setdefault((timeline, entity[len(names.errors) + 1:]), []).append((values, rows))


def _read(path: Path, names: Names) -> Contents:
    import warnings

    import rerun as rr

    contents = Contents()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        reader = rr.chunk.RrdReader(path)
        stores = reader.recordings()
        if not stores:
            return contents
        contents.application_id = stores[0].application_id
        for chunk in reader.stream(store=stores[0]).to_chunks():
            _add_chunk(contents, chunk, names)
    return contents


def _child(path: str, names: Names, sender: object) -> None:
    """The child's work: read, then send ``("ok", Contents)`` or ``("error", first line)``. A Ctrl-C is the
    parent's to answer (it stops the child): here it is ignored, so it never reads as the decoder's error."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.environ.setdefault("RUST_LOG", "off")  # as the parent has it; whatever Rerun logs is captured below
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            result: tuple[str, object] = ("ok", _read(Path(path), names))
        except BaseException as exc:  # noqa: BLE001 (pyo3's PanicException is a BaseException)
            lines = str(exc).strip().splitlines()
            result = ("error", lines[0] if lines else type(exc).__name__)
        sink.seek(0)
        text = _ANSI.sub("", sink.read().decode(errors="replace"))
    log = [line.strip() for line in text.splitlines() if " ERROR " in f" {line} " or " WARN " in f" {line} "]
    if result[0] == "ok":
        result[1].log = log  # type: ignore[attr-defined]
    sender.send(result)  # type: ignore[attr-defined]


def _rss(pid: int) -> int:
    """A process's resident memory in bytes (0 where /proc does not tell)."""
    try:
        with open(f"/proc/{pid}/status", "rb") as status:
            for line in status:
                if line.startswith(b"VmRSS:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return 0


def _death(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f"Rerun's decoder died reading it ({signal.Signals(-code).name})"
        except ValueError:
            return f"Rerun's decoder died reading it (signal {-code})"
    return f"Rerun's decoder ended without an answer (exit {code})"


def decode(path: Path, names: Names, seconds: float) -> Contents:
    """The first recording of ``path``, read by Rerun in a child process (see the module docstring).

    Raises:
        DecodeError: Rerun raised (the message is its first line), or the child died, ran past ``seconds``
            or past ``MAX_DECODER_RSS``.
    """
    context = multiprocessing.get_context("spawn")
    receiver, sender = context.Pipe(duplex=False)
    child = context.Process(target=_child, args=(str(path), names, sender), daemon=True)
    child.start()
    sender.close()
    try:
        deadline = time.monotonic() + seconds
        while not receiver.poll(POLL_SECONDS):
            if not child.is_alive():
                if receiver.poll(0):
                    break
                child.join()
                raise DecodeError(_death(child.exitcode))
            if time.monotonic() > deadline:
                raise DecodeError(f"Rerun's decoder took over {seconds:.0f} s: stopped")
            if _rss(child.pid) > MAX_DECODER_RSS:
                raise DecodeError(f"decoding it took over {MAX_DECODER_RSS >> 30} GiB of memory: stopped")
        try:
            status, value = receiver.recv()
        except (EOFError, OSError):
            child.join()
            raise DecodeError(_death(child.exitcode)) from None
    finally:
        if child.is_alive():
            child.kill()
        child.join()
        receiver.close()
    if status != "ok":
        raise DecodeError(str(value))
    return value  # type: ignore[return-value]
