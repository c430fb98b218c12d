#!/usr/bin/env bash
# make test-new-robot: a robot the project does not ship (the Unitree A1 of example-robot-data)
# through the path docs/robots.md documents, end to end:
#   make import-urdf -> models/a1.toml; make codegen ROBOT=a1 -> generated/robots/a1/;
#   the CLI rebuilt (cargo build --release -p quadbal-cli) runs `quadbal simulate standing-push
#   --robot a1` to a verdict; the Python package reinstalled (pip install ./python) runs a
#   Controller tick on Model.from_file("models/a1.toml") and `python -m quadbal.mujoco
#   standing-push --robot a1`; then the robot is removed again (its model file deleted, make
#   codegen) and generated/ and Cargo.lock must be the checkout's, byte for byte.
# Before each rebuild, the stale programs must say what to rebuild (the CLI: cargo build; the
# installed package: make python / pip install ./python).
#
# All of it happens in a copy of the checkout (target/test-new-robot/repo: the tracked and
# untracked-but-not-ignored files as they are now), so the checkout itself is never written:
# an interrupted run leaves nothing to clean up, and the next run re-syncs the copy. The copy
# keeps its own target/ between runs, seeded from the checkout's release build on its first run
# (Cargo keys the workspace's artifacts by paths relative to it, so they are reused). The
# Python package goes into
# target/test-new-robot/site, not into the virtual environment, which keeps the checkout's.
#   scripts/test_new_robot.sh     (make test-new-robot; needs make venv and make python)
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
venv=$root/.venv
py=$venv/bin/python
work=$root/target/test-new-robot
copy=$work/repo
site=$work/site
out=$work/out
robot=a1
start=$(date +%s)

step() { printf '\n== %s (%ds)\n' "$*" $(($(date +%s) - start)); }
fail() { echo "test-new-robot: FAILED: $*" >&2; exit 1; }
# quiet COMMAND...: its output (make codegen's instruction tables) only if it fails.
quiet() { "$@" >"$work/quiet.log" 2>&1 || { cat "$work/quiet.log" >&2; fail "$*"; }; }
# The checkout's state that the test must not change: asserted at the end.
checkout_state() { git -C "$root" status --porcelain -- generated Cargo.lock "models/$robot.toml"; }
before=$(checkout_state)

test -x "$py" || fail "no virtual environment: run make venv"
step "syncing the checkout into $copy"
mkdir -p "$copy"
git -C "$root" ls-files -z --cached --others --exclude-standard |
  "$py" -c '
import filecmp, os, shutil, sys
root, copy = sys.argv[1], sys.argv[2]
files = {f for f in sys.stdin.read().split("\0") if f and os.path.isfile(os.path.join(root, f))}
# What the copy has beyond the checkout (the last run'"'"'s robot, files deleted since) goes;
# its own target/ and the venv link stay.
for dirpath, dirnames, filenames in os.walk(copy, topdown=True):
    rel = os.path.relpath(dirpath, copy)
    if rel == ".":
        dirnames[:] = [d for d in dirnames if d not in ("target", ".venv", ".git")]
    for name in filenames:
        f = os.path.normpath(os.path.join(rel, name))
        if f not in files and f != ".venv":
            os.remove(os.path.join(copy, f))
for dirpath, dirnames, filenames in os.walk(copy, topdown=False):
    if not os.listdir(dirpath) and os.path.relpath(dirpath, copy) != ".":
        os.rmdir(dirpath)
# Changed and new files, with their times (an unchanged file keeps the copy'"'"'s, so Cargo
# rebuilds nothing for it).
for f in sorted(files):
    src, dst = os.path.join(root, f), os.path.join(copy, f)
    if not (os.path.isfile(dst) and filecmp.cmp(src, dst, shallow=False)):
        os.makedirs(os.path.dirname(dst), exist_ok=True)
        shutil.copy2(src, dst)
' "$root" "$copy"
ln -sfn "$venv" "$copy/.venv"
# A repository of its own: Cargo lists a path dependency's files (vendor/clarabel) through the
# enclosing git repository, and inside the checkout's target/ it would find none, so that
# Clarabel, and all above it, would be rebuilt although nothing changed. Git commands in the
# copy then see the copy, never the checkout.
[ -d "$copy/.git" ] || git -C "$copy" init --quiet
if [ ! -d "$copy/target/release" ] && [ -d "$root/target/release" ]; then
  mkdir -p "$copy/target"
  cp -a "$root/target/release" "$copy/target/release"
fi
cd "$copy"
rm -rf "$out" "$site"
mkdir -p "$out"

step "the command line as the checkout has it (cargo build --release -p quadbal-cli)"
cargo build --release --quiet -p quadbal-cli
cli=$copy/target/release/quadbal

step "make import-urdf: example-robot-data's a1.urdf -> models/$robot.toml"
erd=$("$py" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"] + "/cmeel.prefix/share/example-robot-data")')
desc=$erd/robots/a1_description
make --no-print-directory import-urdf URDF="$desc/urdf/a1.urdf" NAME=$robot \
  IMPORT_ARGS="--srdf $desc/srdf/a1.srdf"
test -f "models/$robot.toml" || fail "make import-urdf wrote no models/$robot.toml"

# expect_failure WHAT TEXT... -- COMMAND: COMMAND fails and its stderr holds every TEXT.
expect_failure() {
  local what=$1; shift
  local texts=()
  while [ "$1" != -- ]; do texts+=("$1"); shift; done
  shift
  local err
  if err=$("$@" 2>&1 >/dev/null); then fail "$what: succeeded"; fi
  for t in "${texts[@]}"; do
    [[ $err == *"$t"* ]] || fail "$what: no \"$t\" in: $err"
  done
  echo "$what: refused, saying \"${texts[-1]}\""
}

expect_failure "quadbal simulate --robot $robot before make codegen" \
  "invalid value '$robot'" "run \`make codegen ROBOT=$robot\`, then rebuild the command line" -- \
  "$cli" simulate standing-push --robot $robot --out "$out/x"

step "make codegen ROBOT=$robot"
quiet make --no-print-directory codegen ROBOT=$robot
test -f "generated/robots/$robot/src/lib.rs" || fail "make codegen wrote no generated/robots/$robot"

step "the programs built before make codegen say what to rebuild"
expect_failure "the stale quadbal simulate --robot $robot" \
  "generated/robots/$robot exists: \`make codegen\` ran after this program was built" \
  "Rebuild the command line: \`cargo build --release -p quadbal-cli\`" -- \
  "$cli" simulate standing-push --robot $robot --out "$out/x"
# The installed package (make python, from the checkout) has no code for the new robot.
expect_failure "the installed package's Controller(Model.from_file(\"models/$robot.toml\"))" \
  "no generated code was built from this model file" \
  "generated/robots/$robot has code for this very file" \
  "Rebuild the Python package: \`make python\`" -- \
  "$py" -c "import quadbal; quadbal.Controller(quadbal.Model.from_file('models/$robot.toml'))"
expect_failure "the installed package's python -m quadbal.mujoco --robot $robot" \
  "argument --robot: unknown robot \`$robot\`" "Rebuild the Python package" -- \
  "$py" -m quadbal.mujoco standing-push --robot $robot --out "$out/x"

step "cargo build --release -p quadbal-cli"
cargo build --release --quiet -p quadbal-cli
step "quadbal simulate standing-push --robot $robot"
# The whole output, then its first line: `| head -1` would close the pipe on a program still
# printing (a BrokenPipeError, a failed pipeline).
verdict=$("$cli" simulate standing-push --robot $robot --no-plots --no-replay --out "$out/simulate")
verdict=${verdict%%$'\n'*}
echo "$verdict"
[[ $verdict == *"($robot)"*": recovered"* ]] || fail "quadbal simulate: $verdict"
"$cli" dynamics --model "models/$robot.toml" --q 0,0,0.26,0,0,0,0,0.8,-1.5,0,0.8,-1.5,0,0.8,-1.5,0,0.8,-1.5 \
  --v 0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0 >/dev/null || fail "quadbal dynamics --model models/$robot.toml"

step "pip install ./python (into $site)"
"$venv/bin/pip" install --quiet --no-deps --target "$site" ./python
step "the reinstalled package: a Controller tick and python -m quadbal.mujoco --robot $robot"
PYTHONPATH=$site "$py" - "$robot" <<'EOF'
import sys

import numpy as np
import quadbal

robot = sys.argv[1]
assert robot in quadbal.robots(), quadbal.robots()
model = quadbal.Model.from_file(f"models/{robot}.toml")
controller = quadbal.Controller(model)
tick = controller.step(model.nominal_q, np.zeros(18))
assert tick.status == "solved", tick.status
assert np.all(np.isfinite(tick.tau)), tick.tau
# The feet carry the robot's weight.
weight = model.total_mass * model.gravity
assert abs(tick.forces[:, 2].sum() - weight) < 1e-6 * weight, (tick.forces, weight)
print(f"Controller({model!r}).step: {tick.status}, sum F_z = {tick.forces[:, 2].sum():.2f} N")
EOF
verdict=$(PYTHONPATH=$site "$py" -m quadbal.mujoco standing-push --robot $robot --no-plots --no-replay \
  --out "$out/mujoco")
verdict=${verdict%%$'\n'*}
echo "$verdict"
[[ $verdict == *"($robot) on mujoco with qp: recovered"* ]] || fail "python -m quadbal.mujoco: $verdict"

step "removing the robot again: rm models/$robot.toml, make codegen"
rm "models/$robot.toml"
quiet make --no-print-directory codegen ROBOT=starleth
cargo metadata --quiet --format-version 1 >/dev/null   # Cargo.lock without the robot's crate
diff -r "$root/generated" generated || fail "generated/ differs from the checkout's after removing $robot"
cmp "$root/Cargo.lock" Cargo.lock || fail "Cargo.lock differs from the checkout's after removing $robot"
echo "generated/ and Cargo.lock are the checkout's again"

[ "$(checkout_state)" = "$before" ] || fail "the checkout changed: $(checkout_state)"
step "test-new-robot passed"
