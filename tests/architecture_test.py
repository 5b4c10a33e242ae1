#!/usr/bin/env python3
"""docs/architecture.md against the tree (issue 24).

    tests/architecture_test.py SOURCE_DIR

Checks that
  1. the modules table names exactly the folders of src/;
  2. every `#include "x/..."` of a file in src/<m>/ names m itself or a module m's row allows
     ("… `y`": y and everything y may include);
  3. no file of src/ opens a file but core/files.cpp (the readers) and app/output.cpp (the
     writers); app/index.cpp may open folders (O_DIRECTORY).
Prints each violation and exits 1, else 0.
"""
import os
import re
import sys

root = sys.argv[1]
doc = open(os.path.join(root, "docs", "architecture.md"), encoding="utf-8").read()
rows = {}
for line in doc.splitlines():
    m = re.match(r"^\| `([a-z_]+)/` \| ([^|]*) \|", line)
    if m:
        rows[m.group(1)] = m.group(2).strip()

problems = []
src = os.path.join(root, "src")
folders = {d for d in os.listdir(src) if os.path.isdir(os.path.join(src, d))}
if set(rows) != folders:
    problems.append(f"the modules table names {sorted(rows)}, src/ holds {sorted(folders)}")


def allowed(m, seen=()):
    cell = rows.get(m, "")
    names = re.findall(r"`([a-z_]+)`", cell)
    out = set(names)
    if cell.startswith("…"):
        for n in names:
            if n not in seen:
                out |= allowed(n, seen + (m,))
    return out


include = re.compile(r'^\s*#\s*include\s+"([a-z_]+)/')
opening = re.compile(r"std::ifstream|std::ofstream|std::fstream|\bfopen\s*\(|::open\s*\(|::openat\s*\(")
for m in sorted(folders & set(rows)):
    ok = allowed(m) | {m}
    for dirpath, _, files in os.walk(os.path.join(src, m)):
        for f in sorted(files):
            path = os.path.join(dirpath, f)
            rel = os.path.relpath(path, root)
            for n, line in enumerate(open(path, encoding="utf-8"), start=1):
                i = include.match(line)
                if i and i.group(1) not in ok and os.path.isdir(os.path.join(src, i.group(1))):
                    problems.append(f"{rel}:{n}: includes {i.group(1)}/, which the row of {m}/ does not allow")
                code = line.split("//", 1)[0]
                if opening.search(code) and rel not in ("src/core/files.cpp", "src/app/output.cpp"):
                    if not (rel == "src/app/index.cpp" and "O_DIRECTORY" in code):
                        problems.append(f"{rel}:{n}: opens a file outside core/files.cpp and app/output.cpp")

for p in problems:
    print(f"architecture_test: {p}")
sys.exit(1 if problems else 0)
