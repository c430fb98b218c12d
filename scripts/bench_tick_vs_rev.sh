#!/usr/bin/env bash
# The generated tick set (four feet) of every robot at an older revision, as the controller's
# tick called it there (all_terms, then contact_terms), against the work tree's one call
# (tick_terms), in one process, pinned to CPU 1 (scripts/tick_vs_rev/main.rs says how it times).
#
#     scripts/bench_tick_vs_rev.sh [REV]     (from the repository root; REV defaults to main)
#
# The older revision's generated crates come out of git (git archive, nothing checked out)
# under target/tick-vs-rev/, renamed so that both revisions' crates can be linked into one
# program; the robots are those of the work tree's models/ that REV also has. Writes only under
# target/. Beside Pinocchio's figures: scripts/bench_pinocchio.sh, run right after.
set -euo pipefail
REV=${1:-main}
OUT=target/tick-vs-rev
[ -f scripts/tick_vs_rev/main.rs ] || { echo "run it from the repository root" >&2; exit 1; }
rm -rf "$OUT" && mkdir -p "$OUT/old" "$OUT/bench/src"
git archive "$REV" generated/robots generated/types | tar -x -C "$OUT/old"
robots=()
for m in models/*.toml; do
  r=$(basename "$m" .toml)
  [ -d "$OUT/old/generated/robots/$r" ] && robots+=("$r")
done
# The old crates as packages of their own (old-quadbal-generated-*), outside any workspace.
for f in "$OUT"/old/generated/robots/*/Cargo.toml "$OUT/old/generated/types/Cargo.toml"; do
  sed -i 's/^name = "quadbal-generated-\(.*\)"/name = "old-quadbal-generated-\1"/;
          s/^edition.workspace = true/edition = "2021"/; /\.workspace = true/d;
          s/^quadbal-generated-types = { path/quadbal-generated-types = { package = "old-quadbal-generated-types", path/' "$f"
done
{
  printf '[package]\nname = "tick-vs-rev"\nversion = "0.1.0"\nedition = "2021"\n'
  printf 'build = "%s/scripts/tick_vs_rev/build.rs"\n\n' "$PWD"
  printf '[[bin]]\nname = "tick-vs-rev"\npath = "%s/scripts/tick_vs_rev/main.rs"\n\n' "$PWD"
  printf '[workspace]\n\n[profile.release]\ndebug = false\n\n[dependencies]\n'
  for r in "${robots[@]}"; do
    printf 'new_%s = { package = "quadbal-generated-%s", path = "%s/generated/robots/%s" }\n' "$r" "$r" "$PWD" "$r"
    printf 'old_%s = { package = "old-quadbal-generated-%s", path = "%s/%s/old/generated/robots/%s" }\n' "$r" "$r" "$PWD" "$OUT" "$r"
  done
} > "$OUT/bench/Cargo.toml"
ROBOTS="${robots[*]}" cargo build --quiet --release --manifest-path "$OUT/bench/Cargo.toml" \
  --target-dir "$OUT/target"
echo "# $REV ($(git rev-parse --short "$REV")) vs the work tree; load average $(cut -d' ' -f1-3 /proc/loadavg)"
taskset -c 1 "$OUT/target/release/tick-vs-rev"
