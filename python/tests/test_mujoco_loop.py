"""The controller in the loop of MuJoCo: the standing and oblique pushes recover by the recovery
criteria (docs/method.md, section 6) with the QP controller, the pseudo-inverse baseline does not, the walking push is
reported, no tick commands more than the model's torque limits, and the outputs are those of
`quadbal simulate` (the same CSV columns and summary fields, the figures)."""

from __future__ import annotations

import csv
import json
import subprocess

import pytest

import quadbal
import quadbal.mujoco
from conftest import CLI, REPO


def run(tmp_path, name, controller="qp", plots=False, robot=None):
    out = tmp_path / f"{name}-{controller}-{robot or 'starleth'}"
    s = quadbal.mujoco.run(name, out, controller=controller, plots=plots, robot=robot)
    return s, out


@pytest.mark.parametrize("name", ["standing-push", "oblique-push", "walking-push"])
def test_the_qp_controller_recovers_in_mujoco(tmp_path, name):
    s, out = run(tmp_path, name)
    print(f"\n{name} on MuJoCo: recovered {s['recovered']}, settle {s['settle_time_s']}, "
          f"max error {s['max_position_error_m'] * 1e3:.1f} mm / {s['max_angle_error_rad']:.4f} rad, "
          f"slip {s['max_foot_slip_m'] * 1e3:.2f} mm, min Fz {s['min_normal_force_n']:.1f} N, "
          f"torque ratio {s['max_torque_ratio']:.2f}, {s['realtime_factor']:.1f}x real time")
    assert s["plant"] == "mujoco" and s["failure"] is None
    assert s["recovered"], s["not_recovered_because"]
    assert s["friction_coefficient"] == quadbal.Scenario.load(name).ground_friction
    # Torque limits are rows of the QP: no tick asked for more.
    assert s["max_torque_ratio"] <= 1.0 + 1e-6
    assert (out / "model.xml").read_text().startswith("<mujoco")


def test_the_baseline_does_not_recover_in_mujoco(tmp_path):
    s, _ = run(tmp_path, "standing-push", controller="pseudo-inverse")
    assert not s["recovered"]
    assert any("slipped" in why or "lifted off" in why for why in s["not_recovered_because"]), s


def test_mujocos_reset_of_an_unstable_state_stops_the_run(tmp_path, monkeypatch):
    """The baseline's oblique push drives MuJoCo's accelerations to NaN (at about 0.8-1.2 s:
    the baseline is unstable there, so the moment depends on the last bits of the dynamics),
    where MuJoCo resets its state to the model's reference pose. That used to come back as the
    next state, a body 7 mm above the ground and level, which the simulation took for a fall;
    now the step fails, the run stops with MuJoCo's warning, and the record ends on the state
    before, with the torques (thousands to millions of times the model's limits) that MuJoCo
    could not step under."""
    monkeypatch.chdir(tmp_path)
    s, out = run(tmp_path, "oblique-push", controller="pseudo-inverse")
    failure = s["failure"]
    t = s["stopped_at_s"]
    assert 0.5 < t < 2.0, s
    assert failure.startswith(f"plant at t = {t:.3f} s: mujoco plant at t = "), failure
    assert f"MuJoCo reset its state in the step from t = {t:.4f} s: Nan, Inf or huge value in QACC" in failure, failure
    with open(out / "timeseries.csv") as f:
        rows = list(csv.DictReader(f))
    last = rows[-1]
    # The state the failed step started from, still standing (not MuJoCo's reset pose), with
    # the command MuJoCo could not step under and nothing of a step.
    assert float(last["t"]) == pytest.approx(t) and last["qp_status"] == "unconstrained"
    assert last["F_LF_z"] == "" and last["cop_margin"] == ""
    # Thousands to millions of times the limits, as the blow-up's moment varies.
    assert s["max_torque_ratio"] > 1e3, s["max_torque_ratio"]
    assert float(last["q_z"]) > 0.2, last["q_z"]
    assert float(rows[-2]["q_z"]) == pytest.approx(float(last["q_z"]), abs=0.05)
    # MuJoCo printed the warning; it wrote no MUJOCO_LOG.TXT into the working directory.
    assert not (tmp_path / "MUJOCO_LOG.TXT").exists()


def test_the_outputs_are_those_of_quadbal_simulate(tmp_path):
    s, out = run(tmp_path, "standing-push", plots=True)
    ref = tmp_path / "cli"
    subprocess.run([str(CLI), "simulate", "standing-push", "--plant", "compliant", "--out", str(ref)],
                   check=True, capture_output=True, cwd=REPO)
    with open(out / "timeseries.csv") as a, open(ref / "timeseries.csv") as b:
        assert next(csv.reader(a)) == next(csv.reader(b))
    ours = json.loads((out / "summary.json").read_text())
    theirs = json.loads((ref / "summary.json").read_text())
    assert ours.keys() == theirs.keys()
    assert ours == s
    assert sorted(ours["plots"]) == sorted(theirs["plots"])
    # The 3-D replay of the MuJoCo run, as quadbal simulate writes one.
    assert ours["replay"] == theirs["replay"] == "replay.html"
    assert (out / "replay.html").stat().st_size > 100_000
    for png in ours["plots"]:
        assert (out / png).stat().st_size > 1000


def test_another_robot_recovers_in_mujoco(tmp_path):
    s, _ = run(tmp_path, "standing-push", robot="go1")
    assert s["robot"] == "go1"
    assert s["recovered"], s["not_recovered_because"]
    assert s["max_torque_ratio"] <= 1.0 + 1e-6


def test_the_runner_takes_every_robot_of_the_package_and_explains_any_other(capsys):
    # The choices are the package's (quadbal.robots()), not a list of its own: a robot added by
    # `make codegen` is taken once the package is reinstalled (make test-new-robot runs that).
    from quadbal.mujoco.runner import _robot

    assert [_robot(r) for r in quadbal.robots()] == quadbal.robots()
    with pytest.raises(SystemExit) as e:
        quadbal.mujoco.runner.main(["standing-push", "--out", "x", "--robot", "spot"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "argument --robot: unknown robot `spot` (this build has: " in err, err
    assert all(r in err for r in quadbal.robots()), err


@pytest.mark.parametrize("name", ["payload-10kg", "com-y-2cm"])
def test_a_perturbed_robot_recovers_in_mujoco(tmp_path, name):
    # [perturbation] reaches MuJoCo's model (the plant's robot), not the controller's.
    path = REPO / "scenarios" / "robust" / f"{name}.toml"
    scenario = quadbal.Scenario.load(str(path))
    nominal, plant = scenario.model, scenario.plant_model
    if name == "payload-10kg":
        assert plant.total_mass == pytest.approx(nominal.total_mass + 10.0, rel=1e-12)
    s = quadbal.mujoco.run(scenario, tmp_path / name, plots=False, replay=False)
    import mujoco

    m = mujoco.MjModel.from_xml_path(str(tmp_path / name / "model.xml"))
    assert m.body_subtreemass[1] == pytest.approx(plant.total_mass, rel=1e-12)
    assert s["recovered"], s["not_recovered_because"]
    assert s["perturbation"] is not None


def test_each_feet_force_is_the_sum_of_its_contact_forces():
    # The plant reads a foot's force as MuJoCo's external force on the foot's body; that is
    # right only while the foot sphere is the body's one contact and nothing else pushes it.
    # Along the oblique push (before, during and after it) it equals summing mj_contactForce
    # over the foot's contacts, in the world frame.
    import mujoco
    import numpy as np

    from quadbal.mujoco import MujocoPlant

    scenario = quadbal.Scenario.load("oblique-push")
    scenario.plant = "compliant"
    sim = quadbal.Simulation(scenario)
    q0, v0 = sim.initial_state()
    worst = []

    class Checked(MujocoPlant):
        def step(self, tau, push, dt):
            out = super().step(tau, push, dt)
            f6 = np.zeros(6)
            summed = np.zeros((4, 3))
            for k in range(self.data.ncon):
                c = self.data.contact[k]
                mujoco.mj_contactForce(self.model, self.data, k, f6)
                world = np.asarray(c.frame).reshape(3, 3).T @ f6[:3]
                for i, g in enumerate(self._feet):
                    if c.geom2 == g:
                        summed[i] += world
                    elif c.geom1 == g:
                        summed[i] -= world
            reported = np.array([foot["force"] for foot in out["feet"]])
            worst.append(np.abs(reported - summed).max())
            return out

    plant = Checked(scenario.model, q0, v0, friction=scenario.ground_friction,
                    ground_height=sim.ground_height)
    s = sim.run(plant=plant, plots=False, replay=False)
    assert s["recovered"]
    assert len(worst) == 3000 and max(worst) <= 1e-9, max(worst)
