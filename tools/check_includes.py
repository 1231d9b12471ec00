#!/usr/bin/env python3
"""Checks the library's include boundaries; prints each crossing and exits 1 if there is one.

  public headers (solver/include/sph/)  include only the standard library and sph/
  solver/effects/                       nothing from passes/dfsph_* (the solver's internals)
  solver/colliders/                     nothing from io/ (files are read by the loader)
  solver/ (all of it)                   only its own files and system headers, never render/

Usage: check_includes.py [ROOT]   (ROOT: the repository, default the one holding this script)
       check_includes.py --expect FIXTURE MESSAGE...
                         passes only if FIXTURE has crossings and every MESSAGE is among them (the
                         check's own test: a tree of deliberately wrong includes must be caught)
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)
# Everything the C++ standard library names: <vector>, <cstdint>, ... (no extension, no slash).
STANDARD = re.compile(r'^[a-z_]+$')


def includes(path):
    with open(path, encoding="utf-8", errors="replace") as f:
        text = f.read()
    for m in INCLUDE.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        yield line, m.group(1), m.group(2)


def check(root):
    solver = os.path.join(root, "solver")
    problems = []
    for folder, _, files in os.walk(solver):
        for name in sorted(files):
            if not name.endswith((".h", ".cpp")):
                continue
            path = os.path.join(folder, name)
            rel = os.path.relpath(path, root)
            public = rel.startswith(os.path.join("solver", "include", "sph") + os.sep)
            for line, kind, target in includes(path):
                close = ">" if kind == "<" else '"'
                where = f"{rel}:{line}: #include {kind}{target}{close}"
                if public and not (kind == "<" and STANDARD.match(target)) and not (kind == '"' and target.startswith("sph/")):
                    problems.append(f"{where}: a public header may include only the standard library and sph/")
                if kind != '"':
                    continue
                if rel.startswith(os.path.join("solver", "effects") + os.sep) and re.match(r"passes/dfsph_", target):
                    problems.append(f"{where}: effects/ must not reach into the DFSPH solver's passes")
                if rel.startswith(os.path.join("solver", "colliders") + os.sep) and target.startswith("io/"):
                    problems.append(f"{where}: colliders/ must not depend on io/ (the loader reads files)")
                own = [os.path.join(solver, target), os.path.join(solver, "include", target), os.path.join(folder, target)]
                if not any(os.path.isfile(p) for p in own):
                    problems.append(f"{where}: not a file of solver/ (the library depends on nothing above it, render/ included)")
    return problems


def main():
    if len(sys.argv) > 2 and sys.argv[1] == "--expect":
        problems = check(sys.argv[2])
        missing = [m for m in sys.argv[3:] if not any(m in p for p in problems)]
        for p in problems:
            print(p)
        for m in missing:
            print(f"expected a crossing matching '{m}', found none")
        return 0 if problems and not missing else 1
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    problems = check(root)
    for p in problems:
        print(p)
    print(f"include boundaries: {len(problems)} crossing(s)")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
