#!/usr/bin/env python3
"""Markdown table of the summary.json files under a directory (standard library only)."""

import json
import sys
from pathlib import Path


def main():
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
