"""quadbal: whole-body balance control for quadrupeds, from Python.

The native part (Rust, PyO3) gives:

- `Model` (a validated model file or a built-in robot, `robots()`), `Dynamics` (M, h, G, foot
  positions and world-frame Jacobians, chi: generated code or the numeric reference);
- `Settings`, `Reference`, `Controller` (`step(q, v, stance, reference) -> Tick`, its QP
  solvers built once and warm-started between calls), `Tick` (torques, forces, COP, status);
- `Scenario`, `Gait` (the reference and contact schedule at any time), `Simulation` (a
  scenario run on the project's plants or on a `Plant` of your own), `Push`;
- the exceptions `QuadbalError` and its subclasses `ModelError`, `ControlError`,
  `ScenarioError`, `SimulationError` (bad arrays are `ValueError`s naming the argument).

Arrays are float64: q = [x, y, z, yaw, pitch, roll, q_L] (18,), v = dq/dt (18,), rows per leg
in the order LF, RF, LH, RH, joints HAA, HFE, KFE.

`quadbal.mujoco` runs the scenarios with MuJoCo as the plant.
"""

from typing import Protocol, runtime_checkable

from ._quadbal import (
    ControlError,
    Controller,
    Dynamics,
    Gait,
    Model,
    ModelError,
    Push,
    QuadbalError,
    Reference,
    Scenario,
    ScenarioError,
    Settings,
    Simulation,
    SimulationError,
    Tick,
    __version__,
    legs,
    robots,
)


@runtime_checkable
class Plant(Protocol):
    """What `Simulation.run(plant=...)` needs of a plant written in Python.

    - `name`: a short name, the run's `plant` in its records (`"mujoco"`);
    - `friction_coefficient` (optional): the ground's mu, recorded as the plant's;
    - `state() -> (q, v, t)`: the current state, in the project's coordinates;
    - `set_stance(legs)`: the feet the schedule wants down (a plant whose ground decides may
      ignore it);
    - `step(tau, push, dt) -> dict`: advance `dt` seconds under the joint torques `tau` (12,)
      held constant and the `Push`; return `{"q", "v", "time", "substeps", "feet"}` with
      `feet` four dicts (LF, RF, LH, RH) of `contact` (bool), `force` (3, world frame, ground
      on robot, the mean over the step), `slipping`, `lift_off` (bools), `slip` (m, from the
      touch-down point) and `anchor` (the touch-down point's sphere centre, or None); or
      `{"error": message}` when the plant cannot step (its state as before the call): the run
      then ends with the message as the plant's failure, as a built-in plant's failed step
      ends it, and nothing is raised.
    """

    name: str

    def state(self): ...

    def set_stance(self, legs) -> None: ...

    def step(self, tau, push, dt: float) -> dict: ...


__all__ = [
    "ControlError",
    "Controller",
    "Dynamics",
    "Gait",
    "Model",
    "ModelError",
    "Plant",
    "Push",
    "QuadbalError",
    "Reference",
    "Scenario",
    "ScenarioError",
    "Settings",
    "Simulation",
    "SimulationError",
    "Tick",
    "__version__",
    "legs",
    "robots",
]
