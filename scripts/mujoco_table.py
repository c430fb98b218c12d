#!/usr/bin/env python3
"""The README's MuJoCo table (docs/figures/mujoco.md): every shipped scenario on MuJoCo with the
controller in the loop, next to the same run on the project's compliant plant. The paper's robot
with both controllers, the other robots with the QP controller. About a minute on 2 cores.

    .venv/bin/python scripts/mujoco_table.py > docs/figures/mujoco.md   (after `make python`)
"""

from __future__ import annotations

import quadbal
import quadbal.mujoco

SCENARIOS = ["standing-push", "oblique-push", "walking-push"]


def fmt(s: dict) -> list[str]:
    settle = "-" if s["settle_time_s"] is None else f"{s['settle_time_s']:.3f}"
    return [
        "yes" if s["recovered"] else "**no**",
        settle,
        f"{s['max_position_error_m'] * 1e3:.1f} / {s['max_angle_error_rad']:.4f}",
        f"{s['max_foot_slip_m'] * 1e3:.2f}",
        f"{s['min_normal_force_n']:.1f}",
        f"{s['max_torque_ratio']:.2f}",
        "yes" if s["lift_off"] else "no",
    ]


def main() -> None:
    print("| robot | scenario | controller | plant | recovered | settle (s) | max error (mm / rad) "
          "| max slip (mm) | min F_z (N) | max torque / limit | lift-off |")
    print("|---|---|---|---|---|---:|---:|---:|---:|---:|---|")
    for robot in quadbal.robots():
        controllers = ["qp", "pseudo-inverse"] if robot == "starleth" else ["qp"]
        for name in SCENARIOS:
            for controller in controllers:
                m = quadbal.mujoco.run(name, None, robot=robot, controller=controller, plots=False)
                s = quadbal.Scenario.load(name).with_robot(robot)
                s.plant, s.controller = "compliant", controller
                c = quadbal.Simulation(s).run(plots=False)
                for plant, summary in [("MuJoCo", m), ("compliant", c)]:
                    cells = [robot, name, controller, plant, *fmt(summary)]
                    print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
