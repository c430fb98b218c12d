"""Type stubs of quadbal's native module (Rust, PyO3). Arrays are float64 numpy arrays; array
arguments accept anything numpy can turn into one (a list, an int array)."""

from os import PathLike
from typing import Any, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

__version__: str

Vec = NDArray[np.float64]
Stance = str | Sequence[str] | None

class QuadbalError(Exception): ...
class ModelError(QuadbalError): ...
class ControlError(QuadbalError): ...
class ScenarioError(QuadbalError): ...
class SimulationError(QuadbalError): ...

def robots() -> list[str]:
    """The names of the robots compiled into this build."""

def legs() -> list[str]:
    """The legs in the order of every per-leg array: LF, RF, LH, RH."""

class Model:
    """A validated quadruped model: floating body, four 3-joint legs, limits, foot radii."""
    @staticmethod
    def builtin(name: str) -> Model: ...
    @staticmethod
    def from_file(path: str | PathLike[str]) -> Model: ...
    @staticmethod
    def from_toml(text: str, path: str = "<string>") -> Model: ...
    @property
    def name(self) -> str: ...
    @property
    def total_mass(self) -> float: ...
    @property
    def gravity(self) -> float: ...
    @property
    def friction_coefficient(self) -> float: ...
    @property
    def nominal_q(self) -> Vec:
        """(18,) the nominal standing configuration."""
    @property
    def torque_limits(self) -> Vec:
        """(4, 3) N m, a row per leg."""
    @property
    def foot_radius(self) -> Vec:
        """(4,) m."""
    @property
    def sha256(self) -> str: ...
    @property
    def path(self) -> str: ...
    def to_json(self) -> str:
        """The validated model as JSON (quadbal-model format, version 1)."""

class Dynamics:
    """M(q) qdd + h(q, v) = [0; tau] + J(q)^T F, q = [x, y, z, yaw, pitch, roll, q_L], v = dq/dt."""
    def __init__(self, model: Model, kind: str = "generated") -> None:
        """`kind`: "generated" (built-in robots) or "numeric" (RNEA/CRBA, any model)."""
    @property
    def kind(self) -> str: ...
    @property
    def model(self) -> Model: ...
    def mass_matrix(self, q: ArrayLike) -> Vec:
        """(18, 18)."""
    def nonlinear_effects(self, q: ArrayLike, v: ArrayLike) -> Vec:
        """(18,) h(q, v)."""
    def gravity(self, q: ArrayLike) -> Vec:
        """(18,) G(q)."""
    def foot_positions(self, q: ArrayLike) -> Vec:
        """(4, 3) world positions of the foot sphere centres, a row per leg."""
    def foot_jacobians(self, q: ArrayLike) -> Vec:
        """(12, 18) world-frame translational Jacobians, rows 3i..3i+3 for leg i."""
    def foot_jdot_v(self, q: ArrayLike, v: ArrayLike) -> Vec:
        """(12,) dJ/dt v."""
    def leg_jacobian_determinants(self, q: ArrayLike) -> Vec:
        """(4,) det J_L per leg."""
    def chi(self, stance_legs: Stance, q: ArrayLike) -> Vec:
        """(18, 18) qd = chi qd_ind for the contact set; ValueError on a singular stance leg."""
    def chidot_v(self, stance_legs: Stance, q: ArrayLike, v_ind: ArrayLike) -> Vec:
        """(18,) chidot qd_ind."""

class SettingsGroup:
    """A group of a Settings' fields (integral, slip, solver, slack_weights): attributes read
    from and written to the Settings it belongs to."""

class _Integral(SettingsGroup):
    """Settings.integral: the integral action on the body pose error."""
    gain: list[float]
    band: list[float]
    limit: list[float]
    speed_gate: float
    reset_on_contact_change: bool

class _Slip(SettingsGroup):
    """Settings.slip: the slip reaction (a moving stance foot's friction bound scaled)."""
    speed: float
    friction_scale: float

class _SlackWeights(SettingsGroup):
    """Settings.slack_weights: the relaxed fallback QP's slack weights."""
    normal_force: float
    cop: float
    torque: float
    friction: float

class _Solver(SettingsGroup):
    """Settings.solver: the QP solvers' settings."""
    max_iter: int
    tol_gap: float
    tol_feas: float
    iterative_refinement: bool
    equilibrate: bool
    max_step_fraction: float
    polish: bool
    polish_tol: float
    warm_start: bool
    active_set: bool
    active_set_max_iter: int

class Settings:
    """The controller's settings: the Rust Settings' fields by the same names (groups as
    objects: s.integral.gain); names and types checked when set, bounds when a controller is
    built or by validate(). Settings.fields() lists every dotted path."""
    kp_body: list[float]
    kv_body: list[float]
    kp_swing: float
    kv_swing: float
    kp_foot: float
    kv_foot: float
    weight_body: list[float]
    weight_swing: list[float]
    force_regularization: float
    friction_coefficient: float
    friction_model: str
    friction_margin: float
    min_normal_force: float
    margin_four_feet: float
    margin_three_feet: float
    margin_two_feet: float
    torque_limits: bool
    singular_leg_ratio: float
    strict: bool
    slack_weights: _SlackWeights
    integral: _Integral
    velocity_filter: float
    slip: _Slip
    solver: _Solver
    @staticmethod
    def for_model(model: Model) -> Settings:
        """A real robot's defaults: torque limits on, friction margin 0.1, scaled COP margins."""
    @staticmethod
    def paper() -> Settings:
        """The paper's QP: mu 0.25, no torque limits, no friction margin."""
    @staticmethod
    def fields() -> list[str]:
        """The dotted path of every field (kp_body, integral.gain, solver.max_iter)."""
    def update(self, table: dict[str, Any]) -> Settings:
        """Sets the keys of a [controller_settings]-like dict (groups as dicts)."""
    def to_dict(self) -> dict[str, Any]: ...
    def friction_bound(self) -> float: ...
    def validate(self) -> None: ...

class Reference:
    """What the controller tracks: desired q, v, a feed-forward acceleration, swing-foot targets."""
    def __init__(
        self,
        q: ArrayLike,
        v: ArrayLike | None = None,
        feedforward: ArrayLike | None = None,
        swing_feet: dict[str, tuple[ArrayLike, ArrayLike, ArrayLike]] | None = None,
    ) -> None: ...
    @staticmethod
    def at_rest(q: ArrayLike) -> Reference: ...
    @property
    def q(self) -> Vec: ...
    @property
    def v(self) -> Vec: ...
    @property
    def feedforward(self) -> Vec: ...
    @property
    def swing_feet(self) -> dict[str, tuple[Vec, Vec, Vec]]: ...

class Tick:
    """One control tick's result."""
    @property
    def tau(self) -> Vec:
        """(12,) N m."""
    @property
    def forces(self) -> Vec:
        """(4, 3) N, world frame, ground on robot."""
    @property
    def cop(self) -> Vec | None: ...
    @property
    def stance(self) -> list[str]: ...
    @property
    def status(self) -> str:
        """solved, almost_solved, solved_relaxed, max_iterations, inaccurate, unconstrained,
        singular_leg_hold."""
    @property
    def status_detail(self) -> dict[str, Any] | None: ...
    @property
    def qdd(self) -> Vec: ...
    @property
    def qdd_ind_desired(self) -> Vec: ...
    @property
    def qdd_ind(self) -> Vec: ...
    @property
    def support_polygon(self) -> Vec: ...
    @property
    def iterations(self) -> int: ...
    @property
    def active_set_iterations(self) -> int: ...
    @property
    def warm_started(self) -> bool: ...
    @property
    def solve_time_us(self) -> float: ...
    @property
    def tick_time_us(self) -> float: ...

class Controller:
    """The balance controller of one model, its QP solvers kept (and warm-started) between ticks."""
    def __init__(
        self,
        model: Model,
        settings: Settings | None = None,
        kind: str = "qp",
        dynamics: str = "generated",
        dt: float = 0.001,
    ) -> None:
        """`dt`: the control period the settings' integral action and velocity filter use."""
    def step(
        self,
        q: ArrayLike,
        v: ArrayLike,
        stance_legs: Stance = None,
        reference: Reference | None = None,
    ) -> Tick:
        """One tick; `stance_legs` None means all four feet; `reference` None the nominal stance."""
    @property
    def settings(self) -> Settings: ...
    @property
    def kind(self) -> str: ...

class Push:
    """A world-frame force at a body-frame point over [start, start + duration)."""
    @property
    def force(self) -> Vec: ...
    @property
    def point(self) -> Vec: ...
    @property
    def start(self) -> float: ...
    @property
    def duration(self) -> float: ...
    @property
    def end(self) -> float: ...
    def force_at(self, t: float) -> Vec: ...

class Scenario:
    """A shipped scenario by name or a scenario file."""
    plant: str
    controller: str
    @staticmethod
    def load(name_or_path: str) -> Scenario: ...
    def with_robot(self, robot: str) -> Scenario: ...
    def override_settings(
        self,
        table: dict[str, Any] | None = None,
        **keys: Any,
    ) -> None:
        """Overrides keys of the scenario's [controller_settings] (None keeps one)."""
    def settings(self) -> Settings: ...
    @property
    def name(self) -> str: ...
    @property
    def description(self) -> str: ...
    @property
    def robot(self) -> str: ...
    @property
    def model(self) -> Model: ...
    @property
    def duration(self) -> float: ...
    @property
    def control_period(self) -> float: ...
    @property
    def ticks(self) -> int: ...
    @property
    def ground_friction(self) -> float:
        """The plant's mu: [ground] friction_coefficient x [perturbation] ground_friction_scale."""
    @property
    def plant_model(self) -> Model:
        """The model with the scenario's [perturbation] applied (the plant's robot)."""
    @property
    def push(self) -> Push | None: ...
    @property
    def source(self) -> str: ...

class Gait:
    """The scenario's plan: stance and reference at any time."""
    def __init__(self, scenario: Scenario) -> None: ...
    def sample(self, t: float) -> tuple[list[str], Reference, str | None]: ...
    def contact_changes(self) -> list[float]: ...
    @property
    def has_swing(self) -> bool: ...

class Simulation:
    """A scenario run to its end on the project's plants or on a Python `Plant`."""
    def __init__(self, scenario: Scenario) -> None: ...
    def initial_state(self) -> tuple[Vec, Vec]: ...
    def initial_stance(self) -> list[str]: ...
    @property
    def ground_height(self) -> float: ...
    @property
    def control_period(self) -> float: ...
    def run(
        self,
        out: str | PathLike[str] | None = None,
        plots: bool = True,
        plant: Any | None = None,
        replay: bool = True,
    ) -> dict[str, Any]:
        """The summary (the fields of summary.json); writes the outputs into `out` if given."""
