"""A seal over every byte of a recording, checked in pure Python before Rerun reads the file.

Rerun's own checks do not cover every byte of an ``.rrd`` (measured on 0.41:
single-byte flips that pass ``rerun rrd verify``, one of which changed a
verdict; flips that abort the reader in native code). So ``bench record``
seals the file it wrote and ``bench inspect`` refuses a file whose seal does
not hold *before* any byte reaches Rerun's native decoder.

The layout of an RRD stream (rerun 0.41, ``re_log_encoding``)::

    StreamHeader  12 B   "RRF2", version, options
    messages      16 B header (kind u64 LE, len u64 LE) + payload, repeated
    End message   kind 0, payload = the RRD footer (protobuf: the manifests)
    StreamFooter  32 B   payload offset u64, payload size u64, xxh32(payload) u32, "RRF2", "FOOT", 1 u32

The seal is one more field of the footer's protobuf message (field 15, bytes:
``bench-seal/1:`` + the SHA-256, in hex, of every byte of the file before the
field). Protobuf readers skip fields they do not know, so Rerun (SDK, viewer,
``rerun rrd verify``) reads the sealed file as before; the StreamFooter's size
and checksum are rewritten to include the field. Checking a file:

1. the StreamFooter: magic, identifier, version, ``offset + size + 32`` equals
   the file length (so a file cut anywhere fails), an End message header right
   before the payload with the same size;
2. the seal field at the very end of the payload; the SHA-256 of everything
   before it;
3. the StreamFooter's xxh32 of the payload (the 4 bytes the SHA-256 cannot
   cover, since they depend on it).

The file is checked from an open file in chunks, never read whole; the footer's payload is bounded.

Every byte is then accounted for: the SHA-256 covers the bytes before the
seal's digest, the digest covers itself (a changed hex digit no longer
matches), and the 32 bytes after it are checked field by field.
"""

from __future__ import annotations

import hashlib
import struct
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO

MAGIC = b"bench-seal/1:"
FIELD_TAG = bytes([(15 << 3) | 2])  # field 15, wire type 2 (length-delimited)
VALUE_SIZE = len(MAGIC) + 64
FIELD = FIELD_TAG + bytes([VALUE_SIZE])  # VALUE_SIZE < 128: a one-byte varint length
STREAM_HEADER = 12
MESSAGE_HEADER = 16
STREAM_FOOTER = 32
FOOTER_TAIL = b"RRF2FOOT" + struct.pack("<I", 1)
END_KIND = 0
CRC_SEED = 7850921  # rerun's StreamFooter::CRC_SEED ("RERUN" in base 26)
MAX_FOOTER_BYTES = 16 << 20  # the RRD footer (chunk manifests: ~250 kB for a 10 s UR5 recording), xxh32'd in Python
CHUNK = 1 << 20


class SealError(Exception):
    """The file is not byte for byte the one ``bench record`` sealed (the message says what is wrong)."""


_M = 0xFFFFFFFF
_P1, _P2, _P3, _P4, _P5 = 2654435761, 2246822519, 3266489917, 668265263, 374761393


def _rotl(x: int, r: int) -> int:
    return ((x << r) | (x >> (32 - r))) & _M


def xxh32(data: bytes, seed: int = 0) -> int:
    """XXH32 (Yann Collet's xxHash, 32-bit), the checksum of Rerun's StreamFooter.

    Pure Python, ~0.2 µs per byte (the footer payload of a 10 s UR5 recording: ~50 ms); on
    inspection it runs only on files whose SHA-256 already matched.
    """
    n, i = len(data), 0
    if n >= 16:
        v1, v2, v3, v4 = (seed + _P1 + _P2) & _M, (seed + _P2) & _M, seed & _M, (seed - _P1) & _M
        M, P1, P2 = _M, _P1, _P2
        for a, b, c, d in struct.iter_unpack("<4I", memoryview(data)[: n - n % 16]):  # rotl(v + x P2, 13) P1, inlined
            v1 = (v1 + a * P2) & M
            v1 = (((v1 << 13) | (v1 >> 19)) * P1) & M
            v2 = (v2 + b * P2) & M
            v2 = (((v2 << 13) | (v2 >> 19)) * P1) & M
            v3 = (v3 + c * P2) & M
            v3 = (((v3 << 13) | (v3 >> 19)) * P1) & M
            v4 = (v4 + d * P2) & M
            v4 = (((v4 << 13) | (v4 >> 19)) * P1) & M
        i = n - n % 16
        h = (_rotl(v1, 1) + _rotl(v2, 7) + _rotl(v3, 12) + _rotl(v4, 18)) & _M
    else:
        h = (seed + _P5) & _M
    h = (h + n) & _M
    while i + 4 <= n:
        h = (_rotl((h + struct.unpack_from("<I", data, i)[0] * _P3) & _M, 17) * _P4) & _M
        i += 4
    while i < n:
        h = (_rotl((h + data[i] * _P5) & _M, 11) * _P1) & _M
        i += 1
    h ^= h >> 15
    h = (h * _P2) & _M
    h ^= h >> 13
    h = (h * _P3) & _M
    h ^= h >> 16
    return h


Read = Callable[[int, int], bytes]  # (offset, size) -> the file's bytes there


def _footer(read: Read, length: int) -> tuple[int, int, int]:
    """(payload offset, payload size, checksum) of the stream of ``length`` bytes, after checking its frame."""
    if read(0, 4) != b"RRF2":
        raise SealError("not a Rerun recording (an .rrd file starts with RRF2)" if length >= 4 else "empty or cut short")
    if length < STREAM_HEADER + MESSAGE_HEADER + STREAM_FOOTER:
        raise SealError("not an RRD file or cut short")
    tail = read(length - STREAM_FOOTER, STREAM_FOOTER)
    if tail[-len(FOOTER_TAIL):] != FOOTER_TAIL:
        raise SealError("the RRD stream footer is missing or altered: the file was cut short or changed")
    offset, size, crc = struct.unpack_from("<QQI", tail)
    if offset + size + STREAM_FOOTER != length or offset < STREAM_HEADER + MESSAGE_HEADER:
        raise SealError(f"the stream footer describes a file of another length than {length} bytes")
    if struct.unpack("<QQ", read(offset - MESSAGE_HEADER, MESSAGE_HEADER)) != (END_KIND, size):
        raise SealError("the end-of-stream message does not match the stream footer")
    if size > MAX_FOOTER_BYTES:
        raise SealError(f"its RRD footer is over {MAX_FOOTER_BYTES >> 20} MiB")
    return offset, size, crc


def seal(path: Path) -> None:
    """Add the seal to the RRD file ``path`` written by Rerun (in place: only the end message's header and the tail change)."""
    with open(path, "r+b") as f:
        data = f.read()
        offset, size, _ = _footer(lambda at, n: data[at:at + n], len(data))
        view = memoryview(data)
        sealed_size = size + len(FIELD) + VALUE_SIZE
        header = struct.pack("<QQ", END_KIND, sealed_size)
        digest = hashlib.sha256(view[: offset - MESSAGE_HEADER])
        for part in (header, view[offset: offset + size], FIELD + MAGIC):
            digest.update(part)
        field = FIELD + MAGIC + digest.hexdigest().encode()
        crc = xxh32(bytes(view[offset: offset + size]) + field, CRC_SEED)
        f.seek(offset - MESSAGE_HEADER)
        f.write(header)
        f.seek(offset + size)
        f.write(field + struct.pack("<QQI", offset, sealed_size, crc) + FOOTER_TAIL)
        f.truncate()


def check_seal(f: BinaryIO, length: int) -> int:
    """Raise :class:`SealError` unless the open file ``f`` (``length`` bytes) is exactly a file :func:`seal` wrote;
    the offset of its end message (where the messages stop).

    The file is read in chunks (never whole): the footer, then every byte before the digest through SHA-256."""
    def read(at: int, n: int) -> bytes:
        f.seek(at)
        return f.read(n)

    offset, size, crc = _footer(read, length)
    end = offset + size
    digest_at = end - 64
    payload = read(offset, size)
    if size < len(FIELD) + VALUE_SIZE or payload[-64 - len(FIELD) - len(MAGIC):-64] != FIELD + MAGIC:
        raise SealError("no bench seal (not written by bench record, or rewritten by another tool)")
    digest = hashlib.sha256()
    f.seek(0)
    for start in range(0, digest_at, CHUNK):
        digest.update(f.read(min(CHUNK, digest_at - start)))
    if digest.hexdigest().encode() != payload[-64:]:
        raise SealError("its bytes do not match the seal written with it")
    if xxh32(payload, CRC_SEED) != crc:
        raise SealError("the stream footer's checksum does not match")
    return offset - MESSAGE_HEADER
