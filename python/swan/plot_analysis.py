"""Bode and Nyquist plots of SWAN's loops (docs/analysis.md §10): from the state-space model a
:class:`swan.LoopModel` carries (``swan.margins(...).loops``), through scipy.signal's frequency
response (``dlti`` / ``dfreqresp``), drawn with the panel style of every SWAN figure.

    import swan, swan.plot_analysis as pa
    m = swan.margins("preset:fig11_path")
    fig = pa.loop_figure([("U = 1 m/s", m["heading_U1_delay1"])], "heading loop")
"""
from __future__ import annotations

from typing import Optional, Sequence, Tuple

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .analysis import LoopModel  # noqa: E402
from .plot_base import finish_axes  # noqa: E402

LOOP_FIGURE_SIZE_IN = (15.0, 5.5)
POINTS = 3000
NYQUIST_VIEW = (-3.0, 1.5, -2.5, 2.5)   # x0, x1, y0, y1 of the Nyquist panel (around −1)


def frequency_grid(loop: LoopModel, decades: float = 4.0, points: int = POINTS) -> np.ndarray:
    """Log-spaced frequencies [rad/s]: `decades` below the Nyquist frequency π/dt up to it (a
    continuous loop: 1e-3 to 1e3 rad/s)."""
    top = np.pi / loop.dt if loop.discrete else 1e3
    bottom = top / 10.0 ** decades if loop.discrete else 1e-3
    return np.logspace(np.log10(bottom), np.log10(top), points)


def response(loop: LoopModel, omega: Optional[np.ndarray] = None) -> Tuple[np.ndarray, np.ndarray]:
    """(ω [rad/s], L(e^{jωT})) by scipy.signal (:meth:`LoopModel.frequency_response`)."""
    w = frequency_grid(loop) if omega is None else np.asarray(omega, dtype=float)
    return w, loop.frequency_response(w)


def phase_deg(loop: LoopModel, w: np.ndarray, L: np.ndarray) -> np.ndarray:
    """The unwrapped phase of L [deg], shifted by whole turns so that at the loop's gain crossover
    (its margins entry, else the first grid point) it lies in (−360°, 0°]: there 180° + ∠L is the
    phase margin, and the −180° line is the one that matters."""
    ph = np.degrees(np.unwrap(np.angle(L)))
    wc = loop.margins.get("crossover_rad_s", w[0])
    at = np.interp(np.log(wc), np.log(w), ph)
    return ph - 360.0 * np.ceil(at / 360.0)


def draw_bode(ax_mag, ax_phase, loop: LoopModel, label: str, **style) -> None:
    """|L| [dB] and the phase of L [deg] (:func:`phase_deg`) against ω (log axis); the gain
    crossover of the loop's margins entry marked on both when it has one."""
    w, L = response(loop)
    line, = ax_mag.semilogx(w, 20.0 * np.log10(np.abs(L)), label=label, **style)
    style = {**style, "color": line.get_color()}
    ph = phase_deg(loop, w, L)
    ax_phase.semilogx(w, ph, label=label, **style)
    wc = loop.margins.get("crossover_rad_s")
    if wc is not None:
        ax_mag.plot([wc], [0.0], "o", color=line.get_color(), ms=4)
        ax_phase.plot([wc], [np.interp(np.log(wc), np.log(w), ph)], "o", color=line.get_color(), ms=4)


def draw_nyquist(ax, loop: LoopModel, label: str, **style) -> None:
    """L(e^{jωT}) for ω from the grid's lowest frequency to π/T, and its mirror image (ω < 0)
    dotted, in a view around the critical point −1."""
    _, L = response(loop)
    line, = ax.plot(L.real, L.imag, label=label, **style)
    ax.plot(L.real, -L.imag, **{**style, "ls": ":", "lw": 0.8, "color": line.get_color()})


def _finish_loop_axes(ax_mag, ax_phase, ax_nyq, title: str) -> None:
    ax_mag.axhline(0.0, color="0.4", lw=0.8)
    finish_axes(ax_mag, "ω [rad/s]", "|L| [dB]", f"{title}: gain (dots: gain crossover)")
    ax_phase.axhline(-180.0, color="0.4", lw=0.8)
    finish_axes(ax_phase, "ω [rad/s]", "∠L [deg]", f"{title}: phase (dots: PM = 180° + ∠L)", legend=False)
    t = np.linspace(0.0, 2.0 * np.pi, 200)
    ax_nyq.plot(np.cos(t), np.sin(t), color="0.6", lw=0.8)
    ax_nyq.plot([-1.0], [0.0], "r+", ms=12, mew=2)
    ax_nyq.annotate("−1", (-1.0, 0.0), textcoords="offset points", xytext=(-14, 6), color="r")
    x0, x1, y0, y1 = NYQUIST_VIEW
    ax_nyq.set_xlim(x0, x1)
    ax_nyq.set_ylim(y0, y1)
    ax_nyq.set_aspect("equal", adjustable="box")
    finish_axes(ax_nyq, "Re L", "Im L", f"{title}: Nyquist (dotted: ω < 0; grey: |L| = 1)", legend=False)


def loop_figure(loops: Sequence[Tuple[str, LoopModel]], title: str,
                styles: Optional[Sequence[dict]] = None):
    """One figure of three panels (gain with the legend, phase, Nyquist) with every (label, loop)
    of `loops`; `styles` (one dict of matplotlib keywords per loop) default to one colour each."""
    fig, (ax_mag, ax_phase, ax_nyq) = plt.subplots(1, 3, figsize=LOOP_FIGURE_SIZE_IN, dpi=100,
                                                   gridspec_kw={"width_ratios": [1.2, 1.2, 1.0]})
    for k, (label, loop) in enumerate(loops):
        style = dict(styles[k]) if styles else {}
        style.setdefault("color", f"C{k % 10}")
        draw_bode(ax_mag, ax_phase, loop, label, **style)
        draw_nyquist(ax_nyq, loop, label, **style)
    _finish_loop_axes(ax_mag, ax_phase, ax_nyq, title)
    fig.tight_layout()
    return fig
