#!/usr/bin/env python3
"""Bounded-time mutation fuzzer of the sweep spec parser (swan.sweeps.load_sweep_spec).

Seeds are the shipped specs (scenarios/studies/*.sweep.yaml). Each round takes a seed, applies a
few random byte-level and YAML-token mutations (flip, insert, delete, duplicate a span, splice in
a fragment from another seed, put a hostile value in place of a number), writes the result next
to a copy of the seed's base scenario and loads it. The accepted outcomes are a spec, a
SweepSpecError (refused with a message) or an OSError / UnicodeDecodeError for a file that
cannot be read as text; anything else is a finding, saved to ARTIFACTS/ with its traceback, and
the run fails. Deterministic for a given --seed.

    python3 tests/fuzz/sweep_spec_fuzz.py --seconds 60 [--seed 1] [--artifacts DIR]

Needs the built Python package on PYTHONPATH (build/release/python), like the Python suite.
"""
import argparse
import pathlib
import random
import shutil
import sys
import tempfile
import time
import traceback
from typing import List

HOSTILE = [b"1e308", b"-1e308", b".nan", b".inf", b"-.inf", b"~", b"[]", b"{}", b"''", b"999999999999999999999",
           b"0", b"-1", b"true", b"*a", b"&a x", b"!!binary AAAA", b"[[[[[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]]]]]",
           b"preset:nope", b"/dev/zero", b"{uniform: [1, 0]}", b"{normal: [0, -1]}", b"{choice: []}"]


def mutate(data: bytes, others, rng: random.Random) -> bytes:
    b = bytearray(data)
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(7)
        i = rng.randrange(len(b) + 1)
        if op == 0 and b:
            b[min(i, len(b) - 1)] ^= 1 << rng.randrange(8)
        elif op == 1:
            b[i:i] = bytes([rng.randrange(256)])
        elif op == 2 and b:
            del b[i:i + rng.randint(1, 16)]
        elif op == 3 and b:
            j = rng.randrange(len(b))
            b[i:i] = b[j:j + rng.randint(1, 40)]
        elif op == 4:
            o = rng.choice(others)
            j = rng.randrange(len(o) + 1)
            b[i:i] = o[j:j + rng.randint(1, 80)]
        else:  # a hostile value after a ':' or inside a flow sequence
            spots = [k for k, c in enumerate(b) if c in b":[,"]
            if spots:
                k = rng.choice(spots) + 1
                end = k
                while end < len(b) and b[end] not in b",]\n":
                    end += 1
                b[k:end] = b" " + rng.choice(HOSTILE)
    return bytes(b)


def parse_args(doc: str) -> argparse.Namespace:
    """The options of the Python fuzzers of tests/fuzz: --seconds, --seed and --artifacts."""
    ap = argparse.ArgumentParser(description=doc.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--artifacts", default="build/fuzz/artifacts")
    return ap.parse_args()


def artifact_path(artifacts: str, name: str) -> pathlib.Path:
    """ARTIFACTS/NAME, where a finding is saved (the directory made when it is not there)."""
    art = pathlib.Path(artifacts)
    art.mkdir(parents=True, exist_ok=True)
    return art / name


def report(summary: str, findings: List[str]) -> int:
    """Prints the summary line on stdout and each finding on stderr; the exit code, 1 with findings."""
    print(summary)
    for f in findings:
        print(f"  finding: {f}", file=sys.stderr)
    return 1 if findings else 0


def main() -> int:
    args = parse_args(__doc__)
    from swan.sweeps import SweepSpecError, load_sweep_spec

    root = pathlib.Path(__file__).resolve().parents[2]
    seeds = sorted((root / "scenarios" / "studies").glob("*.sweep.yaml"))
    if not seeds:
        print("sweep_spec_fuzz: no seed specs found", file=sys.stderr)
        return 2
    seed_bytes = [s.read_bytes() for s in seeds]
    rng = random.Random(args.seed)
    work = pathlib.Path(tempfile.mkdtemp(prefix="swan_sweep_fuzz_"))
    # The specs name their base as ../paper/NAME.yaml: the same layout in the scratch directory.
    shutil.copytree(root / "scenarios" / "paper", work / "paper")
    (work / "studies").mkdir()
    spec_path = work / "studies" / "fuzz.sweep.yaml"
    runs = accepted = refused = 0
    findings = []
    deadline = time.monotonic() + args.seconds
    try:
        while time.monotonic() < deadline:
            data = mutate(rng.choice(seed_bytes), seed_bytes, rng)
            spec_path.write_bytes(data)
            runs += 1
            try:
                load_sweep_spec(spec_path)
                accepted += 1
            except (SweepSpecError, OSError, UnicodeDecodeError):
                refused += 1
            except Exception:  # noqa: BLE001 - every other exception is the finding
                name = artifact_path(args.artifacts, f"sweep-spec-crash-{len(findings)}.yaml")
                name.write_bytes(data)
                name.with_suffix(".txt").write_text(traceback.format_exc())
                findings.append(name)
                if len(findings) >= 10:
                    break
    finally:
        shutil.rmtree(work, ignore_errors=True)
    return report(f"sweep_spec_fuzz: {runs} specs in {args.seconds:g} s: {accepted} accepted, {refused} refused, "
                  f"{len(findings)} finding(s)", [f"{f} (traceback in {f.with_suffix('.txt')})" for f in findings])


if __name__ == "__main__":
    sys.exit(main())
