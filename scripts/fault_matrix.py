#!/usr/bin/env python3
"""Every injected drive fault on each drive at three instants of a docking and of the Fig. 11 path
(docs/faults.md "Measured"): status, detection delay, drive and class found, the mission's error
and the largest roll after the fault.

    PYTHONPATH=build/release/python /usr/bin/python3 scripts/fault_matrix.py
"""
import numpy as np

import swan

MISSIONS = [("fig8_dock_plus90", [15, 60, 110], "dock_position_error_m"),
            ("fig11_path", [20, 60, 100], "cross_track_max_m")]

for preset, times, key in MISSIONS:
    for kind in ["stuck", "runaway", "slowed"]:
        for drive in [1, 2, 3]:
            for t_fault in times:
                r = swan.run("preset:" + preset, {"drives.fault_motor": drive, "drives.fault_time": t_fault,
                                                  "drives.fault_kind": kind})
                tel = r.telemetry
                found = np.nonzero(tel["fault_drive"] > 0)[0]
                delay = f"{tel['t'][found[0]] - t_fault:.3f} s" if len(found) else "-"
                drive_found = int(tel["fault_drive"][found[0]]) if len(found) else 0
                class_found = int(tel["fault_class"][found[0]]) if len(found) else 0
                after = tel["t"] >= t_fault
                roll = np.degrees(np.max(np.abs(tel["roll"][after]))) if after.any() else float("nan")
                print(f"{preset:18s} {kind:8s} drive {drive} at {t_fault:4d} s: {r.status:15s} found after {delay:8s} "
                      f"drive {drive_found} class {class_found}  {key} = {r.metrics.get(key, float('nan')):.3f}  "
                      f"roll after {roll:.1f} deg", flush=True)
