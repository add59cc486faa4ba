#!/usr/bin/env python3
"""What one swan.Simulation.step() costs on top of the simulation itself (docs/performance.md).

For one scenario it times, over the same simulated span and with no telemetry kept:
  cpp       the whole span in one C++ call (Simulation.step_for): the simulation alone;
  binding   a Python loop over the compiled _swan.Simulation.step();
  step      a Python loop over swan.Simulation.step() (the Python class);
  callable  the same with a vehicle-level controller callable that reads the estimate and
            returns a command (the loop of docs/python.md's example).
and reports µs per vehicle period, the overhead over `cpp`, and the run's speed-up over real
time. Each figure is the minimum over --repeat runs (the machine's noise only adds time).

    PYTHONPATH=build/release/python /usr/bin/python3 bench/python_step_overhead.py
"""
import argparse
import json
import math
import sys
import time

import swan
from swan import _swan


def _timed(make, drive, repeat):
    best = math.inf
    for _ in range(repeat):
        sim = make()
        t0 = time.perf_counter()
        drive(sim)
        best = min(best, time.perf_counter() - t0)
    return best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scenario", default="preset:fig8_dock_plus90")
    ap.add_argument("--duration", type=float, default=60.0, help="simulated seconds per run")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    a = ap.parse_args(argv)

    sc = swan.load_scenario(a.scenario, {"simulation.duration": a.duration})
    periods = round(a.duration / _swan.Simulation(sc, "scenario", False).vehicle_period)

    def raw():
        return _swan.Simulation(sc, "scenario", False)

    def loop_raw(sim):
        step = sim.step
        while not step():
            pass

    def wrapped():
        return swan.Simulation(sc, telemetry=False)

    def loop_wrapped(sim):
        while not sim.step():
            pass

    n_fwd = 0.3 * raw().command_limits["prop_speed_forward"]

    def controlled():
        def heading_hold(s):
            est = s.estimate
            return 0.0, max(-0.3, min(0.3, -0.5 * est["heading"] - est["rates_body"][1])), n_fwd
        return swan.Simulation(sc, controller=heading_hold, telemetry=False)

    cpp = _timed(raw, lambda s: s.step_for(a.duration), a.repeat)
    figures = {"scenario": a.scenario, "simulated_s": a.duration, "periods": periods}
    for name, make, drive in [("cpp", raw, lambda s: s.step_for(a.duration)), ("binding", raw, loop_raw),
                              ("step", wrapped, loop_wrapped), ("callable", controlled, loop_wrapped)]:
        wall = cpp if name == "cpp" else _timed(make, drive, a.repeat)
        figures[name] = {"us_per_period": 1e6 * wall / periods,
                         "overhead_us_per_period": 1e6 * (wall - cpp) / periods,
                         "x_real_time": a.duration / wall}
    if a.json:
        print(json.dumps(figures, indent=2))
        return 0
    print(f"{a.scenario}, {a.duration:g} s simulated, {periods} vehicle periods, best of {a.repeat}")
    print(f"{'loop':10s} {'us/period':>10s} {'overhead us':>12s} {'x real time':>12s}")
    for name in ("cpp", "binding", "step", "callable"):
        f = figures[name]
        print(f"{name:10s} {f['us_per_period']:10.2f} {f['overhead_us_per_period']:12.2f} {f['x_real_time']:12.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
