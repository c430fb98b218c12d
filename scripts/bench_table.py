#!/usr/bin/env python3
"""Prints the medians of the criterion benchmarks as Markdown tables (standard library only).

    make bench && python3 scripts/bench_table.py [target/criterion]

For each benchmark group with `generated` and `numeric` members it shows the speed-up; for each
group with a `separate` member too (the fused calls `all_terms` and `contact_terms`, whose
`separate` member makes the generated calls they replace one by one), what the fused generated
call saves over the separate ones.
"""

import json
import platform
import sys
from pathlib import Path


def fmt(ns):
    return f"{ns / 1000:.2f} µs" if ns >= 1000 else f"{ns:.0f} ns"


def cpu():
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown CPU"


def scenario_duration(name):
    """The simulated time (s) of a shipped scenario, from its file."""
    import tomllib
    path = Path(__file__).resolve().parent.parent / "scenarios" / f"{name}.toml"
    return tomllib.loads(path.read_text())["duration"]


def main():
    base = Path(sys.argv[1] if len(sys.argv) > 1 else "target/criterion")
    medians = {}
    for est in sorted(base.glob("**/new/estimates.json")):
        parts = est.parent.parent.relative_to(base).parts
        medians[parts] = json.loads(est.read_text())["median"]["point_estimate"]
    if not medians:
        sys.exit(f"no criterion results under {base}: run `make bench` first")
    import os
    print(f"Machine: {cpu()}, {os.cpu_count()} cores; medians of criterion runs.\n")
    print("| benchmark | generated | numeric | speed-up |")
    print("|---|---:|---:|---:|")
    others = []
    fused = []
    for key, ns in medians.items():
        if "separate" in key:
            gen = tuple("generated" if p == "separate" else p for p in key)
            if gen in medians:
                fused.append(("/".join(p for p in key if p != "separate"), medians[gen], ns))
            else:
                others.append((key, ns))
        elif "generated" in key:
            other = tuple("numeric" if p == "generated" else p for p in key)
            name = "/".join(p for p in key if p != "generated")
            if other in medians:
                print(f"| {name} | {fmt(ns)} | {fmt(medians[other])} | {medians[other] / ns:.1f}x |")
            else:
                others.append((key, ns))
        elif "numeric" not in key:
            others.append((key, ns))
    if fused:
        print("\n| fused call | fused (generated) | separate calls (generated) | saved |")
        print("|---|---:|---:|---:|")
        for name, f, sep in fused:
            print(f"| {name} | {fmt(f)} | {fmt(sep)} | {100 * (1 - f / sep):.0f} % |")
    # Criterion stores the id `<name>/<plant>` of group `scenario` as `<name>_<plant>`.
    scenarios = [(k, ns) for k, ns in others if k[0] == "scenario" and len(k) == 2]
    if scenarios:
        print("\n| scenario | plant | simulation loop | real-time factor |")
        print("|---|---|---:|---:|")
        for (_, id_), ns in scenarios:
            name, plant = id_.rsplit("_", 1)
            duration = scenario_duration(name)
            print(f"| {name} | {plant} | {ns / 1e6:.1f} ms | {duration / (ns * 1e-9):.0f}x |")
        others = [x for x in others if x not in scenarios]
    if others:
        print("\n| benchmark | median |")
        print("|---|---:|")
        for key, ns in others:
            print(f"| {'/'.join(key)} | {fmt(ns)} |")


if __name__ == "__main__":
    main()
