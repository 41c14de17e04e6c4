#!/usr/bin/env python3
"""Compares two results folders of `scripts/reproduce.sh` (or the `reproduce` target) file by file.

Usage: python3 scripts/compare_results.py BEFORE AFTER

Every .csv, .json, .m, .py and .txt file under BEFORE must exist under AFTER with the same bytes;
in CSV files the wall-time columns (names containing "wall", "seconds", "runs_per_s") are
ignored, and a JSON file that differs only in its "wall_s" and "runs_per_s" lines counts as
identical. Prints the counts and the files that differ; exits 1 if any differs or is missing.
Used to prove that a refactoring left every planar result bit-identical (docs/development.md).
"""
import csv
import io
import os
import re
import sys


def strip_wall_csv(text):
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return text
    drop = {i for i, c in enumerate(rows[0]) if "wall" in c or c in ("seconds", "runs_per_s")}
    return "\n".join(",".join(c for i, c in enumerate(r) if i not in drop) for r in rows)


def strip_wall_json(text):
    return re.sub(r'^\s*"(wall_s|runs_per_s)":.*$', "", text, flags=re.M)


def main():
    if len(sys.argv) != 3:
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    before, after = sys.argv[1], sys.argv[2]
    same, differ = 0, []
    for root, _, files in os.walk(before):
        for f in sorted(files):
            if not f.endswith((".csv", ".json", ".m", ".py", ".txt")):
                continue
            rel = os.path.relpath(os.path.join(root, f), before)
            other = os.path.join(after, rel)
            if not os.path.exists(other):
                differ.append("missing: " + rel)
                continue
            a = open(os.path.join(root, f)).read()
            b = open(other).read()
            if a == b or (f.endswith(".csv") and strip_wall_csv(a) == strip_wall_csv(b)) or (
                    f.endswith(".json") and strip_wall_json(a) == strip_wall_json(b)):
                same += 1
            else:
                differ.append(rel)
    print(f"identical {same}, different or missing {len(differ)}")
    for d in differ:
        print("  " + d)
    return 1 if differ else 0


if __name__ == "__main__":
    sys.exit(main())
