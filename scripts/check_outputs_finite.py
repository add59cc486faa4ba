#!/usr/bin/env python3
"""Fails when any output file under DIR holds a non-finite number (issue 18: no output may ever
contain nan, inf or null for a number).

CTest runs it last (`outputs_are_finite`, the cleanup of the fixture every test requires) on the
directory every test writes its outputs into (build/<preset>/swan-test-outputs, the tests'
TMPDIR). It reads every .csv (a cell that is nan/inf in any spelling), .json (NaN, Infinity, or null
for any key but the few of NULL_ALLOWED, which never hold numbers) and .yaml/.yml file (.nan/.inf as a value) and lists each finding with file and line.
With --require-some it also fails when it found no output at all, so that it cannot pass by
looking at an empty directory; CTest runs it without, because a selection of tests (ctest -R)
may write no output.

    scripts/check_outputs_finite.py [--require-some] DIR
"""
import json
import math
import pathlib
import re
import sys

# JSON keys whose value is text or absent, never a number, so null there is not a missing number.
NULL_ALLOWED: set = set()

CSV_CELL = re.compile(r"^[+-]?(nan|inf|infinity)$", re.IGNORECASE)
YAML_VALUE = re.compile(r"(:\s*|-\s+|[\[,]\s*)[+-]?\.(nan|inf)\b", re.IGNORECASE)


def csv_findings(path, text):
    for n, line in enumerate(text.splitlines(), 1):
        for cell in line.split(","):
            if CSV_CELL.match(cell.strip().strip('"')):
                yield n, cell.strip()


def json_findings(path, text):
    def walk(x, where):
        if x is None:
            if where.rsplit(".", 1)[-1] not in NULL_ALLOWED:
                yield where, "null"
        elif isinstance(x, float) and not math.isfinite(x):
            yield where, repr(x)
        elif isinstance(x, dict):
            for k, v in x.items():
                yield from walk(v, f"{where}.{k}")
        elif isinstance(x, list):
            for i, v in enumerate(x):
                yield from walk(v, f"{where}[{i}]")

    try:
        doc = json.loads(text)
    except ValueError:
        return  # not JSON (a test's deliberately broken file); not an output of a run
    for where, what in walk(doc, "$"):
        yield where, what


def yaml_findings(path, text):
    for n, line in enumerate(text.splitlines(), 1):
        code = line.split("#", 1)[0]
        if YAML_VALUE.search(code):
            yield n, code.strip()


READERS = {".csv": csv_findings, ".json": json_findings, ".yaml": yaml_findings, ".yml": yaml_findings}


def main(argv):
    require_some = "--require-some" in argv
    argv = [a for a in argv if a != "--require-some"]
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    root = pathlib.Path(argv[1])
    scanned, findings = 0, []
    for path in sorted(root.rglob("*")):
        reader = READERS.get(path.suffix.lower())
        if reader is None or not path.is_file():
            continue
        try:
            text = path.read_text(encoding="utf-8", errors="replace")
        except OSError:
            continue
        scanned += 1
        findings += [f"{path}:{where}: {what}" for where, what in reader(path, text)]
    if scanned == 0 and require_some:
        print(f"check_outputs_finite: no output file under {root}; the suite wrote nothing?", file=sys.stderr)
        return 1
    if findings:
        print(f"check_outputs_finite: {len(findings)} non-finite number(s) in the outputs:", file=sys.stderr)
        for f in findings[:200]:
            print("  " + f, file=sys.stderr)
        return 1
    print(f"check_outputs_finite: {scanned} output files, every number finite")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
