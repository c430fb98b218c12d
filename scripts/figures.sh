#!/usr/bin/env bash
# Regenerates the figures the README embeds (docs/figures/) and the summaries behind its table.
# Runs the three scenarios on both plants with both controllers, then the capability sweep.
#   scripts/figures.sh            (about 3 minutes on 2 cores)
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
# The README shows the standing push on the rigid plant (what its first command runs), the other
# scenarios on the compliant plant (feet can slip there) and the capability map.
keep() { cp "$runs/$1/$2.png" "docs/figures/$1-$2.png"; }
rm -f docs/figures/*.png
for f in body_pose accelerations joint_torques contact_forces cop; do keep standing-push-rigid-qp "$f"; done
for f in body_pose contact_forces cop; do keep oblique-push-compliant-qp "$f"; done
for f in body_pose swing_tip swing_accelerations contact_forces cop; do keep walking-push-compliant-qp "$f"; done
keep standing-push-compliant-pseudo-inverse contact_forces
cp "$runs/capability/capability.png" docs/figures/capability.png
cp "$runs/capability/capability.csv" docs/figures/capability.csv
python3 scripts/summary_table.py "$runs" > docs/figures/summaries.md
echo "wrote docs/figures"
