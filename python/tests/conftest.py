"""Shared fixtures of the Python package's tests: the repository, the `quadbal` command line
(the independent reference of the bindings: the same Rust, reached through its own front end)."""

from __future__ import annotations

import json
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
CLI = REPO / "target" / "release" / "quadbal"


@pytest.fixture(scope="session")
def cli():
    """Runs `quadbal ARGS...` and returns its JSON output (the Makefile builds it first)."""
    if not CLI.exists():
        pytest.fail(f"{CLI} is missing: build it with `cargo build --release -p quadbal-cli`")

    def run(*args: str):
        out = subprocess.run([str(CLI), *args], capture_output=True, text=True, cwd=REPO)
        if out.returncode != 0:
            raise AssertionError(f"quadbal {' '.join(args)} failed: {out.stderr}")
        return json.loads(out.stdout)

    return run


@pytest.fixture(scope="session", autouse=True)
def no_mujoco_log_file():
    """MuJoCo writes its warnings into `MUJOCO_LOG.TXT` in the working directory (the
    repository's root under `make test`): no test leaves one there."""
    try:
        from quadbal.mujoco.runner import without_log_file
    except ImportError:  # the package without MuJoCo: nothing logs
        yield
        return
    with without_log_file():
        yield


def numbers(x) -> str:
    """A vector as the command line's comma-separated list, every digit kept."""
    return ",".join(repr(float(a)) for a in np.asarray(x, dtype=float))


def random_states(model, n: int, seed: int):
    """Random (q, v) around the nominal stance: body +-2 cm / +-0.1 rad, joints +-0.2 rad,
    velocities +-0.5."""
    rng = np.random.default_rng(seed)
    q0 = model.nominal_q
    for _ in range(n):
        q = q0 + np.concatenate([rng.uniform(-0.02, 0.02, 3), rng.uniform(-0.1, 0.1, 3), rng.uniform(-0.2, 0.2, 12)])
        v = rng.uniform(-0.5, 0.5, 18)
        yield q, v


def rel(a, b) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.abs(a - b).max() / max(1.0, np.abs(b).max()))
