"""A malformed model file is rejected with an error that names the file and the field.

The cases mirror ``tests/model_file.rs`` (the Rust parser), so both sides are held to the same
rules and the same dotted field names.
"""

import os
import subprocess
import sys

import pytest

from conftest import MODEL_PATH, ROOT
from quadbal_codegen.model import ModelError, load_model, parse_model

GOOD = MODEL_PATH.read_text()
BROKEN = "models/broken.toml"


def load(text: str):
    return parse_model(text.encode(), BROKEN)


def edit(after: str, old: str, new: str) -> str:
    """Replace the first `old` after the first `after`."""
    start = GOOD.index(after)
    at = start + GOOD[start:].index(old)
    return GOOD[:at] + new + GOOD[at + len(old):]


def expect(text: str, field: str, part: str = ""):
    with pytest.raises(ModelError) as info:
        load(text)
    err = info.value
    assert err.field == field, str(err)
    shown = str(err)
    assert shown.startswith(f"{BROKEN}: field `{field}`: "), shown
    assert part in shown, shown
    return err


def test_the_shipped_model_loads():
    m = load_model(MODEL_PATH)
    assert m.name == "starleth"
    assert abs(m.total_mass - 50.0) < 1e-12
    assert len(m.sha256) == 64
    assert [leg.name for leg in m.legs] == ["LF", "RF", "LH", "RH"]
    assert m.nominal.kfe_sign == -1.0 and isinstance(m.nominal.kfe_sign, float)


def test_sha256_is_of_the_file_bytes():
    import hashlib

    assert load_model(MODEL_PATH).sha256 == hashlib.sha256(MODEL_PATH.read_bytes()).hexdigest()


def test_missing_field():
    expect(edit("[legs.RF.thigh]", "mass = 2.0\n", ""), "legs.RF.thigh", "missing field `mass`")


def test_missing_top_level_field():
    expect(GOOD.replace("gravity = 9.81", ""), "", "missing field `gravity`")


def test_unknown_field():
    expect(edit("[body]", "mass = 40.0", "mas = 40.0"), "body.mas", "unknown field `mas`")


def test_unknown_table():
    expect(GOOD.replace("[contact]", "[contacts]"), "contacts", "unknown field `contacts`")


def test_wrong_type():
    expect(edit("[contact]", "0.25", '"low"'), "contact.friction_coefficient", "expected f64")


def test_boolean_is_not_a_number():
    expect(edit("[legs.LF]", "[1.0, 0.0, 0.0]", "[true, 0.0, 0.0]"), "legs.LF.axes[0][0]", "boolean")


def test_wrong_vector_length():
    expect(edit("[legs.LH]", "foot = [0.0, 0.0, -0.22]", "foot = [0.0, -0.22]"), "legs.LH.foot",
           "invalid length 2")


def test_negative_mass():
    expect(edit("[legs.LH.shank]", "mass = 0.5", "mass = -0.5"), "legs.LH.shank.mass", "negative")


def test_not_a_number():
    expect(edit("[body]", "mass = 40.0", "mass = nan"), "body.mass", "not a finite number")


def test_non_positive_gravity():
    expect(GOOD.replace("gravity = 9.81", "gravity = 0.0"), "gravity", "must be positive")


def test_kfe_sign():
    expect(GOOD.replace("kfe_sign = -1", "kfe_sign = 0.5"), "nominal.kfe_sign", "must be 1 or -1")


def test_inertia_not_positive_definite():
    text = edit("[legs.LF.thigh]", "[0.0, 0.0, 1.0e-4]", "[0.0, 0.0, -1.0e-4]")
    expect(text, "legs.LF.thigh.inertia", "not positive definite")


def test_inertia_not_symmetric():
    text = edit("[body]", "[[0.4896666666666667, 0.0, 0.0]", "[[0.4896666666666667, 0.1, 0.0]")
    expect(text, "body.inertia", "not symmetric")


def test_inertia_violating_the_triangle_inequality():
    text = edit("[body]", "[0.0, 0.0, 1.2896666666666667]", "[0.0, 0.0, 9.0]")
    expect(text, "body.inertia", "triangle inequality")


def test_massless_link_with_inertia():
    text = edit("[legs.RH.hip]", "[[0.0, 0.0, 0.0]", "[[1.0, 0.0, 0.0]")
    expect(text, "legs.RH.hip.inertia", "massless")


def test_missing_leg():
    start = GOOD.index("# ---------------------------------------------------------------- RH")
    expect(GOOD[:start], "legs.RH", "exactly the legs LF, RF, LH, RH")


def test_unknown_leg():
    expect(GOOD.replace("[legs.RH", "[legs.XX"), "legs.XX", "unknown leg")


def test_a_fifth_leg():
    start = GOOD.index("# ---------------------------------------------------------------- RH")
    fifth = GOOD[start:].replace("legs.RH", "legs.RM")
    expect(GOOD + fifth, "legs.RM", "unknown leg")


def test_leg_names_are_checked_before_leg_contents():
    text = edit("[legs.LF.thigh]", "mass = 2.0", "mass = -2.0").replace("[legs.RH", "[legs.XX")
    expect(text, "legs.XX", "unknown leg")


def test_axis_not_unit():
    text = edit("[legs.RF]", "axes = [[1.0, 0.0, 0.0]", "axes = [[2.0, 0.0, 0.0]")
    expect(text, "legs.RF.axes", "unit vector")


def test_limits_reversed():
    expect(edit("[legs.LF]", "[-0.8, 0.8]", "[0.8, -0.8]"), "legs.LF.position_limits", "not below")


def test_torque_limit_not_positive():
    text = edit("[legs.LH]", "torque_limits = [60.0, 60.0, 60.0]", "torque_limits = [60.0, 0.0, 60.0]")
    expect(text, "legs.LH.torque_limits", "must be positive")


def test_unsupported_format_version():
    expect(GOOD.replace("format_version = 1", "format_version = 7"), "format_version", "reads format 1")


def test_format_version_must_be_an_integer():
    expect(GOOD.replace("format_version = 1", "format_version = 1.0"), "format_version", "expected u32")


def test_not_toml():
    with pytest.raises(ModelError) as info:
        load("this is [ not toml")
    assert str(info.value).startswith(f"{BROKEN}: field ``: ")


def test_unreadable_file_names_the_path():
    with pytest.raises(ModelError) as info:
        load_model("models/does-not-exist.toml")
    assert "models/does-not-exist.toml" in str(info.value)
    assert "cannot read model file" in str(info.value)


def test_cli_rejects_a_bad_model_and_leaves_the_output_alone(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(edit("[legs.LH.shank]", "mass = 0.5", "mass = -0.5"))
    out = tmp_path / "ir.json"
    out.write_text("previous IR\n")
    before = out.stat().st_mtime_ns
    env = dict(os.environ, PYTHONPATH=str(ROOT / "codegen" / "python"))
    r = subprocess.run(
        [sys.executable, "-m", "quadbal_codegen", "derive", "--model", str(bad), "--out", str(out)],
        capture_output=True, text=True, env=env, cwd=ROOT,
    )
    assert r.returncode == 2, r.stderr
    assert "legs.LH.shank.mass" in r.stderr
    assert out.read_text() == "previous IR\n" and out.stat().st_mtime_ns == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.toml", "ir.json"]
