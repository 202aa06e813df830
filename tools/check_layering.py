#!/usr/bin/env python3
"""Checks that every module includes only itself and the modules it links.

A module is src/<name>/ declared in CMakeLists.txt as speechface_module(name DEPS ...).
An `#include "other/..."` in src/<name>/ (tests beside the code included) must name a
module reachable through DEPS, so the layering the README describes is enforced, e.g.
export/ and head/ reach neither vk/, render/ nor face/, markers/ does not reach corpus/
(espeak-ng). Exit status 1 and one line per offending include otherwise.
Usage: check_layering.py SOURCE_DIR
"""
import pathlib
import re
import sys

root = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ".")
cmake = (root / "CMakeLists.txt").read_text()
deps = {}
for m in re.finditer(r"speechface_module\((\w+)\s+DEPS(.*?)(?:TEST_LABEL|\))", cmake, re.S):
    deps[m.group(1)] = [d[len("speechface_"):] for d in m.group(2).split() if d.startswith("speechface_")]
if not deps:
    sys.exit(f"{root}/CMakeLists.txt: no speechface_module(...) declarations found")


def reachable(name, seen=None):
    seen = set() if seen is None else seen
    for d in deps.get(name, []):
        if d not in seen:
            seen.add(d)
            reachable(d, seen)
    return seen


# Headers every module may use without linking anything: generated files, the shaders' SPIR-V.
always = {"core"} | {"generated"}
bad = []
for name in deps:
    allowed = reachable(name) | {name} | always
    for f in sorted((root / "src" / name).glob("*")):
        if f.suffix not in (".h", ".cpp"):
            continue
        for line_no, line in enumerate(f.read_text().splitlines(), 1):
            inc = re.match(r'\s*#\s*include\s+"([\w-]+)/', line)
            if inc and inc.group(1) in deps and inc.group(1) not in allowed:
                bad.append(f"{f.relative_to(root)}:{line_no}: includes {inc.group(1)}/ but {name} links only "
                           f"{', '.join(sorted(allowed - always - {name})) or 'core'}")
print("\n".join(bad) if bad else f"layering: {len(deps)} modules, every include follows DEPS")
sys.exit(1 if bad else 0)
