#!/bin/sh
# The issue-14 perturbations before and after the real-robot terms: every scenario in
# scenarios/robust/ run with the controller's defaults ("after") and with the new terms off
# ("before": integral.gain 0, min_normal_force 0, slip.speed 0, velocity_filter 0), on the
# compliant plant; prints a Markdown table (docs/figures/robustness-table.md).
#
#   scripts/robustness_table.sh [OUT_DIR]   # default out/robust; needs a release build
set -eu
out=${1:-out/robust}
bin=${QUADBAL:-target/release/quadbal}
mkdir -p "$out"
echo "| scenario | controller | recovered | settle (s) | steady z error (mm) | steady pitch (rad) | steady roll (rad) | max slip (mm) | max friction ratio | min F_z (N) |"
echo "|---|---|---|---:|---:|---:|---:|---:|---:|---:|"
for f in scenarios/robust/*.toml; do
  n=$(basename "$f" .toml)
  for variant in before after; do
    file=$f
    if [ $variant = before ]; then
      # The filtered run's "before" is the unfiltered one's.
      grep -q '^\[controller_settings\]' "$f" && continue
      file=$out/$n-before.toml
      cp "$f" "$file"
      printf '\n[controller_settings]\nintegral.gain = [0, 0, 0, 0, 0, 0]\nmin_normal_force = 0.0\nslip.speed = 0.0\nvelocity_filter = 0.0\n' >>"$file"
    fi
    "$bin" simulate "$file" --out "$out/$n-$variant" --no-plots >/dev/null 2>&1 || true
    python3 - "$out/$n-$variant" "$n" "$variant" <<'PY'
import csv, json, sys
d, name, variant = sys.argv[1:]
s = json.load(open(d + "/summary.json"))
last = list(csv.DictReader(open(d + "/timeseries.csv")))[-1]
e = lambda k: float(last["q_" + k]) - float(last["qd_" + k])
settle = "-" if s["settle_time_s"] is None else f"{s['settle_time_s']:.3f}"
rec = "yes" if s["recovered"] else "**no**"
if s["failure"]:
    rec += " (fell)"
print(f"| {name} | {variant} | {rec} | {settle} | {e('z')*1e3:.2f} | {e('pitch'):.4f} | {e('roll'):.4f} "
      f"| {s['max_foot_slip_m']*1e3:.2f} | {s['max_friction_ratio']:.3f} | {s['min_normal_force_n']:.1f} |")
PY
  done
done
