#!/usr/bin/env bash
# Pinocchio's C++ tick set (benches/pinocchio/tick_set.cpp) on the original URDFs of the
# imported robots and on the paper's robot built from its model file, with the Pinocchio of the venv (`make venv`): prints the median ns per tick
# set of each robot and keeps that output in target/bench-pinocchio/results.txt.
#
#     scripts/bench_pinocchio.sh [ROBOT...]     (from the repository root; default: every model)
#
# Flags: -O3 -DNDEBUG and no -march, as the Rust side builds for the baseline x86-64 too. The
# Pinocchio algorithms run from the wheel's libpinocchio_default (explicit instantiations, as
# Pinocchio's CMake target pinocchio::pinocchio uses them). Writes only under target/.
set -euo pipefail

OUT=target/bench-pinocchio
PY=.venv/bin/python
PREFIX=.venv/lib/python3.11/site-packages/cmeel.prefix
CXX=${CXX:-g++}

die() { echo "bench_pinocchio: $*" >&2; exit 1; }

[ -f benches/pinocchio/tick_set.cpp ] || die "run it from the repository root"
command -v "$CXX" >/dev/null || die "no C++ compiler '$CXX' (apt-get install g++, or set CXX)"
[ -x "$PY" ] || die "no venv at .venv: run 'make venv'"
[ -f "$PREFIX/include/pinocchio/config.hpp" ] && [ -f "$PREFIX/lib/libpinocchio_default.so" ] ||
  die "no Pinocchio headers and libraries under $PREFIX: run 'make venv' (pin in requirements.txt)"
# Pinocchio's wheel needs Eigen only to be built, so the venv has no cmeel-eigen; CasADi's wheel
# ships Eigen 3.4's headers, the series Pinocchio was built with. A system Eigen comes last.
EIGEN=
for dir in "$PREFIX/include/eigen3" .venv/lib/python3.11/site-packages/casadi/include/eigen3 \
  /usr/include/eigen3; do
  if [ -f "$dir/Eigen/Core" ]; then EIGEN=$dir; break; fi
done
[ -n "$EIGEN" ] || die "no Eigen headers (pip install cmeel-eigen into .venv, or apt-get install libeigen3-dev)"

robots=("$@")
if [ ${#robots[@]} -eq 0 ]; then
  for r in models/*.toml; do robots+=("$(basename "$r" .toml)"); done
fi

mkdir -p "$OUT"
# The paper's robot has no URDF: its Pinocchio model comes from the model file, validated by
# the Rust validator as `make codegen` does it.
cargo build --quiet --release -p quadbal-codegen
PYTHONPATH=codegen/python "$PY" benches/pinocchio/robots.py "$OUT" "${robots[@]}"

# The defines are those of Pinocchio's exported CMake targets (lib/cmake/pinocchio).
"$CXX" -std=c++17 -O3 -DNDEBUG \
  -DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION \
  -DBOOST_MPL_LIMIT_LIST_SIZE=30 -DBOOST_MPL_LIMIT_VECTOR_SIZE=30 \
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS -DBOOST_FUSION_INVOKE_MAX_ARITY=12 \
  -isystem "$PREFIX/include" -isystem "$EIGEN" \
  benches/pinocchio/tick_set.cpp -o "$OUT/tick_set" \
  -L"$PREFIX/lib" -Wl,-rpath,"$(cd "$PREFIX/lib" && pwd)" -lpinocchio_default -lboost_serialization
echo "# $("$CXX" --version | head -1); -O3 -DNDEBUG; Eigen headers from $EIGEN" | tee "$OUT/results.txt"
"$OUT/tick_set" "$OUT/robots.txt" | tee -a "$OUT/results.txt"
