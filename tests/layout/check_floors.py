#!/usr/bin/env python3
"""Checks that every #include in the tree stands on its own floor or a lower one
(shared/design/house.md, docs/architecture.md): core 1; dds, vehicle and record 2; the role
libraries 3; the shared node library; the node executables and tools 4; bench, tests,
fuzz and the Python module 5. Two folders of one floor never include each other.

  check_floors.py SOURCE_DIR      exit 0 when clean, 1 listing each upward include
"""
import pathlib
import re
import sys

# (folder prefix, floor); the longest matching prefix names a file's folder.
FOLDERS = [
    ("core", 1),
    ("idl", 2), ("dds", 2), ("vehicle", 2), ("record", 2),
    ("agent", 3), ("simulator", 3), ("monitor", 3),
    ("node", 3.5),
    ("agent/node", 4), ("simulator/node", 4), ("monitor/node", 4), ("tools", 4),
    ("bench", 5), ("tests", 5), ("fuzz", 5), ("python", 5),
]
# What `#include "continuum/<dir>/..."` names; a bare "continuum/x.hpp" is core's.
INCLUDE_DIRS = {"dds": "dds", "vehicle": "vehicle", "agent": "agent", "sim": "simulator",
                "monitor": "monitor", "record": "record", "node": "node"}
INCLUDE = re.compile(r'^\s*#\s*include\s+"continuum/(?:([a-z_]+)/)?[^"]+"')


def folder_of(rel):
    best = None
    for prefix, floor in FOLDERS:
        if rel == prefix or rel.startswith(prefix + "/"):
            if best is None or len(prefix) > len(best[0]):
                best = (prefix, floor)
    return best


def main():
    root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".").resolve()
    floor = dict(FOLDERS)
    bad = []
    checked = 0
    for path in sorted(root.rglob("*")):
        if path.suffix not in (".hpp", ".cpp", ".h") or "build" in path.relative_to(root).parts[:1]:
            continue
        rel = path.relative_to(root).as_posix()
        here = folder_of(rel)
        if here is None:
            continue
        for n, line in enumerate(path.read_text(errors="replace").splitlines(), 1):
            m = INCLUDE.match(line)
            if not m:
                continue
            checked += 1
            target = INCLUDE_DIRS.get(m.group(1), "core") if m.group(1) else "core"
            if target != here[0] and floor[target] >= here[1] and here[1] < 5:
                bad.append(f"{rel}:{n}: {here[0]} (floor {here[1]}) includes {target} "
                           f"(floor {floor[target]}): {line.strip()}")
    for b in bad:
        print(b)
    print(f"{checked} includes checked, {len(bad)} run upward or sideways")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
