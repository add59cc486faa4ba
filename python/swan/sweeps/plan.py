"""The plan of a sweep: its rows (grid points × samples), their sampled values and ``--set``
overrides, and the column layout, all fixed before anything runs (docs/sweeps.md)."""
from __future__ import annotations

import numbers
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from .. import _swan
from ..core import _plain, format_value, load_scenario
from .spec import (Problem, SweepSpecError, _Draw, _key_id, _Param, _parse_param, _is_number, _show)

FORMAT = "swan-sweep/1"
"""The ``format`` entry of sweep.json."""

# Spawn-key tags: parameter draws and derived scenario seeds use disjoint streams.
_TAG_PARAM = 0
_TAG_SEED = 1
_SEED_MAX = 2147483647  # environment.seed and the like: integer in [0, 2^31 - 1]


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
        seed_keys, metrics = _check_arguments(n, seed, seed_keys, metrics, problems)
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
        _check_keys(resolved, params, parameters, seed_keys, problems)
        if metrics is not None:
            for k, m in enumerate(metrics):
                if m not in self.metric_units:
                    problems.append(Problem(("metrics", k), m, "a metric of the base scenario: " + ", ".join(self.metric_units)))
        gridded = _check_rows(params, n, problems)
        fail()
        self._lay_out(params, gridded, n, seed, seed_keys)
        self.metrics_of_interest: List[str] = list(metrics) if metrics else _default_metrics(resolved, self.metric_units)
        self.parameters = _plain(dict(parameters))

    def _lay_out(self, params: List[_Param], gridded: List[_Param], n: Optional[int], seed: int,
                 seed_keys: Sequence[str]) -> None:
        """The row count and the column layout of a checked spec."""
        self.params = params
        self.gridded = gridded
        self.n = n
        self.samples = int(n) if n is not None else 1
        self.seed = int(seed)
        self.seed_keys: List[str] = list(seed_keys)
        self.grid_points = int(np.prod([len(p.grid) for p in gridded])) if gridded else 1
        self.total = self.grid_points * self.samples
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
def _version() -> str:
    from .. import __version__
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


def _check_arguments(n: Any, seed: Any, seed_keys: Any, metrics: Any,
                     problems: List[Problem]) -> Tuple[Sequence[str], Optional[Sequence[str]]]:
    """Checks n, seed, seed_keys and metrics by their type; returns seed_keys and metrics, each
    replaced by nothing when it is not a list."""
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
    return seed_keys, metrics


def _check_keys(resolved: Optional[Dict[str, Any]], params: List[_Param], parameters: Mapping[str, Any],
                seed_keys: Sequence[str], problems: List[Problem]) -> None:
    """Every swept key and seed key is a key of the base scenario, of the right width or type
    (checked against the resolved YAML when PyYAML is there)."""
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


def _check_rows(params: List[_Param], n: Optional[int], problems: List[Problem]) -> List[_Param]:
    """The gridded parameters; a problem when the spec gives no row count (random without n, or
    nothing to sweep)."""
    random = [p for p in params if p.kind == "random"
              or (p.kind == "vector" and any(isinstance(c, _Draw) for c in p.components))
              or (p.kind == "direction" and p.grid is None and isinstance(p.magnitude, _Draw))]
    gridded = [p for p in params if p.grid is not None]
    if random and n is None:
        problems.append(Problem(("n",), "", f"required: {random[0].key} is random (n = samples per grid point)"))
    if not gridded and n is None and not random:
        problems.append(Problem(("parameters",), "", "nothing to sweep: give a grid (list), a distribution, or n "
                                "(repeats, with seed_keys for different noise)"))
    return gridded


def sweep_plan(base_scenario: Any, parameters: Mapping[str, Any], n: Optional[int] = None, seed: int = 0, *,
               seed_keys: Sequence[str] = (), metrics: Optional[Sequence[str]] = None) -> SweepPlan:
    """The :class:`SweepPlan` of a sweep without running it (same arguments as :func:`sweep`)."""
    return SweepPlan(base_scenario, parameters, n, seed, seed_keys, metrics)


