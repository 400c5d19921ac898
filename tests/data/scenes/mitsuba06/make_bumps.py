#!/usr/bin/env python3
"""Writes bumps.png: a 64x64 8-bit grey height map, 0.5 + 0.25 (sin 2πx/16 · cos 2πy/16) +
0.2 · a 45° ridge, for the bumpmap scene (no libraries beyond Python's own)."""
import math
import struct
import zlib

W = H = 64
rows = bytearray()
for y in range(H):
    rows.append(0)  # PNG filter: none
    for x in range(W):
        h = 0.5 + 0.25 * math.sin(2 * math.pi * x / 16) * math.cos(2 * math.pi * y / 16)
        h += 0.2 * math.cos(2 * math.pi * (x + y) / 32) ** 8
        rows.append(max(0, min(255, round(255 * h))))


def chunk(kind, data):
    c = struct.pack(">I", len(data)) + kind + data
    return c + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)


png = b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", W, H, 8, 0, 0, 0, 0))
png += chunk(b"IDAT", zlib.compress(bytes(rows), 9)) + chunk(b"IEND", b"")
open("bumps.png", "wb").write(png)
