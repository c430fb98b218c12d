"""quadbal.Settings is the Rust Settings: every field by its name (groups as objects), the same
checks as a scenario file's [controller_settings], and the stub lists every field."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import quadbal

STUB = Path(quadbal.__file__).with_name("_quadbal.pyi")


def stub_fields() -> set[str]:
    """The dotted paths the stub declares: Settings' attributes, a group's through its class."""
    classes = {n.name: n for n in ast.parse(STUB.read_text()).body if isinstance(n, ast.ClassDef)}

    def attributes(name: str) -> dict[str, str]:
        return {
            n.target.id: ast.unparse(n.annotation)
            for n in classes[name].body
            if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
        }

    paths = set()
    for field, kind in attributes("Settings").items():
        if kind in classes and "SettingsGroup" in [ast.unparse(b) for b in classes[kind].bases]:
            paths |= {f"{field}.{inner}" for inner in attributes(kind)}
        else:
            paths.add(field)
    return paths


def test_the_stub_declares_every_field_and_no_other():
    assert stub_fields() == set(quadbal.Settings.fields())


def test_every_field_reads_and_writes_by_its_path():
    model = quadbal.Model.builtin("go1")
    s = quadbal.Settings.for_model(model)
    for path in quadbal.Settings.fields():
        *groups, name = path.split(".")
        owner = s
        for g in groups:
            owner = getattr(owner, g)
        value = getattr(owner, name)
        assert type(value) in (float, int, bool, str, list), (path, value)
        setattr(owner, name, value)  # the same value back: accepted, unchanged
    assert s == quadbal.Settings.for_model(model)
    s.integral.gain = np.array([0.0, 0.0, 100.0, 0.0, 100.0, 100.0])
    s.slip.speed = 0.2
    s.solver.max_iter = 20
    assert s.integral.gain == [0.0, 0.0, 100.0, 0.0, 100.0, 100.0]
    assert s.to_dict()["slip"] == {"speed": 0.2, "friction_scale": 0.5}
    assert s.solver.max_iter == 20 and s.solver.tol_gap == 1e-8
    s.validate()


def test_update_takes_a_controller_settings_table():
    s = quadbal.Settings.for_model(quadbal.Model.builtin("starleth"))
    s.update({"kp_body": [50] * 6, "integral": {"gain": [0, 0, 10, 0, 10, 10]}, "strict": True})
    assert s.kp_body == [50.0] * 6 and s.integral.gain[2] == 10.0 and s.strict
    assert s.integral.band == [0.02, 0.02, 0.02, 0.05, 0.05, 0.05]


def test_bad_names_types_and_values_are_named():
    s = quadbal.Settings.for_model(quadbal.Model.builtin("starleth"))
    with pytest.raises(AttributeError, match="unknown field `ki`"):
        s.ki = 1.0
    with pytest.raises(AttributeError, match="no field `integral.gian`"):
        s.integral.gian
    with pytest.raises(TypeError, match="kp_body: expected 6 values, found 5"):
        s.kp_body = [1.0] * 5
    with pytest.raises(TypeError, match="strict"):
        s.strict = 1.0
    with pytest.raises(ValueError, match="unknown variant `cube`"):
        s.friction_model = "cube"
    assert s == quadbal.Settings.for_model(quadbal.Model.builtin("starleth"))
    s.integral.gain = [0.0, 0.0, 5000.0, 0.0, 0.0, 0.0]  # a type-correct value out of bounds
    with pytest.raises(quadbal.ControlError, match=r"integral\.gain\[2\]"):
        s.validate()
    with pytest.raises(quadbal.ControlError, match=r"integral\.gain\[2\]"):
        quadbal.Controller(quadbal.Model.builtin("starleth"), s)


def test_a_scenarios_settings_take_the_same_keys():
    sc = quadbal.Scenario.load("standing-push")
    sc.override_settings({"integral": {"gain": [0.0] * 6}}, friction_margin=0.0, strict=None)
    s = sc.settings()
    assert s.integral.gain == [0.0] * 6 and s.friction_margin == 0.0
    with pytest.raises(AttributeError, match="unknown field `zzz`"):
        sc.override_settings(zzz=1.0)
