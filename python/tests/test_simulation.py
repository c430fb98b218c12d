"""Scenarios and simulations from Python: the same run as `quadbal simulate`, the reference at
any time, and a plant written in Python driving the Rust simulation."""

from __future__ import annotations

import json
import subprocess

import numpy as np
import pytest

import quadbal
from conftest import CLI, REPO

# Fields that differ between two runs of the same simulation (wall time).
TIMING = {"qp_solve_us", "controller_tick_us", "realtime_factor", "wall_time_s", "plots"}


def without_timing(summary: dict) -> dict:
    return {k: v for k, v in summary.items() if k not in TIMING}


def test_a_simulation_equals_quadbal_simulate(tmp_path):
    out = tmp_path / "cli"
    subprocess.run([str(CLI), "simulate", "walking-push", "--plant", "compliant", "--out", str(out), "--no-plots"],
                   check=True, capture_output=True, cwd=REPO)
    cli = json.loads((out / "summary.json").read_text())
    s = quadbal.Scenario.load("walking-push")
    s.plant = "compliant"
    ours = quadbal.Simulation(s).run(out=tmp_path / "py", plots=False)
    assert without_timing(ours) == without_timing(cli)
    a = (out / "timeseries.csv").read_text().splitlines()
    b = (tmp_path / "py" / "timeseries.csv").read_text().splitlines()
    assert a[0] == b[0] and len(a) == len(b)


def test_a_simulation_runs_once():
    sim = quadbal.Simulation(quadbal.Scenario.load("standing-push"))
    assert sim.run(plots=False)["recovered"]
    with pytest.raises(RuntimeError, match="run already"):
        sim.run()


def test_the_gait_gives_the_stance_and_reference_at_any_time():
    g = quadbal.Gait(quadbal.Scenario.load("walking-push"))
    assert g.has_swing
    changes = g.contact_changes()
    stance, ref, swing = g.sample(0.0)
    assert stance == ["LF", "RF", "LH", "RH"] and swing is None
    mid = [t for t in changes][0] + 0.01
    stance, ref, swing = g.sample(mid)
    assert swing is not None and swing not in stance and len(stance) == 3
    assert swing in ref.swing_feet and ref.q.shape == (18,)
    with pytest.raises(ValueError, match="not finite"):
        g.sample(float("nan"))


def test_scenario_settings_and_push_are_the_robots():
    s = quadbal.Scenario.load("standing-push").with_robot("go1")
    m = quadbal.Model.builtin("go1")
    assert s.robot == "go1" and s.model.name == "go1"
    np.testing.assert_allclose(s.push.force, [0.4077471967380224 * m.total_mass * m.gravity, 0, 0], rtol=1e-14)
    assert s.settings().torque_limits and s.settings().friction_margin == 0.1
    assert s.ground_friction == m.friction_coefficient
    with pytest.raises(ValueError, match="plant"):
        s.plant = "mujoco"


def test_controller_settings_are_overridable_and_checked():
    s = quadbal.Scenario.load("standing-push")
    s.override_settings(friction_margin=0.0, torque_limits=False)
    st = s.settings()
    assert st.friction_margin == 0.0 and not st.torque_limits
    paper = quadbal.Simulation(s).run(plots=False)
    assert paper["controller_friction_bound"] == pytest.approx(0.25 / np.sqrt(2), rel=1e-15)
    s.override_settings(friction_margin=1.5)
    with pytest.raises(quadbal.ScenarioError, match="friction_margin"):
        quadbal.Simulation(s)


class Replay:
    """A plant that replays a built-in run's states, then raises: a Python plant's error must
    reach the caller."""

    name = "replay"

    def __init__(self, q0, fail_at):
        self.q, self.v, self.t = np.array(q0), np.zeros(18), 0.0
        self.fail_at = fail_at
        self.stances = []

    def state(self):
        return self.q, self.v, self.t

    def set_stance(self, legs):
        self.stances.append(list(legs))

    def step(self, tau, push, dt):
        if self.t >= self.fail_at:
            raise RuntimeError("the replay plant broke")
        self.t += dt
        feet = [{"contact": True, "force": [0.0, 0.0, 120.0], "slipping": False, "lift_off": False,
                 "slip": 0.0, "anchor": None} for _ in range(4)]
        return {"q": self.q, "v": self.v, "time": self.t, "substeps": 1, "feet": feet}


def test_an_exception_in_a_python_plant_reaches_the_caller(tmp_path):
    s = quadbal.Scenario.load("standing-push")
    sim = quadbal.Simulation(s)
    q0, _ = sim.initial_state()
    with pytest.raises(RuntimeError, match="the replay plant broke"):
        sim.run(out=tmp_path, plots=False, plant=Replay(q0, fail_at=0.05))
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["plant"] == "replay"
    assert "replay plant at t = 0.05" in summary["failure"] and "RuntimeError" in summary["failure"]


def test_a_python_plant_with_a_malformed_answer_is_named():
    class Broken(Replay):
        def step(self, tau, push, dt):
            out = super().step(tau, push, dt)
            del out["feet"]
            return out

    sim = quadbal.Simulation(quadbal.Scenario.load("standing-push"))
    q0, _ = sim.initial_state()
    with pytest.raises(KeyError, match="lacks `feet`"):
        sim.run(plant=Broken(q0, fail_at=1.0))
