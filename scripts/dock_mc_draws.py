#!/usr/bin/env python3
"""Pre-draw the polar/spherical parameters of the docking Monte Carlo studies.

The sweep spec language (docs/sweeps.md) has uniform/normal/lognormal/choice draws per component,
{vector: [...]} of independent components and {direction: fixed, magnitude: draw}; it has no
derived parameters and no polar or spherical draw. So the two draws it cannot express are made
here, once, with a fixed seed, and written into the spec files as a grid of 200 vectors (n: 1,
one row per vector); the other draws (phi0, free/preset, sensor seeds) stay in the sweep.

  targets  (dock_mc_targets):  P0 = d * u, u uniform on the unit sphere (Y up: above, below,
                               behind, sideways of the start), d uniform on [20, 80] m.
  currents (dock_mc_free_current): c = s * (cos b, 0, -sin b), b uniform on [0, 360) deg
                               (the bearing the water flows towards, counter-clockwise from X0
                               seen from above, as headings are), s uniform on [0, 0.2] m/s.
  cross    (dock_mc_cross_current): the same draw with its own seed, for the preset-heading
                               feasibility study.
"""
import sys
import numpy as np

def targets(n=200, seed=15001):
    g = np.random.Generator(np.random.PCG64(seed))
    u = g.normal(size=(n, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    d = g.uniform(20.0, 80.0, size=n)
    return np.round(u * d[:, None], 2)

def currents(n=200, seed=15002):
    g = np.random.Generator(np.random.PCG64(seed))
    b = np.radians(g.uniform(0.0, 360.0, size=n))
    s = g.uniform(0.0, 0.2, size=n)
    return np.round(np.stack([s * np.cos(b), np.zeros(n), -s * np.sin(b)], axis=1), 4)

if __name__ == "__main__":
    which = sys.argv[1]
    if which not in ("targets", "currents", "cross"):
        sys.exit("usage: dock_mc_draws.py targets|currents|cross")
    arr = targets() if which == "targets" else currents(seed=15003) if which == "cross" else currents()
    for v in arr:
        print("    - [" + ", ".join(f"{x:g}" for x in v) + "]")
