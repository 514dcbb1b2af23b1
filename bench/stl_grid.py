#!/usr/bin/env python3
"""Writes a binary STL of a terraced height field with about N triangles: smooth
slopes (shaded smooth, welded) broken by steps steeper than the 30-degree crease
(split), as a machined part or a scanned terrain has both. Generated at bench
time, never committed.
Usage: bench/stl_grid.py TRIANGLES OUT.stl"""
import math
import struct
import sys


def main():
    target, out = int(sys.argv[1]), sys.argv[2]
    n = max(2, round(math.sqrt(target / 2)))  # n x n cells, two triangles each

    def height(i, j):
        x, y = i / n, j / n
        smooth = 0.05 * math.sin(6 * x) * math.cos(5 * y)
        return smooth + 0.1 * math.floor(8 * (x + y) / 2)  # terraces: steps every 1/8

    z = [[height(i, j) for j in range(n + 1)] for i in range(n + 1)]
    record = struct.Struct("<12fH")
    with open(out, "wb") as f:
        f.write(b"binary STL written by bench/stl_grid.py".ljust(80, b" "))
        f.write(struct.pack("<I", 2 * n * n))
        for i in range(n):
            x0, x1 = i / n, (i + 1) / n
            for j in range(n):
                y0, y1 = j / n, (j + 1) / n
                a, b, c, d = (x0, y0, z[i][j]), (x1, y0, z[i + 1][j]), (x1, y1, z[i + 1][j + 1]), (x0, y1, z[i][j + 1])
                f.write(record.pack(0, 0, 0, *a, *b, *c, 0))
                f.write(record.pack(0, 0, 0, *a, *c, *d, 0))


if __name__ == "__main__":
    main()
