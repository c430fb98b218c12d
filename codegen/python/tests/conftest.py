"""Shared fixtures: the model and one derivation per test session."""

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "codegen" / "python"))

from quadbal_codegen.derive import derive  # noqa: E402
from quadbal_codegen.model import load_model  # noqa: E402

MODEL_PATH = ROOT / "models" / "starleth.toml"


@pytest.fixture(scope="session")
def model():
    return load_model(MODEL_PATH)


@pytest.fixture(scope="session")
def derivation(model):
    return derive(model)


@pytest.fixture(scope="session")
def specs(derivation):
    return derivation.specs


@pytest.fixture(scope="session")
def functions(specs):
    """name -> casadi.Function for every derived function."""
    return {s.name: s.function for s in specs}
