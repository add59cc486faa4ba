#!/usr/bin/env python3
"""Every injected drive fault on each drive at three instants of a docking and of the Fig. 11 path
(docs/faults.md "Measured"): status, detection delay, drive and class found, the mission's error,
the largest roll after the fault, and for weak drives a range of torque scales.

    PYTHONPATH=build/release/python /usr/bin/python3 scripts/fault_matrix.py [--quick]

Prints one line per run and, at the end, one line per (mission, kind): runs, detected with the
right drive and class, the largest delay, the statuses, the error range and the largest roll.
"""
import sys
from collections import defaultdict

import numpy as np

import swan

MISSIONS = [("fig8_dock_plus90", [15, 60, 110], "dock_position_error_m"),
            ("fig11_path", [20, 60, 100], "cross_track_max_m")]
KINDS = [("stuck", None), ("runaway", None)] + [("slowed", s) for s in (0.3, 0.5, 0.6, 0.7, 0.8, 0.9)]
CLASS_OF = {"stuck": "stuck", "runaway": "runaway", "slowed": "weak"}

quick = "--quick" in sys.argv
groups = defaultdict(list)
for preset, times, key in MISSIONS:
    for kind, scale in KINDS:
        for drive in [1, 2, 3]:
            for t_fault in (times[:1] if quick else times):
                sets = {"drives.fault_motor": drive, "drives.fault_time": t_fault, "drives.fault_kind": kind}
                if scale is not None:
                    sets["drives.fault_torque_scale"] = scale
                r = swan.run("preset:" + preset, sets)
                f = r.summary.get("fault", {})
                tel = r.telemetry
                after = tel["t"] >= t_fault
                roll = float(np.degrees(np.max(np.abs(tel["roll"][after])))) if after.any() else float("nan")
                finite = all(np.isfinite(tel[c]).all() for c in ("x", "y", "z", "roll", "theta1", "theta2", "theta3"))
                right = f.get("detected") and f.get("drive") == drive and f.get("class") == CLASS_OF[kind]
                delay = f.get("delay_s", float("nan")) if right else float("nan")
                err = r.metrics.get(key, float("nan"))
                label = kind if scale is None else f"slowed {scale}"
                groups[(preset, label)].append((bool(right), delay, r.status, err, roll, finite))
                extra = f"  torque ratio {f['torque_ratio']:.2f}" if "torque_ratio" in f else ""
                print(f"{preset:18s} {label:11s} drive {drive} at {t_fault:4d} s: {r.status:20s} "
                      f"found {'%.3f s' % delay if right else '-':8s} {f.get('class', '-'):7s} {key} = {err:.3f}  "
                      f"roll after {roll:.1f} deg{extra}{'' if finite else '  NON-FINITE'}", flush=True)

print()
print("mission            fault        found  max delay  statuses                      error range       max roll")
for (preset, label), rows in groups.items():
    found = sum(r[0] for r in rows)
    delays = [r[1] for r in rows if r[0]]
    statuses = defaultdict(int)
    for r in rows:
        statuses[r[2]] += 1
    errs = [r[3] for r in rows]
    print(f"{preset:18s} {label:11s} {found:3d}/{len(rows):<3d} "
          f"{(max(delays) if delays else float('nan')):8.3f} s  "
          f"{', '.join(f'{k} {v}' for k, v in statuses.items()):28s}  "
          f"{min(errs):.3f}-{max(errs):.3f}  {max(r[4] for r in rows):6.1f} deg"
          f"{'' if all(r[5] for r in rows) else '  NON-FINITE'}")
