"""The IR of codegen/IR.md: structure, and the instruction streams replayed against CasADi."""

import json
import math
import re

import casadi as ca
import numpy as np
import pytest

from conftest import MODEL_PATH
from quadbal_codegen.derive import N_LEGS, contact_set_name
from quadbal_codegen.ir import build_ir, write_ir

MODULES = {"mass_matrix": "dynamics", "nonlinear_effects": "dynamics", "gravity": "dynamics",
           "all_terms": "dynamics", "foot_positions": "kinematics",
           "foot_jacobians": "kinematics", "foot_jdot_v": "kinematics",
           "leg_jacobian_determinants": "kinematics", "chi": "contact", "chidot_v": "contact",
           "chidot": "contact", "contact_terms": "contact", "tick_terms": "contact"}
KINDS = set(MODULES)
#: The fused kinds and the functions whose outputs they have, in order.
FUSED = {"all_terms": ["mass_matrix", "nonlinear_effects", "foot_positions", "foot_jacobians",
                       "leg_jacobian_determinants"],
         "contact_terms": ["chi", "chidot_v"],
         "tick_terms": ["all_terms", "contact_terms"]}
#: Parts of a per-set fused function that are one function for all sets (`tick_terms_<set>`
#: has the outputs of `all_terms` and of `contact_terms_<set>`).
WHOLE = {"all_terms"}
RUST_KEYWORDS = {"as", "break", "const", "continue", "crate", "else", "enum", "extern", "false",
                 "fn", "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut",
                 "pub", "ref", "return", "self", "static", "struct", "super", "trait", "true",
                 "type", "unsafe", "use", "where", "while", "async", "await", "dyn", "gen"}


@pytest.fixture(scope="module")
def ir(model, specs, tmp_path_factory):
    path = tmp_path_factory.mktemp("ir") / "ir.json"
    write_ir(path, build_ir(model, "models/starleth.toml", specs))
    return json.loads(path.read_text())


def test_header(ir, model):
    assert ir["format"] == "quadbal-ir" and ir["version"] == 3
    assert ir["model"] == {"name": "starleth", "path": "models/starleth.toml", "sha256": model.sha256}
    assert ir["generator"]["casadi"] == ca.__version__
    assert ir["dims"] == {"nq": 18, "nv": 18, "n_base": 6, "n_legs": 4, "joints_per_leg": 3}
    assert [l["name"] for l in ir["legs"]] == ["LF", "RF", "LH", "RH"]
    assert [j["name"] for j in ir["joints"]] == ["HAA", "HFE", "KFE"]
    assert set(ir) == {"format", "version", "model", "generator", "dims", "legs", "joints",
                       "op_names", "functions"}


def test_functions_and_order(ir):
    names = [f["name"] for f in ir["functions"]]
    assert names[:8] == ["mass_matrix", "nonlinear_effects", "gravity", "foot_positions",
                         "foot_jacobians", "foot_jdot_v", "leg_jacobian_determinants",
                         "all_terms"]
    sets = [f["contact_set"] for f in ir["functions"][8:]]
    assert sets == sorted(sets) and set(sets) == set(range(1 << N_LEGS))
    for bits in range(1 << N_LEGS):
        kinds = [f["kind"] for f in ir["functions"] if f["contact_set"] == bits]
        # no chidot: the default build leaves it out (derive --with-chidot)
        assert kinds == ["chi", "chidot_v", "contact_terms", "tick_terms"]
    assert "chi_flight" in names and "chidot_v_stance_lf_rf_lh_rh" in names
    assert "contact_terms_flight" in names and "contact_terms_stance_lf_rf_lh_rh" in names
    assert len(set(names)) == len(names)
    for f in ir["functions"]:
        assert f["kind"] in KINDS
        assert f["module"] == MODULES[f["kind"]]
        if f["contact_set"] is not None:
            assert f["name"] == f"{f['kind']}_{contact_set_name(f['contact_set'])}"


def test_fused_functions_have_their_parts_ports_and_fewer_instructions(ir):
    by_name = {f["name"]: f for f in ir["functions"]}
    fused = [f for f in ir["functions"] if f["kind"] in FUSED]
    assert len(fused) == 1 + 2 * (1 << N_LEGS)
    for f in fused:
        suffix = f["name"][len(f["kind"]):]  # "" or "_<set>"
        parts = [by_name[p + ("" if p in WHOLE else suffix)] for p in FUSED[f["kind"]]]
        assert f["outputs"] == [o for p in parts for o in p["outputs"]]
        widest = max(parts, key=lambda p: len(p["inputs"]))
        assert f["inputs"] == widest["inputs"]
        separate = sum(p["n_instructions"] for p in parts)
        assert f["n_instructions"] <= separate
        # tick_terms saves less (M and h share little with chi): at most what it saves
        if f["kind"] != "tick_terms" and (f["kind"] == "all_terms" or f["contact_set"]):
            assert f["n_instructions"] < 0.9 * separate, (f["name"], f["n_instructions"], separate)


def test_port_names_are_safe_rust_parameters(ir):
    """The emitter's rule (codegen/IR.md): names its locals cannot collide with."""
    for f in ir["functions"]:
        names = [p["name"] for p in f["inputs"] + f["outputs"]]
        assert len(set(names)) == len(names), f["name"]
        for n in names:
            assert re.fullmatch(r"[a-z][a-z0-9_]*", n) and not n[-1].isdigit(), n
            assert n not in RUST_KEYWORDS and n != "t" and not n.startswith(("sin_", "cos_")), n


def test_each_sine_and_cosine_is_computed_once_per_function(ir):
    """No function evaluates sin or cos of the same input element twice (the fused ones
    included: that is what they are for)."""
    names = {int(k): v for k, v in ir["op_names"].items()}
    for f in ir["functions"]:
        source = {}  # work slot -> input element it holds
        seen = set()
        for op, inp, out in zip(f["instruction_id"], f["instruction_input"],
                                f["instruction_output"]):
            name = names[op]
            if name in ("OP_SIN", "OP_COS"):
                key = (name, source.get(inp[0]))
                assert key[1] is not None, f"{f['name']}: {name} of a non-input"
                assert key not in seen, f"{f['name']}: {name} of input {key[1]} twice"
                seen.add(key)
            if name != "OP_OUTPUT":
                source[out[0]] = tuple(inp) if name == "OP_INPUT" else None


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
