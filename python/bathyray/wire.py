"""Packed repeated fields read straight from a message's wire bytes.

Turning a repeated field of a parsed message into an array walks it element by element
(~100 us for 2048 floats); the same field in the serialized bytes is one contiguous run
(proto3 packs repeated scalars), which NumPy reads at once. The frames of render calls
use this; parsed messages are still kept for every other field.
"""

from __future__ import annotations

from typing import Dict, List, Tuple

import numpy as np

Span = Tuple[int, int]


def _varint(buf, pos: int) -> Tuple[int, int]:
    result = shift = 0
    while True:
        byte = buf[pos]
        pos += 1
        result |= (byte & 0x7F) << shift
        if byte < 0x80:
            return result, pos
        shift += 7


def length_delimited(buf, start: int = 0, end: int = -1) -> Dict[int, List[Span]]:
    """Field number -> spans of its length-delimited values (sub-messages, packed
    repeated fields, bytes) in buf[start:end], in order; other fields are skipped."""
    end = len(buf) if end < 0 else end
    fields: Dict[int, List[Span]] = {}
    pos = start
    while pos < end:
        key, pos = _varint(buf, pos)
        number, wire_type = key >> 3, key & 7
        if wire_type == 0:
            _, pos = _varint(buf, pos)
        elif wire_type == 1:
            pos += 8
        elif wire_type == 5:
            pos += 4
        elif wire_type == 2:
            size, pos = _varint(buf, pos)
            fields.setdefault(number, []).append((pos, pos + size))
            pos += size
        else:
            raise ValueError(f"unsupported wire type {wire_type} of field {number}")
    if pos != end:
        raise ValueError("truncated message")
    return fields


def packed_fixed(buf, spans: List[Span], dtype: str) -> np.ndarray:
    """A packed float/double/fixed field (dtype "<f4", "<f8", ...), as a writable copy."""
    item = np.dtype(dtype).itemsize
    parts = [np.frombuffer(buf, dtype=dtype, count=(e - s) // item, offset=s) for s, e in spans]
    if not parts:
        return np.zeros(0, dtype=np.dtype(dtype).newbyteorder("="))
    return (parts[0] if len(parts) == 1 else np.concatenate(parts)).astype(
        np.dtype(dtype).newbyteorder("="), copy=True)


def packed_varint(buf, spans: List[Span], dtype) -> np.ndarray:
    """A packed uint32/uint64 field, decoded with NumPy (no per-element Python): one pass
    per byte of the longest varint (values below 128 need one, below 16384 two)."""
    parts = []
    for s, e in spans:
        raw = np.frombuffer(buf, dtype=np.uint8, count=e - s, offset=s)
        ends = np.flatnonzero(raw < 0x80)
        if ends.size == raw.size:
            parts.append(raw.astype(dtype))
            continue
        starts = np.empty_like(ends)
        starts[0] = 0
        starts[1:] = ends[:-1] + 1
        lengths = ends - starts + 1
        low = (raw & 0x7F).astype(np.uint64)
        values = low[starts]
        for j in range(1, int(lengths.max())):
            longer = lengths > j
            values[longer] |= low[starts[longer] + j] << np.uint64(7 * j)
        parts.append(values.astype(dtype))
    if not parts:
        return np.zeros(0, dtype=dtype)
    return parts[0] if len(parts) == 1 else np.concatenate(parts)
