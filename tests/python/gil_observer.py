"""Shows that a call releases the GIL, on any machine speed.

An observer thread does pure-Python work (which needs the GIL) while the call runs in a worker
thread; the call is sized from a calibration on this machine, and the assertions compare the
observer's ticks with what it does when unhindered. Used by the tests of swan.run and of
swan.Simulation.
"""
import math
import os
import sys
import threading
import time

import numpy as np

# SWAN_TEST_SPEED=k makes the observer's tick k times heavier: relative to it, the simulator is
# k times faster, as on a faster machine (scripts/test_timing.sh runs the suite so).
TICK_WORK = 2000 * max(1, int(os.environ.get("SWAN_TEST_SPEED", "1")))


def python_tick():
    """Pure-Python work that needs the GIL: one tick of the observing thread."""
    x = 0
    for i in range(TICK_WORK):
        x += i
    return x


def tick_seconds(calib_ticks=50):
    """Wall time of one observer tick on this machine, unhindered [s]."""
    t0 = time.perf_counter()
    for _ in range(calib_ticks):
        python_tick()
    return (time.perf_counter() - t0) / calib_ticks


def sized_duration(simulate, tick_s, probe=20.0):
    """Simulated seconds long enough for 2000 observer ticks and 100 GIL switch intervals (where
    a thread holding the GIL would be asked to drop it), with a factor 2 for the machine's noise.
    `simulate(seconds)` runs that much simulated time. Whole seconds: a run stops on a vehicle
    period, so a fractional duration would end short of it."""
    t0 = time.perf_counter()
    simulate(probe)
    sim_s_per_wall_s = probe / (time.perf_counter() - t0)
    target_wall = 2.0 * max(2000 * tick_s, 100 * sys.getswitchinterval())
    return float(math.ceil(min(1e6, max(probe, target_wall * sim_s_per_wall_s))))


def assert_call_releases_the_gil(call, tick_s):
    """Runs `call()` in a worker while this thread ticks; returns what `call` returned."""
    ticks = []
    box = {}

    def worker():
        box["first"] = len(ticks)  # the observer's ticks before the call ...
        t_start = time.perf_counter()
        box["result"] = call()
        box["wall"] = time.perf_counter() - t_start
        box["last"] = len(ticks)  # ... and after it

    th = threading.Thread(target=worker)
    th.start()
    while th.is_alive():
        ticks.append(time.perf_counter())
        python_tick()
    th.join()
    wall = box["wall"]
    inside = ticks[box["first"]:box["last"]]
    # Unhindered, the observer ticks wall / tick_s times. With the GIL held by the call it could
    # tick only in the Python glue around the C++ call; released, it keeps a large share even
    # when it shares one core with the run (a half) and with a competing process (a third).
    unhindered = wall / tick_s
    assert len(inside) > 0.1 * unhindered, f"{len(inside)} ticks during the call, {unhindered:.0f} unhindered"
    gaps = np.diff(inside) if len(inside) > 1 else np.array([wall])
    assert gaps.max() < 0.5 * wall, f"longest stall {gaps.max():.4f} s of a {wall:.4f} s call"
    return box["result"]
