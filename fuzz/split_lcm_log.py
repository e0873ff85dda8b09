#!/usr/bin/env python3
"""Splits LCM event logs into one file per distinct message (its bytes as
published): the seeds of lcm_decoders_fuzz.

Usage: split_lcm_log.py OUT_DIR LOG...

The event format (LCM's, big-endian): sync word 0xEDA1DA01, int64 event
number, int64 timestamp (us), int32 channel length, int32 data length, the
channel, the data. Stops at the first damaged event.
"""
import hashlib
import os
import struct
import sys

SYNC = 0xEDA1DA01
HEADER = struct.Struct(">IqqII")


def main():
    out_dir, logs = sys.argv[1], sys.argv[2:]
    os.makedirs(out_dir, exist_ok=True)
    written = 0
    for log in logs:
        with open(log, "rb") as f:
            data = f.read()
        pos = 0
        while pos + HEADER.size <= len(data):
            sync, _, _, channel_len, data_len = HEADER.unpack_from(data, pos)
            end = pos + HEADER.size + channel_len + data_len
            if sync != SYNC or end > len(data):
                break
            message = data[pos + HEADER.size + channel_len:end]
            name = hashlib.sha1(message).hexdigest()
            path = os.path.join(out_dir, name)
            if not os.path.exists(path):
                with open(path, "wb") as f:
                    f.write(message)
                written += 1
            pos = end
    print(f"split_lcm_log: {written} messages into {out_dir}")


if __name__ == "__main__":
    main()
