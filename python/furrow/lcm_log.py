"""Reading LCM event logs written by Furrow (``furrow run --lcm-log``,
``furrow-controller --lcm-log``) into NumPy arrays or pandas frames.

The log format is LCM's: events one after the other, each a big-endian
header (sync word 0xEDA1DA01, event number int64, timestamp int64 in
microseconds, channel length int32, data length int32), the channel name
and the message bytes. Each message starts with its type's 8-byte
fingerprint; the message types are Furrow's own (``lcmtypes/*.lcm``,
generated for Python by ``lcm-gen -p`` into the package ``furrow_lcm``),
so a message is decoded by the type whose fingerprint it carries, whatever
its channel is called.
"""
import os
import struct

import numpy as np

from ._errors import LcmLogError

SYNC = 0xEDA1DA01
_HEADER = struct.Struct(">IqqII")


def _types():
    """Furrow's message classes by packed fingerprint."""
    import furrow_lcm

    by_fingerprint = {}
    for name in dir(furrow_lcm):
        cls = getattr(furrow_lcm, name)
        if isinstance(cls, type) and hasattr(cls, "_get_packed_fingerprint"):
            by_fingerprint[cls._get_packed_fingerprint()] = cls
    return by_fingerprint


def iter_events(path):
    """Yields (event_number, utime_us, channel, data) for every event.

    Raises LcmLogError naming the file and the byte offset of a bad sync
    word or a truncated event (everything before it has been yielded)."""
    path = os.fspath(path)
    try:
        f = open(path, "rb")
    except OSError as e:
        raise LcmLogError(f"{path}: cannot open the LCM log: {e.strerror}") from None
    with f:
        offset = 0
        while True:
            head = f.read(_HEADER.size)
            if not head:
                return
            if len(head) < _HEADER.size:
                raise LcmLogError(f"{path}: byte {offset}: truncated event header "
                                  f"({len(head)} of {_HEADER.size} bytes)")
            sync, number, utime, clen, dlen = _HEADER.unpack(head)
            if sync != SYNC:
                raise LcmLogError(f"{path}: byte {offset}: sync word 0x{sync:08X}, expected "
                                  f"0x{SYNC:08X} (not an LCM log, or damaged here)")
            body = f.read(clen + dlen)
            if len(body) < clen + dlen:
                raise LcmLogError(f"{path}: byte {offset}: truncated event {number} "
                                  f"({len(body)} of {clen + dlen} bytes)")
            try:
                channel = body[:clen].decode("utf-8")
            except UnicodeDecodeError:
                raise LcmLogError(f"{path}: byte {offset}: the channel name is not UTF-8") from None
            yield number, utime, channel, body[clen:]
            offset += _HEADER.size + clen + dlen


def _column(values):
    """A list of message field values as a NumPy array (numbers, bools) or
    an object array (strings, nested messages, sequences)."""
    if values and all(isinstance(v, bool) for v in values):
        return np.array(values, dtype=bool)
    if values and all(isinstance(v, int) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=np.int64)
    if values and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in values):
        return np.array(values, dtype=np.float64)
    out = np.empty(len(values), dtype=object)
    out[:] = values
    return out


def read_lcm_log(path, channels=None, as_frames=False):
    """Reads a Furrow LCM log.

    Returns {channel: table}. A table is a dict: ``type``, the message
    type's name (a str), and equal-length columns: ``log_utime`` (the
    event's log timestamp, µs) then every field of the message type
    (numbers and bools as NumPy arrays, strings and sequences as object
    arrays). ``channels`` limits the channels read (an iterable of names).
    With ``as_frames=True`` each table is a pandas DataFrame whose
    ``attrs["type"]`` is the type's name (pandas must be installed).

    Channels whose messages are of no Furrow type are not decoded; they
    are counted under the key ``None`` as {channel: events}.
    Raises LcmLogError (see iter_events) for a damaged log.
    """
    types = _types()
    wanted = set(channels) if channels is not None else None
    rows = {}
    unknown = {}
    for _, utime, channel, data in iter_events(path):
        if wanted is not None and channel not in wanted:
            continue
        cls = types.get(bytes(data[:8]))
        if cls is None:
            unknown[channel] = unknown.get(channel, 0) + 1
            continue
        msg = cls.decode(data)
        entry = rows.setdefault(channel, {"cls": cls, "utime": [], "fields": {s: [] for s in cls.__slots__}})
        if entry["cls"] is not cls:
            raise LcmLogError(f"{os.fspath(path)}: channel '{channel}' carries both "
                              f"{entry['cls'].__name__} and {cls.__name__}")
        entry["utime"].append(utime)
        for s in cls.__slots__:
            entry["fields"][s].append(getattr(msg, s))
    out = {}
    for channel, entry in rows.items():
        table = {"log_utime": np.array(entry["utime"], dtype=np.int64)}
        for s, values in entry["fields"].items():
            table[s] = _column(values)
        table["type"] = entry["cls"].__name__
        if as_frames:
            import pandas as pd

            name = table.pop("type")
            frame = pd.DataFrame(table)
            frame.attrs["type"] = name
            out[channel] = frame
        else:
            out[channel] = table
    if unknown:
        out[None] = unknown
    return out
