"""Shared fixtures: the model and one derivation per test session.

The models come as the derivation gets them in ``make codegen``: validated by the Rust
``quadbal-codegen model-json`` (the one validator), read back from its JSON.
"""

import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[3]
sys.path.insert(0, str(ROOT / "codegen" / "python"))

from quadbal_codegen.derive import derive  # noqa: E402
from quadbal_codegen.model import load_model_json  # noqa: E402

MODEL_PATH = ROOT / "models" / "starleth.toml"


def rust_model_json(model_path, out_dir: Path) -> Path:
    """Validates ``model_path`` with ``quadbal-codegen model-json`` (run from the repository root,
    so a relative path is recorded as given); the path of the JSON it wrote."""
    out = Path(out_dir) / "model.json"
    r = subprocess.run(
        ["cargo", "run", "--release", "--quiet", "-p", "quadbal-codegen", "--",
         "model-json", "--model", str(model_path), "--out", str(out)],
        cwd=ROOT, capture_output=True, text=True,
    )
    assert r.returncode == 0, f"quadbal-codegen model-json {model_path} failed:\n{r.stderr}"
    return out


@pytest.fixture(scope="session")
def model_json(tmp_path_factory):
    """The model JSON of the shipped model, as ``make codegen`` writes it."""
    return rust_model_json(MODEL_PATH.relative_to(ROOT), tmp_path_factory.mktemp("model"))


@pytest.fixture(scope="session")
def model(model_json):
    return load_model_json(model_json)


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


def perturbed_model_text():
    """The shipped model with general (non axis-aligned) axes, off-diagonal inertias, offset
    centres of mass and a massive hip: exercises the code paths that folding hides."""
    import math

    text = MODEL_PATH.read_text()

    def unit(*v):
        n = math.sqrt(sum(x * x for x in v))
        return "[" + ", ".join(repr(x / n) for x in v) + "]"

    def sub(after, old, new):
        start = text.index(after)
        at = start + text[start:].index(old)
        return text[:at] + new + text[at + len(old):]

    text = sub("[body]", "com = [0.0, 0.0, 0.0]", "com = [0.01, -0.02, 0.005]")
    text = sub("[body]", "[[0.4896666666666667, 0.0, 0.0], [0.0, 0.8666666666666667, 0.0]",
               "[[0.4896666666666667, 0.02, -0.01], [0.02, 0.8666666666666667, 0.0]")
    text = sub("[body]", "[0.0, 0.0, 1.2896666666666667]", "[-0.01, 0.0, 1.2896666666666667]")
    text = sub("[legs.LF]", "axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]",
               f"axes = [{unit(1.0, 0.1, 0.05)}, [0.0, 1.0, 0.0], {unit(0.05, 1.0, -0.02)}]")
    text = sub("[legs.RF]", "origins = [[0.25, -0.185, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, -0.2]]",
               "origins = [[0.25, -0.185, 0.01], [0.02, -0.01, 0.0], [0.01, 0.0, -0.2]]")
    text = sub("[legs.RF]", "axes = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]",
               "axes = [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 1.0, 0.0]]")
    text = sub("[legs.RF]", "foot = [0.0, 0.0, -0.22]", "foot = [0.01, 0.02, -0.22]")
    # HFE turning about -y stands at the opposite angle
    text = sub("[legs.RF]", "nominal_angles = [0.0, 0.618", "nominal_angles = [0.0, -0.618")
    text = sub("[legs.LH.hip]", "mass = 0.0", "mass = 0.3")
    text = sub("[legs.LH.hip]", "com = [0.0, 0.0, 0.0]", "com = [0.01, 0.02, -0.01]")
    text = sub("[legs.LH.hip]", "[[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]]",
               "[[3e-4, 1e-5, 0.0], [1e-5, 2e-4, 0.0], [0.0, 0.0, 2e-4]]")
    text = sub("[legs.LH.thigh]", "com = [0.0, 0.0, -0.02]", "com = [0.005, 0.003, -0.02]")
    text = sub("[legs.RH.shank]", "[[0.0020166666666666666, 0.0, 0.0]",
               "[[0.0020166666666666666, 2e-5, 1e-5]")
    text = sub("[legs.RH.shank]", "[0.0, 0.0020166666666666666, 0.0]",
               "[2e-5, 0.0020166666666666666, 0.0]")
    text = sub("[legs.RH.shank]", "[0.0, 0.0, 1.0e-4]", "[1e-5, 0.0, 1.0e-4]")
    return text


@pytest.fixture(scope="session")
def perturbed(tmp_path_factory):
    """(model, name -> Function) for the perturbed model."""
    tmp = tmp_path_factory.mktemp("perturbed")
    toml = tmp / "perturbed.toml"
    toml.write_text(perturbed_model_text())
    model = load_model_json(rust_model_json(toml, tmp))
    return model, {s.name: s.function for s in derive(model).specs}


# ------------------------------------------------------------- Pinocchio on the original URDFs


def pinocchio_on_urdf(urdf_path):
    """Pinocchio's model of a URDF with a root of PX, PY, PZ, RZ, RY, RX joints: its q and v are
    quadbal's x, y, z, yaw, pitch, roll (ZYX) and their time derivatives."""
    import pinocchio as pin

    root = pin.JointModelComposite()
    for j in (pin.JointModelPX(), pin.JointModelPY(), pin.JointModelPZ(),
              pin.JointModelRZ(), pin.JointModelRY(), pin.JointModelRX()):
        root.addJoint(j)
    return pin.buildModelFromUrdf(str(urdf_path), root)


@pytest.fixture(scope="module")
def worst():
    """The largest relative error per key (robot, term...), printed at the end (pytest -s)."""
    table = {}
    yield table
    for key, value in sorted(table.items()):
        print(f"\nworst relative error vs Pinocchio, {key}: {value:.2e}", end="")
