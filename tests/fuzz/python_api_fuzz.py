#!/usr/bin/env python3
"""Bounded-time mutation fuzzer of the Python entry points (swan.run, swan.Simulation).

Each round does one of three things, chosen at random:
- scenario text: a shipped scenario mutated at the byte level (the sweep-spec fuzzer's flips,
  insertions, deletions, spliced spans and hostile values, then hostile numbers after a ':'), loaded with swan.load_scenario_text and, when it
  loads, run for a fraction of a second with swan.run;
- overrides: a preset with a handful of overrides, real keys or mangled ones, whose values are
  hostile Python objects (nan, inf, 1e308, huge integers, strings, lists, dicts, None, bytes, an
  object()), passed to swan.run as a mapping;
- commands: a swan.Simulation of a preset at a random control level (or a wrong one), stepped
  a few periods with hostile vehicle or drive commands (wrong lengths, non-finite, huge, wrong
  types), reading every property after each step, then finished.

The documented outcomes are a result, or ValueError (bad scenario, override or command; the
ConfigError text or the command's reason), TypeError (a value of the wrong type) and, for a
command of the other control level only, RuntimeError (docs/python.md). A run that
returns must have finite metrics and finite telemetry. Anything else is a finding, saved to
ARTIFACTS/ with its traceback, and the run fails. Deterministic for a given --seed.

    python3 tests/fuzz/python_api_fuzz.py --seconds 60 [--seed 1] [--artifacts DIR]

Needs the built Python package on PYTHONPATH (build/release/python), like the Python suite.
"""
import math
import pathlib
import random
import sys
import time
import traceback

import sweep_spec_fuzz  # tests/fuzz, this script's directory: its byte-level mutations and options

HOSTILE_TEXT = [b"1e308", b"-1e308", b".nan", b".inf", b"-.inf", b"~", b"[]", b"{}", b"''", b"999999999999999999999",
                b"0", b"-1", b"5e-324", b"true", b"*a", b"&a x", b"[1, 2]", b"[[1, 2, 3], [1, 2, 3]]",
                b"[[[[[[[[[[[[[[[[[[[[1]]]]]]]]]]]]]]]]]]]]"]
HOSTILE_VALUES = [float("nan"), float("inf"), -float("inf"), 1e308, -1e308, 5e-324, 0, -1, 10**30, -(10**30), 2**31,
                  True, None, "", "abc", "1e999", "[1, 2", [], [1, 2], [float("nan")] * 3, {"a": 1}, b"\xff",
                  object(), 0.5, 80.0, 1e-9]
HOSTILE_NUMBERS = [float("nan"), float("inf"), -float("inf"), 1e308, -1e308, 5e-324, 0.0, -0.0, 1e9, -1e9, 0.3, -0.3,
                   10.0, 25.0, 100.0, 2**63, "1", None]
LEVELS = ["scenario", "vehicle", "drive", "bogus", ""]


def mutate(data: bytes, others, rng: random.Random) -> bytes:
    """The sweep-spec fuzzer's byte-level mutations, then maybe one of this fuzzer's hostile values."""
    b = bytearray(sweep_spec_fuzz.mutate(data, others, rng))
    spots = [k for k, c in enumerate(b) if c == ord(":")]
    if spots and rng.random() < 0.5:
        k = rng.choice(spots) + 1
        end = k
        while end < len(b) and b[end] not in b"\n#":
            end += 1
        b[k:end] = b" " + rng.choice(HOSTILE_TEXT)
    return bytes(b)


def check_result(res) -> None:
    """A run that returned: its metrics and telemetry are finite (docs/reliability.md)."""
    for name, value in res.metrics.items():
        if not math.isfinite(value):
            raise AssertionError(f"metric {name} = {value} (status {res.status})")
    for column, values in res.telemetry.items():
        for v in values:
            if not math.isfinite(v):
                raise AssertionError(f"telemetry {column} holds {v} (status {res.status})")


def short(swan, scenario):
    """The scenario cut to at most 0.3 s of simulated time (the fuzzer is about input, not length)."""
    return swan.load_scenario(scenario, {"simulation.duration": 0.3})


def round_text(swan, rng, seeds, log):
    text = mutate(rng.choice(seeds), seeds, rng).decode("utf-8", errors="replace")
    log.append(("text", text))
    sc = swan.load_scenario_text(text, "fuzz")
    check_result(swan.run(short(swan, sc)))


def round_overrides(swan, rng, keys, presets, log):
    ov = {}
    for _ in range(rng.randint(1, 4)):
        key = rng.choice(keys)
        if rng.random() < 0.2:
            key = key[: rng.randrange(len(key) + 1)] + rng.choice(["", ".x", "..", "[0]", "=", " "])
        ov[key] = rng.choice(HOSTILE_VALUES)
    preset = rng.choice(presets)
    log.append(("overrides", preset, repr(ov)))
    check_result(swan.run(short(swan, "preset:" + preset), ov))


def round_commands(swan, rng, presets, log):
    preset = rng.choice(presets)
    level = rng.choice(LEVELS)
    log.append(("commands", preset, level))
    sim = swan.Simulation(short(swan, "preset:" + preset), control=level)
    for _ in range(rng.randint(1, 6)):
        kind = rng.randrange(3)
        # docs/python.md: a command for the other control level raises RuntimeError.
        wrong_level = (kind == 0 and sim.control_level != "vehicle") or (kind == 1 and sim.control_level != "drive")
        try:
            if kind == 0:
                args = [rng.choice(HOSTILE_NUMBERS) for _ in range(rng.choice([3, 4]))]
                log.append(("set_vehicle_command", repr(args)))
                sim.set_vehicle_command(*args)
            elif kind == 1:
                volts = [rng.choice(HOSTILE_NUMBERS) for _ in range(rng.choice([0, 2, 3, 4]))]
                prop = rng.choice(HOSTILE_NUMBERS)
                log.append(("set_drive_command", repr(volts), repr(prop)))
                sim.set_drive_command(volts, prop)
            else:
                seconds = rng.choice([0.0, 0.01, 0.05, -1.0, float("nan"), 1e9])
                log.append(("step_for", seconds))
                sim.step_for(seconds) if seconds != 1e9 else sim.step()
        except RuntimeError:
            if not wrong_level:
                raise
        except (ValueError, TypeError):
            pass  # a refused command: the documented answer, and the simulation goes on
        for prop in ("time", "done", "status", "message", "state", "sensors", "estimate", "control", "command",
                     "command_limits", "vehicle_ticks"):
            getattr(sim, prop)
    check_result(sim.finish())


def main() -> int:
    args = sweep_spec_fuzz.parse_args(__doc__)
    import swan

    root = pathlib.Path(__file__).resolve().parents[2]
    seeds = [p.read_bytes() for p in sorted((root / "scenarios" / "paper").glob("*.yaml"))]
    if not seeds:
        print("python_api_fuzz: no seed scenarios found", file=sys.stderr)
        return 2
    keys = sorted(swan.scenario_keys())
    presets = sorted(swan.presets())
    rng = random.Random(args.seed)
    counts = {"text": 0, "overrides": 0, "commands": 0}
    ran = refused = 0
    findings = []
    deadline = time.monotonic() + args.seconds
    while time.monotonic() < deadline and len(findings) < 10:
        log = []
        kind = rng.choice(list(counts))
        counts[kind] += 1
        try:
            if kind == "text":
                round_text(swan, rng, seeds, log)
            elif kind == "overrides":
                round_overrides(swan, rng, keys, presets, log)
            else:
                round_commands(swan, rng, presets, log)
            ran += 1
        except (ValueError, TypeError):
            refused += 1
        except Exception:  # noqa: BLE001 - every other exception (and a non-finite result) is a finding
            name = sweep_spec_fuzz.artifact_path(args.artifacts, f"python-api-finding-{len(findings)}.txt")
            name.write_text("\n".join(repr(x) for x in log) + "\n\n" + traceback.format_exc())
            findings.append(name)
    total = sum(counts.values())
    return sweep_spec_fuzz.report(
        f"python_api_fuzz: {total} rounds in {args.seconds:g} s ({counts['text']} scenario texts, "
        f"{counts['overrides']} override sets, {counts['commands']} command sequences): {ran} ran, "
        f"{refused} refused, {len(findings)} finding(s)", [str(f) for f in findings])


if __name__ == "__main__":
    sys.exit(main())
