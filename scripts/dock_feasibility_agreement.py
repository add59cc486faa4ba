#!/usr/bin/env python3
"""Agreement of the preset-heading feasibility prediction with the outcome (math.md §6.8).

Reads the rows.csv of scenarios/studies/dock_mc_cross_current.sweep.yaml (or any preset-heading
docking sweep that lists dock_hold_prediction, dock_heading_released and the current) and prints:
  * agreement: predicted holdable and docked, or predicted not holdable and refused (message
    "docking refused") or released (final_heading_policy into_current applied);
  * the prediction against the true current's cross component and the limit;
  * how the released rows ended.
Usage: dock_feasibility_agreement.py SWEEP_DIR [FINAL_HEADING_DEG]   (default 90)
"""
import sys

import numpy as np
import pandas as pd


def main():
    d = pd.read_csv(f"{sys.argv[1]}/rows.csv")
    phi0 = np.radians(float(sys.argv[2]) if len(sys.argv) > 2 else 90.0)
    # The docking plane is (X0, -Z0); the cross component is along the left normal of phi0.
    cx, cz = d["environment.current[0]"], d["environment.current[2]"]
    true_across = cx * -np.sin(phi0) + (-cz) * np.cos(phi0)
    pred = d["dock_hold_prediction"].round().astype(int)
    limit = d["dock_cross_limit_mps"].max()
    msg = d["message"].fillna("")
    refused = msg.str.contains("docking refused")
    released = d["dock_heading_released"].round() == 1
    docked = d["success"].astype(bool)
    agree = ((pred == 1) & docked) | ((pred == 0) & (refused | released))
    n = len(d)
    print(f"rows {n}; limit {limit:.4f} m/s")
    print(f"agreement {agree.sum()}/{n} = {100 * agree.mean():.1f} %")
    for p, name in [(1, "predicted holdable"), (0, "predicted not holdable"), (-1, "never reached the axis")]:
        sel = pred == p
        print(f"  {name}: {sel.sum()} rows, docked {(sel & docked).sum()}, refused {(sel & refused).sum()}, "
              f"released {(sel & released).sum()}")
    truth = true_across.abs() <= limit
    print("prediction against the true cross component (|c_across| <= limit):")
    print(f"  true holdable {truth.sum()}: predicted holdable {(truth & (pred == 1)).sum()}, "
          f"not {(truth & (pred == 0)).sum()}")
    print(f"  true not holdable {(~truth).sum()}: predicted holdable {(~truth & (pred == 1)).sum()}, "
          f"not {(~truth & (pred == 0)).sum()}")
    err = (d["dock_cross_current_mps"] - true_across)[pred >= 0]
    print(f"  estimate error of the cross component at the prediction: median |e| {err.abs().median():.4f}, "
          f"p95 {err.abs().quantile(0.95):.4f} m/s")
    rel = released
    if rel.any():
        print(f"released rows: {rel.sum()}, docked {(rel & docked).sum()} "
              f"({100 * (rel & docked).sum() / rel.sum():.1f} %)")
    bad = d[~agree]
    if len(bad):
        print("disagreeing rows (row, |true across|, estimate, prediction, status, message head):")
        for _, r in bad.iterrows():
            i = r.name
            print(f"  {int(r['row'])}: {abs(true_across[i]):.4f} {r['dock_cross_current_mps']:.4f} {pred[i]} "
                  f"{r['status']} {str(r['message'])[:110]}")


if __name__ == "__main__":
    main()
