#!/usr/bin/env python3
"""List the two-way module pairs of the library's import graph.

    python3 scripts/module_cycles.py [SRC_DIR [DEPTH]]

DEPTH 1 groups by top-level module (`analysis`, `sim`, ...), DEPTH 2 by second-level module
(`analysis::linear`, ...). A module refers to another when its code (not its `#[cfg(test)]`
module, not its comments: `//`, `///`, `//!` lines and trailing `//` comments, so rustdoc
links do not count) names `crate::...` or `super::...`. Prints one `a <-> b` line per pair
that refers both ways; prints nothing when the graph has no two-way pair.
"""
import os
import re
import sys


def strip_comments(text):
    """Drop comment lines and trailing line comments (not `//` inside string literals)."""
    out = []
    for line in text.split("\n"):
        if line.lstrip().startswith("//"):
            continue
        # A trailing `//` comment outside a string literal.
        in_str = False
        cut = None
        i = 0
        while i < len(line) - 1:
            c = line[i]
            if c == "\\" and in_str:
                i += 2
                continue
            if c == '"':
                in_str = not in_str
            elif not in_str and line[i : i + 2] == "//":
                cut = i
                break
            i += 1
        out.append(line if cut is None else line[:cut])
    return "\n".join(out)


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "src"
    depth = int(sys.argv[2]) if len(sys.argv) > 2 else 1
    mods = {}
    for dp, _, fs in os.walk(root):
        for f in fs:
            if not f.endswith(".rs"):
                continue
            p = os.path.join(dp, f)
            rel = os.path.relpath(p, root)[:-3].split(os.sep)
            if rel[-1] in ("mod", "lib", "main"):
                rel = rel[:-1]
            if not rel:
                continue
            with open(p) as fh:
                mods["::".join(rel)] = fh.read()

    def key(path):
        return "::".join(path.split("::")[:depth])

    edges = set()
    for m, t in mods.items():
        t = re.split(r"#\[cfg\(test\)\]", t)[0]
        t = strip_comments(t)
        src = key(m)
        refs = set()
        for mm in re.finditer(r"crate::([a-z_0-9]+(?:::[a-z_0-9]+)*)", t):
            refs.add(mm.group(1))
        for mm in re.finditer(r"use crate::\{([^;]*)\}", t, re.S):
            for part in re.findall(r"([a-z_0-9]+(?:::[a-z_0-9]+)*)", mm.group(1)):
                refs.add(part)
        for mm in re.finditer(r"\bsuper::([a-z_0-9]+)", t):
            parent = "::".join(m.split("::")[:-1])
            refs.add((parent + "::" if parent else "") + mm.group(1))
        for r in refs:
            parts = r.split("::")
            best = None
            for i in range(len(parts), 0, -1):
                c = "::".join(parts[:i])
                if c in mods:
                    best = c
                    break
            if not best:
                continue
            dst = key(best)
            if dst != src and not src.startswith(dst + "::") and not dst.startswith(src + "::"):
                edges.add((src, dst))
    pairs = sorted({tuple(sorted(e)) for e in edges if (e[1], e[0]) in edges})
    for a, b in pairs:
        print(f"{a} <-> {b}")


if __name__ == "__main__":
    main()
