"""Control analysis from Python: :func:`linearize`, :func:`margins` and :func:`tune`, the three
commands ``swan linearize``, ``swan margins`` and ``swan tune`` (docs/analysis.md §10).

Each loads the scenario as :func:`swan.run` does (path, ``"preset:NAME"``, dict or Scenario, with
the CLI's ``--set`` overrides), runs the same C++ builders as the CLI with the GIL released, and
returns the CLI's JSON as a dict (``.data``) together with the state-space model of every loop
(:class:`LoopModel`: A, B, C, D and the sample time as numpy arrays), so that frequency responses
can be computed in Python (:mod:`swan.plot_analysis`). Bad input raises ``ValueError`` with the
text the CLI prints (the scenario's ConfigError lines, or the option and its value).
"""
from __future__ import annotations

import json
import os
import warnings
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple

import numpy as np

from . import _swan
from .core import ScenarioLike, load_scenario

DEFAULT_SPEEDS = (0.3, 1.0, 2.0)
"""Speeds of the attitude loops' level trims when none are given [m/s] (the CLI's default)."""


@dataclass
class LoopModel:
    """One open loop L, closed by unit negative feedback: x⁺ = A x + B u, y = C x + D u, sampled
    with period ``dt`` [s] (0: continuous). ``margins`` is the loop's margins.json entry (empty
    where the CLI reports none)."""

    name: str
    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    dt: float
    state_names: List[str] = field(default_factory=list)
    input_names: List[str] = field(default_factory=list)
    output_names: List[str] = field(default_factory=list)
    margins: Dict[str, Any] = field(default_factory=dict)
    _system: Any = field(default=None, repr=False, compare=False)

    @property
    def discrete(self) -> bool:
        return self.dt > 0.0

    def zpk(self) -> Tuple[np.ndarray, np.ndarray, float]:
        """(zeros, poles, gain) of the SISO loop. The poles are the eigenvalues of A, the zeros the
        finite generalised eigenvalues of the system pencil ([A B; C D], [I 0; 0 0]) (scipy.linalg),
        and the gain matches the response at one frequency. scipy.signal's own conversion goes
        through the coefficients of the transfer function, which for the attitude loops (15
        states, the hull's neutral modes on the unit circle) is badly conditioned."""
        from scipy import linalg
        n = self.A.shape[0]
        pencil = np.block([[self.A, self.B], [self.C, self.D]])
        mass = np.zeros_like(pencil)
        mass[:n, :n] = np.eye(n)
        z = linalg.eigvals(pencil, mass)
        zeros = z[np.isfinite(z) & (np.abs(z) < 1e8)]
        poles = linalg.eigvals(self.A) if n else np.zeros(0, dtype=complex)
        s0 = np.exp(0.5j * np.pi) if self.discrete else 1.0j  # z at a quarter of the sample rate, or s = j
        exact = (self.C @ linalg.solve(s0 * np.eye(n) - self.A, self.B) + self.D)[0, 0] if n else self.D[0, 0]
        shape = np.prod(s0 - zeros) / np.prod(s0 - poles)
        return zeros, poles, float(np.real(exact / shape))

    def system(self) -> Any:
        """The loop as a scipy.signal zeros-poles-gain model: ``dlti`` (sampled) or ``lti``."""
        if self._system is None:
            from scipy import signal
            z, p, k = self.zpk()
            self._system = signal.dlti(z, p, k, dt=self.dt) if self.discrete else signal.lti(z, p, k)
        return self._system

    def frequency_response(self, omega: Any) -> np.ndarray:
        """L at the frequencies ``omega`` [rad/s] (scipy.signal.dfreqresp / freqresp), complex."""
        from scipy import signal
        w = np.atleast_1d(np.asarray(omega, dtype=float))
        if self.discrete:
            return signal.dfreqresp(self.system(), w=w * self.dt)[1]
        return signal.freqresp(self.system(), w=w)[1]


def _loop(name: str, raw: Mapping[str, Any], margins: Optional[Dict[str, Any]] = None) -> LoopModel:
    return LoopModel(name=name, A=np.asarray(raw["A"], dtype=float), B=np.asarray(raw["B"], dtype=float),
                     C=np.asarray(raw["C"], dtype=float), D=np.asarray(raw["D"], dtype=float), dt=float(raw["dt"]),
                     state_names=list(raw["state_names"]), input_names=list(raw["input_names"]),
                     output_names=list(raw["output_names"]), margins=dict(margins or {}))


def _loops(raw: Mapping[str, Any], entries: Mapping[str, Dict[str, Any]]) -> Dict[str, LoopModel]:
    return {str(n): _loop(str(n), m, entries.get(str(n))) for n, m in raw.items()}


@dataclass
class LinearizeResult:
    """``swan linearize``: ``data`` is linearization.json; ``vehicle`` the continuous linearised
    vehicle (A, B; C = I, D = 0); ``loops`` the heading and pitch loops at the trim, broken at the
    block's deflection command (their closed-loop poles are ``data["attitude_loops"]``'s)."""

    data: Dict[str, Any]
    vehicle: LoopModel
    loops: Dict[str, LoopModel]

    @property
    def A(self) -> np.ndarray:
        return self.vehicle.A

    @property
    def B(self) -> np.ndarray:
        return self.vehicle.B


@dataclass
class MarginsResult:
    """``swan margins``: ``data`` is margins.json; ``loops`` maps each loop's name to its
    :class:`LoopModel` (its margins.json entry in ``.margins``); ``refused`` names the speeds
    without a level trim (left out, as the CLI leaves them out, with a warning)."""

    data: Dict[str, Any]
    loops: Dict[str, LoopModel]
    refused: List[str]

    def __getitem__(self, name: str) -> LoopModel:
        return self.loops[name]


@dataclass
class TuneResult:
    """``swan tune``: ``data`` is tune.json, ``tuned_gains_yaml`` the tuned_gains.yaml text,
    ``overrides`` the tuned gains as ``key=value`` overrides, ``met`` whether every target holds
    (the CLI's exit code 0), ``loops`` the attitude loops at every speed with the tuned gains (their
    margins.json entries in ``.margins``, as ``swan margins`` gives them for the tuned scenario)."""

    data: Dict[str, Any]
    tuned_gains_yaml: str
    overrides: List[str]
    met: bool
    loops: Dict[str, LoopModel]

    @property
    def override_dict(self) -> Dict[str, str]:
        """The overrides as a mapping, for ``swan.run(sc, tuned.override_dict)``."""
        return dict(o.split("=", 1) for o in self.overrides)


def _speeds(speeds: Optional[Sequence[float]]) -> List[float]:
    return [float(s) for s in (DEFAULT_SPEEDS if speeds is None else speeds)]


def linearize(scenario: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None, *, speed: float = 1.0,
              climb_deg: float = 0.0, branch: str = "low", **kwargs: Any) -> LinearizeResult:
    """The trim at ``speed`` [m/s] and ``climb_deg`` (``branch`` "low" or "high"), the linearisation
    about it and the attitude loops, as ``swan linearize`` computes them. ValueError for bad input
    or when there is no trim (the CLI's "no trim: ..." reason)."""
    sc = load_scenario(scenario, overrides, **kwargs)
    # linearization.json names the scenario as the CLI's argument did: the path or preset:NAME.
    name = os.fspath(scenario) if isinstance(scenario, (str, os.PathLike)) else (sc.file or sc.source)
    raw = _swan.linearize(sc, float(speed), float(climb_deg), str(branch), name)
    vehicle = _loop("vehicle", raw["vehicle"])
    return LinearizeResult(data=json.loads(raw["json"]), vehicle=vehicle, loops=_loops(raw["loops"], {}))


def linearize_hover(scenario: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None, *,
                    current: Optional[Sequence[float]] = None, heading_deg: float = 0.0,
                    into_current: bool = False, **kwargs: Any) -> LinearizeResult:
    """The trim at rest over the ground in a current (``current`` (CX, CY, CZ) in world axes, Y up,
    default the scenario's ``environment.current``), at ``heading_deg`` or heading into the current,
    and the linearisation about it, as ``swan linearize --hover`` computes them
    (docs/linearization.md §8). ``loops`` is empty: no attitude loops at rest. ValueError for bad
    input or when there is no hover trim (the CLI's "no hover trim: ..." reason)."""
    if into_current and heading_deg != 0.0:
        raise ValueError("--heading excludes --into-current")
    sc = load_scenario(scenario, overrides, **kwargs)
    name = os.fspath(scenario) if isinstance(scenario, (str, os.PathLike)) else (sc.file or sc.source)
    cur = None if current is None else [float(c) for c in current]
    raw = _swan.linearize_hover(sc, cur, float(heading_deg), bool(into_current), name)
    return LinearizeResult(data=json.loads(raw["json"]), vehicle=_loop("vehicle", raw["vehicle"]), loops={})


def margins(scenario: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None, *,
            speeds: Optional[Sequence[float]] = None, wrist: str = "lag", **kwargs: Any) -> MarginsResult:
    """The margins of every loop, as ``swan margins [--speeds ...] [--wrist ...]`` computes them
    (servo loops, then heading and pitch at each of ``speeds``, default 0.3, 1, 2 m/s, then speed
    and roll); ``wrist`` is ``"lag"`` or ``"servo-loop"``, the wrist model of the heading and
    pitch loops."""
    sc = load_scenario(scenario, overrides, **kwargs)
    raw = _swan.margins(sc, _speeds(speeds), str(wrist))
    data = json.loads(raw["json"])
    for why in raw["refused"]:
        warnings.warn(f"attitude loops: {why}", RuntimeWarning, stacklevel=2)
    entries = {e["name"]: e for e in data["loops"]}
    return MarginsResult(data=data, loops=_loops(raw["loops"], entries), refused=list(raw["refused"]))


def tune(scenario: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None, *,
         speeds: Optional[Sequence[float]] = None, pm: float = 45.0, gm: float = 6.0, dm: float = 2.0,
         wc: float = 0.8, ki_min: float = 1.0, nominal: float = 1.0, wc_keep: float = 0.9,
         schedule: str = "fit", servo: bool = False, servo_pm: float = 45.0, servo_gm: float = 6.0,
         servo_dm: float = 2.0, servo_wc_keep: float = 0.9, **kwargs: Any) -> TuneResult:
    """Attitude gains designed against margin targets, as ``swan tune`` designs them (the keyword
    arguments are its options ``--pm``, ``--gm``, ``--dm``, ``--wc``, ``--ki-min``, ``--nominal``,
    ``--wc-keep``, ``--schedule``: ``"fit"`` or ``"keep"``; ``servo=True`` is ``--servo``, the drive
    servo's k_y and t_d designed too, with ``servo_pm``, ``servo_gm``, ``servo_dm``, ``servo_wc_keep``
    its ``--servo-pm`` ... targets; ``data["servo"]`` then holds its section of tune.json).
    Unmet targets do not raise: ``met`` is False and ``data["heading"]["unmet"]`` (or
    ``data["servo"]["unmet"]``) says why."""
    sc = load_scenario(scenario, overrides, **kwargs)
    raw = _swan.tune(sc, _speeds(speeds), float(pm), float(gm), float(dm), float(wc), float(ki_min), float(nominal),
                      float(wc_keep), str(schedule), bool(servo), float(servo_pm), float(servo_gm), float(servo_dm),
                      float(servo_wc_keep))
    entries = {e["name"]: e for e in json.loads(raw["margins_json"])["loops"]}
    return TuneResult(data=json.loads(raw["json"]), tuned_gains_yaml=str(raw["tuned_gains_yaml"]),
                      overrides=list(raw["overrides"]), met=bool(raw["met"]), loops=_loops(raw["loops"], entries))
