"""The message frame of a sealed recording, checked in pure Python before Rerun's decoder sees it.

The seal (:mod:`bench.recording.seal`) proves a file is the one ``bench record`` wrote, but it has no
key: anyone can change the bytes and compute the seal again. So the frame is checked too, and the
work the decoder would do is bounded before it starts. Between the 12-byte stream header and the end
message (rerun 0.41, ``re_log_encoding``), each message is a 16-byte header (kind, length: u64 LE) and
a protobuf payload; an ``ArrowMsg`` (kind 2) declares how large its LZ4-compressed Arrow payload is
once decompressed (field 3), and Rerun allocates that much before decompressing. A message that runs
past the end, a kind Rerun does not write, too many messages, or declared sizes over
``MAX_DECODED_BYTES`` in all (a compression bomb) are :class:`~bench.recording.seal.SealError`.
The file is read message by message, never whole.
"""

from __future__ import annotations

import struct
from typing import BinaryIO

from bench.recording.seal import MESSAGE_HEADER, STREAM_HEADER, SealError

MAX_DECODED_BYTES = 512 << 20  # the Arrow payloads once decompressed, in all
MAX_MESSAGES = 200_000  # a 10 s UR5 recording has ~2 000
KINDS = {1: "SetStoreInfo", 2: "ArrowMsg", 3: "BlueprintActivationCommand"}
ARROW_MSG, COMPRESSION, UNCOMPRESSED_SIZE, PAYLOAD = 2, 2, 3, 5  # message kind; ArrowMsg's protobuf fields
LZ4 = 2  # ArrowMsg.compression: 1 none, 2 LZ4


def _varint(data: bytes, at: int) -> tuple[int, int]:
    value = shift = 0
    while shift < 64:
        if at >= len(data):
            raise SealError("a message's protobuf is cut short")
        byte = data[at]
        value |= (byte & 0x7F) << shift
        at, shift = at + 1, shift + 7
        if byte < 0x80:
            return value, at
    raise SealError("a message's protobuf holds a varint over 10 bytes")


def _fields(payload: bytes) -> dict[int, int]:
    """The top-level fields of a protobuf message: varints by value, length-delimited ones by length."""
    fields, at = {}, 0
    while at < len(payload):
        key, at = _varint(payload, at)
        number, wire = key >> 3, key & 7
        if wire == 0:
            fields[number], at = _varint(payload, at)
        elif wire == 2:
            size, at = _varint(payload, at)
            if at + size > len(payload):
                raise SealError("a message's protobuf field runs past its end")
            fields[number], at = size, at + size
        elif wire in (1, 5):
            at += 8 if wire == 1 else 4
        else:
            raise SealError(f"a message's protobuf has wire type {wire}")
    return fields


def _decoded_size(payload: bytes) -> int:
    """What an ArrowMsg's Arrow payload is once decompressed (its own size when it is not compressed)."""
    fields = _fields(payload)
    return fields.get(UNCOMPRESSED_SIZE, 0) if fields.get(COMPRESSION) == LZ4 else fields.get(PAYLOAD, 0)


def check_structure(f: BinaryIO, end_message: int) -> int:
    """Walk the messages of the open, sealed file ``f`` from its stream header to ``end_message`` (the end
    message's header offset); the Arrow payloads' decompressed size in all.

    Raises:
        SealError: the frame is broken, or the decoder's work is over its bounds.
    """
    at, count, decoded = STREAM_HEADER, 0, 0
    f.seek(at)
    while at < end_message:
        header = f.read(MESSAGE_HEADER)
        if len(header) < MESSAGE_HEADER:
            raise SealError("a message header is cut short")
        kind, size = struct.unpack("<QQ", header)
        at += MESSAGE_HEADER
        if kind not in KINDS:
            raise SealError(f"message {count + 1} has kind {kind}, which Rerun does not write")
        if size > end_message - at:
            raise SealError(f"message {count + 1} runs past the end of the stream")
        count += 1
        if count > MAX_MESSAGES:
            raise SealError(f"over {MAX_MESSAGES} messages")
        if kind == ARROW_MSG:
            decoded += _decoded_size(f.read(size))
            if decoded > MAX_DECODED_BYTES:
                raise SealError(f"its messages would decompress to over {MAX_DECODED_BYTES >> 20} MiB "
                                f"(a compression bomb?)")
        else:
            f.seek(size, 1)
        at += size
    if at != end_message:
        raise SealError("the messages do not end where the end message begins")
    return decoded
