#!/usr/bin/env python3
"""Prints the tick set of every robot as a Markdown table (standard library only): the generated
code's one call the tick makes (`tick_terms`) and the two it made before (`all_terms` +
`contact_terms`) and the numeric RNEA/CRBA (criterion, benches/robots.rs) beside Pinocchio's
C++ (scripts/bench_pinocchio.sh), with each model's total mass and the CasADi instructions of
the generated tick function.

    make bench-robots
    python3 scripts/bench_robots.py [target/criterion] [target/bench-pinocchio/results.txt]

The tick set is M, h, the feet's positions and Jacobians, det J_L, chi and chidot v with four
feet in stance; Pinocchio's has no chi and chidot v, so it does less than quadbal's. A robot
without a Pinocchio time shows a dash.
"""

import json
import os
import re
import sys
import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
LINKS = ("hip", "thigh", "shank")
# The generated functions the tick set calls, as named in each module's doc table.
TICK_FUNCTIONS = ("contact::stance_lf_rf_lh_rh::tick_terms",)


def total_mass(model):
    return model["body"]["mass"] + sum(leg[link]["mass"] for leg in model["legs"].values()
                                       for link in LINKS)


def casadi_instructions(robot):
    text = (ROOT / "generated" / "robots" / robot / "src" / "lib.rs").read_text()
    total = 0
    for name in TICK_FUNCTIONS:
        m = re.search(rf"^//! \| `{re.escape(name)}` \| (\d+) \|", text, re.MULTILINE)
        if not m:
            sys.exit(f"generated/robots/{robot}/src/lib.rs: no `{name}` in its doc table")
        total += int(m.group(1))
    return total


def criterion_median(base, implementation, robot, group="robot_tick_set"):
    est = base / group / implementation / robot / "new" / "estimates.json"
    if not est.exists():
        sys.exit(f"no {est}: run `cargo bench -p quadbal --bench robots` first")
    return json.loads(est.read_text())["median"]["point_estimate"]


def pinocchio_medians(path):
    if not path.exists():
        sys.exit(f"no {path}: run `scripts/bench_pinocchio.sh` first")
    medians, notes = {}, []
    for line in path.read_text().splitlines():
        if line.startswith("#"):
            notes.append(line.lstrip("# "))
        elif line.strip():
            robot, ns = line.split()
            medians[robot] = float(ns)
    return medians, notes


def cpu():
    for line in Path("/proc/cpuinfo").read_text().splitlines():
        if line.startswith("model name"):
            return line.split(":", 1)[1].strip()
    return "unknown CPU"


def load():
    return " ".join(Path("/proc/loadavg").read_text().split()[:3])


def main():
    base = Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")
    pin_path = Path(sys.argv[2] if len(sys.argv) > 2 else "target/bench-pinocchio/results.txt")
    pinocchio, notes = pinocchio_medians(pin_path)
    print(f"Machine: {cpu()}, {os.cpu_count()} cores, load average {load()}. Medians: "
          f"criterion (generated, numeric); Pinocchio: {'; '.join(notes[:2])}.\n")
    print("| robot | total mass | generated `tick_terms` | generated `all_terms` + "
          "`contact_terms` | numeric RNEA/CRBA | Pinocchio C++ | `tick_terms` vs Pinocchio "
          "| CasADi instructions (`tick_terms`) |")
    print("|---|---:|---:|---:|---:|---:|---:|---:|")
    for path in sorted((ROOT / "models").glob("*.toml")):
        robot = path.stem
        model = tomllib.loads(path.read_text())
        fused = criterion_median(base, "fused", model["name"])
        gen = criterion_median(base, "generated", model["name"])
        num = criterion_median(base, "numeric", model["name"])
        pin = pinocchio.get(robot)
        pin_cols = f"{pin / 1000:.2f} µs | {pin / fused:.1f}x" if pin else "– | –"
        print(f"| {robot} | {total_mass(model):.2f} kg | {fused / 1000:.2f} µs "
              f"| {gen / 1000:.2f} µs | {num / 1000:.2f} µs | {pin_cols} "
              f"| {casadi_instructions(robot)} |")
    # The controller and the compliant plant, per robot (benches/robots.rs's other groups).
    print("\n| robot | control tick, random states | control tick, standing-push trajectory "
          "| standing push, compliant plant | walking push, compliant plant |")
    print("|---|---:|---:|---:|---:|")
    for path in sorted((ROOT / "models").glob("*.toml")):
        robot = tomllib.loads(path.read_text())["name"]
        tick = [criterion_median(base, k, robot, "robot_control_tick")
                for k in ("random", "trajectory")]
        # 3 s simulated per run: the real-time factor is 3 s over the run's wall time.
        rtf = [3e9 / criterion_median(base, k, robot, "robot_compliant_run")
               for k in ("standing-push", "walking-push")]
        print(f"| {robot} | {tick[0] / 1000:.1f} µs | {tick[1] / 1000:.1f} µs "
              f"| {rtf[0]:.0f}x real time | {rtf[1]:.0f}x real time |")


if __name__ == "__main__":
    main()
