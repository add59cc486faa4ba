#!/usr/bin/env python3
"""Runs every paper scenario with two `swan` binaries and compares what they write (behaviour must
not change in a refactoring; docs/performance.md).

    scripts/compare_runs.py OLD_SWAN NEW_SWAN [--work DIR]

Each scenario of scenarios/paper/ runs with the `ideal` sensor profile, and the docking and path
ones with `mems_nav` too. telemetry.csv is compared value by value (as text, so bitwise) on the
columns both binaries write; summary.json is compared without its wall-clock keys. Exit code 1 on
any difference, which is printed.
"""
import argparse
import csv
import glob
import json
import os
import subprocess
import sys
import tempfile

WALL_KEYS = {"wall_time_s", "real_time_factor"}


def run(swan, scenario, profile, out):
    p = subprocess.run([swan, "run", scenario, "--out", out, "--set", f"sensors.profile={profile}"],
                       capture_output=True, text=True)
    return p.returncode


def telemetry_difference(a_path, b_path):
    with open(a_path) as fa, open(b_path) as fb:
        a, b = list(csv.reader(fa)), list(csv.reader(fb))
    common = [c for c in a[0] if c in b[0]]
    ia, ib = [a[0].index(c) for c in common], [b[0].index(c) for c in common]
    if len(a) != len(b):
        return f"{len(a) - 1} rows against {len(b) - 1}"
    for r, (x, y) in enumerate(zip(a[1:], b[1:])):
        for c, i, j in zip(common, ia, ib):
            if x[i] != y[j]:
                return f"row {r} column {c}: {x[i]} against {y[j]}"
    return None


def summary_difference(a_path, b_path):
    def load(p):
        with open(p) as f:
            return {k: v for k, v in json.load(f).items() if k not in WALL_KEYS}
    a, b = load(a_path), load(b_path)
    keys = sorted(set(a) | set(b))
    diff = [k for k in keys if a.get(k) != b.get(k)]
    return ", ".join(diff) if diff else None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("old")
    ap.add_argument("new")
    ap.add_argument("--work", default=None, help="where the runs go (default: a temporary directory)")
    a = ap.parse_args(argv)
    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    work = a.work or tempfile.mkdtemp(prefix="swan-compare-")
    failures, runs = 0, 0
    for scenario in sorted(glob.glob(os.path.join(root, "scenarios", "paper", "*.yaml"))):
        name = os.path.splitext(os.path.basename(scenario))[0]
        profiles = ["ideal", "mems_nav"] if name.startswith(("fig8", "fig11", "dock")) else ["ideal"]
        for profile in profiles:
            runs += 1
            tag = f"{name}_{profile}"
            out_old, out_new = os.path.join(work, "old_" + tag), os.path.join(work, "new_" + tag)
            rc_old, rc_new = run(a.old, scenario, profile, out_old), run(a.new, scenario, profile, out_new)
            problems = []
            if rc_old != rc_new:
                problems.append(f"exit code {rc_old} against {rc_new}")
            t = telemetry_difference(os.path.join(out_old, "telemetry.csv"), os.path.join(out_new, "telemetry.csv"))
            if t:
                problems.append("telemetry: " + t)
            s = summary_difference(os.path.join(out_old, "summary.json"), os.path.join(out_new, "summary.json"))
            if s:
                problems.append("summary: " + s)
            if problems:
                failures += 1
                print(f"{tag}: " + "; ".join(problems))
    print(f"{runs} runs compared, {failures} with differences (outputs in {work})")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
