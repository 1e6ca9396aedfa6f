#!/usr/bin/env python3
"""Column digests of vdyn CSV outputs, for the paper-reproduction guard in tests/paper_model.rs.

usage: golden_digests.py FILE.csv > FILE.sha256

One line per column: the column name and the SHA-256 of its cells as written, joined by
newlines. A later vdyn may add columns; the guard checks that every column listed here is still
there with exactly the same text.
"""
import csv
import hashlib
import sys

with open(sys.argv[1], newline="") as f:
    rows = list(csv.reader(f))
header, body = rows[0], rows[1:]
for j, name in enumerate(header):
    text = "\n".join(r[j] for r in body)
    print(name, hashlib.sha256(text.encode()).hexdigest())
