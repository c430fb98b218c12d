# quadbal: build-time code generation, tests and benchmarks.
#
#   make codegen        per model file: Rust validator -> model JSON -> CasADi (Python) -> IR JSON
#                       -> Rust emitter -> the robot's crate generated/robots/<robot>/; then the
#                       index (generated/Cargo.toml, src/lib.rs, types/) (stops, writing nothing,
#                       on a bad model); ROBOT=go1 for one robot
#   make codegen-check  regenerate into target/ and fail if generated/ differs (CI)
#   make test           everything CI checks: freshness, Rust tests, Python tests vs Pinocchio,
#                       the 3-D replay in headless Chromium (make test-replay), a new robot end
#                       to end (make test-new-robot)
#   make bench          criterion benchmarks
#   make bench-rebuild  seconds from `make codegen ROBOT=go1` to a rebuilt release CLI
#
# Python is needed only for codegen and its tests; it lives in a virtual environment made here.

PYTHON ?= python3
VENV   := .venv
PY     := $(VENV)/bin/python
# Every model file is a robot with its own crate in generated/robots/; `make codegen ROBOT=go1`
# regenerates one (the index, generated/Cargo.toml and src/lib.rs, always covers all).
MODELS := $(sort $(wildcard models/*.toml))
ROBOTS := $(patsubst models/%.toml,%,$(MODELS))
ROBOT  ?= $(ROBOTS)
CHECK  := target/codegen-check
PYPATH := PYTHONPATH=codegen/python
# model-json: the model file's one validator (quadbal-model); render: the IR into Rust. Built
# once, then run directly: running it needs no `cargo run`, whose workspace (generated/ is part
# of it) is what the emitter is rewriting.
CODEGEN := $(or $(CARGO_TARGET_DIR),target)/release/quadbal-codegen

.PHONY: venv codegen codegen-check test test-setup test-rust test-dependant test-outside test-python lint bench bench-build bench-rebuild clean-venv

$(VENV)/.stamp: codegen/python/requirements.txt
	$(PYTHON) -m venv $(VENV)
	$(VENV)/bin/pip install --quiet --upgrade pip
	$(VENV)/bin/pip install --quiet -r codegen/python/requirements.txt
	touch $@

venv: $(VENV)/.stamp

# One robot: model file -> validated JSON -> CasADi -> IR -> its crate in $(2)/robots/$(1).
define derive_robot
	@mkdir -p target/codegen/$(1)
	$(CODEGEN) model-json --model models/$(1).toml --out target/codegen/$(1)/model.json
	$(PYPATH) $(PY) -m quadbal_codegen derive --model-json target/codegen/$(1)/model.json --out target/codegen/$(1)/ir.json
	$(CODEGEN) render --ir target/codegen/$(1)/ir.json --model models/$(1).toml --out $(2)/robots/$(1)

endef

codegen: venv
	cargo build --quiet --release -p quadbal-codegen
	$(foreach r,$(ROBOT),$(call derive_robot,$(r),generated))
	$(CODEGEN) index --out generated $(MODELS)

codegen-check: venv
	cargo build --quiet --release -p quadbal-codegen
	@rm -rf $(CHECK) && mkdir -p $(CHECK)
	$(foreach r,$(ROBOTS),$(call derive_robot,$(r),$(CHECK)))
	$(CODEGEN) index --out $(CHECK) $(MODELS)
	@diff -r -q generated $(CHECK) >/dev/null || { \
	  diff -r generated $(CHECK) | head -40; \
	  echo "generated/ differs (above) from what the model files in models/ derive on this machine;"; \
	  echo "'make codegen' regenerates it (the derivation is the same on any CPU: codegen/python/tests/test_cpu_independence.py)"; exit 1; }
	rustfmt --edition 2021 --check $$(find generated -name '*.rs')
	@echo "generated/ is up to date with $(MODELS)"

test-rust:
	cargo test --workspace --release

# A crate outside the workspace, depending on the library as a user's crate does: its ticks must
# not allocate either (examples/dependant/tests/no_alloc.rs). Shares the build directory.
test-dependant:
	cargo test --release --manifest-path examples/dependant/Cargo.toml --target-dir target
	cargo fmt --manifest-path examples/dependant/Cargo.toml -- --check

# The command line away from the repository: built-in model and scenarios, no files needed.
test-outside:
	cargo build --release --quiet -p quadbal-cli
	@d=$$(mktemp -d) && bin=$(CURDIR)/target/release/quadbal && cd $$d && \
	  $$bin simulate standing-push --out out/standing-push >/dev/null && test -s out/standing-push/summary.json && \
	  $$bin solve --v 0,1,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0 >/dev/null && \
	  $$bin dynamics >/dev/null && \
	  $$bin dynamics --q 0,0,0.35,0,0,0,0,0.6,-1.2,0,0.6,-1.2,0,0.6,-1.2,0,0.6,-1.2 --v 0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0 >/dev/null && \
	  rm -rf $$d && echo "quadbal simulate, solve, dynamics run outside the repository"

test-python: venv
	cargo build --release --quiet
	cargo build --release --quiet -p quadbal-codegen
	$(PYPATH) $(PY) -m pytest codegen/python/tests -q

lint:
	cargo fmt --all -- --check
	cargo clippy --workspace --all-targets -- -D warnings
	@# A dependant that takes one robot only (the features of generated/Cargo.toml), and the
	@# library with only the paper's robot.
	cargo check --quiet -p quadbal-generated --no-default-features --features go1
	cargo check --quiet -p quadbal --no-default-features

# Every check CI runs. The setup comes first and stops at once if something needs a root; then
# every check runs even when one fails (make -k), so one failure does not hide the others.
TESTS := codegen-check import-check lint test-rust test-dependant test-outside test-python \
         test-python-package test-replay test-new-robot

test-setup:
	@PYTHON=$(PYTHON) scripts/test_setup.sh

test: test-setup
	@$(MAKE) --no-print-directory -k $(TESTS) || { \
	  echo "make test: a check above failed (make -k ran the others; search for 'Error')"; exit 1; }
	@echo "make test: all checks passed ($(TESTS))"

bench:
	cargo bench -p quadbal --bench dynamics --bench controller --bench simulation
	python3 scripts/bench_table.py target/criterion

clean-venv:
	rm -rf $(VENV)

# Wall time of the derivation + emission, and of a cold release build of the generated crates.
bench-build: venv
	@mkdir -p target/bench-build
	@/usr/bin/time -f "make codegen-check (derive, emit, compare) wall time: %e s" \
	  $(MAKE) --no-print-directory codegen-check >/dev/null
	@CARGO_TARGET_DIR=target/bench-build cargo clean --release 2>/dev/null; \
	  /usr/bin/time -f "cold release build of quadbal-generated with every robot's crate: %e s" \
	  env CARGO_TARGET_DIR=target/bench-build cargo build --quiet --release -p quadbal-generated

# Issue 20: seconds from `make codegen ROBOT=$(BENCH_ROBOT)` to a rebuilt release CLI after a
# real change to that robot's model file, then after restoring it (scripts/bench_rebuild.sh,
# which puts the file back on any exit). From a full release build of the CLI, made first.
BENCH_ROBOT ?= go1
bench-rebuild: venv
	cargo build --release --quiet -p quadbal-cli
	cargo build --release --quiet -p quadbal-codegen
	scripts/bench_rebuild.sh $(BENCH_ROBOT)

# ---------------------------------------------------------------- URDF import
# Model files from the robots' original URDFs (codegen/python/quadbal_codegen/urdf):
#   make import-urdf URDF=robot.urdf NAME=robot [IMPORT_ARGS='--srdf robot.srdf ...']
#                       one URDF -> models/$(NAME).toml
#   make import [ROBOT=go1]   the recipes models/import/*.toml (or one) -> models/<robot>.toml
#   make import-check   re-import every recipe into target/import-check/, fail if models/ differs
.PHONY: import-urdf import import-check

RECIPES      := $(wildcard models/import/*.toml)
IMPORT_CHECK := target/import-check
IMPORT       := $(PYPATH) $(PY) -m quadbal_codegen import-urdf

import-urdf: venv
	@test -n "$(URDF)" -a -n "$(NAME)" || { echo "usage: make import-urdf URDF=robot.urdf NAME=robot [IMPORT_ARGS=...]"; exit 1; }
	$(IMPORT) --urdf $(URDF) --name $(NAME) $(IMPORT_ARGS) --out models/$(NAME).toml

# ROBOT defaults to every model file (for codegen); here, unless given, to every recipe.
IMPORT_ROBOTS = $(if $(filter file,$(origin ROBOT)),$(RECIPES:models/import/%.toml=%),$(ROBOT))

import: venv
	@for r in $(IMPORT_ROBOTS); do \
	  $(IMPORT) --recipe models/import/$$r.toml --out models/$$r.toml || exit 1; done

import-check: venv
	@mkdir -p $(IMPORT_CHECK)
	@for r in $(RECIPES); do \
	  $(IMPORT) --recipe $$r --out $(IMPORT_CHECK)/$$(basename $$r) >/dev/null || exit 1; \
	  diff -u models/$$(basename $$r) $(IMPORT_CHECK)/$$(basename $$r) | head -40; \
	  cmp -s models/$$(basename $$r) $(IMPORT_CHECK)/$$(basename $$r) || { \
	    echo "models/$$(basename $$r) differs (above) from what its recipe $$r imports on this machine;"; \
	    echo "'make import ROBOT=$$(basename $$r .toml)' regenerates it (an import is the same on any CPU: codegen/python/tests/test_cpu_independence.py)"; exit 1; }; \
	done
	@echo "models/ is up to date with the recipes in models/import/"

# ---------------------------------------------------------------- per-robot benchmarks
# The tick set (M, h, feet, chi, chidot v) of every robot: generated vs numeric (criterion,
# benches/robots.rs) vs Pinocchio's C++ on the original URDFs (needs g++), as one table.
.PHONY: bench-robots

bench-robots: venv
	cargo bench -p quadbal --bench robots
	scripts/bench_pinocchio.sh
	python3 scripts/bench_robots.py target/criterion target/bench-pinocchio/results.txt

# ---------------------------------------------------------------- Python package
#   make python               the package (python/: PyO3 + maturin, release build) installed
#                             into the venv with its test extras (pytest, MuJoCo)
#   make test-python-package  its tests: the bindings against the command line, MuJoCo's model
#                             against the generated dynamics, the controller in MuJoCo's loop
#   make bench-python         Controller.step's overhead over the Rust tick; MuJoCo's real-time factor
.PHONY: python test-python-package bench-python

python: venv
	$(VENV)/bin/pip install --quiet "./python[test]"

test-python-package: python
	cargo build --release --quiet -p quadbal-cli
	$(PY) -m pytest python/tests -q

bench-python: python
	$(PY) scripts/bench_python.py

# ---------------------------------------------------------------- a new robot, end to end
# A robot the project does not ship (Unitree A1, example-robot-data's URDF) through the documented
# path in a copy of the checkout (scripts/test_new_robot.sh; the checkout is never written):
# make import-urdf, make codegen ROBOT=a1, the stale CLI's and package's messages, the CLI rebuilt
# running `quadbal simulate standing-push --robot a1`, the package reinstalled running a tick and
# `python -m quadbal.mujoco --robot a1`, the robot removed again, generated/ as the checkout's.
.PHONY: test-new-robot

test-new-robot: python
	scripts/test_new_robot.sh

# ---------------------------------------------------------------- 3-D replay
# replay.html (quadbal simulate) in headless Chromium, Debian's /usr/bin/chromium driven by
# Playwright (tests/browser/test_replay.py; a missing chromium fails it). Its Python packages,
# pinned in tests/browser/requirements.txt, go into the same virtual environment.
#   make test-replay          build the CLI, run the browser test
#   make replay-screenshots   the same, keeping the README's docs/figures/replay-*.png
.PHONY: test-replay replay-screenshots

$(VENV)/.stamp-browser: $(VENV)/.stamp tests/browser/requirements.txt
	$(VENV)/bin/pip install --quiet -r tests/browser/requirements.txt
	touch $@

test-replay: $(VENV)/.stamp-browser
	cargo build --release --quiet -p quadbal-cli
	$(PY) -m pytest tests/browser -q -p no:cacheprovider

replay-screenshots: $(VENV)/.stamp-browser
	cargo build --release --quiet -p quadbal-cli
	REPLAY_SCREENSHOTS=docs/figures $(PY) -m pytest tests/browser -q -p no:cacheprovider
