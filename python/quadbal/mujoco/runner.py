"""A scenario run with MuJoCo as the plant: `run(...)`, and `python -m quadbal.mujoco`."""

from __future__ import annotations

import argparse
import contextlib
import sys
import time

import mujoco

import quadbal

from .mjcf import ContactOptions
from .plant import MujocoPlant


def run(scenario, out=None, *, controller: str | None = None, robot: str | None = None,
        plots: bool = True, replay: bool = True, options: ContactOptions | None = None,
        friction_margin: float | None = None, torque_limits: bool | None = None) -> dict:
    """Runs `scenario` (a `quadbal.Scenario` or its name / path) on MuJoCo with the quadbal
    controller in the loop at the scenario's control rate. Writes `timeseries.csv`,
    `summary.json`, the 3-D `replay.html` and the figures into `out` if given; returns the summary (a dict, the
    fields of `summary.json`, `plant` = `mujoco`).

    The ground's friction is the scenario's (`[ground] friction_coefficient`, times its
    `[perturbation] ground_friction_scale`); the MuJoCo model is written from the robot's model
    file with the scenario's `[perturbation]` applied (`Scenario.plant_model`,
    `quadbal.mujoco.write_mjcf`) and saved as `model.xml` beside the outputs. The `[sensors]`
    noise and delay act between MuJoCo and the controller, as on the project's plants.

    MuJoCo logs its warnings into `MUJOCO_LOG.TXT` in the working directory by default; during
    the run it does not (it still prints them): a warning that stops the run (MuJoCo found the
    state unstable and reset it, `MujocoPlant.step`) is the run's recorded failure.
    """
    if not isinstance(scenario, quadbal.Scenario):
        scenario = quadbal.Scenario.load(str(scenario))
    if robot is not None:
        scenario = scenario.with_robot(robot)
    if controller is not None:
        scenario.controller = controller
    scenario.override_settings(friction_margin=friction_margin, torque_limits=torque_limits)
    # MuJoCo's ground decides which feet are down, as the compliant plant's does: the
    # simulation then waits for a swing foot to touch the ground before it counts as stance.
    scenario.plant = "compliant"
    sim = quadbal.Simulation(scenario)
    q0, v0 = sim.initial_state()
    mu = scenario.ground_friction
    opts = options or ContactOptions(friction=mu)
    plant = MujocoPlant(scenario.plant_model, q0, v0, friction=opts.friction,
                        ground_height=sim.ground_height, options=opts)
    with without_log_file():
        summary = sim.run(out=None if out is None else str(out), plots=plots, plant=plant, replay=replay)
    if out is not None:
        from pathlib import Path

        Path(out, "model.xml").write_text(plant.xml)
    return summary


@contextlib.contextmanager
def without_log_file():
    """MuJoCo's log handler without its file (`MUJOCO_LOG.TXT` in the working directory)
    inside the block, as it was after."""
    config = mujoco.MjLogConfig.get()
    was = config.logto_file
    config.logto_file = False
    config.set()
    try:
        yield
    finally:
        config = mujoco.MjLogConfig.get()
        config.logto_file = was
        config.set()


def _robot(name: str) -> str:
    """`--robot`: a robot compiled into the installed package (`quadbal.robots()`, as `quadbal
    simulate --robot` takes the command line's). For any other name the error is the package's,
    which says when the repository has the robot this package lacks (`make codegen` ran after
    the package was installed: reinstall it)."""
    if name in quadbal.robots():
        return name
    try:
        quadbal.Model.builtin(name)
    except quadbal.ModelError as e:
        raise argparse.ArgumentTypeError(str(e)) from None
    return name


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m quadbal.mujoco",
        description="Run a quadbal scenario with MuJoCo as the plant and the controller in the loop.",
    )
    p.add_argument("scenario", help="a shipped scenario (standing-push, oblique-push, walking-push) or a scenario file")
    p.add_argument("--out", required=True, help="output directory (timeseries.csv, summary.json, figures, model.xml)")
    p.add_argument("--controller", choices=["qp", "pseudo-inverse"], help="instead of the scenario's")
    p.add_argument("--robot", type=_robot, metavar="ROBOT",
                   help="instead of the scenario's: a robot compiled into this package, "
                        f"{', '.join(quadbal.robots())}")
    p.add_argument("--no-plots", action="store_true", help="skip the figures")
    p.add_argument("--no-replay", action="store_true", help="skip the 3-D replay (replay.html)")
    p.add_argument("--friction-margin", type=float,
                   help="the fraction of mu the QP keeps in reserve (default 0.1; 0: the paper's QP)")
    p.add_argument("--no-torque-limits", action="store_true",
                   help="leave out the QP's torque-limit rows (the paper has none)")
    args = p.parse_args(argv)
    start = time.perf_counter()
    try:
        s = run(args.scenario, args.out, controller=args.controller, robot=args.robot,
                plots=not args.no_plots, replay=not args.no_replay,
                friction_margin=args.friction_margin,
                torque_limits=False if args.no_torque_limits else None)
    except quadbal.QuadbalError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    wall = time.perf_counter() - start
    verdict = "recovered" if s["recovered"] else "NOT recovered (" + "; ".join(s["not_recovered_because"]) + ")"
    settle = "never" if s["settle_time_s"] is None else f"{s['settle_time_s']:.3f} s"
    print(
        f"{s['scenario']} ({s['robot']}) on mujoco with {s['controller']}: {verdict} "
        f"(settle {settle}, max error {s['max_position_error_m'] * 1e3:.1f} mm / "
        f"{s['max_angle_error_rad']:.4f} rad, slip {s['max_foot_slip_m'] * 1e3:.2f} mm, "
        f"max torque ratio {s['max_torque_ratio']:.2f}, {s['duration_s'] / wall:.1f}x real time)\n"
        f"wrote {args.out}"
    )
    return 0
