#!/usr/bin/env python3
"""The per-robot figures the README quotes from a capability map of several robots: the weakest
and the mean push (in weights) standing and during the swing, from the map's capability.csv.
   python3 scripts/capability_table.py docs/figures/capability-robots.csv > docs/figures/capability-robots.md
(scripts/figures.sh runs it after the map, so the table and the plot come from one run)."""
import csv
import sys
from collections import defaultdict


def main(path):
    pushes = defaultdict(lambda: defaultdict(list))
    weights = {}
    for row in csv.DictReader(open(path, newline="")):
        case = "standing" if row["case"] == "standing" else "swing"
        pushes[row["robot"]][case].append((float(row["max_push_weights"]), float(row["direction_deg"])))
        weights[row["robot"]] = float(row["weight_n"])
    print("# Push-recovery limits per robot\n")
    print(f"Written by `scripts/capability_table.py` from `{path}` (`scripts/figures.sh`): the")
    print("largest push each robot recovers from, in its own weights, over the map's directions;")
    print("the swing columns over every push time during a crawl's swing.\n")
    print("| robot | weight (N) | standing: weakest (direction) | standing: mean | swing: weakest (direction) | swing: mean |")
    print("|---|---:|---:|---:|---:|---:|")
    for robot in sorted(pushes):
        cells = [robot, f"{weights[robot]:.1f}"]
        for case in ("standing", "swing"):
            values = pushes[robot][case]
            low, direction = min(values)
            cells += [f"{low:.2f} ({direction:g}°)", f"{sum(v for v, _ in values) / len(values):.2f}"]
        print("| " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main(sys.argv[1])
