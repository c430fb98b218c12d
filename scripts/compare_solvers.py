#!/usr/bin/env python3
"""Runs the paper's three scenarios on both plants and every robot with two `quadbal` binaries
(before and after a change of the QP solver) and compares their outputs.

    python3 scripts/compare_solvers.py OLD_BIN NEW_BIN [--out DIR] [--robot R ...] [--plant P ...]

For each run: the verdict (`recovered`, `not_recovered_because`, the settle time, every
figure of `summary.json` but the wall times and the status counts, which are printed), and
the largest absolute difference of timeseries.csv between the two, per column group: the
state (q, v), the commanded torques (tau), the plant's and the controller's contact forces
(F, Fcmd), the admissible accelerations (qdd_adm). Timing columns and the status/iteration
columns are not compared (they differ by construction). Exit status 1 if any verdict differs.

Only the standard library: no virtual environment needed.
"""

import argparse
import csv
import json
import math
import subprocess
import sys
from pathlib import Path

SCENARIOS = ["standing-push", "oblique-push", "walking-push"]
PLANTS = ["rigid", "compliant"]
ROBOTS = ["starleth", "anymal_c", "go1", "hyq", "solo12"]
GROUPS = {
    "state": ("q_", "v_"),
    "tau": ("tau_",),
    "F_plant": ("F_",),
    "F_cmd": ("Fcmd_",),
    "qdd_adm": ("qdd_adm_",),
}
# Summary fields that are wall times or solver bookkeeping, not outcomes.
SKIP = {"qp_solve_us", "controller_tick_us", "realtime_factor", "wall_time_s", "qp_status", "plots", "replay"}


def run(binary, scenario, plant, robot, out):
    cmd = [binary, "simulate", scenario, "--plant", plant, "--robot", robot, "--out", str(out),
           "--no-plots", "--no-replay"]
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    summary = json.loads((out / "summary.json").read_text())
    with open(out / "timeseries.csv", newline="") as f:
        rows = list(csv.reader(f))
    return summary, rows[0], rows[1:]


def num(s):
    return float(s) if s not in ("", "nan") else math.nan


def group_of(col):
    for g, prefixes in GROUPS.items():
        if any(col.startswith(p) for p in prefixes) and not col.startswith("qd_"):
            if g == "F_plant" and col.startswith("Fcmd_"):
                continue
            return g
    return None


def diff_series(h_old, r_old, h_new, r_new):
    """Largest |new - old| per group over the common ticks; NaN on both sides counts 0."""
    assert h_old == h_new, "the CSV headers differ"
    worst = {g: 0.0 for g in GROUPS}
    where = {g: "" for g in GROUPS}
    for row_o, row_n in zip(r_old, r_new):
        for k, col in enumerate(h_old):
            g = group_of(col)
            if g is None:
                continue
            a, b = num(row_o[k]), num(row_n[k])
            if math.isnan(a) and math.isnan(b):
                continue
            d = abs(a - b) if not (math.isnan(a) or math.isnan(b)) else math.inf
            if d > worst[g]:
                worst[g] = d
                where[g] = f"{col} at t={row_o[0]}"
    return worst, where, len(r_old) != len(r_new)


def outcome(summary):
    return {k: v for k, v in summary.items() if k not in SKIP}


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("old")
    p.add_argument("new")
    p.add_argument("--out", default="target/compare-solvers")
    p.add_argument("--robot", action="append")
    p.add_argument("--plant", action="append")
    a = p.parse_args()
    out = Path(a.out)
    verdicts_differ = False
    print("| scenario | plant | robot | recovered old / new | settle old / new (s) | max abs diff: state | tau (N m) | F plant (N) | F cmd (N) | qdd_adm | other summary fields that differ | statuses new |")
    print("|---|---|---|---|---|---:|---:|---:|---:|---:|---|---|")
    for scenario in SCENARIOS:
        for plant in a.plant or PLANTS:
            for robot in a.robot or ROBOTS:
                tag = f"{scenario}-{plant}-{robot}"
                so, ho, ro = run(a.old, scenario, plant, robot, out / "old" / tag)
                sn, hn, rn = run(a.new, scenario, plant, robot, out / "new" / tag)
                worst, where, length = diff_series(ho, ro, hn, rn)
                oo, on = outcome(so), outcome(sn)
                changed = []
                for k in oo:
                    if oo[k] != on.get(k):
                        x, y = oo[k], on.get(k)
                        if isinstance(x, float) and isinstance(y, float):
                            changed.append(f"{k} {y - x:+.2e}")
                        else:
                            changed.append(f"{k}: {x} -> {y}")
                same = (so["recovered"] == sn["recovered"]
                        and so["not_recovered_because"] == sn["not_recovered_because"])
                verdicts_differ |= not same
                statuses = {k: v for k, v in sn["qp_status"].items() if v}
                print(f"| {scenario} | {plant} | {robot} | {so['recovered']} / {sn['recovered']}"
                      f"{'' if same else ' **DIFFERS**'} | {so['settle_time_s']} / {sn['settle_time_s']} | "
                      + " | ".join(f"{worst[g]:.1e}" for g in GROUPS)
                      + f" | {'; '.join(changed) or '-'}{' (lengths differ)' if length else ''}"
                      + f" | {statuses} |")
                sys.stdout.flush()
                for g in GROUPS:
                    if worst[g] > 1e-6:
                        print(f"<!-- {tag}: largest {g} difference at {where[g]} -->")
    if verdicts_differ:
        print("verdicts differ", file=sys.stderr)
        sys.exit(1)


if __name__ == "__main__":
    main()
