#!/usr/bin/env python3
"""Writes the STL test fixtures in tests/data/stl/ (run from the repository root; committed output).

good_cube_binary.stl   closed unit cube, 12 triangles, binary, header starts with "solid" on purpose
good_cube_ascii.stl    the same cube in ASCII
good_degenerate.stl    the cube plus 2 zero-area triangles (skipped with a warning)
good_open.stl          the cube without its top (not watertight: a warning)
bad_*.stl              one defect each; tests/data/stl/bad_stl.txt lists the message each must give
"""
import math
import os
import struct

OUT = os.path.join("tests", "data", "stl")

CUBE = []
_c = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
for a, b, c, d in [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (2, 3, 7, 6), (1, 2, 6, 5), (3, 0, 4, 7)]:
    CUBE.append((_c[a], _c[b], _c[c]))
    CUBE.append((_c[a], _c[c], _c[d]))


def binary(tris, header=b"solid binary cube, not ascii", count=None):
    out = header.ljust(80, b"\0")[:80] + struct.pack("<I", len(tris) if count is None else count)
    for t in tris:
        out += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v) for v in t) + b"\0\0"
    return out


def ascii_stl(tris):
    lines = ["solid cube"]
    for t in tris:
        lines += ["  facet normal 0 0 0", "    outer loop"] + ["      vertex %g %g %g" % v for v in t]
        lines += ["    endloop", "  endfacet"]
    return ("\n".join(lines + ["endsolid cube"]) + "\n").encode()


def write(name, data):
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(data)


os.makedirs(OUT, exist_ok=True)
write("good_cube_binary.stl", binary(CUBE))
write("good_cube_ascii.stl", ascii_stl(CUBE))
write("good_degenerate.stl", binary(CUBE + [((0, 0, 0), (1, 0, 0), (2, 0, 0)), ((3, 3, 3), (3, 3, 3), (3, 3, 3))]))
write("good_open.stl", binary([t for i, t in enumerate(CUBE) if i not in (2, 3)]))
write("bad_truncated.stl", binary(CUBE)[:-30])
write("bad_count_mismatch.stl", binary(CUBE, count=48213))
write("bad_huge_count.stl", binary(CUBE, count=4000000000)[:84 + 50 * 12])
nan = list(CUBE)
nan[5] = ((0, 0, 0), (float("nan"), 0, 0), (0, 1, 0))
write("bad_nonfinite.stl", binary(nan))
write("bad_empty.stl", binary([]))
write("bad_only_degenerate.stl", binary([((0, 0, 0), (0, 0, 0), (0, 0, 0))]))
write("bad_not_stl.stl", b"PNG\x89 this is not a mesh at all, just some bytes that are not STL" * 3)
write("bad_tiny.stl", b"sol")
write("bad_ascii_vertex.stl", b"solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0\n   vertex 1 0 0\n"
      b"   vertex 0 1 0\n  endloop\n endfacet\nendsolid x\n")
write("bad_ascii_inf.stl", b"solid x\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 1e60\n   vertex 1 0 0\n"
      b"   vertex 0 1 0\n  endloop\n endfacet\nendsolid x\n")
print("wrote", len(os.listdir(OUT)), "files to", OUT)
