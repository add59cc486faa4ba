"""Step a SWAN simulation yourself, and close the loop with your own controller (docs/python.md).

``swan.Simulation(scenario)`` is the C++ step API (``swan::Simulation``): one call of
:meth:`Simulation.step` advances one vehicle-controller period with the GIL released, and
:attr:`~Simulation.state`, :attr:`~Simulation.sensors` and :attr:`~Simulation.estimate` return the
true state, what the controller sees and the navigation solution as dicts of floats and numpy
arrays. Who controls the plant:

* ``control="scenario"`` (default): the scenario's own controller, exactly as ``swan.run``;
* ``control="vehicle"``: your set-points through :meth:`~Simulation.set_vehicle_command`
  (thrust direction, propeller speed, duct); SWAN's thrust-vector control and servos do the rest;
* ``control="drive"``: your three motor voltages and propeller speed
  (:meth:`~Simulation.set_drive_command`);
* ``controller=f``: a Python callable at the vehicle level, called at the start of every step
  with the simulation and returning the command (see :meth:`Simulation.__init__`).
"""
from __future__ import annotations

import math
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Union

from . import _swan
from .core import Result, ScenarioLike, load_scenario

#: What a vehicle-level controller callable returns: (delta_d, delta_r, prop_speed) or the same
#: with a fourth element, the duct rate; or a dict with those keys (duct_rate optional).
VehicleCommandLike = Union[Sequence[float], Mapping[str, float]]

_LEVELS = ("scenario", "vehicle", "drive")


class Simulation:
    """The closed loop of one scenario, stepped by you.

    Args:
        scenario: a path, a dict, a preset name as ``"preset:NAME"`` or a loaded
            :class:`swan.Scenario` (as :func:`swan.load_scenario`).
        overrides, **kwargs: ``key.path=value`` overrides (as :func:`swan.run`).
        control: ``"scenario"``, ``"vehicle"`` or ``"drive"`` (see the module docs).
        controller: a callable ``f(sim) -> command`` at the vehicle level (implies
            ``control="vehicle"``). It is called with the GIL held at the start of every
            :meth:`step`, before the C++ period runs, and returns ``(delta_d, delta_r, prop_speed)``
            [rad, rad, rev/s], optionally a fourth value ``duct_rate`` [rad/s], or a dict with
            those keys, or ``None`` to keep the command in force. A refused command raises
            ``ValueError`` from :meth:`step` with the reason.
        telemetry: keep the telemetry rows (for :meth:`finish`); False keeps none.
    """

    def __init__(self, scenario: ScenarioLike, overrides: Optional[Mapping[str, Any]] = None, *,
                 control: Optional[str] = None,
                 controller: Optional[Callable[["Simulation"], Optional[VehicleCommandLike]]] = None,
                 telemetry: bool = True, **kwargs: Any):
        if controller is not None and not callable(controller):
            raise TypeError(f"Simulation: controller must be callable, got {type(controller).__name__}")
        if controller is not None and control not in (None, "vehicle"):
            raise ValueError(f"Simulation: a controller callable works at the vehicle level, not control={control!r}")
        level = "vehicle" if controller is not None else (control or "scenario")
        if level not in _LEVELS:
            raise ValueError(f"Simulation: control must be one of {', '.join(_LEVELS)}, not {level!r}")
        self.scenario = load_scenario(scenario, overrides, **kwargs)
        self._sim = _swan.Simulation(self.scenario, level, telemetry)
        self._controller = controller

    # ---- advancing ----------------------------------------------------------------------------
    def step(self) -> bool:
        """One vehicle-controller period (the controller callable first, if any). Returns done."""
        if self._controller is not None and not self._sim.done:
            self._apply(self._controller(self))
        return self._sim.step()

    def step_for(self, seconds: float) -> bool:
        """About ``seconds`` of simulated time: round(seconds / vehicle_period) periods. Returns done.

        Without a controller callable the whole span runs in one C++ call (GIL released)."""
        if self._controller is None:
            return self._sim.step_for(seconds)
        periods = round(seconds / self._sim.vehicle_period) if seconds > 0 else 0
        for _ in range(int(periods)):
            if self.step():
                break
        return self._sim.done

    def run(self) -> Result:
        """Steps to the end of the run and returns :meth:`finish`'s result."""
        if self._controller is None:
            self._sim.run_to_end()
        else:
            while not self.step():
                pass
        return self.finish()

    def finish(self) -> Result:
        """Ends the run where it is: status, metrics, criteria and telemetry, as :func:`swan.run`."""
        return Result(self._sim.finish(), self.scenario)

    def reset(self, seed: Optional[int] = None) -> None:
        """Back to t = 0; ``seed`` replaces the scenario's ``sensors.seed``."""
        self._sim.reset(seed)

    # ---- commands -----------------------------------------------------------------------------
    def set_vehicle_command(self, delta_d: float, delta_r: float, prop_speed: float,
                            duct_rate: Optional[float] = None) -> None:
        """Thrust direction (δd, δr) [rad] in the roll-free frame, propeller speed n [rev/s] and,
        when given, a fixed duct rate [rad/s] (else SWAN's torque balance). ValueError with the
        reason when not finite or out of range (:attr:`command_limits`)."""
        self._sim.set_vehicle_command(delta_d, delta_r, prop_speed, duct_rate)

    def set_drive_command(self, voltages: Sequence[float], prop_speed: float) -> None:
        """The three motor voltages [V] and the propeller speed [rev/s] (control="drive")."""
        self._sim.set_drive_command(voltages, prop_speed)

    def _apply(self, cmd: Optional[VehicleCommandLike]) -> None:
        if cmd is None:
            return
        if isinstance(cmd, Mapping):
            self._sim.set_vehicle_command(float(cmd["delta_d"]), float(cmd["delta_r"]), float(cmd["prop_speed"]),
                                          None if cmd.get("duct_rate") is None else float(cmd["duct_rate"]))
            return
        values = tuple(cmd)
        if len(values) not in (3, 4):
            raise ValueError(f"controller returned {len(values)} values; expected (delta_d, delta_r, prop_speed"
                             f"[, duct_rate])")
        duct = None if len(values) == 3 or values[3] is None else float(values[3])
        self._sim.set_vehicle_command(float(values[0]), float(values[1]), float(values[2]), duct)

    # ---- what there is to read ----------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulated time [s]."""
        return self._sim.time

    @property
    def done(self) -> bool:
        return self._sim.done

    @property
    def status(self) -> str:
        return self._sim.status

    @property
    def message(self) -> str:
        return self._sim.message

    @property
    def control_level(self) -> str:
        return self._sim.control_level

    @property
    def vehicle_period(self) -> float:
        """Length of one step [s]."""
        return self._sim.vehicle_period

    @property
    def vehicle_ticks(self) -> int:
        """Vehicle-controller periods run so far (one per step)."""
        return self._sim.vehicle_ticks

    @property
    def state(self) -> Dict[str, Any]:
        """The true plant state: position, quaternion (w, x, y, z), velocity_body, rates_body,
        heading/pitch/roll, theta, motor_speed, motor_current, prop_speed, delta_d/delta_r (live
        thrust axis), thrust, duct_rate, motor_voltage, current (water, world axes)."""
        return self._sim.state

    @property
    def sensors(self) -> Dict[str, Any]:
        """What the controller sees: the navigation solution plus theta, theta_rate, motor_current
        and prop_speed from the drives' sensors."""
        return self._sim.sensors

    @property
    def estimate(self) -> Dict[str, Any]:
        """The navigation solution (the filter's, or the truth with the ideal sensor profile)."""
        return self._sim.estimate

    @property
    def control(self) -> Dict[str, Any]:
        """The controller's references (heading_ref, delta_d_ref, theta_ref, ...)."""
        return self._sim.control

    @property
    def command(self) -> Dict[str, Any]:
        """The actuator command in force: motor_voltage, prop_speed."""
        return self._sim.command

    @property
    def command_limits(self) -> Dict[str, Any]:
        """What set_vehicle_command and set_drive_command accept."""
        return self._sim.command_limits

    def __repr__(self) -> str:
        return (f"<swan.Simulation {self.scenario.name!r} control={self.control_level} t={self.time:g}s "
                f"status={self.status}>")


def wrap_angle(a: float) -> float:
    """An angle wrapped into (−π, π] [rad] (for heading errors in a controller)."""
    return math.atan2(math.sin(a), math.cos(a))
