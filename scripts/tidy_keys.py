#!/usr/bin/env python3
"""What clang-tidy's verdict on a file depends on, as one SHA-256 a file (scripts/lint).

    scripts/tidy_keys.py ROOT COMPILE_COMMANDS_JSON FILE...

prints "<sha256> <file>" for each FILE (a path under ROOT, as git names it), "none" for a file
that has no compile command or whose includes cannot be listed. The key covers clang-tidy's
version, .clang-tidy, the file's compile command (ROOT and the build folder written as
placeholders, so a clone elsewhere gives the same key) and the bytes of every file its
translation unit reads: the file itself and each header it includes (ours, the standard
library's, Eigen's), comments included (a NOLINT comment counts). A change to any of them, to a
flag or to the checks gives the file a new key.

The headers are listed by clang-scan-deps (clang-tools, which clang-tidy depends on), for every
file in one run: under a second for the 67 files of src/ and bench/, where preprocessing each
file (clang++ -E -C -dD) and hashing its text took 13 s.
"""
import hashlib
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile


def scanner():
    for name in ("clang-scan-deps-14", "clang-scan-deps"):
        if shutil.which(name):
            return name
    sys.exit("scripts/tidy_keys.py: clang-scan-deps not found (Debian package clang-tools-14)")


def main():
    root, db_path, files = os.path.realpath(sys.argv[1]), sys.argv[2], sys.argv[3:]
    build = os.path.realpath(os.path.dirname(db_path))
    entries = {os.path.realpath(os.path.join(e["directory"], e["file"])): e for e in json.load(open(db_path))}
    wanted = {os.path.realpath(os.path.join(root, rel)): rel for rel in files}
    common = hashlib.sha256()
    common.update(subprocess.run(["clang-tidy", "--version"], capture_output=True, check=True).stdout)
    common.update(open(os.path.join(root, ".clang-tidy"), "rb").read())

    # One make rule a translation unit, "object: source header header \\\n header ...", a space
    # in a name escaped as "\ ". A file that does not scan (a missing header) has no rule.
    deps = {}
    with tempfile.NamedTemporaryFile("w", suffix=".json") as db:
        json.dump([entries[p] for p in wanted if p in entries], db)
        db.flush()
        scan = subprocess.run([scanner(), "-compilation-database", db.name, "-j", str(os.cpu_count() or 2)],
                              capture_output=True, text=True)
    for rule in re.split(r"\n(?=\S)", scan.stdout.replace("\\\n", " ").strip()):
        if ":" not in rule:
            continue
        names = [n.replace("\\ ", " ") for n in re.split(r"(?<!\\) +", rule.split(":", 1)[1].strip())]
        if names:
            source = os.path.realpath(os.path.join(build, names[0]))
            deps[source] = names

    hashes = {}

    def content(path):
        if path not in hashes:
            with open(path, "rb") as f:
                hashes[path] = hashlib.sha256(f.read()).digest()
        return hashes[path]

    def placeholders(text):
        return text.replace(build, "<build>").replace(root, "<root>")

    for path, rel in wanted.items():
        e = entries.get(path)
        if e is None or path not in deps:
            print(f"none {rel}")
            continue
        command = " ".join(e["arguments"]) if "arguments" in e else e["command"]
        h = common.copy()
        h.update(placeholders(command).encode())
        h.update(b"\0")
        for name in deps[path]:
            dep = os.path.realpath(os.path.join(e["directory"], name))
            h.update(placeholders(dep).encode())
            h.update(b"\0")
            h.update(content(dep))
        print(f"{h.hexdigest()} {rel}")


if __name__ == "__main__":
    main()
