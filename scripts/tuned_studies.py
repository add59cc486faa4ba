#!/usr/bin/env python3
"""Runs every shipped sweep study with the scenario's default gains and with a tuned-gains
fragment added to each row, on the same row draws, and prints both success rates
(docs/analysis.md §9.1).

    PYTHONPATH=build/release/python /usr/bin/python3 scripts/tuned_studies.py TUNED_GAINS_YAML [--work DIR] [--only STUDY]

TUNED_GAINS_YAML is the tuned_gains.yaml that `swan tune` writes. Each study is copied into
--work with an absolute `base` and the fragment's keys as one-element parameter lists, then both
versions run with `swan sweep --serial`. About 15 minutes for the seven studies. SWAN_BIN names
another swan binary (for example a copy, so the build tree can be rebuilt meanwhile).
"""
import argparse
import glob
import os
import subprocess
import sys
import tempfile

import pandas as pd
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SWAN = os.environ.get("SWAN_BIN", os.path.join(ROOT, "build", "release", "apps", "swan", "swan"))


def flatten(tree, prefix=""):
    """The dotted keys of a nested YAML mapping, with their values."""
    for key, value in tree.items():
        name = f"{prefix}{key}"
        if isinstance(value, dict):
            yield from flatten(value, name + ".")
        else:
            yield name, value


def sweep(spec_path, out_dir):
    subprocess.run([SWAN, "sweep", spec_path, "--serial", "--overwrite", "--out", out_dir], check=True,
                   stdout=subprocess.DEVNULL)
    return pd.read_csv(os.path.join(out_dir, "rows.csv"))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("tuned_gains")
    parser.add_argument("--work", default=None)
    parser.add_argument("--only", action="append", help="run only this study (repeatable)")
    args = parser.parse_args()
    work = args.work or tempfile.mkdtemp(prefix="swan_tuned_")
    os.makedirs(work, exist_ok=True)
    gains = dict(flatten(yaml.safe_load(open(args.tuned_gains))))
    for study in sorted(glob.glob(os.path.join(ROOT, "scenarios", "studies", "*.sweep.yaml"))):
        name = os.path.basename(study)[: -len(".sweep.yaml")]
        if args.only and name not in args.only:
            continue
        spec = yaml.safe_load(open(study))
        spec["base"] = os.path.abspath(os.path.join(os.path.dirname(study), spec["base"]))
        spec["parameters"].update({key: [value] for key, value in gains.items()})
        tuned_spec = os.path.join(work, name + ".sweep.yaml")
        with open(tuned_spec, "w") as f:
            yaml.safe_dump(spec, f, sort_keys=False)
        base_rows = sweep(study, os.path.join(work, name + "-default"))
        tuned_rows = sweep(tuned_spec, os.path.join(work, name + "-tuned"))
        drawn = list(base_rows.columns[1:base_rows.columns.get_loc("status")])
        same = all((base_rows[c].astype(str) == tuned_rows[c].astype(str)).all() for c in drawn)
        print(f"{name:22s} rows {len(base_rows):4d}  success default {base_rows.success.mean():6.1%}  "
              f"tuned {tuned_rows.success.mean():6.1%}  {'same draws' if same else 'DRAWS DIFFER'}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
