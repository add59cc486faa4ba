"""The parameter specs of a sweep: what ``parameters`` may map a scenario key to (a grid, a
distribution, a vector, a direction with a magnitude, a fixed value), checked into
:class:`_Param` objects, and the errors that name what is wrong (docs/sweeps.md)."""
from __future__ import annotations

import json
import math
import numbers
import zlib
from dataclasses import dataclass, field
from typing import Any, Callable, Iterable, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from ..core import _plain

DISTRIBUTIONS = ("uniform", "normal", "lognormal", "choice")
"""Names of the random specs of one value."""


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
    if isinstance(spec, (list, tuple)):
        return _parse_grid(key, kid, spec, path, problems)
    if _is_scalar(spec):
        return _Param(key, "fixed", [], [], fixed=_plain(spec), key_id=kid)
    if not isinstance(spec, Mapping):
        problems.append(Problem(path, _show(spec), "a list (grid), a distribution {uniform|normal|lognormal|choice: ...}, "
                                "{vector: [...]}, {direction: [...], magnitude: ...} or a fixed value"))
        return None
    keys = list(spec.keys())
    if len(keys) == 1 and keys[0] in DISTRIBUTIONS:
        return _parse_random(key, kid, spec, path, problems)
    if len(keys) == 1 and keys[0] == "vector":
        return _parse_vector(key, kid, spec["vector"], path, problems)
    if set(keys) == {"direction", "magnitude"}:
        return _parse_direction(key, kid, spec, path, problems)
    problems.append(Problem(path, _show(spec),
                            "exactly one of uniform, normal, lognormal, choice, vector; or direction with magnitude"))
    return None


def _parse_grid(key: str, kid: int, spec: Sequence[Any], path: Tuple[Any, ...],
                problems: List[Problem]) -> Optional[_Param]:
    """A list: the grid points of one key."""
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


def _parse_random(key: str, kid: int, spec: Mapping[str, Any], path: Tuple[Any, ...],
                  problems: List[Problem]) -> Optional[_Param]:
    """{uniform|normal|lognormal|choice: ...}: one value drawn per row."""
    d = _parse_draw(spec, path, problems)
    if d is None:
        return None
    if d.kind == "choice":
        cols = _columns_of(key, d.args[0])
        return _Param(key, "random", cols, list(cols), draw=d, key_id=kid, value_kinds=_column_kinds(d.args, len(cols)))
    return _Param(key, "random", [key], [key], draw=d, key_id=kid, value_kinds=["float"])


def _parse_vector(key: str, kid: int, comps: Any, path: Tuple[Any, ...], problems: List[Problem]) -> Optional[_Param]:
    """{vector: [c0, c1, ...]}: components that are numbers or draws."""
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


def _parse_direction(key: str, kid: int, spec: Mapping[str, Any], path: Tuple[Any, ...],
                     problems: List[Problem]) -> Optional[_Param]:
    """{direction: [x, y, z], magnitude: m}: m times the unit vector, m a number, a grid or a draw."""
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
