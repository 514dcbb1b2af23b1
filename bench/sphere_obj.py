#!/usr/bin/env python3
"""Writes a UV sphere as an OBJ file with about N triangles (bench/models.sh's
triangle ladder; generated at bench time, never committed).
Usage: bench/sphere_obj.py TRIANGLES OUT.obj"""
import math
import sys


def main():
    target, out = int(sys.argv[1]), sys.argv[2]
    # stacks n, slices 2n: 2 * 2n * (n - 1) triangles (the poles' rows are fans) ~ 4 n^2.
    n = max(3, round(math.sqrt(target / 4)))
    slices = 2 * n
    with open(out, "w") as f:
        f.write(f"# UV sphere, {n} stacks x {slices} slices, unit radius, written by bench/sphere_obj.py\n")
        f.write("v 0 1 0\nvn 0 1 0\n")
        for i in range(1, n):
            theta = math.pi * i / n
            for j in range(slices):
                phi = 2 * math.pi * j / slices
                x, y, z = math.sin(theta) * math.cos(phi), math.cos(theta), -math.sin(theta) * math.sin(phi)
                f.write(f"v {x:.7f} {y:.7f} {z:.7f}\nvn {x:.7f} {y:.7f} {z:.7f}\n")
        f.write("v 0 -1 0\nvn 0 -1 0\n")
        south = 2 + (n - 1) * slices  # 1-based index of the south pole

        def ring(i, j):  # 1-based index of ring i (1..n-1), slice j
            return 2 + (i - 1) * slices + j % slices

        faces = []
        for j in range(slices):  # counter-clockwise seen from outside
            faces.append((1, ring(1, j), ring(1, j + 1)))
            faces.append((south, ring(n - 1, j + 1), ring(n - 1, j)))
        for i in range(1, n - 1):
            for j in range(slices):
                a, b, c, d = ring(i, j), ring(i, j + 1), ring(i + 1, j), ring(i + 1, j + 1)
                faces.append((a, c, d))
                faces.append((a, d, b))
        f.write("".join(f"f {a}//{a} {b}//{b} {c}//{c}\n" for a, b, c in faces))
    print(len(faces))


if __name__ == "__main__":
    main()
