"""A structural check of a ROS 1 ``.bag`` file before rosbags reads it: every record's
declared header and data lengths must fit in the file (and in its chunk), so a damaged
or hostile length cannot make the reader allocate gigabytes (a read of n bytes allocates
n up front). Reads 8 bytes a record and the small record headers, never the data."""

from __future__ import annotations

from pathlib import Path
from typing import BinaryIO

__all__ = ["check_ros1_lengths", "MAGIC"]

MAGIC = b"#ROSBAG V2.0\n"
_CHUNK_OP = b"\x05"
#: Largest record header read to look for a chunk's compression [bytes]; real ones are < 200.
MAX_HEADER_BYTES = 1 << 16


def _u32(fh: BinaryIO) -> int | None:
    raw = fh.read(4)
    return int.from_bytes(raw, "little") if len(raw) == 4 else None


def _fields(header: bytes) -> dict[bytes, bytes]:
    out, pos = {}, 0
    while pos + 4 <= len(header):
        n = int.from_bytes(header[pos:pos + 4], "little")
        name, _, value = header[pos + 4:pos + 4 + n].partition(b"=")
        out[name] = value
        pos += 4 + n
    return out


def _walk(fh: BinaryIO, start: int, end: int, *, inner: bool) -> str | None:
    """The first problem of the records in [start, end), or None."""
    pos = start
    while pos < end:
        fh.seek(pos)
        header_len = _u32(fh)
        if header_len is None or pos + 8 + header_len > end:
            return f"the record at byte {pos} declares a {header_len}-byte header"
        header = fh.read(header_len) if header_len <= MAX_HEADER_BYTES else b""
        data_len = _u32(fh)
        data_at = pos + 8 + header_len
        if data_len is None or data_at + data_len > end:
            return f"the record at byte {pos} declares {data_len} bytes of data"
        fields = _fields(header)
        if not inner and fields.get(b"op") == _CHUNK_OP and fields.get(b"compression") == b"none":
            problem = _walk(fh, data_at, data_at + data_len, inner=True)
            if problem:
                return problem
        pos = data_at + data_len
    return None


def check_ros1_lengths(path: Path) -> str | None:
    """None if every record of the ``.bag`` at ``path`` fits, else what does not."""
    with open(path, "rb") as fh:
        if fh.read(len(MAGIC)) != MAGIC:
            return "not a ROS 1 bag (no '#ROSBAG V2.0' line)"
        fh.seek(0, 2)
        return _walk(fh, len(MAGIC), fh.tell(), inner=False)
