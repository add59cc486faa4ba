#!/usr/bin/env python3
"""Checks that no include crosses a layer the wrong way (docs/code.md §1).

    scripts/check_layers.py [REPO]

A layer is a folder of include/swan/ and src/. The layers it may include are read from the
`swan_add_library(NAME ... PUBLIC_DEPS swan::A ... PRIVATE_DEPS ...)` call of src/NAME/CMakeLists.txt,
followed transitively, so an include that the link graph does not allow is reported. On top of
that, the vehicle side (nav, control) must never reach plant or sim, whatever CMake says.
Exit code 1 with one line per include that crosses: file, line, the include, what is allowed.
"""
import os
import re
import sys

INCLUDE = re.compile(r'^\s*#\s*include\s*"swan/([a-z_]+)/')
LIBRARY = re.compile(r"swan_add_library\(\s*([a-z_]+)(.*?)\)", re.S)
DEP = re.compile(r"swan::([a-z_]+)")
NEVER = {"nav": {"plant", "sim"}, "control": {"plant", "sim"}}


def declared_deps(repo):
    deps = {}
    src = os.path.join(repo, "src")
    for layer in sorted(os.listdir(src)):
        path = os.path.join(src, layer, "CMakeLists.txt")
        if not os.path.isfile(path):
            continue
        with open(path, encoding="utf-8") as f:
            for m in LIBRARY.finditer(f.read()):
                deps[m.group(1)] = set(DEP.findall(m.group(2)))
    return deps


def reachable(deps, layer):
    seen, todo = {layer}, [layer]
    while todo:
        for d in deps.get(todo.pop(), ()):
            if d not in seen:
                seen.add(d)
                todo.append(d)
    return seen


def check(repo):
    deps = declared_deps(repo)
    problems = []
    for layer in sorted(deps):
        allowed = reachable(deps, layer) - NEVER.get(layer, set())
        for top in (os.path.join(repo, "include", "swan", layer), os.path.join(repo, "src", layer)):
            for root, _, files in os.walk(top):
                for name in sorted(files):
                    if not name.endswith((".hpp", ".cpp", ".h")):
                        continue
                    path = os.path.join(root, name)
                    with open(path, encoding="utf-8") as f:
                        for number, line in enumerate(f, 1):
                            m = INCLUDE.match(line)
                            if m and m.group(1) not in allowed:
                                rel = os.path.relpath(path, repo)
                                problems.append(f"{rel}:{number}: layer {layer} includes swan/{m.group(1)}/; "
                                                f"it may include {', '.join(sorted(allowed))}")
    return problems


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    sys.path.insert(0, here)
    from check_citations import report  # the same output and exit code as the citation check
    repo = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..")
    return report(check(repo), "no include crosses a layer the wrong way",
                  "include(s) cross a layer the wrong way")


if __name__ == "__main__":
    sys.exit(main())
