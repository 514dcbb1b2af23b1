#!/usr/bin/env python3
"""Checks that each file named is a whole, valid PNG: signature, every chunk's CRC,
IHDR, and IDAT inflating to exactly the rows IHDR promises. Exit 1 on the first bad one."""
import struct
import sys
import zlib

def check(path):
    data = open(path, "rb").read()
    if data[:8] != b"\x89PNG\r\n\x1a\n":
        return "no PNG signature"
    at, idat, ihdr, ended = 8, b"", None, False
    while at < len(data):
        if at + 8 > len(data):
            return "truncated chunk header"
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        crc = data[at + 8 + length:at + 12 + length]
        if len(body) != length or len(crc) != 4:
            return f"truncated {kind!r} chunk"
        if zlib.crc32(kind + body) != struct.unpack(">I", crc)[0]:
            return f"bad CRC in {kind!r}"
        if kind == b"IHDR":
            ihdr = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat += body
        elif kind == b"IEND":
            ended = True
        at += 12 + length
    if not ihdr or not ended:
        return "missing IHDR or IEND"
    width, height, depth, color = ihdr[:4]
    channels = {2: 3, 6: 4, 0: 1, 4: 2}.get(color, 0)
    if depth != 8 or not channels:
        return f"unexpected depth {depth} / color type {color}"
    raw = zlib.decompress(idat)
    if len(raw) != height * (1 + width * channels):
        return f"image data inflates to {len(raw)} bytes, not {height * (1 + width * channels)}"
    return None

bad = 0
for path in sys.argv[1:]:
    problem = check(path)
    if problem:
        print(f"{path}: {problem}")
        bad += 1
print(f"{len(sys.argv) - 1 - bad} valid PNG, {bad} bad")
sys.exit(1 if bad else 0)
