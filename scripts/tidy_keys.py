#!/usr/bin/env python3
"""What clang-tidy's verdict on a file depends on, as one SHA-256 a file (scripts/lint).

    scripts/tidy_keys.py ROOT COMPILE_COMMANDS_JSON FILE...

prints "<sha256> <file>" for each FILE (a path under ROOT, as git names it). The key covers
clang-tidy's version, .clang-tidy, the file's compile command (ROOT and the build folder written
as placeholders, so a clone elsewhere gives the same key) and the file's translation unit as the
preprocessor sees it, comments and macro definitions kept (clang++ -E -P -C -dD: a NOLINT comment counts): a change to the file, to any
header it includes (ours, the standard library's, Eigen's), to a flag or to the checks gives the
file a new key; so does a changed comment, which may hold a NOLINT.
"""
import concurrent.futures
import hashlib
import json
import os
import shlex
import subprocess
import sys


def main():
    root, db_path, files = os.path.realpath(sys.argv[1]), sys.argv[2], sys.argv[3:]
    build = os.path.realpath(os.path.dirname(db_path))
    entries = {os.path.realpath(e["file"]): e for e in json.load(open(db_path))}
    common = hashlib.sha256()
    common.update(subprocess.run(["clang-tidy", "--version"], capture_output=True, check=True).stdout)
    common.update(open(os.path.join(root, ".clang-tidy"), "rb").read())

    def key(rel):
        path = os.path.realpath(os.path.join(root, rel))
        e = entries.get(path)
        if e is None:
            return None
        args = e["arguments"] if "arguments" in e else shlex.split(e["command"])
        out, skip = [], False
        for a in args:
            if skip:
                skip = False
                continue
            if a == "-o":
                skip = True
                continue
            if a == "-c":
                continue
            out.append(a)
        pre = subprocess.run(out + ["-E", "-P", "-C", "-dD", "-o", "-"], cwd=e["directory"], capture_output=True)
        if pre.returncode != 0:
            return None
        h = common.copy()
        shown = " ".join(out).replace(build, "<build>").replace(root, "<root>")
        h.update(shown.encode())
        h.update(b"\0")
        h.update(pre.stdout.replace(build.encode(), b"<build>").replace(root.encode(), b"<root>"))
        return h.hexdigest()

    with concurrent.futures.ThreadPoolExecutor(max_workers=os.cpu_count() or 2) as pool:
        for rel, k in zip(files, pool.map(key, files)):
            print(f"{k or 'none'} {rel}")


if __name__ == "__main__":
    main()
