#!/usr/bin/env bash
# The wall times and sizes the docs quote, measured in one run on this machine, written with the
# machine to docs/figures/timings.md: each figure is stated there once, and the README and docs
# point to it instead of repeating it.
#   scripts/timings.sh            (about 8 minutes on 2 cores, after a release build)
# Each is one run: on a machine shared with other work the figures vary by tens of percent.
set -euo pipefail
cd "$(dirname "$0")/.."
out=docs/figures/timings.md
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cargo build --release --quiet -p quadbal-cli -p quadbal-codegen
# The whole environment make test builds (the size below is of all of it).
make --no-print-directory python .venv/.stamp-browser >/dev/null
bin=target/release/quadbal

wall() { # label, command...: runs the command, prints "label|seconds"
  local label=$1; shift
  local t0 t1
  t0=$(date +%s.%N); "$@" >"$tmp/log" 2>&1 || { cat "$tmp/log" >&2; exit 1; }; t1=$(date +%s.%N)
  printf '%s|%.1f\n' "$label" "$(echo "$t1 - $t0" | bc)"
}

load=$(cut -d' ' -f1-3 /proc/loadavg)
rows=()
rows+=("$(wall "the main job: \`quadbal simulate standing-push\` (simulation, CSV, plots, replay)" \
  "$bin" simulate standing-push --out "$tmp/standing-push")")
rows+=("$(wall "the capability map of the paper's robot: \`quadbal sweep\` (1440 simulations, 2 threads)" \
  "$bin" sweep --out "$tmp/capability")")
rows+=("$(wall "the map of every robot: \`quadbal sweep --robot all --controller qp --directions 8 --resolution 0.05 --swing-pushes 2\`" \
  "$bin" sweep --robot all --controller qp --directions 8 --resolution 0.05 --swing-pushes 2 --out "$tmp/robots")")
derive() { # robot: the per-robot step of `make codegen`, into $tmp
  mkdir -p "$tmp/gen/$1"
  target/release/quadbal-codegen model-json --model "models/$1.toml" --out "$tmp/gen/$1/model.json"
  PYTHONPATH=codegen/python .venv/bin/python -m quadbal_codegen derive \
    --model-json "$tmp/gen/$1/model.json" --out "$tmp/gen/$1/ir.json"
  target/release/quadbal-codegen render --ir "$tmp/gen/$1/ir.json" --model "models/$1.toml" --out "$tmp/gen/robots/$1"
}
for m in models/*.toml; do
  r=$(basename "$m" .toml)
  rows+=("$(wall "\`make codegen ROBOT=$r\`'s derivation and rendering (model JSON, CasADi, IR, Rust)" derive "$r")")
done
rows+=("$(wall "\`make codegen-check\` (every robot derived, rendered and compared)" \
  make --no-print-directory codegen-check)")
rows+=("$(wall "\`make test-new-robot\` (A1 imported, derived, built, run in the CLI, the package and MuJoCo, removed)" \
  scripts/test_new_robot.sh)")
# Issue 20's bound: at most 60 s from make codegen ROBOT=x to a rebuilt command line.
scripts/bench_rebuild.sh >"$tmp/rebuild"

venv_mb=$(du -sm .venv | cut -f1)
{
  echo "# Wall times and sizes"
  echo
  echo "Written by \`scripts/timings.sh\` on $(date -u +%Y-%m-%d); one run each, on"
  echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB"
  echo "(load average $load at the start: above 0 when other work shared the machine)."
  echo
  echo "| what | wall time (s) |"
  echo "|---|---:|"
  for row in "${rows[@]}"; do echo "| ${row%|*} | ${row##*|} |"; done
  echo
  echo "From \`make codegen ROBOT=...\` to a rebuilt release command line (\`scripts/bench_rebuild.sh\`,"
  echo "\`make bench-rebuild\`; docs/robots.md, *Rebuild time*):"
  echo
  echo '```'
  cat "$tmp/rebuild"
  echo '```'
  echo
  echo "The Python virtual environment \`make test\` builds (\`.venv\`: CasADi, Pinocchio, numpy,"
  echo "example-robot-data, MuJoCo, maturin, Playwright, the package itself) takes ${venv_mb} MB on disk."
} > "$out"
cat "$out"
