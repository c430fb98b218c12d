#!/usr/bin/env python3
"""Markdown table of the summary.json files under a directory (standard library only)."""

import json
import sys
from pathlib import Path


def by_robot(base):
    """One row per robot, scenario and plant: the QP's outcome beside the baseline's."""
    order = {r: i for i, r in enumerate(["starleth", "solo12", "go1", "anymal_c", "hyq"])}
    runs = {}
    for f in base.glob("*/*/summary.json"):
        s = json.loads(f.read_text())
        runs[(s["robot"], s["scenario"], s["plant"], s["controller"])] = s
    print("| robot | scenario | plant | QP: recovered | settle (s) | max error (mm / rad) "
          "| max friction ratio | max slip (mm) | max torque / limit "
          "| pseudo-inverse: recovered | its friction ratio | its slip (mm) |")
    print("|---|---|---|---|---:|---:|---:|---:|---:|---|---:|---:|")
    keys = sorted({k[:3] for k in runs}, key=lambda k: (order.get(k[0], 99), k[1], k[2]))

    def ratio(x):
        return "inf" if x is None else f"{x:.3f}"

    for robot, scenario, plant in keys:
        q = runs[(robot, scenario, plant, "qp")]
        b = runs[(robot, scenario, plant, "pseudo-inverse")]
        settle = q["settle_time_s"]
        base = "yes" if b["recovered"] else ("**no**, fell" if b["failure"] else "**no**")
        print(f"| {robot} | {scenario} | {plant} | {'yes' if q['recovered'] else '**no**'} | "
              f"{'-' if settle is None else f'{settle:.3f}'} | "
              f"{q['max_position_error_m'] * 1000:.1f} / {q['max_angle_error_rad']:.4f} | "
              f"{ratio(q['max_friction_ratio'])} | {q['max_foot_slip_m'] * 1000:.2f} | "
              f"{q['max_torque_ratio']:.2f} | {base} | {ratio(b['max_friction_ratio'])} | "
              f"{b['max_foot_slip_m'] * 1000:.1f} |")


def main():
    if sys.argv[1:2] == ["--by-robot"]:
        by_robot(Path(sys.argv[2] if len(sys.argv) > 2 else "target/robots"))
        return
    base = Path(sys.argv[1] if len(sys.argv) > 1 else "target/figures")
    print("| scenario | plant | controller | recovered | settle (s) | max error (mm / rad) "
          "| max friction ratio | min F_z (N) | min COP margin (mm) | max slip (mm) | lift-off "
          "| QP solve median / p99 (µs) | real-time factor |")
    print("|---|---|---|---|---:|---:|---:|---:|---:|---:|---|---:|---:|")
    for f in sorted(base.glob("*/summary.json")):
        s = json.loads(f.read_text())
        settle = s["settle_time_s"]
        qp = s["qp_solve_us"]

        def num(x, scale=1.0, fmt=".1f"):
            # Rounded first, then + 0.0: a value that rounds to zero prints "0.0", not "-0.0".
            return "-" if x is None else format(round(scale * x, int(fmt[1:-1])) + 0.0, fmt)

        print(f"| {s['scenario']} | {s['plant']} | {s['controller']} | "
              f"{'yes' if s['recovered'] else '**no**'} | "
              f"{'-' if settle is None else f'{settle:.3f}'} | "
              f"{num(s['max_position_error_m'], 1000)} / {num(s['max_angle_error_rad'], 1, '.4f')} | "
              f"{num(s['max_friction_ratio'], 1, '.3f')} | {num(s['min_normal_force_n'])} | "
              f"{num(s['min_cop_margin_m'], 1000)} | {num(s['max_foot_slip_m'], 1000, '.2f')} | "
              f"{'yes' if s['lift_off'] else 'no'} | {qp['median']:.0f} / {qp['p99']:.0f} | "
              f"{s['realtime_factor']:.0f}x |")


if __name__ == "__main__":
    main()
