"""Spherical-wrist kinematics with numpy arrays (math.md §3; docs/python.md).

Angles are in **radians** by default. Pass ``degrees=True`` to give *and get* angles in degrees
(joint angles, deflections, duct angle, roll, tilt, azimuth); dimensionless outputs (Jacobian,
singularity measures, residuals) are unaffected. Every function broadcasts its inputs and loops
in C++ with the GIL released; results keep the broadcast shape (``theta`` adds a last axis of 3,
rotation matrices and Jacobians two last axes of 3×3).

Frames (docs/conventions.md): the wrist frame {s} has z_s along the hull axis x_b; joint angles
θ_i are about z_s from x_s, absolute and multi-turn; ``delta_d``/``delta_r`` are the thrust-axis
deflections in the vertical/horizontal plane (paper eq. 1); the duct angle σ is the torsion.

``model`` is a :class:`swan._swan.WristModel` (see :func:`model`), a :class:`swan.Scenario`
(its wrist is used), or None for the paper's wrist.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Optional, Union

import numpy as np

from . import _swan

WristModel = _swan.WristModel

IK_STATUS = ("ok", "scaled_back", "unreachable")
"""Statuses of the C++ IK (IkStatus), in enum order."""
IK_SOLUTION_STATUS = ("ok", "clamped", "scaled_back", "unreachable")
"""Statuses of :func:`ik`: the IK's, plus ``clamped`` when ``limit=True`` changed the request and
the IK then reached it (``swan wrist ik --apply-limit`` says the same)."""
FK_STATUS = ("ok", "recovered", "not_converged")

ModelLike = Union["_swan.WristModel", "_swan.Scenario", None]

_DEFAULT: Optional["_swan.WristModel"] = None


def model(**keys: Any) -> "_swan.WristModel":
    """A wrist from the keys of the scenario's ``wrist`` block, validated like a file.

    Keys and units as in YAML: ``alpha1_deg``, ``alpha2_deg``, ``eta0_deg``, ``branch``, ``limit``
    (``"cone"``/``"box"``), ``tilt_max_deg``, ``delta_d_max_deg``, ``delta_r_max_deg``. No keys:
    the paper's wrist. Raises ValueError (ConfigError text, keys named ``wrist.*``).

    >>> m = model(alpha2_deg=90, tilt_max_deg=30)
    """
    import json
    return _swan.wrist_from_yaml(json.dumps({"wrist": keys}), "<wrist>")


def _model(m: ModelLike) -> "_swan.WristModel":
    global _DEFAULT
    if m is None:
        if _DEFAULT is None:
            _DEFAULT = _swan.default_wrist()
        return _DEFAULT
    if isinstance(m, _swan.Scenario):
        return m.wrist
    if isinstance(m, _swan.WristModel):
        return m
    raise TypeError(f"model: expected a WristModel, a Scenario or None, got {type(m).__name__}")


def _in(x: Any, degrees: bool) -> np.ndarray:
    a = np.asarray(x, dtype=np.float64)
    return np.deg2rad(a) if degrees else a


def _out(a: np.ndarray, degrees: bool) -> np.ndarray:
    return np.rad2deg(a) if degrees else a


def _theta_in(theta: Any, degrees: bool) -> np.ndarray:
    th = _in(theta, degrees)
    if th.ndim == 0 or th.shape[-1] != 3:
        raise ValueError(f"theta: expected a last axis of length 3 (θ1, θ2, θ3), got shape {th.shape}")
    return th


@dataclass
class IkSolution:
    """Result of :func:`ik` (angles in the unit asked for).

    theta: joint angles θ_i, shape (..., 3); tilt: tilt actually used; delta_d, delta_r: the
    deflections as used (after the tilt limit when ``limit=True`` and after any IK scale-back, so
    that ``tilt_azimuth(delta_d, delta_r)[0] == tilt``); status: array of ``"ok"`` (as asked),
    ``"clamped"`` (the tilt limit changed the request), ``"scaled_back"`` (the IK reduced the tilt
    further), ``"unreachable"``; clamped: the tilt limit changed the request; R_sp: platform
    orientation the command gives, shape (..., 3, 3).
    """

    theta: np.ndarray
    tilt: np.ndarray
    delta_d: np.ndarray
    delta_r: np.ndarray
    status: np.ndarray
    clamped: np.ndarray
    R_sp: np.ndarray

    @property
    def ok(self) -> np.ndarray:
        return self.status == "ok"


@dataclass
class FkSolution:
    """Result of :func:`fk` (angles in the unit asked for).

    delta_d, delta_r: thrust-axis deflections; duct_angle: torsion σ, multi-turn consistent with
    θ; R_sp: platform orientation in {s}, shape (..., 3, 3); residual: max closure error;
    iterations: Newton iterations; status: ``"ok"``, ``"recovered"`` or ``"not_converged"``.
    """

    delta_d: np.ndarray
    delta_r: np.ndarray
    duct_angle: np.ndarray
    R_sp: np.ndarray
    residual: np.ndarray
    iterations: np.ndarray
    status: np.ndarray

    @property
    def ok(self) -> np.ndarray:
        return self.status != "not_converged"


def ik(delta_d: Any, delta_r: Any, duct: Any = 0.0, roll: Any = 0.0, *, degrees: bool = False,
       limit: bool = False, model: ModelLike = None) -> IkSolution:
    """Joint angles for a thrust direction, duct angle and body roll (SolveThrustIk).

    The exact three-term command θ_i = θ_i^IK(Tilt(a − σ, ε)) + σ − ϑ (math.md §3.4). With
    ``limit=True`` the model's cone/box tilt limit is applied first (ApplyTiltLimit), as
    ``swan wrist ik --apply-limit`` does, and a request it changes is flagged ``clamped``. An
    unreachable request is scaled back in tilt along its azimuth and flagged ``scaled_back``; the
    returned ``delta_d``/``delta_r`` are then those of the reduced tilt. The result is never NaN.

    >>> sol = ik(10, 0, degrees=True)          # 10° down-deflection, duct at 0
    >>> sol.theta.shape
    (3,)
    """
    m = _model(model)
    dd, dr, du, ro = np.broadcast_arrays(_in(delta_d, degrees), _in(delta_r, degrees),
                                         _in(duct, degrees), _in(roll, degrees))
    shape = dd.shape
    flat = [np.ascontiguousarray(a.reshape(-1)) for a in (dd, dr, du, ro)]
    r = _swan.wrist_thrust_ik(m, *flat, bool(limit))
    R = _swan.wrist_thrust_orientation(r["delta_d"], r["delta_r"], r["tilt"], flat[2], flat[3])
    status = np.array(IK_STATUS, dtype=object)[r["status"]]
    clamped = r["clamped"].astype(bool)
    status[clamped & (status == "ok")] = "clamped"
    used_d, used_r = np.array(r["delta_d"], dtype=np.float64), np.array(r["delta_r"], dtype=np.float64)
    scaled = status == "scaled_back"
    if scaled.any():  # the deflections of the tilt the IK used, along the commanded azimuth
        _, azimuth = tilt_azimuth(used_d[scaled], used_r[scaled])
        used_d[scaled], used_r[scaled] = deflection(r["tilt"][scaled], azimuth)
    return IkSolution(
        theta=_out(r["theta"].reshape(shape + (3,)), degrees),
        tilt=_out(r["tilt"].reshape(shape), degrees),
        delta_d=_out(used_d.reshape(shape), degrees),
        delta_r=_out(used_r.reshape(shape), degrees),
        status=status.reshape(shape),
        clamped=clamped.reshape(shape),
        R_sp=R.reshape(shape + (3, 3)),
    )


def fk(theta: Any, *, degrees: bool = False, model: ModelLike = None) -> FkSolution:
    """Thrust direction and duct angle from absolute joint angles θ (SolveFk).

    Newton FK in the working mode (warm start not used here: a cold start from the joints'
    common mode, then the continuation fallback). ``theta`` has a last axis of 3.

    >>> fk([0.0, 2.0944, 4.1888]).status     # doctest: +SKIP
    """
    m = _model(model)
    th = _theta_in(theta, degrees)
    shape = th.shape[:-1]
    r = _swan.wrist_fk(m, np.ascontiguousarray(th.reshape(-1, 3)))
    return FkSolution(
        delta_d=_out(r["delta_d"].reshape(shape), degrees),
        delta_r=_out(r["delta_r"].reshape(shape), degrees),
        duct_angle=_out(r["duct_angle"].reshape(shape), degrees),
        R_sp=r["R_sp"].reshape(shape + (3, 3)),
        residual=r["residual"].reshape(shape),
        iterations=r["iterations"].reshape(shape),
        status=np.array(FK_STATUS, dtype=object)[r["status"]].reshape(shape),
    )


def _pose(m: "_swan.WristModel", theta: Any, R_sp: Any, degrees: bool):
    th = _theta_in(theta, degrees)
    shape = th.shape[:-1]
    th2 = np.ascontiguousarray(th.reshape(-1, 3))
    if R_sp is None:
        R = _swan.wrist_fk(m, th2)["R_sp"]
    else:
        R = np.asarray(R_sp, dtype=np.float64)
        R = np.ascontiguousarray(np.broadcast_to(R, shape + (3, 3)).reshape(-1, 3, 3))
    return shape, th2, R


def jacobian(theta: Any, R_sp: Any = None, *, degrees: bool = False, model: ModelLike = None) -> np.ndarray:
    """J_thetadot_omega = B⁻¹A (CalcJacobian): joint rates per platform angular velocity (in {s},
    relative to the hull). Dimensionless (rad/s per rad/s), shape (..., 3, 3).

    ``R_sp`` defaults to the FK pose of ``theta``. Precondition: not at a serial singularity.
    """
    m = _model(model)
    shape, th, R = _pose(m, theta, R_sp, degrees)
    return _swan.wrist_jacobian(m, th, R).reshape(shape + (3, 3))


def singularity(theta: Any, R_sp: Any = None, *, degrees: bool = False, model: ModelLike = None) -> dict:
    """Singularity measures (CalcSingularity), each of the broadcast shape:

    ``serial`` z1 = min_i |B_ii| / sin α1 (0 at the workspace boundary), ``parallel``
    z2 = |det[â1 â2 â3]| (0 at a parallel singularity), ``inv_cond`` = 1/κ₂(J).
    ``R_sp`` defaults to the FK pose of ``theta``.
    """
    m = _model(model)
    shape, th, R = _pose(m, theta, R_sp, degrees)
    s = _swan.wrist_singularity(m, th, R)
    return {"serial": s[:, 0].reshape(shape), "parallel": s[:, 1].reshape(shape),
            "inv_cond": s[:, 2].reshape(shape)}


@dataclass
class WristMap:
    """Conditioning grid of :func:`map` (the ``swan wrist map`` grid). Arrays of shape
    (steps, steps, steps) indexed [tilt, azimuth, duct]; angles in the unit asked for."""

    tilt: np.ndarray
    azimuth: np.ndarray
    duct: np.ndarray
    serial: np.ndarray
    parallel: np.ndarray
    inv_cond: np.ndarray
    status: np.ndarray
    theta: np.ndarray

    def rows(self):
        """Flat rows (tilt, azimuth, duct, serial, parallel, inv_cond, status), CLI CSV order."""
        return zip(self.tilt.ravel(), self.azimuth.ravel(), self.duct.ravel(), self.serial.ravel(),
                   self.parallel.ravel(), self.inv_cond.ravel(), self.status.ravel())


def map(steps: int = 12, *, tilt_max: Optional[float] = None, degrees: bool = False,
        model: ModelLike = None) -> WristMap:  # noqa: A001 - the CLI verb
    """Singularity measures over tilt × azimuth × duct angle, like ``swan wrist map --steps N``.

    Tilt runs over [0, tilt_max] inclusive in ``steps`` points (default: the model's cone limit
    ``tilt_max``), azimuth and duct angle over [0, 2π) in ``steps`` points. At each orientation
    Rz(a)Ry(ε)Rz(σ−a) the closed-form IK (SolveIk) and CalcSingularity are evaluated.
    """
    if int(steps) < 2:
        raise ValueError(f"steps = {steps}: must be an integer >= 2")
    n = int(steps)
    m = _model(model)
    e_max = m.tilt_max if tilt_max is None else float(np.deg2rad(tilt_max) if degrees else tilt_max)
    tilt = np.array([e_max * i / (n - 1) for i in range(n)])
    ring = np.array([2.0 * math.pi * j / n for j in range(n)])
    T, A, S = np.meshgrid(tilt, ring, ring, indexing="ij")
    r = _swan.wrist_map(m, np.ascontiguousarray(T.ravel()), np.ascontiguousarray(A.ravel()),
                        np.ascontiguousarray(S.ravel()))
    shape = T.shape
    meas = r["measures"]
    return WristMap(
        tilt=_out(T, degrees), azimuth=_out(A, degrees), duct=_out(S, degrees),
        serial=meas[:, 0].reshape(shape), parallel=meas[:, 1].reshape(shape),
        inv_cond=meas[:, 2].reshape(shape),
        status=np.array(IK_STATUS, dtype=object)[r["status"]].reshape(shape),
        theta=_out(r["theta"].reshape(shape + (3,)), degrees),
    )


def tilt_azimuth(delta_d: Any, delta_r: Any, *, degrees: bool = False):
    """(tilt, azimuth) of thrust-axis deflections (ToTiltAzimuth), broadcast."""
    dd, dr = np.broadcast_arrays(_in(delta_d, degrees), _in(delta_r, degrees))
    out = np.array([_swan.to_tilt_azimuth(float(a), float(b)) for a, b in zip(dd.ravel(), dr.ravel())])
    out = out.reshape(dd.shape + (2,))
    return _out(out[..., 0], degrees), _out(out[..., 1], degrees)


def deflection(tilt: Any, azimuth: Any, *, degrees: bool = False):
    """(delta_d, delta_r) of a tilt and azimuth (ToDeflection), broadcast."""
    ti, az = np.broadcast_arrays(_in(tilt, degrees), _in(azimuth, degrees))
    out = np.array([_swan.to_deflection(float(a), float(b)) for a, b in zip(ti.ravel(), az.ravel())])
    out = out.reshape(ti.shape + (2,))
    return _out(out[..., 0], degrees), _out(out[..., 1], degrees)
