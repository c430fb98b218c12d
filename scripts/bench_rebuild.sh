#!/usr/bin/env bash
# Issue 20's figure: the seconds from `make codegen ROBOT=<robot>` to a rebuilt release command
# line when one robot changes or is added, whatever the number of robots (the bound is 60 s on
# 2 cores). Four rebuilds, each timed as `make codegen ROBOT=...` + `cargo build --release -p
# quadbal-cli`:
#   1. a real change of one robot: the first `mass` of models/<robot>.toml times 1.01 (its
#      hash, so the index, and all of its generated code change);
#   2. the file restored (a second change of one robot);
#   3. a robot added: models/<robot>_probe.toml, the robot's file under another name (a new
#      crate, a new feature and variant in the index);
#   4. that robot removed again (its crate removed by make codegen).
# Run from a full release build of the CLI (`make bench-rebuild` does it first).
#   scripts/bench_rebuild.sh [ROBOT]      (default go1)
# The model files are restored, and generated/ and Cargo.lock with them, on any exit (Ctrl-C
# included); the checkout is as before, bar file times.
set -euo pipefail
cd "$(dirname "$0")/.."
robot=${1:-go1}
model=models/$robot.toml
probe=${robot}_probe
test -f "$model" || { echo "no model file $model" >&2; exit 1; }
test ! -e "models/$probe.toml" || { echo "models/$probe.toml exists already" >&2; exit 1; }
backup=$(mktemp)
cp "$model" "$backup"
# Idempotent: after a normal run the files are already back and generated/ up to date (nothing
# is rewritten then).
restore() {
  cp "$backup" "$model"
  rm -f "models/$probe.toml" "$backup"
  make --no-print-directory codegen ROBOT="$robot" >/dev/null 2>&1 ||
    echo "restoring: make codegen ROBOT=$robot failed; run it" >&2
  cargo metadata --quiet --format-version 1 >/dev/null || true   # Cargo.lock without the probe
}
trap restore EXIT

now() { date +%s.%N; }
# One timed rebuild: make codegen for one robot, then the release CLI.
rebuild() {
  local what=$1 target=$2 t0 t1 t2
  t0=$(now)
  make --no-print-directory codegen ROBOT="$target" >/dev/null 2>&1
  t1=$(now)
  cargo build --release --quiet -p quadbal-cli
  t2=$(now)
  awk -v a="$t0" -v b="$t1" -v c="$t2" -v what="$what" 'BEGIN {
    printf "%-30s %5.1f s  (make codegen %4.1f s, cargo build %5.1f s)\n", what, c - a, b - a, c - b }'
}

n_robots=$(ls models/*.toml | wc -l)
cpu=$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ *//')
echo "make codegen ROBOT=... + cargo build --release -p quadbal-cli, $n_robots robots"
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
rebuild "$robot: one mass x 1.01" "$robot"
cp "$backup" "$model"
rebuild "$robot: the file restored" "$robot"
sed "s/^name = \"$robot\"/name = \"$probe\"/" "$model" >"models/$probe.toml"
grep -q "^name = \"$probe\"" "models/$probe.toml" || { echo "$model: no name = \"$robot\" line" >&2; exit 1; }
rebuild "$probe: added" "$probe"
rm "models/$probe.toml"
rebuild "$probe: removed" "$robot"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
