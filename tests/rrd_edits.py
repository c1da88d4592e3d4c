"""Editing a sealed recording the way an attacker would: change bytes, then compute the seal again (it has no
key). Used by tests/test_hostile_recordings.py; ``python tests/rrd_edits.py FILE OUT`` searches for a byte
flip that makes Rerun's decoder die in native code (each try decoded in a forked child), writes the
re-sealed file to OUT and exits 0, or exits 1 if none of its tries did.
"""

from __future__ import annotations

import hashlib
import os
import random
import struct
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from bench.recording.seal import CRC_SEED, MESSAGE_HEADER, STREAM_FOOTER, STREAM_HEADER, xxh32  # noqa: E402
from bench.recording.structure import ARROW_MSG, UNCOMPRESSED_SIZE  # noqa: E402

TRIES = 600


def reseal(data: bytes) -> bytes:
    """``data`` with its seal digest and the stream footer's checksum computed again."""
    out = bytearray(data)
    offset, size, _ = struct.unpack_from("<QQI", out, len(out) - STREAM_FOOTER)
    end = offset + size
    out[end - 64:end] = hashlib.sha256(out[:end - 64]).hexdigest().encode()
    struct.pack_into("<I", out, len(out) - STREAM_FOOTER + 16, xxh32(bytes(out[offset:end]), CRC_SEED))
    return bytes(out)


def arrow_messages(data: bytes) -> list[tuple[int, int]]:
    """(payload offset, payload size) of every ArrowMsg."""
    found, at = [], STREAM_HEADER
    end = struct.unpack_from("<Q", data, len(data) - STREAM_FOOTER)[0] - MESSAGE_HEADER
    while at < end:
        kind, size = struct.unpack_from("<QQ", data, at)
        if kind == ARROW_MSG:
            found.append((at + MESSAGE_HEADER, size))
        at += MESSAGE_HEADER + size
    return found


def _varint(value: int) -> bytes:
    out = bytearray()
    while True:
        out.append((value & 0x7F) | (0x80 if value > 0x7F else 0))
        value >>= 7
        if not value:
            return bytes(out)


def with_declared_size(data: bytes, message: int, declared: int | None = None) -> bytes:
    """The ArrowMsg number ``message`` re-encoded with its declared decompressed size set to ``declared`` (None:
    kept), its header, what follows and the stream footer moved to fit, and the file sealed again."""
    start, size = arrow_messages(data)[message]
    payload, at, out = data[start:start + size], 0, bytearray()
    while at < len(payload):
        key_start = at
        key = payload[at]
        at += 1
        value_start = at
        while payload[at] & 0x80:
            at += 1
        at += 1
        if key & 7 == 2:  # length-delimited: the varint read is its length
            length = sum((b & 0x7F) << (7 * k) for k, b in enumerate(payload[value_start:at]))
            at += length
        elif key & 7 == 0 and key >> 3 == UNCOMPRESSED_SIZE and declared is not None:
            out += bytes([key]) + _varint(declared)
            continue
        out += payload[key_start:at]
    grown = len(out) - size
    edited = bytearray(data[:start - MESSAGE_HEADER] + struct.pack("<QQ", ARROW_MSG, len(out)) + out
                       + data[start + size:])
    offset, total, crc = struct.unpack_from("<QQI", edited, len(edited) - STREAM_FOOTER)
    struct.pack_into("<QQI", edited, len(edited) - STREAM_FOOTER, offset + grown, total, crc)
    return reseal(bytes(edited))


def _dies(path: Path) -> bool:
    """Whether Rerun's decoder dies on ``path`` by a signal (decoded in a forked child, its stderr dropped)."""
    import rerun as rr

    pid = os.fork()
    if pid == 0:
        os.dup2(os.open(os.devnull, os.O_WRONLY), 2)
        try:
            reader = rr.chunk.RrdReader(path)
            for chunk in reader.stream(store=reader.recordings()[0]).to_chunks():
                chunk.to_record_batch()
        except BaseException:  # noqa: BLE001
            os._exit(1)
        os._exit(0)
    return os.WIFSIGNALED(os.waitpid(pid, 0)[1])


def find_abort(source: Path, out: Path) -> bool:
    data, rng = source.read_bytes(), random.Random(25)
    messages = arrow_messages(data)
    for _ in range(TRIES):
        start, size = rng.choice(messages)
        flipped = bytearray(data)
        flipped[start + rng.randrange(size)] ^= 1 << rng.randrange(8)
        out.write_bytes(reseal(bytes(flipped)))
        if _dies(out):
            return True
    out.unlink()
    return False


if __name__ == "__main__":
    sys.exit(0 if find_abort(Path(sys.argv[1]), Path(sys.argv[2])) else 1)
