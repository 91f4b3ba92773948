#!/usr/bin/python3
"""The layers of the tree (docs/ARCHITECTURE.md), as a check: every #include "..." of a C/C++ file
must reach a header of its own part or of a part below it. The build already refuses most upward
includes (each library's include directory is its own and a target links only the layers below it);
this names the file and line of the ones it cannot see (a header included through a wider link), and
keeps services/ out of everything else.

Usage: deploy/check-layers.py [--root DIR]   Exit 0: clean; 1: upward includes (listed); 2: usage.
"""
import argparse
import os
import re
import sys

# Each part of the tree, the folder it is, and the parts it may include from. A part's headers live
# under <folder>/include (libraries) or anywhere in the folder (programs, tests).
LAYERS = [
    ("units", "common/units", []),
    ("core", "common/core", ["units"]),
    ("wire", "common/wire", ["units"]),
    ("idlgen", "common/wire/gen", ["wire", "bus", "units"]),  # reads the IDL and the bus table
    ("bus", "common/bus", []),
    ("cli", "common/cli", []),
    ("mcap", "common/mcap", []),
    ("node", "common/node", ["core", "bus"]),
    ("loop", "common/loop", ["node", "core", "bus"]),
    ("io", "common/io", ["core"]),
    ("config", "common/config", ["core", "bus", "node", "wire", "units"]),
    ("campaign", "common/campaign", ["loop", "config", "node", "core", "bus", "io", "units"]),
    ("dds", "common/dds", ["bus", "config", "core", "wire"]),
    ("fault_args", "common/fault_args", ["node", "core", "bus"]),
    ("recording", "common/recording", ["dds", "mcap", "wire", "bus", "config", "core"]),
    ("recorded", "common/recorded",
     ["recording", "mcap", "wire", "loop", "config", "io", "node", "core", "bus", "units"]),
    ("service", "common/service", ["dds", "node", "loop", "config", "io", "bus", "core", "cli"]),
    ("services", "services", ["service", "dds", "node", "loop", "config", "io", "bus", "core"]),
]
LIBRARIES = [name for name, _, _ in LAYERS if name not in ("services", "idlgen")]
# The programs may use any library, never the service adapters; tests may also use the tools' own
# libraries (the bridge's protocol core).
for name, folder, extra in [("tools", "tools", []), ("bench", "bench", []), ("tests", "tests", ["tools"]),
                            ("fuzz", "fuzz", [])]:
    LAYERS.append((name, folder, LIBRARIES + [name] + extra))

# Headers the build generates, by the part that owns them.
GENERATED = {
    "fcs/bus/types.hpp": "bus",
    "fcs/dds/types.hpp": "dds",
    "fcs_idl_text.hpp": "wire",
}
GENERATED_PREFIXES = {"fcs/idl/": "dds"}  # fastddsgen's output

INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"')
SOURCES = (".c", ".h", ".cpp", ".hpp")


def part_of(path):
    """The part a repository-relative path belongs to (the longest folder that holds it)."""
    best = None
    for name, folder, _ in LAYERS:
        if path == folder or path.startswith(folder + "/"):
            if best is None or len(folder) > len(best[1]):
                best = (name, folder)
    return best[0] if best else None


def header_index(root):
    """Every header of the tree by the name it is included as: <part>/include/<name>, or its path
    below the part's folder (a program's or test's own headers, included by file name)."""
    index = {}
    for name, folder, _ in LAYERS:
        base = os.path.join(root, folder)
        for dirpath, _, files in os.walk(base):
            for f in files:
                if not f.endswith((".h", ".hpp")):
                    continue
                full = os.path.join(dirpath, f)
                rel = os.path.relpath(full, base)
                key = rel.split("include" + os.sep, 1)[1] if ("include" + os.sep) in rel else None
                if key:
                    index.setdefault(key.replace(os.sep, "/"), set()).add(name)
    return index


def owners(include, source_part, source_dir, root, index):
    if include in GENERATED:
        return {GENERATED[include]}
    for prefix, part in GENERATED_PREFIXES.items():
        if include.startswith(prefix):
            return {part}
    if include in index:
        return index[include]
    # Relative to the including file: its own part.
    if os.path.exists(os.path.join(source_dir, include)):
        return {source_part}
    return set()


def check(root):
    allowed = {name: set(deps) | {name} for name, _, deps in LAYERS}
    index = header_index(root)
    problems = []
    for name, folder, _ in LAYERS:
        base = os.path.join(root, folder)
        for dirpath, dirs, files in os.walk(base):
            dirs[:] = [d for d in dirs if d not in ("node_modules", "build")]
            for f in files:
                if not f.endswith(SOURCES):
                    continue
                full = os.path.join(dirpath, f)
                rel = os.path.relpath(full, root).replace(os.sep, "/")
                part = part_of(rel)
                with open(full, encoding="utf-8", errors="replace") as src:
                    in_raw_string = False  # code a generator writes out is not this file's include
                    for number, line in enumerate(src, 1):
                        if in_raw_string:
                            in_raw_string = ')"' not in line
                            continue
                        if 'R"(' in line and ')"' not in line.split('R"(', 1)[1]:
                            in_raw_string = True
                        m = INCLUDE.match(line)
                        if not m:
                            continue
                        found = owners(m.group(1), part, dirpath, root, index)
                        if not found or found & allowed[part]:
                            continue
                        problems.append(
                            f"{rel}:{number}: includes {m.group(1)} ({', '.join(sorted(found))}), "
                            f"above {part}, which may include only "
                            f"{', '.join(sorted(allowed[part] - {part})) or 'nothing'}")
    return problems


def main():
    parser = argparse.ArgumentParser(description="Fails on an include that runs up a layer.")
    parser.add_argument("--root", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    args = parser.parse_args()
    root = os.path.abspath(args.root)
    if not os.path.isdir(os.path.join(root, "common")):
        print(f"check-layers: {root} has no common/ folder: not an FCS tree", file=sys.stderr)
        return 2
    problems = check(root)
    for p in problems:
        print(p, file=sys.stderr)
    if problems:
        print(f"check-layers: {len(problems)} include(s) run up a layer (the layers: docs/ARCHITECTURE.md)",
              file=sys.stderr)
        return 1
    print(f"check-layers: every include keeps to its layer ({len(LAYERS)} parts)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
