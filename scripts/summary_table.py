#!/usr/bin/env python3
"""Markdown table of the summary.json files under a directory (standard library only)."""

import json
import sys
from pathlib import Path


def by_robot(base):
    """One row per robot and scenario: the QP on both plants (the figures the compliant plant's,
    the torque ratio the larger of the two), the baseline's outcomes beside."""
    order = ["starleth", "solo12", "go1", "anymal_c", "hyq"]
    runs = {}
    for f in base.glob("*/*/summary.json"):
        s = json.loads(f.read_text())
        runs[(s["robot"], s["scenario"], s["plant"], s["controller"])] = s
    robots = sorted({k[0] for k in runs}, key=lambda r: order.index(r) if r in order else 99)

    def yes(s):
        return "yes" if s["recovered"] else "**no**"

    print("| robot | scenario | QP recovered (rigid / compliant) | settle (s) "
          "| max error (mm / rad) | max slip (mm) | max friction ratio | max torque / limit "
          "| baseline recovered (rigid / compliant) |")
    print("|---|---|---|---:|---:|---:|---:|---:|---|")
    for robot in robots:
        for scenario in ["standing-push", "oblique-push", "walking-push"]:
            qr, qc, br, bc = (runs[(robot, scenario, p, c)]
                              for c in ("qp", "pseudo-inverse") for p in ("rigid", "compliant"))
            settle = qc["settle_time_s"]
            print(f"| {robot} | {scenario} | {yes(qr)} / {yes(qc)} | "
                  f"{'-' if settle is None else f'{settle:.3f}'} | "
                  f"{qc['max_position_error_m'] * 1000:.1f} / {qc['max_angle_error_rad']:.4f} | "
                  f"{qc['max_foot_slip_m'] * 1000:.2f} | {qc['max_friction_ratio']:.3f} | "
                  f"{max(qr['max_torque_ratio'], qc['max_torque_ratio']):.2f} | "
                  f"{yes(br)} / {yes(bc)} |")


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
