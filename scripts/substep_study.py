#!/usr/bin/env python3
"""How the compliant plant's results depend on its substep (standard library only).

    cargo build --release && python3 scripts/substep_study.py [--out target/substep-study]

Runs each shipped scenario on the compliant plant with the QP controller at several substeps
and compares each run with the finest one (1/32 ms): the largest body position and orientation
difference over the run, the largest foot slip, and the real-time factor of the run. Prints a
Markdown table (the one in the README's *Simulation* section).
"""

import argparse
import csv
import json
import math
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
SCENARIOS = ["standing-push", "oblique-push", "walking-push"]
SUBSTEPS = [1 / 32000, 1e-4, 2.5e-4, 5e-4, 1e-3]
BODY = ["x", "y", "z", "yaw", "pitch", "roll"]


def run(binary, scenario, substep, out):
    text = (ROOT / "scenarios" / f"{scenario}.toml").read_text()
    text, n = re.subn(r"(?m)^compliant_substep = \S+", f"compliant_substep = {substep!r}", text)
    if n != 1:
        sys.exit(f"{scenario}.toml: no compliant_substep line")
    text = re.sub(r'(?m)^plant = "\w+"', 'plant = "compliant"', text)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"{scenario}-{substep:.3e}.toml"
    path.write_text(text)
    result = out / path.stem
    subprocess.run([binary, "simulate", str(path), "--no-plots", "--out", str(result)],
                   check=True, stdout=subprocess.DEVNULL)
    summary = json.loads((result / "summary.json").read_text())
    with open(result / "timeseries.csv", newline="") as f:
        rows = [[float(r[f"q_{k}"]) for k in BODY] for r in csv.DictReader(f)]
    return summary, rows


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default=str(ROOT / "target" / "substep-study"))
    parser.add_argument("--bin", default=str(ROOT / "target" / "release" / "quadbal"))
    args = parser.parse_args()
    out = Path(args.out)
    print("| scenario | substep (ms) | body position vs finest (µm) | orientation vs finest "
          "(µrad) | max slip (mm) | recovered | real-time factor |")
    print("|---|---:|---:|---:|---:|---|---:|")
    for scenario in SCENARIOS:
        runs = [(h, *run(args.bin, scenario, h, out)) for h in SUBSTEPS]
        _, _, finest = runs[0]
        for h, summary, rows in runs:
            dp = max(math.dist(a[:3], b[:3]) for a, b in zip(rows, finest))
            da = max(abs(x - y) for a, b in zip(rows, finest) for x, y in zip(a[3:], b[3:]))
            print(f"| {scenario} | {h * 1e3:.4g} | {dp * 1e6:.1f} | {da * 1e6:.1f} | "
                  f"{summary['max_foot_slip_m'] * 1e3:.3f} | "
                  f"{'yes' if summary['recovered'] else '**no**'} | "
                  f"{summary['realtime_factor']:.0f}x |")


if __name__ == "__main__":
    main()
