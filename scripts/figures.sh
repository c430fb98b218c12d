#!/usr/bin/env bash
# Regenerates the figures the README embeds (docs/figures/) and the summaries behind its table.
# Runs the three scenarios on both plants with both controllers, then the capability map of the
# paper's robot and, coarser, the map of every robot on one plot.
#   scripts/figures.sh            (about 4 minutes on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/quadbal
runs=target/figures
rm -rf "$runs" && mkdir -p "$runs" docs/figures
for s in standing-push oblique-push walking-push; do
  for p in rigid compliant; do
    for c in qp pseudo-inverse; do
      "$bin" simulate "$s" --plant "$p" --controller "$c" --out "$runs/$s-$p-$c" | sed -n 1p
    done
  done
done
"$bin" sweep --out "$runs/capability" 2>/dev/null
# Every robot of the build, weight-normalised, at a coarse setting (8 directions, 0.05 weights,
# 2 push times in the swing): the comparison, not each robot's detail.
"$bin" sweep --robot all --controller qp --directions 8 --resolution 0.05 --swing-pushes 2 \
  --out "$runs/capability-robots" 2>/dev/null
# The README shows the standing push on the rigid plant (what its first command runs), the other
# scenarios on the compliant plant (feet can slip there) and the capability map.
keep() { cp "$runs/$1/$2.png" "docs/figures/$1-$2.png"; }
# Only this script's own figures (the replay's and the robustness map's have their own scripts).
rm -f docs/figures/{standing,oblique,walking}-push-*.png docs/figures/capability-*.png
for f in body_pose accelerations joint_torques contact_forces cop; do keep standing-push-rigid-qp "$f"; done
for f in body_pose contact_forces cop; do keep oblique-push-compliant-qp "$f"; done
for f in body_pose swing_tip swing_accelerations contact_forces cop; do keep walking-push-compliant-qp "$f"; done
keep standing-push-compliant-pseudo-inverse contact_forces
for f in capability-starleth.png capability-starleth-swing.png capability.csv; do
  cp "$runs/capability/$f" "docs/figures/$f"
done
cp "$runs/capability-robots/capability-robots.png" docs/figures/capability-robots.png
cp "$runs/capability-robots/capability.csv" docs/figures/capability-robots.csv
python3 scripts/capability_table.py docs/figures/capability-robots.csv > docs/figures/capability-robots.md
python3 scripts/summary_table.py "$runs" > docs/figures/summaries.md
echo "wrote docs/figures"
