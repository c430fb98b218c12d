"""The IR of codegen/IR.md: structure, and the instruction streams replayed against CasADi."""

import json
import math

import casadi as ca
import numpy as np
import pytest

from conftest import MODEL_PATH
from quadbal_codegen.derive import N_LEGS, contact_set_name
from quadbal_codegen.ir import build_ir, write_ir

KINDS = {"mass_matrix", "nonlinear_effects", "gravity", "foot_positions", "foot_jacobians",
         "foot_jdot_v", "leg_jacobian_determinants", "chi", "chidot_v", "chidot"}


@pytest.fixture(scope="module")
def ir(model, specs, tmp_path_factory):
    path = tmp_path_factory.mktemp("ir") / "ir.json"
    write_ir(path, build_ir(model, "models/starleth.toml", specs))
    return json.loads(path.read_text())


def test_header(ir, model):
    assert ir["format"] == "quadbal-ir" and ir["version"] == 1
    assert ir["model"] == {"name": "starleth", "path": "models/starleth.toml", "sha256": model.sha256}
    assert ir["generator"]["casadi"] == ca.__version__
    assert ir["dims"] == {"nq": 18, "nv": 18, "n_base": 6, "n_legs": 4, "joints_per_leg": 3}
    assert [l["name"] for l in ir["legs"]] == ["LF", "RF", "LH", "RH"]
    assert [j["name"] for j in ir["joints"]] == ["HAA", "HFE", "KFE"]
    assert set(ir) == {"format", "version", "model", "generator", "dims", "legs", "joints",
                       "op_names", "functions"}


def test_functions_and_order(ir):
    names = [f["name"] for f in ir["functions"]]
    assert names[:7] == ["mass_matrix", "nonlinear_effects", "gravity", "foot_positions",
                         "foot_jacobians", "foot_jdot_v", "leg_jacobian_determinants"]
    sets = [f["contact_set"] for f in ir["functions"][7:]]
    assert sets == sorted(sets) and set(sets) == set(range(1 << N_LEGS))
    assert "chi_flight" in names and "chidot_v_stance_lf_rf_lh_rh" in names
    assert len(set(names)) == len(names)
    for f in ir["functions"]:
        assert f["kind"] in KINDS
        assert f["module"] == {"chi": "contact", "chidot_v": "contact", "chidot": "contact"}.get(
            f["kind"], "dynamics" if f["kind"] in ("mass_matrix", "nonlinear_effects", "gravity")
            else "kinematics")
        if f["contact_set"] is not None:
            assert f["name"] == f"{f['kind']}_{contact_set_name(f['contact_set'])}"


def test_ports_and_instructions_are_consistent(ir):
    used = set()
    for f in ir["functions"]:
        for p in f["inputs"] + f["outputs"]:
            assert len(p["colind"]) == p["ncol"] + 1 and p["colind"][0] == 0
            assert p["colind"][-1] == len(p["row"]) and all(0 <= r < p["nrow"] for r in p["row"])
            assert all(a <= b for a, b in zip(p["colind"], p["colind"][1:]))
        for p in f["inputs"]:
            assert len(p["row"]) == p["nrow"] * p["ncol"]  # inputs are dense
        n = f["n_instructions"]
        assert all(len(f[k]) == n for k in ("instruction_id", "instruction_input",
                                            "instruction_output", "instruction_constant"))
        for op, c in zip(f["instruction_id"], f["instruction_constant"]):
            if op != ca.OP_CONST:
                assert c == 0
            else:
                assert math.isfinite(c)
        used |= set(f["instruction_id"])
    assert {int(k) for k in ir["op_names"]} == used
    for k, name in ir["op_names"].items():
        assert getattr(ca, name) == int(k)


def run(f: dict, op_names: dict, args: list) -> list:
    """Execute one function's instruction stream (CasADi's work-vector machine)."""
    unary = {"OP_NEG": lambda a: -a, "OP_SQ": lambda a: a * a, "OP_TWICE": lambda a: 2.0 * a,
             "OP_INV": lambda a: 1.0 / a, "OP_SIN": math.sin, "OP_COS": math.cos,
             "OP_SQRT": math.sqrt, "OP_ASSIGN": lambda a: a}
    binary = {"OP_ADD": lambda a, b: a + b, "OP_SUB": lambda a, b: a - b,
              "OP_MUL": lambda a, b: a * b, "OP_DIV": lambda a, b: a / b}
    outs = [np.zeros(p["nrow"] * p["ncol"]) for p in f["outputs"]]
    nz_index = [[c * p["nrow"] + p["row"][k] for c in range(p["ncol"])
                 for k in range(p["colind"][c], p["colind"][c + 1])] for p in f["outputs"]]
    w = {}
    for op, inp, out, const in zip(f["instruction_id"], f["instruction_input"],
                                   f["instruction_output"], f["instruction_constant"]):
        name = op_names[str(op)]
        if name == "OP_INPUT":
            w[out[0]] = float(args[inp[0]][inp[1]])
        elif name == "OP_OUTPUT":
            outs[out[0]][nz_index[out[0]][out[1]]] = w[inp[0]]
        elif name == "OP_CONST":
            w[out[0]] = const
        elif name in unary:
            w[out[0]] = unary[name](w[inp[0]])
        else:
            w[out[0]] = binary[name](w[inp[0]], w[inp[1]])
    return [o.reshape(p["ncol"], p["nrow"]).T for o, p in zip(outs, f["outputs"])]


def test_instruction_streams_reproduce_the_casadi_functions(ir, functions):
    rng = np.random.default_rng(5)
    for f in ir["functions"]:
        args = [rng.uniform(-1, 1, p["nrow"]) for p in f["inputs"]]
        ours = run(f, ir["op_names"], args)
        ref = functions[f["name"]](*args)
        ref = [ref] if len(f["outputs"]) == 1 else ref
        for a, b in zip(ours, ref):
            np.testing.assert_allclose(a, np.array(b), rtol=0, atol=1e-13)


def test_floats_round_trip(ir):
    for f in ir["functions"]:
        for c in f["instruction_constant"]:
            assert float(json.dumps(c)) == c


def test_write_is_atomic_and_replaces(tmp_path):
    path = tmp_path / "sub" / "ir.json"
    write_ir(path, {"a": 1.0})
    write_ir(path, {"a": 0.1})
    assert json.loads(path.read_text()) == {"a": 0.1}
    assert [p.name for p in path.parent.iterdir()] == ["ir.json"]
    with pytest.raises(ValueError):
        write_ir(path, {"a": float("nan")})
    assert json.loads(path.read_text()) == {"a": 0.1}
    assert [p.name for p in path.parent.iterdir()] == ["ir.json"]


def test_model_path_is_recorded_as_given(model, specs):
    ir = build_ir(model, str(MODEL_PATH), specs[:1])
    assert ir["model"]["path"] == str(MODEL_PATH)
