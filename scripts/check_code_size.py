#!/usr/bin/env python3
"""Checks the size limits of the project's code: no source file above 500 lines and no function
above 80 lines, outside tests (docs/conventions.md).

    scripts/check_code_size.py [--repo DIR] [--build DIR] [--jobs N]

Python functions are measured with the `ast` module (from `def` to the last line of the body,
decorators excluded). C++ functions are measured by clang-tidy's readability-function-size check
with the compile commands of --build (a configured build tree); without --build only the file
sizes and the Python functions are checked. The parameter tables are not functions in this sense:
a `Visit` of a parameter struct is one declaration per YAML key (name, unit, range, source), so its
length is the number of keys and it is not measured (docs/code.md §6). Exit code 1 with one line per file or function over
its limit.
"""
import argparse
import ast
import concurrent.futures
import os
import re
import shutil
import subprocess
import sys

FILE_LIMIT = 500
FUNCTION_LIMIT = 80
SOURCE_SUFFIXES = (".cpp", ".hpp", ".h", ".py")
CPP_UNITS = (".cpp",)
TIDY_WARNING = re.compile(r"^(.*?):(\d+):\d+: warning: function '([^']*)' exceeds recommended size")
TIDY_LINES = re.compile(r"^.*note: (\d+) lines including whitespace and comments \(threshold (\d+)\)")


def sources(repo):
    out = subprocess.run(["git", "-C", repo, "ls-files"], capture_output=True, text=True, check=True)
    return [f for f in out.stdout.splitlines()
            if f.endswith(SOURCE_SUFFIXES) and not f.startswith("tests/")]


def long_files(repo, files):
    problems = []
    for rel in files:
        with open(os.path.join(repo, rel), encoding="utf-8") as f:
            n = sum(1 for _ in f)
        if n > FILE_LIMIT:
            problems.append(f"{rel}: {n} lines (limit {FILE_LIMIT})")
    return problems


def long_python_functions(repo, files):
    problems = []
    for rel in (f for f in files if f.endswith(".py")):
        with open(os.path.join(repo, rel), encoding="utf-8") as f:
            tree = ast.parse(f.read(), filename=rel)
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                n = node.end_lineno - node.lineno + 1
                if n > FUNCTION_LIMIT:
                    problems.append(f"{rel}:{node.lineno}: function {node.name} has {n} lines "
                                    f"(limit {FUNCTION_LIMIT})")
    return problems


def tidy_one(tidy, build, repo, unit):
    config = ("{CheckOptions: [{key: readability-function-size.LineThreshold, value: %d}, "
              "{key: readability-function-size.StatementThreshold, value: 1000000}]}" % FUNCTION_LIMIT)
    header_filter = "^" + re.escape(os.path.abspath(repo)) + "/(include|src|apps|python)/"
    p = subprocess.run([tidy, "-p", build, "--quiet", "-checks=-*,readability-function-size",
                        f"-config={config}", f"-header-filter={header_filter}", unit],
                       capture_output=True, text=True)
    found, current = [], None
    for line in p.stdout.splitlines():
        m = TIDY_WARNING.match(line)
        if m:
            current = [os.path.relpath(m.group(1), repo), m.group(2), m.group(3), None]
            found.append(current)
            continue
        m = TIDY_LINES.match(line)
        if m and current is not None and current[3] is None:
            current[3] = m.group(1)
    return found


def long_cpp_functions(repo, files, build, jobs):
    tidy = shutil.which("clang-tidy")
    if tidy is None:
        return ["clang-tidy is not installed (scripts/deps.sh installs it)"]
    if not os.path.isfile(os.path.join(build, "compile_commands.json")):
        return [f"{build} has no compile_commands.json"]
    units = [os.path.join(os.path.abspath(repo), f) for f in files if f.endswith(CPP_UNITS)]
    seen, problems = set(), []
    with concurrent.futures.ThreadPoolExecutor(max_workers=jobs) as pool:
        for found in pool.map(lambda u: tidy_one(tidy, build, repo, u), units):
            for rel, line, name, lines in found:
                if rel.startswith("tests/") or (rel, line) in seen or name == "Visit":
                    continue
                seen.add((rel, line))
                problems.append(f"{rel}:{line}: function {name} has {lines or 'more than %d' % FUNCTION_LIMIT} "
                                f"lines (limit {FUNCTION_LIMIT})")
    return sorted(problems)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repo", default=os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
    ap.add_argument("--build", help="a configured build tree with compile_commands.json (C++ functions)")
    ap.add_argument("--jobs", type=int, default=os.cpu_count() or 1)
    a = ap.parse_args()
    files = sources(a.repo)
    problems = long_files(a.repo, files) + long_python_functions(a.repo, files)
    if a.build:
        problems += long_cpp_functions(a.repo, files, a.build, a.jobs)
    for p in problems:
        print(p)
    if problems:
        print(f"{len(problems)} size problem(s)")
        return 1
    print(f"{len(files)} files within {FILE_LIMIT} lines, functions within {FUNCTION_LIMIT} lines")
    return 0


if __name__ == "__main__":
    sys.exit(main())
