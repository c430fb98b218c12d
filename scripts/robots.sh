#!/usr/bin/env bash
# The paper's three scenarios on every shipped robot (pushes of 0.41 of each robot's weight,
# the crawl scaled to its height), both plants, both controllers: docs/figures/robots.md, the
# README's per-robot table.
#   scripts/robots.sh            (about 2 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/quadbal
runs=target/robots
rm -rf "$runs" && mkdir -p "$runs" docs/figures
for r in starleth solo12 go1 anymal_c hyq; do
  for s in standing-push oblique-push walking-push; do
    for p in rigid compliant; do
      for c in qp pseudo-inverse; do
        "$bin" simulate "$s" --robot "$r" --plant "$p" --controller "$c" --no-plots \
          --out "$runs/$r/$s-$p-$c" >/dev/null
      done
    done
  done
done
python3 scripts/summary_table.py --by-robot "$runs" > docs/figures/robots.md
echo "wrote docs/figures/robots.md"
