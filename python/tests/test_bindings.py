"""The bindings against the command line (the same Rust through its own front end): dynamics
to 1e-12, a controller step equal to `quadbal solve`, and every bad input a clear exception."""

from __future__ import annotations

import numpy as np
import pytest

import quadbal
from conftest import numbers, random_states, rel

ROBOTS = quadbal.robots()


@pytest.mark.parametrize("robot", ROBOTS)
def test_dynamics_equal_the_command_line(robot, cli):
    model = quadbal.Model.builtin(robot)
    d = quadbal.Dynamics(model)
    worst = 0.0
    for q, v in random_states(model, 5, seed=7):
        ref = cli("dynamics", "--robot", robot, "--q", numbers(q), "--v", numbers(v))
        assert ref["implementation"] == "generated"
        pairs = [
            (d.mass_matrix(q), ref["M"]),
            (d.nonlinear_effects(q, v), ref["h"]),
            (d.gravity(q), ref["G"]),
            (d.foot_positions(q), ref["foot_positions"]),
            (d.foot_jacobians(q), ref["foot_jacobians"]),
            (d.foot_jdot_v(q, v), ref["foot_jdot_v"]),
            (d.leg_jacobian_determinants(q), ref["leg_jacobian_determinants"]),
        ]
        for ours, theirs in pairs:
            assert np.shape(ours) == np.shape(theirs)
            worst = max(worst, rel(ours, theirs))
    assert worst <= 1e-12, worst


@pytest.mark.parametrize("robot", ROBOTS)
def test_generated_equals_numeric(robot):
    model = quadbal.Model.builtin(robot)
    g, n = quadbal.Dynamics(model), quadbal.Dynamics(model, kind="numeric")
    assert (g.kind, n.kind) == ("generated", "numeric")
    for q, v in random_states(model, 10, seed=3):
        assert rel(g.mass_matrix(q), n.mass_matrix(q)) < 1e-9
        assert rel(g.nonlinear_effects(q, v), n.nonlinear_effects(q, v)) < 1e-9
        assert rel(g.foot_jacobians(q), n.foot_jacobians(q)) < 1e-9
        for stance in ["LF,RF,LH,RH", ["RF", "LH", "RH"], "LF,RH"]:
            assert rel(g.chi(stance, q), n.chi(stance, q)) < 1e-9
            assert rel(g.chidot_v(stance, q, v), n.chidot_v(stance, q, v)) < 1e-9


def solve_args(q, v, stance, controller):
    return ["solve", "--q", numbers(q), "--v", numbers(v), "--stance", stance, "--controller", controller]


@pytest.mark.parametrize("controller", ["qp", "pseudo-inverse"])
@pytest.mark.parametrize("stance", ["LF,RF,LH,RH", "RF,LH,RH"])
def test_a_step_equals_quadbal_solve(controller, stance, cli):
    model = quadbal.Model.builtin("starleth")
    for q, v in random_states(model, 4, seed=11):
        ref = cli(*solve_args(q, v, stance, controller))
        # A fresh controller, as `solve` builds one: the same solve, to the last bit.
        tick = quadbal.Controller(model, kind=controller).step(q, v, stance)
        assert tick.status == ref["status"]["kind"]
        assert tick.stance == ref["stance"].split(",")
        np.testing.assert_array_equal(tick.tau, ref["tau"])
        forces = tick.forces[[quadbal.legs().index(l) for l in tick.stance]]
        np.testing.assert_array_equal(forces, ref["forces"])
        np.testing.assert_array_equal(tick.qdd_ind, ref["qdd_ind"])
        if ref["cop"] is not None:
            np.testing.assert_array_equal(tick.cop, ref["cop"])


def test_settings_reach_the_controller_as_the_command_lines_flags(cli):
    model = quadbal.Model.builtin("go1")
    q, v = next(random_states(model, 1, seed=5))
    s = quadbal.Settings.for_model(model)
    s.friction_coefficient = 0.4
    s.friction_margin = 0.2
    s.torque_limits = False
    ref = cli("solve", "--robot", "go1", "--q", numbers(q), "--v", numbers(v),
              "--friction", "0.4", "--friction-margin", "0.2", "--no-torque-limits")
    tick = quadbal.Controller(model, s).step(q, v)
    np.testing.assert_array_equal(tick.tau, ref["tau"])
    assert s.friction_bound() == pytest.approx(0.4 * 0.8 / np.sqrt(2), rel=1e-15)


def test_defaults_are_a_real_robots_and_the_papers_are_reachable():
    model = quadbal.Model.builtin("starleth")
    s = quadbal.Settings.for_model(model)
    assert s.torque_limits and s.friction_margin == 0.1 and not s.strict
    p = quadbal.Settings.paper()
    assert not p.torque_limits and p.friction_margin == 0.0
    assert quadbal.Controller(model).settings.torque_limits


def test_the_controller_keeps_its_warm_start_between_steps():
    model = quadbal.Model.builtin("starleth")
    c = quadbal.Controller(model)
    q, v = model.nominal_q, np.zeros(18)
    # A fast body: the friction rows are active. The first tick has no previous active set and
    # starts cold, from the unconstrained minimiser; the active-set solver answers, not Clarabel.
    v[0], v[1] = 1.0, 0.5
    first = c.step(q, v)
    again = c.step(q, v)
    assert not first.warm_started and first.active_set_iterations > 0 and first.iterations == 0
    # The same data again: the previous tick's active set is the optimum's, no correction.
    assert again.warm_started and again.active_set_iterations == 0 and again.iterations == 0
    np.testing.assert_allclose(again.tau, first.tau, rtol=0, atol=1e-9)
    s = quadbal.Settings.for_model(model)
    s.solver.warm_start = False
    cold = quadbal.Controller(model, s)
    cold.step(q, v)
    tick = cold.step(q, v)
    assert not tick.warm_started and tick.active_set_iterations > 0
    np.testing.assert_allclose(tick.tau, first.tau, rtol=0, atol=1e-9)


def test_a_singular_stance_leg_holds_unless_strict():
    model = quadbal.Model.builtin("starleth")
    q = model.nominal_q.copy()
    q[6 + 3 + 2] = 0.0  # RF's knee straight
    tick = quadbal.Controller(model).step(q, np.zeros(18))
    assert tick.status == "singular_leg_hold"
    assert tick.status_detail["leg"] == "RF" and tick.status_detail["ratio"] < 0.05
    assert np.all(np.isfinite(tick.tau))
    assert tick.forces[:, 2].sum() == pytest.approx(model.total_mass * model.gravity, rel=1e-9)
    s = quadbal.Settings.for_model(model)
    s.strict = True
    with pytest.raises(quadbal.ControlError, match="stance leg RF is singular"):
        quadbal.Controller(model, s).step(q, np.zeros(18))


def test_arrays_are_numpy_in_numpy_out_and_lists_are_accepted():
    model = quadbal.Model.builtin("solo12")
    d = quadbal.Dynamics(model)
    q = model.nominal_q
    m = d.mass_matrix(list(q))
    assert isinstance(m, np.ndarray) and m.dtype == np.float64 and m.shape == (18, 18)
    assert d.foot_positions(q).shape == (4, 3) and d.foot_jacobians(q).shape == (12, 18)
    # A strided view is read correctly.
    big = np.zeros(36)
    big[::2] = q
    np.testing.assert_array_equal(d.mass_matrix(big[::2]), d.mass_matrix(q))
    tick = quadbal.Controller(model).step(q, [0] * 18, None)
    assert tick.tau.shape == (12,) and tick.forces.shape == (4, 3) and tick.cop.shape == (2,)


@pytest.mark.parametrize(
    "call, message",
    [
        (lambda d, c, q: d.mass_matrix(np.zeros(17)), r"q: expected shape \(18,\), got \[17\]"),
        (lambda d, c, q: d.mass_matrix(np.zeros((18, 1))), r"q: expected shape \(18,\)"),
        (lambda d, c, q: d.mass_matrix("eighteen"), "q: "),
        (lambda d, c, q: d.nonlinear_effects(q, np.full(18, np.nan)), r"v\[0\] = NaN is not finite"),
        (lambda d, c, q: c.step(np.where(np.arange(18) == 4, np.inf, q), np.zeros(18)), r"q\[4\] = inf is not finite"),
        (lambda d, c, q: c.step(q, np.zeros(18), "LF,XX"), "unknown leg `XX`"),
        (lambda d, c, q: c.step(q, np.zeros(18), ["LF", "RF", "front"]), "unknown leg `front`"),
        (lambda d, c, q: c.step(q, np.zeros(18), 42), "stance: expected"),
        (lambda d, c, q: d.chi("LF,RF", np.where(np.arange(18) == 8, 0.0, q)), "stance leg LF is singular"),
        (lambda d, c, q: quadbal.Reference(q, swing_feet={"XX": ([0, 0, 0],) * 3}), "unknown leg `XX`"),
        (lambda d, c, q: quadbal.Reference(q, swing_feet={"LF": ([0, 0, np.nan],) * 3}), r"position\[2\] = NaN"),
        (lambda d, c, q: quadbal.Dynamics(d.model, kind="symbolic"), "kind: `symbolic`"),
        (lambda d, c, q: quadbal.Controller(d.model, kind="lqr"), "kind: `lqr`"),
    ],
)
def test_bad_input_is_a_value_error_naming_it(call, message):
    model = quadbal.Model.builtin("starleth")
    d, c = quadbal.Dynamics(model), quadbal.Controller(model)
    with pytest.raises(ValueError, match=message):
        call(d, c, model.nominal_q)


def test_errors_are_quadbal_exceptions_with_the_rust_message(tmp_path):
    with pytest.raises(quadbal.ModelError, match="unknown robot `spot`"):
        quadbal.Model.builtin("spot")
    with pytest.raises(quadbal.ModelError, match="field"):
        quadbal.Model.from_toml("name = 'x'\nformat_version = 2\n")
    with pytest.raises(quadbal.ScenarioError, match="no-such-scenario"):
        quadbal.Scenario.load("no-such-scenario")
    s = quadbal.Settings.for_model(quadbal.Model.builtin("go1"))
    s.friction_margin = 1.5
    with pytest.raises(quadbal.ControlError, match="friction_margin"):
        quadbal.Controller(quadbal.Model.builtin("go1"), s)
    s.friction_margin = 0.1
    with pytest.raises(ValueError, match="friction_model: unknown variant `elliptic`"):
        s.friction_model = "elliptic"
    for e in (quadbal.ModelError, quadbal.ControlError, quadbal.ScenarioError, quadbal.SimulationError):
        assert issubclass(e, quadbal.QuadbalError)


def test_a_model_file_outside_the_build_runs_on_the_numeric_dynamics(tmp_path):
    from pathlib import Path

    src = Path(quadbal.Model.builtin("go1").path)
    repo = Path(__file__).resolve().parents[2]
    text = (repo / src).read_text().replace("name = \"go1\"", "name = \"go1_heavy\"", 1)
    model = quadbal.Model.from_toml(text, "go1_heavy.toml")
    assert model.name == "go1_heavy"
    with pytest.raises(quadbal.ModelError, match="no generated code") as e:
        quadbal.Dynamics(model)
    # The remedy is the package's: generate the code, then reinstall this package (a CLI
    # rebuild would not reach it).
    assert "put it at models/go1_heavy.toml and run `make codegen ROBOT=go1_heavy`" in str(e.value)
    assert "rebuild the Python package: `make python`" in str(e.value), str(e.value)
    c = quadbal.Controller(model, dynamics="numeric")
    assert c.step(model.nominal_q, np.zeros(18)).status == "solved"


def test_the_integral_action_of_the_settings_runs_between_steps():
    # The body 1 cm low and at rest: the real robot's defaults integrate the error from tick to
    # tick (the controller keeps the integral), so the same state gets growing z torque; the
    # paper's settings have no integral and repeat the same tick.
    model = quadbal.Model.builtin("starleth")
    q = model.nominal_q.copy()
    q[2] -= 0.01
    for settings, grows in [(quadbal.Settings.for_model(model), True), (quadbal.Settings.paper(), False)]:
        c = quadbal.Controller(model, settings, dt=0.001)
        fz = [c.step(q, np.zeros(18)).forces[:, 2].sum() for _ in range(50)]
        if grows:
            assert fz[-1] > fz[0] + 1.0 and all(b >= a for a, b in zip(fz, fz[1:])), fz[::10]
        else:
            assert max(fz) - min(fz) < 1e-9, fz[::10]
    with pytest.raises(ValueError, match="dt"):
        quadbal.Controller(model, dt=0.0)
