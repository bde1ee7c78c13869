#!/usr/bin/env python3
"""Prints robot-link frames as hex, for the `send_hex` of a `fake_robot` setup in a case file.

The layout is docs/hardware.md, "Frames": "LR", major, type, u32 sequence, u16 payload length,
u16 header check (low 16 bits of the CRC-32 of bytes 2..9), payload, u32 CRC-32 of bytes 2..end.
Usage: frames.py NAME  (one of the names in FRAMES below), or frames.py to list them all.
"""
import struct
import sys
import zlib


def frame(msg_type, payload=b"", major=1, seq=0, length=None, header_check=None, crc=None):
    n = len(payload) if length is None else length
    head = struct.pack("<BBIH", major, msg_type, seq, n)
    check = zlib.crc32(head) & 0xFFFF if header_check is None else header_check
    body = head + struct.pack("<H", check) + payload
    tail = zlib.crc32(body) if crc is None else crc
    return b"LR" + body + struct.pack("<I", tail)


HELLO_A = struct.pack("<BBB", 1, 0, 0)
STATE = struct.pack("<9dB", 0, 70.7, 70.7, 0, 0, 70.7, 70.7, 0, 0, 0)

FRAMES = {
    "hello_v2": frame(1, struct.pack("<BBB", 2, 0, 0), major=2),
    "hello_says_v2": frame(1, struct.pack("<BBB", 2, 0, 0)),
    "hello_bad_crc": frame(1, HELLO_A, crc=0x12345678),
    "hello_bad_header_check": frame(1, HELLO_A, header_check=0xBEEF),
    "hello_short_payload": frame(1, b"\x01\x00"),
    "state_for_hello": frame(6, STATE),
    "error_lost_ladder": frame(9, struct.pack("<H", 7) + b"lost the ladder"),
    "unknown_type": frame(42, b""),
    "oversized": frame(1, b"", length=2000),
    "hello_a": frame(1, HELLO_A),
    "hello_b": frame(1, struct.pack("<BBB", 1, 0, 1)),
}

if __name__ == "__main__":
    names = sys.argv[1:] or list(FRAMES)
    for name in names:
        print(name, FRAMES[name].hex())
