#!/usr/bin/env bash
# Issue 20's figure: the seconds from `make codegen ROBOT=<robot>` to a rebuilt release command
# line after a real change to that one robot's model file, whatever the number of robots (the
# bound is 60 s on 2 cores). The change is the first `mass` of the file times 1.01 (its hash,
# so the index, and its generated code change); then the original file is put back and the same
# is timed again (a second change of one robot). Run from a full release build of the CLI
# (`make bench-rebuild` does it first).
#   scripts/bench_rebuild.sh [ROBOT]      (default go1)
# The model file is restored, and its crate regenerated, on any exit: Ctrl-C included.
set -euo pipefail
cd "$(dirname "$0")/.."
robot=${1:-go1}
model=models/$robot.toml
test -f "$model" || { echo "no model file $model" >&2; exit 1; }
backup=$(mktemp)
cp "$model" "$backup"
# Idempotent: after a normal run the file is already back and its crate up to date (nothing
# is rewritten then).
restore() {
  cp "$backup" "$model"
  make --no-print-directory codegen ROBOT="$robot" >/dev/null 2>&1 ||
    echo "restoring: make codegen ROBOT=$robot failed; run it" >&2
  rm -f "$backup"
}
trap restore EXIT

now() { date +%s.%N; }
# One timed rebuild: make codegen for the robot, then the release CLI.
rebuild() {
  local t0 t1 t2
  t0=$(now)
  make --no-print-directory codegen ROBOT="$robot" >/dev/null 2>&1
  t1=$(now)
  cargo build --release --quiet -p quadbal-cli
  t2=$(now)
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v what="$1" 'BEGIN {
    printf "%-34s %5.1f s  (make codegen %4.1f s, cargo build %5.1f s)\n", what, c - a, b - a, c - b }'
}

n_robots=$(ls models/*.toml | wc -l)
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
echo "make codegen ROBOT=$robot + cargo build --release -p quadbal-cli, $n_robots robots"
echo "machine: $cpu, $(nproc) cores; load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$model" <<'EOF'
import re, sys
path = sys.argv[1]
text = open(path).read()
m = re.search(r"^mass = (\S+)$", text, re.M)
if not m:
    sys.exit(f"{path}: no `mass = ...` line to change")
new = repr(float(m.group(1)) * 1.01)
open(path, "w").write(text[: m.start(1)] + new + text[m.end(1):])
EOF
rebuild "one mass x 1.01:"
cp "$backup" "$model"
rebuild "the file restored:"
