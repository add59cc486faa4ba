"""Monte Carlo and grid sweeps of a scenario, run on Dask: :func:`sweep` and
``python3 -m swan.sweep SPEC.yaml`` (docs/sweeps.md).

A sweep is a base scenario plus a set of ``--set`` keys whose values change from row to row:

    res = swan.sweep("scenarios/paper/fig8_dock_plus90.yaml",
                     {"environment.current": {"direction": [1, 0, 1], "magnitude": {"uniform": [0, 0.5]}},
                      "drives.coulomb_friction": [0.005, 0.01, 0.02]},
                     n=50, seed=1, out="dock_sweep")
    res.column("dock_position_error_m"), res.success_rate()

Every row is one run without telemetry. Its sampled values come from a random generator seeded
by (seed, row index, key) alone, so a row has the same values whatever the number of workers or
the order in which rows finish, and a row can be run again on its own (:meth:`SweepPlan.overrides`).
A run that fails, diverges or does not even load is a row with its status, never a lost run.
"""
from __future__ import annotations

import argparse
import csv
import datetime
import io
import json
import math
import numbers
import os
import signal
import sys
import time
import zlib
from dataclasses import dataclass, field
from typing import Any, Callable, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _swan
from .core import _plain, format_value, load_scenario

FORMAT = "swan-sweep/1"
"""The ``format`` entry of sweep.json."""

DISTRIBUTIONS = ("uniform", "normal", "lognormal", "choice")
"""Names of the random specs of one value."""

STATUS_INVALID = "invalid"
"""Status of a row whose scenario does not load (the sampled value is out of bounds, ...)."""
STATUS_ERROR = "error"
"""Status of a row whose run raised something else, or whose worker died."""

SPEC_KEYS = ("base", "parameters", "n", "seed", "seed_keys", "metrics", "description")
"""Keys a sweep spec file may have."""

SERIAL = "serial"
"""``client=SERIAL``: run every row in this process, one after the other (no Dask)."""

# Spawn-key tags: parameter draws and derived scenario seeds use disjoint streams.
_TAG_PARAM = 0
_TAG_SEED = 1
_SEED_MAX = 2147483647  # environment.seed and the like: integer in [0, 2^31 - 1]


# ---- errors -----------------------------------------------------------------------------------

@dataclass
class Problem:
    """One thing wrong with a sweep spec: where (a path of keys), the value, what is allowed."""

    path: Tuple[Any, ...]
    value: str
    allowed: str

    def key(self) -> str:
        return ".".join(str(p) if not isinstance(p, int) else f"[{p}]" for p in self.path).replace(".[", "[")


class SweepSpecError(ValueError):
    """A sweep spec (arguments of :func:`sweep` or a spec file) is invalid.

    ``str()`` gives one line per problem, ``FILE:LINE: key = value: allowed`` as the scenario
    loader writes them (without FILE:LINE for arguments given in Python).
    """

    def __init__(self, problems: Sequence[Problem], file: str = "", lines: Optional[Mapping[Tuple[Any, ...], int]] = None):
        self.problems = list(problems)
        self.file = file
        self.lines = dict(lines or {})
        super().__init__("\n".join(self._format(p) for p in self.problems))

    def _format(self, p: Problem) -> str:
        where = self.file or "sweep"
        line = 0
        for k in range(len(p.path), 0, -1):  # the deepest key that was written in the file
            line = self.lines.get(tuple(p.path[:k]), 0)
            if line:
                break
        if line:
            where += f":{line}"
        out = f"{where}: {p.key() or '(top level)'}"
        if p.value:
            out += f" = {p.value}"
        if p.allowed:
            out += f": {p.allowed}"
        return out


class SweepDirError(ValueError):
    """The output directory holds a different sweep (resume refused) or is not usable."""


def _show(v: Any) -> str:
    """A value as the user wrote it, for messages."""
    if isinstance(v, str):
        return v
    try:
        return json.dumps(_plain(v))
    except (TypeError, ValueError):
        return repr(v)


def _is_number(x: Any) -> bool:
    return isinstance(x, numbers.Real) and not isinstance(x, (bool, np.bool_))


def _is_scalar(x: Any) -> bool:
    return isinstance(x, (str, bool, np.bool_)) or _is_number(x)


# ---- parameter specs --------------------------------------------------------------------------

@dataclass
class _Draw:
    """A random spec of one number: uniform [lo, hi], normal [mean, sd], lognormal [mu, sigma]
    (exp of a normal: median exp(mu)), or choice [values...] (each equally likely)."""

    kind: str
    args: List[Any]

    def sample(self, rng: np.random.Generator) -> Any:
        if self.kind == "uniform":
            return float(rng.uniform(self.args[0], self.args[1]))
        if self.kind == "normal":
            return float(rng.normal(self.args[0], self.args[1]))
        if self.kind == "lognormal":
            return float(rng.lognormal(self.args[0], self.args[1]))
        return _plain(self.args[int(rng.integers(len(self.args)))])  # choice


def _parse_draw(spec: Mapping[str, Any], path: Tuple[Any, ...], problems: List[Problem]) -> Optional[_Draw]:
    """{"uniform": [lo, hi]} etc. → _Draw, or None after adding problems."""
    (kind, args), = spec.items()
    p = path + (kind,)
    if kind == "choice":
        if not isinstance(args, (list, tuple)) or not args:
            problems.append(Problem(p, _show(args), "a non-empty list of values to choose from"))
            return None
        if not _same_shape(list(args), p, problems):
            return None
        return _Draw(kind, _plain(list(args)))
    what = {"uniform": "[lo, hi] with lo < hi", "normal": "[mean, sd] with sd > 0",
            "lognormal": "[mu, sigma] with sigma > 0 (the value is exp(N(mu, sigma)), median exp(mu))"}[kind]
    if (not isinstance(args, (list, tuple)) or len(args) != 2 or not all(_is_number(a) for a in args)
            or not all(math.isfinite(float(a)) for a in args)):
        problems.append(Problem(p, _show(args), "two finite numbers " + what))
        return None
    a, b = float(args[0]), float(args[1])
    if (kind == "uniform" and not a < b) or (kind != "uniform" and not b > 0):
        problems.append(Problem(p, _show(args), what))
        return None
    return _Draw(kind, [a, b])


def _same_shape(values: List[Any], path: Tuple[Any, ...], problems: List[Problem]) -> bool:
    """Grid points and choices are all scalars, or all lists of one length (one column each)."""
    lens = set()
    for k, v in enumerate(values):
        if _is_scalar(v):
            lens.add(None)
        elif isinstance(v, (list, tuple)) and v and all(_is_scalar(x) for x in v):
            lens.add(len(v))
        else:
            problems.append(Problem(path + (k,), _show(v), "a number, a string, a bool or a flat list of them"))
            return False
    if len(lens) > 1:
        problems.append(Problem(path, _show(values), "every value a scalar, or every value a list of the same length"))
        return False
    return True


def _columns_of(key: str, example: Any) -> List[str]:
    if isinstance(example, (list, tuple)):
        return [f"{key}[{i}]" for i in range(len(example))]
    return [key]


def _column_values(value: Any) -> List[Any]:
    return list(value) if isinstance(value, (list, tuple)) else [value]


@dataclass
class _Param:
    """One swept key. ``grid`` lists its grid points (None when it has none); ``value(point, rng)``
    gives the scenario value of a row and ``cells(value)`` its column values."""

    key: str
    kind: str                       # fixed, grid, random, vector, direction
    columns: List[str]
    primary: List[str]              # columns worth plotting against (those that vary)
    grid: Optional[List[Any]] = None
    fixed: Any = None
    draw: Optional[_Draw] = None
    components: List[Any] = field(default_factory=list)   # vector: numbers or _Draw
    direction: Optional[np.ndarray] = None                 # direction: unit vector
    magnitude: Any = None                                   # direction: number or _Draw (grid → grid)
    key_id: int = 0
    value_kinds: List[str] = field(default_factory=list)   # per column: float, int, bool, str

    def value(self, point: Any, rng: Callable[[int], np.random.Generator]) -> Tuple[Any, List[Any]]:
        if self.kind == "fixed":
            return self.fixed, []
        if self.kind == "grid":
            return point, _column_values(point)
        if self.kind == "random":
            v = self.draw.sample(rng(0))
            return v, _column_values(v)
        if self.kind == "vector":
            v = [c.sample(rng(i)) if isinstance(c, _Draw) else c for i, c in enumerate(self.components)]
            return v, list(v)
        # direction × magnitude
        if self.grid is not None:
            m = float(point)
        elif isinstance(self.magnitude, _Draw):
            m = float(self.magnitude.sample(rng(0)))
        else:
            m = float(self.magnitude)
        v = [float(m * c) for c in self.direction]
        return v, v + [m]


def _kind_of(values: Iterable[Any]) -> str:
    vals = list(values)
    if vals and all(isinstance(v, (bool, np.bool_)) for v in vals):
        return "bool"
    if vals and all(_is_number(v) and float(v).is_integer() and not isinstance(v, (float, np.floating)) for v in vals):
        return "int"
    if vals and all(_is_number(v) for v in vals):
        return "float"
    return "str"


def _column_kinds(values: List[Any], n_cols: int) -> List[str]:
    """Kinds of the columns a list of grid points / choices fills."""
    if n_cols == 1 and not isinstance(values[0], (list, tuple)):
        return [_kind_of(values)]
    return [_kind_of(v[i] for v in values) for i in range(n_cols)]


def _key_id(key: str) -> int:
    return zlib.crc32(key.encode("utf-8"))


def _parse_param(key: Any, spec: Any, problems: List[Problem]) -> Optional[_Param]:
    path: Tuple[Any, ...] = ("parameters", key)
    if not isinstance(key, str) or not key or any(c.isspace() for c in key) or "=" in key:
        problems.append(Problem(path, _show(key), "a dotted scenario key as for --set, e.g. environment.current"))
        return None
    kid = _key_id(key)
    if isinstance(spec, (list, tuple)):  # grid
        if not spec:
            problems.append(Problem(path, "[]", "a grid needs at least one value"))
            return None
        if not _same_shape(list(spec), path, problems):
            return None
        grid = _plain(list(spec))
        cols = _columns_of(key, grid[0])
        kinds = _column_kinds(grid, len(cols))
        primary = [c for i, c in enumerate(cols) if len({_show(_column_values(g)[i]) for g in grid}) > 1]
        return _Param(key, "grid", cols, primary, grid=grid, key_id=kid, value_kinds=kinds)
    if _is_scalar(spec):
        return _Param(key, "fixed", [], [], fixed=_plain(spec), key_id=kid)
    if not isinstance(spec, Mapping):
        problems.append(Problem(path, _show(spec), "a list (grid), a distribution {uniform|normal|lognormal|choice: ...}, "
                                "{vector: [...]}, {direction: [...], magnitude: ...} or a fixed value"))
        return None
    keys = list(spec.keys())
    allowed_one = "exactly one of uniform, normal, lognormal, choice, vector; or direction with magnitude"
    if len(keys) == 1 and keys[0] in DISTRIBUTIONS:
        d = _parse_draw(spec, path, problems)
        if d is None:
            return None
        if d.kind == "choice":
            cols = _columns_of(key, d.args[0])
            return _Param(key, "random", cols, list(cols), draw=d, key_id=kid, value_kinds=_column_kinds(d.args, len(cols)))
        return _Param(key, "random", [key], [key], draw=d, key_id=kid, value_kinds=["float"])
    if len(keys) == 1 and keys[0] == "vector":
        comps = spec["vector"]
        if not isinstance(comps, (list, tuple)) or not comps:
            problems.append(Problem(path + ("vector",), _show(comps), "a list of components, each a number or a "
                                    "distribution {uniform|normal|lognormal|choice: ...}"))
            return None
        parsed: List[Any] = []
        for i, c in enumerate(comps):
            cp = path + ("vector", i)
            if _is_number(c):
                parsed.append(float(c) if isinstance(c, (float, np.floating)) else _plain(c))
            elif isinstance(c, Mapping) and len(c) == 1 and next(iter(c)) in DISTRIBUTIONS:
                d = _parse_draw(c, cp, problems)
                if d is None:
                    return None
                if d.kind == "choice" and not all(_is_number(v) for v in d.args):
                    problems.append(Problem(cp + ("choice",), _show(d.args), "numbers (one component each)"))
                    return None
                parsed.append(d)
            else:
                problems.append(Problem(cp, _show(c), "a number or a distribution {uniform|normal|lognormal|choice: ...}"))
                return None
        cols = [f"{key}[{i}]" for i in range(len(parsed))]
        primary = [cols[i] for i, c in enumerate(parsed) if isinstance(c, _Draw)]
        kinds = ["float" if isinstance(c, _Draw) else _kind_of([c]) for c in parsed]
        return _Param(key, "vector", cols, primary, components=parsed, key_id=kid, value_kinds=kinds)
    if set(keys) == {"direction", "magnitude"}:
        d = spec["direction"]
        if (not isinstance(d, (list, tuple)) or not d or not all(_is_number(x) and math.isfinite(float(x)) for x in d)
                or not float(np.linalg.norm(np.asarray(d, dtype=float))) > 0):
            problems.append(Problem(path + ("direction",), _show(d), "a list of finite numbers, not all zero "
                                    "(scaled to unit length)"))
            return None
        u = np.asarray(d, dtype=float)
        u = u / np.linalg.norm(u)
        m = spec["magnitude"]
        mp = path + ("magnitude",)
        cols = [f"{key}[{i}]" for i in range(len(u))] + [f"{key}[magnitude]"]
        par = _Param(key, "direction", cols, [cols[-1]], direction=u, key_id=kid, value_kinds=["float"] * len(cols))
        if _is_number(m) and math.isfinite(float(m)):
            par.magnitude = float(m)
            par.primary = []
        elif isinstance(m, (list, tuple)) and m and all(_is_number(x) and math.isfinite(float(x)) for x in m):
            par.grid = [float(x) for x in m]
            if len(par.grid) == 1:
                par.primary = []
        elif isinstance(m, Mapping) and len(m) == 1 and next(iter(m)) in ("uniform", "normal", "lognormal"):
            par.magnitude = _parse_draw(m, mp, problems)
            if par.magnitude is None:
                return None
        else:
            problems.append(Problem(mp, _show(m), "a number, a list of numbers (grid) or a distribution "
                                    "{uniform|normal|lognormal: [a, b]}"))
            return None
        return par
    problems.append(Problem(path, _show(spec), allowed_one))
    return None


# ---- the plan ---------------------------------------------------------------------------------

def _leaf(tree: Any, key: str) -> Tuple[bool, Any]:
    node = tree
    for part in key.split("."):
        if not isinstance(node, dict) or part not in node:
            return False, None
        node = node[part]
    return not isinstance(node, dict), node


def _all_leaves(tree: Any, prefix: str = "") -> List[str]:
    out: List[str] = []
    if isinstance(tree, dict):
        for k, v in tree.items():
            if isinstance(v, dict):
                out += _all_leaves(v, f"{prefix}{k}.")
            else:
                out.append(f"{prefix}{k}")
    return out


class SweepPlan:
    """The rows of a sweep, fixed before anything runs: grid points × samples, column layout and
    per-row overrides. Build it with :func:`sweep_plan` (or let :func:`sweep` do it).

    Row ``i`` belongs to grid point ``i // samples`` and sample ``i % samples`` (grid points in
    ``itertools.product`` order of the gridded keys, the last key fastest). Its random values come
    from ``numpy.random.SeedSequence(seed, spawn_key=(i, 0, crc32(key), component))``; its derived
    scenario seeds (``seed_keys``) from ``spawn_key=(i, 1, crc32(key))``.
    """

    def __init__(self, base: Any, parameters: Mapping[str, Any], n: Optional[int], seed: int,
                 seed_keys: Sequence[str] = (), metrics: Optional[Sequence[str]] = None,
                 base_label: Optional[str] = None, spec_lines: Optional[Mapping[Tuple[Any, ...], int]] = None,
                 spec_file: str = ""):
        problems: List[Problem] = []
        lines = dict(spec_lines or {})

        def fail() -> None:
            if problems:
                raise SweepSpecError(problems, spec_file, lines)

        if not isinstance(parameters, Mapping):
            problems.append(Problem(("parameters",), _show(parameters), "a mapping of scenario keys to grids or distributions"))
            fail()
        if n is not None and (not isinstance(n, numbers.Integral) or isinstance(n, bool) or n < 1):
            problems.append(Problem(("n",), _show(n), "an integer >= 1 (samples per grid point) or absent"))
        if not isinstance(seed, numbers.Integral) or isinstance(seed, bool) or seed < 0:
            problems.append(Problem(("seed",), _show(seed), "an integer >= 0"))
        if isinstance(seed_keys, str) or not isinstance(seed_keys, (list, tuple)):
            problems.append(Problem(("seed_keys",), _show(seed_keys), "a list of integer scenario keys, e.g. [environment.seed]"))
            seed_keys = []
        if metrics is not None and (isinstance(metrics, str) or not isinstance(metrics, (list, tuple))
                                    or not all(isinstance(m, str) for m in metrics)):
            problems.append(Problem(("metrics",), _show(metrics), "a list of metric names"))
            metrics = None
        params: List[_Param] = []
        for key, spec in parameters.items():
            p = _parse_param(key, spec, problems)
            if p is not None:
                params.append(p)
        fail()

        # The base scenario, validated here so that a bad base stops everything before any run.
        try:
            sc = load_scenario(base)
        except (ValueError, OSError, TypeError) as e:
            problems.append(Problem(("base",), _show(base_label if base_label is not None else
                                                     (base if isinstance(base, (str, os.PathLike)) else "<dict>")),
                                    f"the base scenario does not load: {e}"))
            fail()
        self.scenario = sc
        self.spec_file = spec_file
        self.base_label = base_label if base_label is not None else (
            os.fspath(base) if isinstance(base, (str, os.PathLike)) else sc.source)
        self.base_text: str = sc.text
        self.base_source: str = sc.source
        self.base_overrides: List[str] = list(sc.overrides)
        self.base_yaml: str = sc.resolved_yaml()
        self.metric_units: Dict[str, str] = {name: unit for name, unit in _swan.metric_names(sc)}

        resolved = _resolved_tree(self.base_yaml)
        if resolved is not None:
            leaves = None
            for p in params:
                ok, current = _leaf(resolved, p.key)
                if not ok:
                    leaves = leaves or _all_leaves(resolved)
                    problems.append(Problem(("parameters", p.key), "", _unknown_key(p.key, leaves)))
                    continue
                width = len(p.direction) if p.kind == "direction" else len(p.components) if p.kind == "vector" else None
                if width is not None and (not isinstance(current, list) or len(current) != width):
                    problems.append(Problem(("parameters", p.key), "", f"a {p.kind} spec gives {width} numbers, the "
                                            f"scenario value is {_show(current)}"))
        seen = set()
        for k, key in enumerate(seed_keys):
            if not isinstance(key, str) or not key:
                problems.append(Problem(("seed_keys", k), _show(key), "a scenario key"))
                continue
            if key in parameters:
                problems.append(Problem(("seed_keys", k), key, "is also a swept parameter; give it in one place only"))
            if key in seen:
                problems.append(Problem(("seed_keys", k), key, "given twice"))
            seen.add(key)
            if resolved is not None:
                ok, current = _leaf(resolved, key)
                if not ok:
                    problems.append(Problem(("seed_keys", k), key, _unknown_key(key, _all_leaves(resolved))))
                elif not (isinstance(current, int) and not isinstance(current, bool)):
                    problems.append(Problem(("seed_keys", k), key, f"not an integer key (its value is {_show(current)})"))
        if metrics is not None:
            for k, m in enumerate(metrics):
                if m not in self.metric_units:
                    problems.append(Problem(("metrics", k), m, "a metric of the base scenario: " + ", ".join(self.metric_units)))
        random = [p for p in params if p.kind == "random"
                  or (p.kind == "vector" and any(isinstance(c, _Draw) for c in p.components))
                  or (p.kind == "direction" and p.grid is None and isinstance(p.magnitude, _Draw))]
        gridded = [p for p in params if p.grid is not None]
        if random and n is None:
            problems.append(Problem(("n",), "", f"required: {random[0].key} is random (n = samples per grid point)"))
        if not gridded and n is None and not random:
            problems.append(Problem(("parameters",), "", "nothing to sweep: give a grid (list), a distribution, or n "
                                    "(repeats, with seed_keys for different noise)"))
        fail()

        self.params = params
        self.gridded = gridded
        self.n = n
        self.samples = int(n) if n is not None else 1
        self.seed = int(seed)
        self.seed_keys: List[str] = list(seed_keys)
        self.grid_points = int(np.prod([len(p.grid) for p in gridded])) if gridded else 1
        self.total = self.grid_points * self.samples
        self.metrics_of_interest: List[str] = list(metrics) if metrics else _default_metrics(resolved, self.metric_units)
        self.param_columns: List[str] = [c for p in params for c in p.columns]
        self.primary_columns: List[str] = [c for p in params for c in p.primary]
        self.metric_columns: List[str] = list(self.metric_units)
        self.columns: List[str] = (["row"] + self.param_columns + list(self.seed_keys) + ["status", "success"]
                                   + self.metric_columns + ["sim_time", "message", "failed_criteria", "wall_time"])
        kinds: Dict[str, str] = {"row": "int", "status": "str", "success": "bool", "sim_time": "float",
                                 "message": "str", "failed_criteria": "str", "wall_time": "float"}
        for p in params:
            kinds.update(zip(p.columns, p.value_kinds))
        kinds.update({k: "int" for k in self.seed_keys})
        kinds.update({m: "float" for m in self.metric_columns})
        self.kinds = kinds
        self.parameters = _plain(dict(parameters))

    # -- rows --

    def _grid_point(self, g: int) -> Dict[str, Any]:
        out: Dict[str, Any] = {}
        for p in reversed(self.gridded):
            g, k = divmod(g, len(p.grid))
            out[p.key] = p.grid[k]
        return out

    def row(self, i: int) -> Tuple[Dict[str, Any], List[str], Dict[str, Any]]:
        """(values by key, ``--set`` overrides, column values) of row ``i``."""
        if not 0 <= i < self.total:
            raise IndexError(f"row {i} not in 0..{self.total - 1}")
        point = self._grid_point(i // self.samples)
        values: Dict[str, Any] = {}
        cells: Dict[str, Any] = {"row": i}
        for p in self.params:
            def rng(comp: int, _p: _Param = p) -> np.random.Generator:
                ss = np.random.SeedSequence(self.seed, spawn_key=(i, _TAG_PARAM, _p.key_id, comp))
                return np.random.Generator(np.random.PCG64(ss))
            v, cv = p.value(point.get(p.key), rng)
            values[p.key] = v
            cells.update(zip(p.columns, cv))
        for key in self.seed_keys:
            ss = np.random.SeedSequence(self.seed, spawn_key=(i, _TAG_SEED, _key_id(key)))
            s = int(ss.generate_state(1, np.uint32)[0]) & _SEED_MAX
            values[key] = s
            cells[key] = s
        overrides = [f"{k}={format_value(v)}" for k, v in values.items()]
        return values, overrides, cells

    def overrides(self, i: int) -> List[str]:
        """``key=value`` overrides of row ``i``: ``swan run BASE --set ...`` runs that row alone."""
        return self.row(i)[1]

    def spec(self) -> Dict[str, Any]:
        """The content of sweep.json (what identifies the sweep, plus its column layout)."""
        return {
            "format": FORMAT,
            "swan_version": _version(),
            "spec_file": os.path.abspath(self.spec_file) if self.spec_file else None,
            "base": self.base_label,
            "base_source": self.base_source,
            "base_overrides": self.base_overrides,
            "base_text": self.base_text,
            "base_yaml": self.base_yaml,
            "parameters": self.parameters,
            "n": self.n,
            "seed": self.seed,
            "seed_keys": self.seed_keys,
            "metrics": self.metrics_of_interest,
            "metric_units": self.metric_units,
            "grid_points": self.grid_points,
            "rows": self.total,
            "columns": self.columns,
            "parameter_columns": [{"name": c, "key": p.key, "kind": p.kind, "primary": c in p.primary}
                                  for p in self.params for c in p.columns],
        }


# Entries of sweep.json that must agree for --resume (the others describe, they do not decide).
_MATCH_KEYS = ("format", "swan_version", "base_yaml", "parameters", "n", "seed", "seed_keys", "columns")


def _version() -> str:
    from . import __version__
    return __version__


def _resolved_tree(text: str) -> Optional[Dict[str, Any]]:
    try:
        import yaml  # Debian's python3-yaml; without it keys are checked by the loader, row by row
    except ImportError:  # pragma: no cover - depends on the machine
        return None
    try:
        tree = yaml.safe_load(text)
    except yaml.YAMLError:  # pragma: no cover - the C++ writer makes valid YAML
        return None
    return tree if isinstance(tree, dict) else None


def _unknown_key(key: str, leaves: List[str]) -> str:
    import difflib
    block = key.split(".")[0] + "."
    same_block = [k for k in leaves if k.startswith(block)]
    close = difflib.get_close_matches(key, same_block or leaves, n=3, cutoff=0.6)
    hint = "; did you mean " + " or ".join(f"'{c}'" for c in close) + "?" if close else ""
    return "not a key of the base scenario (scenario.resolved.yaml has every key)" + hint


def _default_metrics(resolved: Optional[Dict[str, Any]], units: Mapping[str, str]) -> List[str]:
    """The metrics the base scenario has criteria on; else the first few of its list."""
    crit = (resolved or {}).get("criteria") or {}
    picked = [k for k, v in crit.items() if _is_number(v) and v > 0 and k in units]
    return picked or list(units)[:3]


def sweep_plan(base_scenario: Any, parameters: Mapping[str, Any], n: Optional[int] = None, seed: int = 0, *,
               seed_keys: Sequence[str] = (), metrics: Optional[Sequence[str]] = None) -> SweepPlan:
    """The :class:`SweepPlan` of a sweep without running it (same arguments as :func:`sweep`)."""
    return SweepPlan(base_scenario, parameters, n, seed, seed_keys, metrics)


# ---- rows and CSV cells -----------------------------------------------------------------------

def _cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, (bool, np.bool_)):
        return "true" if v else "false"
    if isinstance(v, np.generic):
        v = v.item()
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        # Shortest text that reads back to the same double; a value a row does not have (an
        # invalid or failed run's metrics) is an empty cell, read back as nan: no output file
        # holds nan or inf (docs/reliability.md).
        return repr(v) if math.isfinite(v) else ""
    return str(v)


def _parse(s: str, kind: str) -> Any:
    if kind == "str":
        return s
    if kind == "float":
        return float(s) if s != "" else float("nan")
    if kind == "int":
        return int(s) if s != "" else None
    if kind == "bool":
        if s not in ("true", "false"):
            raise ValueError(f"expected true or false, got {s!r}")
        return s == "true"
    return s


def _one_line(text: str) -> str:
    return " | ".join(part.strip() for part in str(text).splitlines() if part.strip())


def _run_one(base: Tuple[str, str, List[str]], row: int, overrides: List[str]) -> Dict[str, Any]:
    """Loads and runs one row on a worker; never raises (a failure is a status)."""
    text, source, base_overrides = base
    t0 = time.perf_counter()
    out: Dict[str, Any] = {"row": row, "status": STATUS_ERROR, "success": False, "metrics": {},
                           "sim_time": float("nan"), "message": "", "failed_criteria": []}
    try:
        sc = _swan.load_scenario_text(text, source, list(base_overrides) + list(overrides))
    except ValueError as e:
        out.update(status=STATUS_INVALID, message=str(e))
    except Exception as e:  # noqa: BLE001 - a row records whatever went wrong
        out.update(message=f"{type(e).__name__}: {e}")
    else:
        try:
            r = _swan.run(sc, None, False)
            out.update(status=r["status"], success=bool(r["success"]), sim_time=float(r["sim_time"]),
                       message=r["message"], failed_criteria=list(r["failed_criteria"]),
                       metrics={name: float(value) for name, value, _ in r["metrics"]})
        except Exception as e:  # noqa: BLE001
            out.update(message=f"{type(e).__name__}: {e}")
    out["wall_time"] = time.perf_counter() - t0
    return out


def _run_batch(base: Tuple[str, str, List[str]], items: List[Tuple[int, List[str]]]) -> List[Dict[str, Any]]:
    """The Dask task: a few rows, one after the other."""
    return [_run_one(base, row, ov) for row, ov in items]


# ---- results ----------------------------------------------------------------------------------

class SweepResult:
    """Rows of a sweep, sorted by row index.

    Attributes:
        rows: list of dicts, one per run (keys = :attr:`columns`).
        columns: column names in CSV order: row, the parameter columns (a vector key ``k`` gives
            ``k[0]``, ``k[1]``, ...; a direction spec adds ``k[magnitude]``), the derived seeds,
            status, success, every metric, sim_time, message, failed_criteria, wall_time.
        spec: the content of sweep.json.
        stats: how it ran (workers, wall time, runs/s, rows resumed); the content of
            sweep_summary.json.
        out_dir: the output directory, or None.
    """

    def __init__(self, rows: List[Dict[str, Any]], columns: List[str], spec: Dict[str, Any],
                 stats: Optional[Dict[str, Any]] = None, out_dir: Optional[str] = None):
        self.rows = sorted(rows, key=lambda r: r["row"])
        self.columns = list(columns)
        self.spec = spec
        self.stats = dict(stats or {})
        self.out_dir = out_dir

    def __len__(self) -> int:
        return len(self.rows)

    def __repr__(self) -> str:
        return f"<swan.SweepResult {len(self.rows)} rows, success rate {self.success_rate():.3g}>"

    def column(self, name: str) -> np.ndarray:
        """One column as a numpy array (float64 for numbers, bool for success, object for text)."""
        if name not in self.columns:
            raise KeyError(f"no column {name!r}; columns: {', '.join(self.columns)}")
        vals = [r.get(name) for r in self.rows]
        kind = _kind_of_column(self.spec, name)
        if kind == "bool":
            return np.array(vals, dtype=bool)
        if kind in ("float", "int"):
            return np.array([np.nan if v is None else v for v in vals], dtype=np.float64 if kind == "float" else None)
        return np.array(vals, dtype=object)

    def success_rate(self) -> float:
        return float(np.mean([bool(r["success"]) for r in self.rows])) if self.rows else float("nan")

    def status_counts(self) -> Dict[str, int]:
        out: Dict[str, int] = {}
        for r in self.rows:
            out[r["status"]] = out.get(r["status"], 0) + 1
        return dict(sorted(out.items()))

    def percentiles(self, metric: str, q: Sequence[float] = (5, 50, 95)) -> Dict[str, float]:
        """Percentiles of a metric over the rows where it is finite (numpy's linear method)."""
        x = self.column(metric)
        x = x[np.isfinite(x)]
        out = {f"p{g:g}": float(np.percentile(x, g)) if x.size else float("nan") for g in q}
        out["max"] = float(x.max()) if x.size else float("nan")
        out["finite"] = int(x.size)
        return out

    def to_csv(self, path: Union[str, "os.PathLike[str]"]) -> str:
        """Writes the rows (sorted by row index) as CSV; returns the path."""
        path = os.fspath(path)
        with open(path, "w", encoding="utf-8", newline="") as f:
            f.write(_csv_text(self.columns, self.rows))
        return path

    def dataframe(self) -> Any:
        """The rows as a pandas DataFrame (pandas is optional)."""
        try:
            import pandas as pd  # type: ignore[import-not-found]
        except ImportError as e:  # pragma: no cover - depends on the machine
            raise ImportError("SweepResult.dataframe() needs pandas, which is not installed; "
                              "use SweepResult.column(name) instead") from e
        return pd.DataFrame({c: self.column(c) for c in self.columns})


def _kind_of_column(spec: Mapping[str, Any], name: str) -> str:
    kinds = spec.get("column_kinds") or {}
    return kinds.get(name, "str")


def _csv_text(columns: Sequence[str], rows: Iterable[Mapping[str, Any]], header: bool = True) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    if header:
        w.writerow(columns)
    for r in rows:
        w.writerow([_cell(r.get(c)) for c in columns])
    return buf.getvalue()


def _make_row(plan: SweepPlan, cells: Dict[str, Any], res: Dict[str, Any]) -> Dict[str, Any]:
    """The CSV-shaped row of a result (the same values a re-read of rows.csv gives)."""
    row = dict(cells)
    row["status"] = res["status"]
    row["success"] = bool(res["success"])
    metrics = res.get("metrics") or {}
    for m in plan.metric_columns:
        row[m] = metrics.get(m, float("nan"))
    row["sim_time"] = res["sim_time"]
    message = _one_line(res.get("message", ""))
    extra = [m for m in metrics if m not in plan.metric_units]
    if extra:  # a metric the base scenario does not have (the row changed the mission type)
        message = (message + " | " if message else "") + "metrics not in the columns: " + ", ".join(extra)
    row["message"] = message
    row["failed_criteria"] = "; ".join(res.get("failed_criteria") or [])
    row["wall_time"] = float(res["wall_time"])
    return _normalise(row, plan.columns, plan.kinds)


def _normalise(row: Mapping[str, Any], columns: Sequence[str], kinds: Mapping[str, str]) -> Dict[str, Any]:
    return {c: _parse(_cell(row.get(c)), kinds.get(c, "str")) for c in columns}


# ---- output directory -------------------------------------------------------------------------

ROWS_CSV = "rows.csv"
SWEEP_JSON = "sweep.json"
SUMMARY_JSON = "sweep_summary.json"
ROWS_PARQUET = "rows.parquet"


def _write_atomic(path: str, text: str) -> None:
    tmp = path + ".tmp"
    try:
        with open(tmp, "w", encoding="utf-8", newline="") as f:
            f.write(text)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    except BaseException:  # an error or a stop signal: no half-written sibling stays behind
        try:
            os.remove(tmp)
        except OSError:
            pass
        raise


def _json_round(x: Any) -> Any:
    return json.loads(json.dumps(x, allow_nan=True))


def _check_resume(out: str, spec: Dict[str, Any]) -> None:
    path = os.path.join(out, SWEEP_JSON)
    try:
        with open(path, "r", encoding="utf-8") as f:
            old = json.load(f)
    except (OSError, ValueError) as e:
        raise SweepDirError(f"{path}: cannot be read ({e}); it is not a sweep this version can resume") from e
    new = _json_round(spec)
    diffs = []
    for k in _MATCH_KEYS:
        if old.get(k) != new.get(k):
            if k in ("base_yaml",):
                diffs.append(f"{k}: the base scenario differs (resolved YAML)")
            else:
                diffs.append(f"{k}: {_show(old.get(k))} in the directory, {_show(new.get(k))} now")
    if diffs:
        raise SweepDirError(f"{path}: the directory holds a different sweep; not resuming:\n  " + "\n  ".join(diffs)
                            + "\nChoose another --out directory, or repeat the sweep as it was specified.")


def _read_done(out: str, plan: SweepPlan) -> List[Dict[str, Any]]:
    """Rows already in DIR/rows.csv, sorted (a last line cut off by a kill is left out)."""
    path = os.path.join(out, ROWS_CSV)
    if not os.path.exists(path):
        return []
    with open(path, "r", encoding="utf-8", newline="") as f:
        text = f.read()
    if not text:
        return []
    complete = text if text.endswith("\n") else text[: text.rfind("\n") + 1]
    records = list(csv.reader(io.StringIO(complete)))
    if not records or records[0] != plan.columns:
        raise SweepDirError(f"{path}: its header is not the sweep's columns; not resuming")
    rows: Dict[int, Dict[str, Any]] = {}
    for k, rec in enumerate(records[1:], start=2):
        if len(rec) != len(plan.columns):
            if k == len(records):  # a record cut short by a kill: run it again
                break
            raise SweepDirError(f"{path}:{k}: {len(rec)} fields, the header has {len(plan.columns)}; not resuming")
        try:
            row = {c: _parse(v, plan.kinds.get(c, "str")) for c, v in zip(plan.columns, rec)}
        except ValueError as e:
            raise SweepDirError(f"{path}:{k}: {e}; not resuming") from e
        i = row["row"]
        if not isinstance(i, int) or not 0 <= i < plan.total:
            raise SweepDirError(f"{path}:{k}: row {rec[0]!r} is not in 0..{plan.total - 1}; not resuming")
        rows.setdefault(i, row)
    return [rows[i] for i in sorted(rows)]


class _RowWriter:
    """Appends rows to DIR/rows.csv as they finish (one header, flushed after every row)."""

    def __init__(self, path: str, columns: Sequence[str]):
        new = not os.path.exists(path) or os.path.getsize(path) == 0
        self._f = open(path, "a", encoding="utf-8", newline="")
        self._columns = list(columns)
        if new:
            self._f.write(_csv_text(self._columns, [], header=True))
            self._f.flush()

    def write(self, row: Mapping[str, Any]) -> None:
        self._f.write(_csv_text(self._columns, [row], header=False))
        self._f.flush()

    def close(self) -> None:
        self._f.close()


# ---- progress ---------------------------------------------------------------------------------

class _Progress:
    """Rows done of a sweep: ``callback(done, total)`` after each row, or tqdm's bar on stderr
    when no callback is given and stderr is a terminal (Debian: python3-tqdm; without it, no bar)."""

    def __init__(self, total: int, done: int, failed: int, callback: Any):
        self.total, self.done, self.failed = total, done, failed
        self.callback = callback if callable(callback) else None
        self.bar = None
        if callback is None and sys.stderr.isatty():
            try:
                from tqdm import tqdm
            except ImportError:  # pragma: no cover - depends on the machine
                tqdm = None
            if tqdm is not None:
                self.bar = tqdm(total=total, initial=done, unit="run", file=sys.stderr, dynamic_ncols=True,
                                desc="swan sweep", postfix={"failed": failed})
        if self.callback is not None:
            self.callback(self.done, self.total)

    def add(self, success: bool) -> None:
        self.done += 1
        self.failed += 0 if success else 1
        if self.callback is not None:
            self.callback(self.done, self.total)
        if self.bar is not None:
            if not success:
                self.bar.set_postfix(failed=self.failed, refresh=False)
            self.bar.update(1)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


# ---- execution --------------------------------------------------------------------------------

def _get_client(client: Any, workers: Optional[int]) -> Tuple[Any, Callable[[], None], str]:
    """(client, close function, description) for ``client``: None → a LocalCluster of its own."""
    try:
        from distributed import Client, LocalCluster
    except ImportError as e:  # pragma: no cover - depends on the machine
        raise RuntimeError("swan.sweep needs dask.distributed (Debian: python3-distributed); "
                           "client='serial' runs without it") from e
    if client is None:
        import logging
        n = workers if workers is not None else (os.cpu_count() or 1)
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=logging.ERROR)
        c = Client(cluster)

        def close() -> None:
            c.close()
            cluster.close()
        return c, close, f"LocalCluster({n} workers)"
    if workers is not None:
        raise ValueError("workers= applies only to the LocalCluster sweep() creates (client=None)")
    if isinstance(client, str):
        c = Client(client, timeout="30s")
        return c, c.close, client
    if isinstance(client, Client):
        return client, lambda: None, str(getattr(client, "scheduler", "client"))
    raise TypeError(f"client: expected None, 'serial', a scheduler address or a distributed.Client, "
                    f"got {type(client).__name__}")


def _n_workers(client: Any) -> int:
    try:
        return len(client.scheduler_info().get("workers", {}))
    except Exception:  # noqa: BLE001
        return 0


class SweepWorkerError(RuntimeError):
    """A Dask worker cannot run the rows: it does not import swan, or imports another version.
    Raised by the preflight before anything is written; ``swan sweep`` exits 2."""


def preflight(client: Any) -> Dict[str, str]:
    """Checks that every worker of ``client`` imports swan at this process's version.

    Returns worker address → the swan package path it imports; raises :class:`SweepWorkerError`
    naming each worker that fails and why."""
    def probe() -> Dict[str, str]:
        # Nested, so cloudpickle sends it by value: a worker without swan can still run it.
        try:
            import swan as swan_on_worker
            return {"version": str(swan_on_worker.__version__), "path": str(swan_on_worker.__file__)}
        except Exception as e:  # noqa: BLE001 - whatever stops the import is the answer
            return {"error": f"{type(e).__name__}: {e}"}

    answers = client.run(probe)
    ours = _version()
    bad = []
    for worker, a in sorted(answers.items()):
        if "error" in a:
            bad.append(f"{worker}: cannot import swan ({a['error']})")
        elif a["version"] != ours:
            bad.append(f"{worker}: imports swan {a['version']} from {a['path']}, this process runs {ours}")
    if bad:
        raise SweepWorkerError("the Dask workers cannot run this sweep (set PYTHONPATH for them to this swan):\n  "
                               + "\n  ".join(bad))
    return {w: a["path"] for w, a in answers.items()}


class _Executor:
    """Where rows run: this process (``"serial"``) or a Dask cluster (connected, and its workers
    checked by :func:`preflight`, before any file is written, so a scheduler that cannot be
    reached or a worker without swan leaves nothing behind)."""

    def __init__(self, client: Any, workers: Optional[int], worker_timeout: float):
        self.serial = isinstance(client, str) and client == SERIAL
        self.client = None
        self._close: Callable[[], None] = lambda: None
        self.what = SERIAL
        self.worker_timeout = worker_timeout
        if not self.serial:
            self.client, self._close, self.what = _get_client(client, workers)
            try:
                self.client.wait_for_workers(1, timeout=worker_timeout)
                preflight(self.client)
            except BaseException:
                self._close()
                raise

    def close(self) -> None:
        self._close()

    def run(self, plan: SweepPlan, todo: List[int], batch_size: int,
            on_result: Callable[[Dict[str, Any]], None]) -> int:
        """Runs the rows ``todo``; ``on_result`` gets each result as it arrives. Returns the
        number of workers that were there at the start."""
        base = (plan.base_text, plan.base_source, plan.base_overrides)
        items = [(i, plan.overrides(i)) for i in todo]
        batches = [items[k:k + batch_size] for k in range(0, len(items), batch_size)]
        if self.serial:
            for b in batches:
                for r in _run_batch(base, b):
                    on_result(r)
            return 1
        from distributed import as_completed
        c = self.client
        nw = _n_workers(c)
        futures: Dict[Any, List[Tuple[int, List[str]]]] = {}
        try:
            token = f"{os.getpid()}-{time.time_ns()}"
            for b in batches:
                f = c.submit(_run_batch, base, b, key=f"swan-sweep-{token}-{b[0][0]}", pure=False)
                futures[f] = b
            for f in as_completed(list(futures)):
                b = futures.pop(f)
                try:
                    results = f.result()
                except Exception as e:  # noqa: BLE001 - the worker died or the task was lost: still rows
                    results = [{"row": i, "status": STATUS_ERROR, "success": False, "metrics": {},
                                "sim_time": float("nan"), "failed_criteria": [], "wall_time": float("nan"),
                                "message": f"task failed on the cluster: {type(e).__name__}: {e}"} for i, _ in b]
                f.release()
                for r in results:
                    on_result(r)
        finally:
            for f in futures:  # interrupted: do not leave work queued on a shared cluster
                f.cancel()
        return nw


def sweep(base_scenario: Any, parameters: Mapping[str, Any], n: Optional[int] = None, seed: int = 0,
          client: Any = None, out: Optional[Union[str, "os.PathLike[str]"]] = None, resume: bool = False,
          progress: Any = None, *, seed_keys: Sequence[str] = (), metrics: Optional[Sequence[str]] = None,
          workers: Optional[int] = None, batch_size: int = 1, overwrite: bool = False,
          worker_timeout: float = 120.0) -> SweepResult:
    """Runs a grid and/or Monte Carlo sweep of a scenario; returns a :class:`SweepResult`.

    Args:
        base_scenario: anything :func:`swan.load_scenario` accepts (path, ``"preset:NAME"``, dict,
            Scenario).
        parameters: dotted ``--set`` key → spec. A list is a grid (cartesian product over the
            gridded keys); ``{"uniform": [lo, hi]}``, ``{"normal": [mean, sd]}``,
            ``{"lognormal": [mu, sigma]}`` (exp of a normal), ``{"choice": [v, ...]}`` draw one
            value per row; ``{"vector": [c0, c1, c2]}`` builds a vector whose components are
            numbers or draws; ``{"direction": [x, y, z], "magnitude": m}`` is ``m`` times the unit
            vector (``m`` a number, a grid list or a draw); a plain number or string is a fixed
            override of every row.
        n: samples per grid point (required when anything is random); None: one row per grid point.
        seed: the only source of randomness: row ``i`` draws from SeedSequence(seed, (i, ...)).
        client: None → a LocalCluster of ``workers`` processes (default: the CPU count), one thread
            each, closed at the end; ``"serial"`` → this process, no Dask; a scheduler address
            (``"tcp://host:port"``) or a ``distributed.Client`` → that cluster (its workers must
            import swan: set PYTHONPATH for them).
        out: directory for rows.csv (appended as rows finish), sweep.json (written first),
            sweep_summary.json and, when pyarrow imports, rows.parquet (at the end).
        resume: with ``out`` holding the same sweep (sweep.json matches), rows already in rows.csv
            are kept and not run again; a different sweep raises :class:`SweepDirError`. An ``out``
            without a sweep starts one.
        progress: ``callable(done, total)``; None → a bar on stderr when it is a terminal; False → quiet.
        seed_keys: integer scenario keys (e.g. ``("environment.seed",)``) that get a seed derived
            from the row, so noise and current variation differ between rows. Not set unless asked.
        metrics: metrics of interest (plots, summaries); default: those the base has criteria on.
        workers: LocalCluster size (only with client=None).
        batch_size: rows per Dask task.
        overwrite: replace the sweep files in ``out`` (without it an existing sweep there is an error).
        worker_timeout: seconds to wait for a first worker on the cluster.

    Raises :class:`SweepSpecError` (a ValueError) for a bad spec or base scenario and
    :class:`SweepDirError` for an ``out`` it will not write into, before anything runs or is written.
    """
    plan = SweepPlan(base_scenario, parameters, n, seed, seed_keys, metrics)
    return run_plan(plan, client=client, out=out, resume=resume, progress=progress, workers=workers,
                    batch_size=batch_size, overwrite=overwrite, worker_timeout=worker_timeout)


def run_plan(plan: SweepPlan, *, client: Any = None, out: Optional[Union[str, "os.PathLike[str]"]] = None,
             resume: bool = False, progress: Any = None, workers: Optional[int] = None, batch_size: int = 1,
             overwrite: bool = False, worker_timeout: float = 120.0) -> SweepResult:
    """Runs a :class:`SweepPlan` (the keyword arguments are those of :func:`sweep`)."""
    if isinstance(batch_size, bool) or not isinstance(batch_size, int) or batch_size < 1:
        raise ValueError(f"batch_size = {batch_size!r}: an integer >= 1")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers = {workers!r}: an integer >= 1")
    if workers is not None and client is not None:
        raise ValueError(f"workers = {workers}: applies only to the LocalCluster sweep() creates (client=None), "
                         f"not to client={client!r}")
    if isinstance(client, str) and client != SERIAL and "://" not in client:
        raise ValueError(f"client = {client!r}: 'serial' or a scheduler address such as tcp://127.0.0.1:8786")
    spec = plan.spec()
    spec["column_kinds"] = {c: plan.kinds[c] for c in plan.columns}

    out_dir = os.fspath(out) if out is not None else None
    continuing = False
    if out_dir is not None:
        if os.path.exists(out_dir) and not os.path.isdir(out_dir):
            raise SweepDirError(f"{out_dir}: exists and is not a directory")
        has_sweep = any(os.path.exists(os.path.join(out_dir, f)) for f in (SWEEP_JSON, ROWS_CSV))
        if has_sweep and resume:
            _check_resume(out_dir, spec)
            continuing = True
        elif has_sweep and not overwrite:
            raise SweepDirError(f"{out_dir}: already holds a sweep (sweep.json/rows.csv); resume it with resume=True "
                                f"(--resume), replace it with overwrite=True (--overwrite), or choose another directory")

    done: List[Dict[str, Any]] = _read_done(out_dir, plan) if continuing and out_dir is not None else []
    have = {r["row"] for r in done}
    todo = [i for i in range(plan.total) if i not in have]

    started = datetime.datetime.now().isoformat(timespec="seconds")
    load_start = _loadavg()
    # Connect first: a scheduler that cannot be reached leaves the directory as it was.
    executor = _Executor(client if todo else SERIAL, workers if todo else None, worker_timeout)
    if not todo:
        executor.what = "nothing (every row was already in rows.csv)"
    writer: Optional[_RowWriter] = None
    closers: List[Callable[[], None]] = []
    try:
        if out_dir is not None:
            os.makedirs(out_dir, exist_ok=True)
            stale = [SUMMARY_JSON, ROWS_PARQUET] + ([] if continuing else [ROWS_CSV] + _plot_files(out_dir))
            for name in stale:
                if os.path.exists(os.path.join(out_dir, name)):
                    os.remove(os.path.join(out_dir, name))
            if continuing:  # the kept rows only (drops a line cut short by a kill), then append
                _write_atomic(os.path.join(out_dir, ROWS_CSV), _csv_text(plan.columns, done))
            # A key with no value (no n for a grid, no spec file) is left out, never null; resuming
            # reads a missing key as None, so the comparison with the spec is unchanged.
            written = {k: v for k, v in spec.items() if v is not None}
            _write_atomic(os.path.join(out_dir, SWEEP_JSON), json.dumps(written, indent=2, allow_nan=True) + "\n")
            writer = _RowWriter(os.path.join(out_dir, ROWS_CSV), plan.columns)

        rows: List[Dict[str, Any]] = list(done)
        bar = _Progress(plan.total, len(done), sum(1 for r in done if not r["success"]),
                        progress if progress is not False else (lambda d, t: None))
        closers.append(bar.close)

        def on_result(res: Dict[str, Any]) -> None:
            row = _make_row(plan, plan.row(res["row"])[2], res)
            rows.append(row)
            if writer is not None:
                writer.write(row)
            bar.add(bool(row["success"]))

        t0 = time.perf_counter()
        n_workers = executor.run(plan, todo, batch_size, on_result)
        elapsed = time.perf_counter() - t0
    finally:
        for close in closers:
            close()
        if writer is not None:
            writer.close()
        executor.close()

    fresh = [r for r in rows if r["row"] not in have]
    stats: Dict[str, Any] = {
        "rows": plan.total,
        "ran": len(fresh),
        "resumed": len(done),
        "executor": executor.what,
        "workers": n_workers,
        "batch_size": batch_size,
        "started": started,
        "finished": datetime.datetime.now().isoformat(timespec="seconds"),
        "wall_time_s": elapsed,
        "runs_per_s": len(fresh) / elapsed if elapsed > 0 and fresh else float("nan"),
        "run_time_sum_s": float(np.nansum([r["wall_time"] for r in fresh])) if fresh else 0.0,
        "load_average_start": load_start,
        "load_average_end": _loadavg(),
    }
    result = SweepResult(rows, plan.columns, spec, stats, out_dir)
    stats["success_rate"] = result.success_rate()
    stats["status_counts"] = result.status_counts()
    stats["metrics"] = {m: result.percentiles(m) for m in plan.metrics_of_interest}
    result.stats = stats
    if out_dir is not None:
        _write_atomic(os.path.join(out_dir, ROWS_CSV), _csv_text(plan.columns, result.rows))
        _write_atomic(os.path.join(out_dir, SUMMARY_JSON), json.dumps(_json_safe(stats), indent=2) + "\n")
        _write_parquet(out_dir, result)
    return result


def _plot_files(out_dir: str) -> List[str]:
    """PNG files swan.sweep_plot wrote into a sweep directory (removed when it is overwritten)."""
    try:
        names = os.listdir(out_dir)
    except OSError:
        return []
    return [n for n in names if n.endswith(".png") and (n.startswith(("hist_", "scatter_")) or n == "success_rate.png")]


def _loadavg() -> Optional[List[float]]:
    try:
        return [round(x, 2) for x in os.getloadavg()]
    except OSError:  # pragma: no cover
        return None


def _json_safe(x: Any) -> Any:
    if isinstance(x, float) and not math.isfinite(x):
        return None
    if isinstance(x, dict):  # a statistic without a value (no fresh run to time) is left out, never null
        return {k: _json_safe(v) for k, v in x.items() if not (isinstance(v, float) and not math.isfinite(v))}
    if isinstance(x, (list, tuple)):
        return [_json_safe(v) for v in x]
    return x


def _write_parquet(out_dir: str, result: SweepResult) -> Optional[str]:
    """DIR/rows.parquet when pyarrow imports (it is optional); None otherwise."""
    try:
        import pyarrow as pa  # type: ignore[import-not-found]
        import pyarrow.parquet as pq  # type: ignore[import-not-found]
    except ImportError:
        return None
    table = pa.table({c: list(result.column(c)) for c in result.columns})
    path = os.path.join(out_dir, ROWS_PARQUET)
    pq.write_table(table, path)
    return path


def read_sweep(out_dir: Union[str, "os.PathLike[str]"]) -> SweepResult:
    """Reads a sweep directory (sweep.json, rows.csv, sweep_summary.json if present)."""
    out_dir = os.fspath(out_dir)
    with open(os.path.join(out_dir, SWEEP_JSON), "r", encoding="utf-8") as f:
        spec = json.load(f)
    columns = spec.get("columns") or []
    kinds = spec.get("column_kinds") or {}
    rows: List[Dict[str, Any]] = []
    path = os.path.join(out_dir, ROWS_CSV)
    if os.path.exists(path):
        with open(path, "r", encoding="utf-8", newline="") as f:
            records = list(csv.reader(f))
        if records and records[0] != columns:
            raise ValueError(f"{path}: its header is not the columns of sweep.json")
        for k, rec in enumerate(records[1:], start=2):
            if len(rec) != len(columns):
                continue  # a line cut short while the sweep was running
            rows.append({c: _parse(v, kinds.get(c, "str")) for c, v in zip(columns, rec)})
    stats: Dict[str, Any] = {}
    sp = os.path.join(out_dir, SUMMARY_JSON)
    if os.path.exists(sp):
        with open(sp, "r", encoding="utf-8") as f:
            stats = json.load(f)
    return SweepResult(rows, columns, spec, stats, out_dir)


# ---- spec files -------------------------------------------------------------------------------

@dataclass
class SweepSpec:
    """A sweep spec file, validated: what :func:`sweep` needs, plus where it came from."""

    path: str
    base: str
    parameters: Dict[str, Any]
    n: Optional[int]
    seed: int
    seed_keys: List[str]
    metrics: Optional[List[str]]
    description: str
    lines: Dict[Tuple[Any, ...], int]

    def plan(self, n: Optional[int] = None, seed: Optional[int] = None) -> SweepPlan:
        """The plan, with ``n``/``seed`` replaced when given (the CLI's --n and --seed)."""
        return SweepPlan(self.base_source(), self.parameters, self.n if n is None else n,
                         self.seed if seed is None else seed, self.seed_keys, self.metrics,
                         base_label=self.base, spec_lines=self.lines, spec_file=self.path)

    def base_source(self) -> str:
        """The base scenario: preset:NAME as is, a path taken relative to the spec file."""
        if self.base.startswith("preset:") or os.path.isabs(self.base):
            return self.base
        return os.path.normpath(os.path.join(os.path.dirname(self.path), self.base))


def _node_lines(node: Any, path: Tuple[Any, ...], lines: Dict[Tuple[Any, ...], int], problems: List[Problem]) -> None:
    import yaml
    if isinstance(node, yaml.MappingNode):
        seen = set()
        for k, v in node.value:
            key = k.value if isinstance(k, yaml.ScalarNode) else str(k.value)
            p = path + (key,)
            if key in seen:
                problems.append(Problem(p, "", "given twice"))
                lines.setdefault(p, k.start_mark.line + 1)
            seen.add(key)
            lines.setdefault(p, k.start_mark.line + 1)
            _node_lines(v, p, lines, problems)
    elif isinstance(node, yaml.SequenceNode):
        for i, v in enumerate(node.value):
            lines.setdefault(path + (i,), v.start_mark.line + 1)
            _node_lines(v, path + (i,), lines, problems)


def load_sweep_spec(path: Union[str, "os.PathLike[str]"]) -> SweepSpec:
    """Reads and validates a sweep spec file (YAML); raises :class:`SweepSpecError` naming the file
    and line of every problem, OSError when it cannot be read. The scenario keys, distributions
    and base scenario are checked too (by building the plan)."""
    import yaml  # Debian's python3-yaml
    path = os.fspath(path)
    with open(path, "r", encoding="utf-8") as f:
        text = f.read()
    problems: List[Problem] = []
    lines: Dict[Tuple[Any, ...], int] = {}
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        if mark is not None:
            lines[("yaml",)] = mark.line + 1
        raise SweepSpecError([Problem(("yaml",), "", f"not valid YAML: {getattr(e, 'problem', e)}")], path, lines) from e
    if node is not None:
        _node_lines(node, (), lines, problems)
    if not isinstance(data, dict):
        raise SweepSpecError([Problem((), _show(data), "a mapping with keys " + ", ".join(SPEC_KEYS))], path, lines)
    for k in data:
        if k not in SPEC_KEYS:
            problems.append(Problem((k,), "", "unknown key; allowed: " + ", ".join(SPEC_KEYS)))
    base = data.get("base")
    if not isinstance(base, str) or not base:
        problems.append(Problem(("base",), _show(base) if "base" in data else "",
                                "required: a scenario file (relative to this spec file) or preset:NAME"))
    params = data.get("parameters")
    if not isinstance(params, dict):
        problems.append(Problem(("parameters",), _show(params) if "parameters" in data else "",
                                "required: a mapping of scenario keys to grids or distributions"))
    n = data.get("n")
    if "n" in data and (not isinstance(n, int) or isinstance(n, bool) or n < 1):
        problems.append(Problem(("n",), _show(n), "an integer >= 1"))
    seed = data.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        problems.append(Problem(("seed",), _show(seed), "an integer >= 0"))
    seed_keys = data.get("seed_keys", [])
    if not isinstance(seed_keys, list) or not all(isinstance(s, str) for s in seed_keys):
        problems.append(Problem(("seed_keys",), _show(seed_keys), "a list of integer scenario keys"))
    metrics = data.get("metrics")
    if "metrics" in data and (not isinstance(metrics, list) or not metrics or not all(isinstance(m, str) for m in metrics)):
        problems.append(Problem(("metrics",), _show(metrics), "a non-empty list of metric names"))
    desc = data.get("description", "")
    if not isinstance(desc, str):
        problems.append(Problem(("description",), _show(desc), "text"))
    if problems and isinstance(params, dict):  # report the parameters' own problems as well
        for key, value in params.items():
            _parse_param(key, value, problems)
    if problems:
        raise SweepSpecError(problems, path, lines)
    spec = SweepSpec(path=path, base=base, parameters=params, n=n, seed=seed, seed_keys=list(seed_keys),
                     metrics=list(metrics) if metrics is not None else None, description=desc, lines=lines)
    spec.plan()  # every remaining check (keys, distributions, base) with this file's lines
    return spec


# ---- command line -----------------------------------------------------------------------------

def _print_summary(res: SweepResult, plan: SweepPlan) -> None:
    s = res.stats
    print(f"rows: {len(res)} ({s.get('ran', 0)} run now, {s.get('resumed', 0)} kept from before)")
    print("status: " + ", ".join(f"{k} {v}" for k, v in res.status_counts().items()))
    print(f"success rate: {res.success_rate():.4g}")
    for m in plan.metrics_of_interest:
        p = res.percentiles(m)
        unit = plan.metric_units.get(m, "")
        print(f"  {m:<26} p5 {p['p5']:.4g}  p50 {p['p50']:.4g}  p95 {p['p95']:.4g}  max {p['max']:.4g} {unit}"
              f"  ({p['finite']} finite)")
    print(f"wall time {s.get('wall_time_s', float('nan')):.3f} s on {s.get('executor')} "
          f"({s.get('workers')} workers): {s.get('runs_per_s', float('nan')):.3g} runs/s")
    if res.out_dir:
        print(f"outputs in {res.out_dir} (rows.csv, sweep.json, sweep_summary.json)")


def _default_out(spec_path: str) -> str:
    stem = os.path.basename(spec_path)
    for suffix in (".yaml", ".yml", ".sweep"):
        if stem.endswith(suffix):
            stem = stem[: -len(suffix)]
    return stem + "-sweep"


class SweepInterrupted(KeyboardInterrupt):
    """SIGINT or SIGTERM arrived during ``swan sweep`` (``signum``): raised where the main thread
    is, so the cluster is shut down and rows.csv is closed on whole rows on the way out."""

    def __init__(self, signum: int):
        super().__init__(f"signal {signum}")
        self.signum = signum


def _catch_stop_signals() -> Dict[int, Any]:
    """SIGINT and SIGTERM raise :class:`SweepInterrupted` once; a second signal takes its default
    action (kills at once), as for ``swan run``. Returns the handlers it replaced."""
    previous = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}

    def on_stop(signum: int, _frame: Any) -> None:
        for s in previous:
            signal.signal(s, signal.SIG_DFL)
        raise SweepInterrupted(signum)

    for s in previous:
        signal.signal(s, on_stop)
    return previous


def main(argv: Optional[Iterable[str]] = None) -> int:
    ap = argparse.ArgumentParser(prog="python3 -m swan.sweep",
                                 description="Run a sweep spec (YAML) on Dask; rows go to DIR/rows.csv (docs/sweeps.md).")
    ap.add_argument("spec", help="sweep spec file (YAML: base, parameters, n, seed, seed_keys, metrics)")
    ap.add_argument("--out", help="output directory (default: SPEC name without .sweep.yaml, plus -sweep)")
    ap.add_argument("--scheduler", help="Dask scheduler address tcp://HOST:PORT (default: a local cluster)")
    ap.add_argument("--workers", type=int, help="local cluster size (default: the CPU count)")
    ap.add_argument("--serial", action="store_true", help="run in this process, no Dask")
    ap.add_argument("--resume", action="store_true", help="continue the sweep in --out, skipping finished rows")
    ap.add_argument("--overwrite", action="store_true", help="replace a sweep already in --out")
    ap.add_argument("--n", type=int, help="samples per grid point (replaces the spec's n)")
    ap.add_argument("--seed", type=int, help="random seed (replaces the spec's seed)")
    ap.add_argument("--batch-size", type=int, default=1, help="rows per Dask task (default 1)")
    args = ap.parse_args(list(argv) if argv is not None else None)

    def bad(msg: str) -> int:
        print(msg, file=sys.stderr)
        print("swan sweep: nothing was run or written", file=sys.stderr)
        return 2

    chosen = [x for x in (args.scheduler is not None, args.serial) if x]
    if len(chosen) > 1:
        return bad("swan sweep: --scheduler and --serial exclude each other")
    if args.workers is not None and (args.scheduler is not None or args.serial):
        return bad("swan sweep: --workers sets the size of the local cluster; it does not apply with "
                   + ("--scheduler" if args.scheduler is not None else "--serial"))
    if args.workers is not None and args.workers < 1:
        return bad(f"swan sweep: --workers {args.workers}: an integer >= 1")
    if args.n is not None and args.n < 1:
        return bad(f"swan sweep: --n {args.n}: an integer >= 1")
    if args.seed is not None and args.seed < 0:
        return bad(f"swan sweep: --seed {args.seed}: an integer >= 0")
    if args.batch_size < 1:
        return bad(f"swan sweep: --batch-size {args.batch_size}: an integer >= 1")
    try:
        spec = load_sweep_spec(args.spec)
        plan = spec.plan(n=args.n, seed=args.seed)
    except SweepSpecError as e:
        return bad(str(e))
    except ImportError as e:  # pragma: no cover - yaml missing
        return bad(f"swan sweep: reading spec files needs Python's yaml module (Debian: python3-yaml): {e}")
    except OSError as e:
        return bad(f"swan sweep: {args.spec}: {e.strerror or e}")
    out = args.out or _default_out(args.spec)
    client: Any = SERIAL if args.serial else args.scheduler
    previous = _catch_stop_signals()
    try:
        res = run_plan(plan, client=client, out=out, resume=args.resume, workers=args.workers,
                       batch_size=args.batch_size, overwrite=args.overwrite)
    except (SweepDirError, SweepWorkerError) as e:
        return bad(f"swan sweep: {e}")
    except KeyboardInterrupt as e:  # SIGINT or SIGTERM: run_plan has closed the rows and the cluster
        signum = getattr(e, "signum", signal.SIGINT)
        where = (f"finished rows are in {out}/rows.csv; continue with --resume"
                 if os.path.exists(os.path.join(out, ROWS_CSV)) else "nothing was written")
        print(f"\nswan sweep: interrupted by signal {signum}; {where}", file=sys.stderr)
        return 128 + signum
    except Exception as e:  # noqa: BLE001 - the cluster failed (unreachable scheduler, no workers, ...)
        print(f"swan sweep: {type(e).__name__}: {e}", file=sys.stderr)
        if os.path.exists(os.path.join(out, ROWS_CSV)):
            print(f"swan sweep: finished rows are in {out}/rows.csv; continue with --resume", file=sys.stderr)
        return 1
    finally:
        for s, h in previous.items():
            signal.signal(s, h)
    _print_summary(res, plan)
    return 0


if __name__ == "__main__":
    # `python3 -m swan.sweep`: run the copy the package imported (swan/__init__.py), so that the
    # functions sent to Dask workers are swan.sweep.*, importable there, not __main__.*.
    import importlib
    sys.exit(importlib.import_module("swan.sweep").main())
