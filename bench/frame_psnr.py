#!/usr/bin/env python3
"""PSNR in dB of one 8-bit PNG frame against another of the same size (RGB; inf where equal).
Decodes with zlib alone (any colour type glserve writes: RGB or RGBA, 8 bits, every filter)."""
import math
import struct
import sys
import zlib


def pixels(path):
    data = open(path, "rb").read()
    at, idat = 8, b""
    while at < len(data):
        length, kind = struct.unpack(">I4s", data[at:at + 8])
        body = data[at + 8:at + 8 + length]
        if kind == b"IHDR":
            width, height, depth, colour = struct.unpack(">IIBB", body[:10])
        elif kind == b"IDAT":
            idat += body
        at += 12 + length
    if depth != 8 or colour not in (2, 6):
        raise SystemExit(f"{path}: not an 8-bit RGB or RGBA PNG")
    bpp = 3 if colour == 2 else 4
    raw, stride = zlib.decompress(idat), width * bpp
    rows, previous = [], bytearray(stride)
    for y in range(height):
        kind, line = raw[y * (stride + 1)], bytearray(raw[y * (stride + 1) + 1:(y + 1) * (stride + 1)])
        for x in range(stride if kind else 0):  # filter 0 (glserve's default): the bytes as they are
            a = line[x - bpp] if x >= bpp else 0
            b = previous[x]
            c = previous[x - bpp] if x >= bpp else 0
            if kind == 1:
                line[x] = (line[x] + a) & 255
            elif kind == 2:
                line[x] = (line[x] + b) & 255
            elif kind == 3:
                line[x] = (line[x] + (a + b) // 2) & 255
            elif kind == 4:
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[x] = (line[x] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 255
        rows.append(line)
        previous = line
    return width, height, bpp, rows


def main():
    w, h, bpp, a = pixels(sys.argv[1])
    w2, h2, bpp2, b = pixels(sys.argv[2])
    if (w, h) != (w2, h2):
        raise SystemExit("frames differ in size")
    total = 0
    for y in range(h):
        ra, rb = a[y], b[y]
        for k in range(3):
            total += sum((p - q) * (p - q) for p, q in zip(ra[k::bpp], rb[k::bpp2]))
    mse = total / (w * h * 3)
    print("inf" if mse == 0 else f"{10 * math.log10(255 * 255 / mse):.2f}")


if __name__ == "__main__":
    main()
