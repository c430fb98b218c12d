"""The derivation reads the model the Rust validator wrote (``quadbal-codegen model-json``) and
checks only the format and version of that JSON: the rules on a model file are tested in Rust
(``model/tests/model_file.rs``, ``codegen/tests/cli.rs``)."""

import hashlib
import json
import os
import subprocess
import sys

import pytest

from conftest import MODEL_PATH, ROOT
from quadbal_codegen.model import JSON_FORMAT, JSON_VERSION, ModelJsonError, parse_model_json


def test_the_model_is_the_one_rust_validated(model):
    assert model.name == "starleth"
    assert model.path == "models/starleth.toml"
    assert model.sha256 == hashlib.sha256(MODEL_PATH.read_bytes()).hexdigest()
    assert abs(model.total_mass - 50.0) < 1e-12
    assert [leg.name for leg in model.legs] == ["LF", "RF", "LH", "RH"]
    assert all(leg.foot_radius == 0.0 and isinstance(leg.foot_radius, float) for leg in model.legs)
    assert all(angles[2] < 0 for angles in model.nominal.joint_angles)


@pytest.mark.parametrize(
    "change, shown",
    [
        ({"format": "quadbal-ir"}, f"has format `quadbal-ir` version {JSON_VERSION}"),
        ({"version": JSON_VERSION + 1}, f"has format `{JSON_FORMAT}` version {JSON_VERSION + 1}"),
        ({"format": None}, "has format `None`"),
    ],
)
def test_another_format_or_version_is_refused(model_json, change, shown):
    doc = json.loads(model_json.read_text())
    doc.update(change)
    with pytest.raises(ModelJsonError) as info:
        parse_model_json(json.dumps(doc), "m.json")
    assert str(info.value).startswith("m.json: this reader takes format `quadbal-model` version 2")
    assert shown in str(info.value)


def test_not_json_is_refused():
    with pytest.raises(ModelJsonError, match="^m.json: not JSON"):
        parse_model_json("[legs.LF]\nmass = 1", "m.json")
    with pytest.raises(ModelJsonError, match="this reader takes format"):
        parse_model_json("[1, 2]", "m.json")


def test_cli_refuses_a_model_file_that_is_not_the_json_and_leaves_the_output_alone(tmp_path):
    out = tmp_path / "ir.json"
    out.write_text("previous IR\n")
    before = out.stat().st_mtime_ns
    env = dict(os.environ, PYTHONPATH=str(ROOT / "codegen" / "python"))
    r = subprocess.run(
        [sys.executable, "-m", "quadbal_codegen", "derive", "--model-json", str(MODEL_PATH),
         "--out", str(out)],
        capture_output=True, text=True, env=env, cwd=ROOT,
    )
    assert r.returncode == 2, r.stderr
    assert r.stderr.startswith(f"error: {MODEL_PATH}: not JSON"), r.stderr
    assert out.read_text() == "previous IR\n" and out.stat().st_mtime_ns == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["ir.json"]
