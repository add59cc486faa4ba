"""Sweep spec files (YAML): :func:`load_sweep_spec` reads one, checks it and names the file and
line of every problem (docs/sweeps.md, "Spec files")."""
from __future__ import annotations

import os
from dataclasses import dataclass
from typing import Any, Dict, List, Optional, Tuple, Union

from .plan import SweepPlan
from .spec import Problem, SweepSpecError, _parse_param, _show

SPEC_KEYS = ("base", "parameters", "n", "seed", "seed_keys", "metrics", "description")
"""Keys a sweep spec file may have."""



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


