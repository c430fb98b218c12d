//! The emitter rejects malformed IR with a typed error instead of rendering wrong code.

use quadbal_codegen::ir::Ir;
use quadbal_codegen::lower::{literal, lower};
use quadbal_codegen::EmitError;
use serde_json::{json, Value};

/// A one-function IR: gravity(q) = [sin(q0) * 2.5, 0, ...] with CasADi's instruction layout.
fn ir() -> Value {
    let dense = |n: usize| json!({"name": "x", "nrow": n, "ncol": 1, "colind": [0, n], "row": (0..n).collect::<Vec<_>>()});
    json!({
        "format": "quadbal-ir",
        "version": 3,
        "model": {"name": "toy", "path": "models/toy.toml", "sha256": "00"},
        "generator": {"casadi": "3.8.2"},
        "dims": {"nq": 18, "nv": 18, "n_base": 6, "n_legs": 4, "joints_per_leg": 3},
        "legs": [{"name": "LF", "doc": ""}, {"name": "RF", "doc": ""}, {"name": "LH", "doc": ""}, {"name": "RH", "doc": ""}],
        "joints": [{"name": "HAA", "doc": ""}, {"name": "HFE", "doc": ""}, {"name": "KFE", "doc": ""}],
        "op_names": {"1": "OP_INPUT", "2": "OP_OUTPUT", "3": "OP_CONST", "4": "OP_SIN", "5": "OP_MUL"},
        "functions": [{
            "name": "gravity", "module": "dynamics", "doc": "toy", "kind": "gravity", "contact_set": null,
            "inputs": [dense(18)],
            "outputs": [{"name": "g", "nrow": 18, "ncol": 1, "colind": [0, 1], "row": [0]}],
            "n_instructions": 5,
            "instruction_id": [1, 4, 3, 5, 2],
            "instruction_input": [[0, 0], [0], [], [0, 1], [1]],
            "instruction_output": [[0], [0], [1], [1], [0, 0]],
            "instruction_constant": [0.0, 0.0, 2.5, 0.0, 0.0]
        }]
    })
}

/// A fused function with two outputs: contact_terms of contact set `bits` (n_ind inputs), with
/// chi[0] = t0 = sin(q0) * 2.5 and chidot_v[1] = v_ind0 * t0 (one temporary, two outputs).
fn contact_terms(bits: u8, n_ind: usize) -> Value {
    let dense = |name: &str, n: usize| json!({"name": name, "nrow": n, "ncol": 1, "colind": [0, n], "row": (0..n).collect::<Vec<_>>()});
    let mut chi_colind = vec![1usize; n_ind + 1];
    chi_colind[0] = 0;
    json!({
        "name": format!("contact_terms_{bits}"), "module": "contact", "doc": "toy",
        "kind": "contact_terms", "contact_set": bits,
        "inputs": [dense("q", 18), dense("v_ind", n_ind)],
        "outputs": [
            {"name": "chi", "nrow": 18, "ncol": n_ind, "colind": chi_colind, "row": [0]},
            {"name": "chidot_v", "nrow": 18, "ncol": 1, "colind": [0, 1], "row": [1]}
        ],
        "n_instructions": 8,
        "instruction_id": [1, 4, 3, 5, 2, 1, 5, 2],
        "instruction_input": [[0, 0], [0], [], [0, 1], [1], [1, 0], [2, 1], [3]],
        "instruction_output": [[0], [0], [1], [1], [0, 0], [2], [3], [1, 0]],
        "instruction_constant": [0.0, 0.0, 2.5, 0.0, 0.0, 0.0, 0.0, 0.0]
    })
}

fn with_functions(functions: Vec<Value>) -> Value {
    let mut v = ir();
    v["functions"] = Value::Array(functions);
    v
}

fn parse(v: &Value) -> Result<Ir, EmitError> {
    Ir::parse(&v.to_string())
}

#[test]
fn a_valid_stream_lowers_to_ssa_with_structural_zeros() {
    let ir = parse(&ir()).unwrap();
    let mut f = ir.functions[0].clone();
    f.inputs[0].name = "q".into();
    let body = lower(&ir, &f).unwrap();
    assert_eq!(body.n_ops, 2);
    assert_eq!(body.lines[0], "let q0 = q[0];");
    // only the sine is read: the pair call binds it alone
    assert_eq!(body.lines[1], "let sin_q0 = crate::sin_cos(q0).0;");
    assert_eq!(body.lines[2], "let t0 = sin_q0 * 2.5;");
    assert_eq!(body.lines[3], "g[0] = t0;");
    assert_eq!(body.lines.len(), 4 + 17, "17 structural zeros written");
    assert!(body.lines[4..].iter().all(|l| l.ends_with("= 0.0;")));
}

#[test]
fn a_sine_and_cosine_of_one_input_come_from_one_sin_cos_call() {
    // g[0] = cos(q0) * sin(q0): the first of the two binds both, the second adds no line.
    let mut v = ir();
    v["op_names"]["6"] = json!("OP_COS");
    v["functions"][0]["n_instructions"] = json!(5);
    v["functions"][0]["instruction_id"] = json!([1, 6, 4, 5, 2]);
    v["functions"][0]["instruction_input"] = json!([[0, 0], [0], [0], [1, 2], [3]]);
    v["functions"][0]["instruction_output"] = json!([[0], [1], [2], [3], [0, 0]]);
    v["functions"][0]["instruction_constant"] = json!([0.0, 0.0, 0.0, 0.0, 0.0]);
    let ir = parse(&v).unwrap();
    let mut f = ir.functions[0].clone();
    f.inputs[0].name = "q".into();
    let body = lower(&ir, &f).unwrap();
    assert_eq!(
        body.n_ops, 3,
        "sin, cos and the product, as CasADi counts them"
    );
    assert_eq!(
        &body.lines[..4],
        [
            "let q0 = q[0];",
            "let (sin_q0, cos_q0) = crate::sin_cos(q0);",
            "let t0 = cos_q0 * sin_q0;",
            "g[0] = t0;",
        ]
    );
}

#[test]
fn several_outputs_lower_into_their_own_arrays_named_from_the_ir() {
    let ir = parse(&with_functions(vec![contact_terms(15, 6)])).unwrap();
    let body = lower(&ir, &ir.functions[0]).unwrap();
    assert_eq!(body.inputs_used, [true, true]);
    assert_eq!(
        &body.lines[..6],
        [
            "let q0 = q[0];",
            "let sin_q0 = crate::sin_cos(q0).0;",
            "let t0 = sin_q0 * 2.5;",
            "chi[0] = t0;",
            "let v_ind0 = v_ind[0];",
            "let t1 = v_ind0 * t0;",
        ]
    );
    assert_eq!(body.lines[6], "chidot_v[1] = t1;");
    let zeros = &body.lines[7..];
    assert_eq!(
        zeros.len(),
        (18 * 6 - 1) + (18 - 1),
        "every other element zeroed"
    );
    assert!(zeros[..18 * 6 - 1].iter().all(|l| l.starts_with("chi[")));
    assert!(zeros[18 * 6 - 1..]
        .iter()
        .all(|l| l.starts_with("chidot_v[")));
}

#[test]
fn fused_outputs_out_of_order_are_rejected() {
    let mut f = contact_terms(15, 6);
    let outs = f["outputs"].as_array().unwrap().clone();
    f["outputs"] = json!([outs[1], outs[0]]);
    let err = parse(&with_functions(vec![f])).unwrap_err();
    assert!(
        matches!(&err, EmitError::Shape { function, .. } if function == "contact_terms_15"),
        "{err}"
    );
}

#[test]
fn a_function_in_the_wrong_module_is_rejected() {
    let mut v = ir();
    v["functions"][0]["module"] = json!("kinematics");
    let err = parse(&v).unwrap_err();
    assert!(
        matches!(
            &err,
            EmitError::Module {
                expected: "dynamics",
                ..
            }
        ),
        "{err}"
    );
    let mut f = contact_terms(15, 6);
    f["module"] = json!("dynamics");
    assert!(matches!(
        parse(&with_functions(vec![f])),
        Err(EmitError::Module {
            expected: "contact",
            ..
        })
    ));
}

#[test]
fn port_names_that_are_no_safe_rust_parameter_are_rejected() {
    for (port, bad) in [
        ("outputs", "fn"),
        ("outputs", "Chi"),
        ("outputs", "chi-dot"),
        ("outputs", "chi2"),
        ("outputs", "q"),
        ("outputs", "sin_q"),
        ("inputs", "t"),
        ("inputs", "cos_v"),
        ("inputs", ""),
    ] {
        let mut f = contact_terms(15, 6);
        f[port][1]["name"] = json!(bad);
        let err = parse(&with_functions(vec![f])).unwrap_err();
        assert!(
            matches!(&err, EmitError::PortName { name, .. } if name == bad),
            "{port} `{bad}`: {err}"
        );
    }
}

#[test]
fn contact_sets_of_one_kind_must_name_their_ports_alike() {
    let mut other = contact_terms(14, 9);
    other["outputs"][1]["name"] = json!("chidot_v_ind");
    let err = parse(&with_functions(vec![contact_terms(15, 6), other])).unwrap_err();
    assert!(
        matches!(&err, EmitError::PortNamesDiffer { function, other, .. }
            if function == "contact_terms_14" && other == "contact_terms_15"),
        "{err}"
    );
    assert!(parse(&with_functions(vec![
        contact_terms(15, 6),
        contact_terms(14, 9)
    ]))
    .is_ok());
}

#[test]
fn unknown_op_is_rejected() {
    let mut v = ir();
    v["op_names"]["4"] = json!("OP_BSPLINE");
    let ir = parse(&v).unwrap();
    let err = lower(&ir, &ir.functions[0]).unwrap_err();
    assert!(
        matches!(&err, EmitError::UnknownOp { op, index: 1, .. } if op == "OP_BSPLINE"),
        "{err}"
    );
}

#[test]
fn op_id_missing_from_the_name_table_is_rejected() {
    let mut v = ir();
    v["functions"][0]["instruction_id"][1] = json!(99);
    let ir = parse(&v).unwrap();
    assert!(matches!(
        lower(&ir, &ir.functions[0]),
        Err(EmitError::UnknownOp { .. })
    ));
}

#[test]
fn wrong_output_shape_is_rejected() {
    let mut v = ir();
    v["functions"][0]["outputs"][0]["nrow"] = json!(17);
    let err = parse(&v).unwrap_err();
    assert!(
        matches!(&err, EmitError::Shape { function, .. } if function == "gravity"),
        "{err}"
    );
}

#[test]
fn wrong_input_count_is_rejected() {
    let mut v = ir();
    let q = v["functions"][0]["inputs"][0].clone();
    v["functions"][0]["inputs"] = json!([q.clone(), q]);
    assert!(matches!(parse(&v), Err(EmitError::Shape { .. })));
}

#[test]
fn invalid_sparsity_is_rejected() {
    let mut v = ir();
    v["functions"][0]["outputs"][0]["row"] = json!([18]);
    assert!(matches!(parse(&v), Err(EmitError::Shape { .. })));
}

#[test]
fn instruction_arrays_of_unequal_length_are_rejected() {
    let mut v = ir();
    v["functions"][0]["instruction_constant"] = json!([0.0]);
    assert!(matches!(parse(&v), Err(EmitError::Shape { .. })));
}

#[test]
fn reading_an_unwritten_slot_is_rejected() {
    let mut v = ir();
    v["functions"][0]["instruction_input"][3] = json!([0, 7]);
    let ir = parse(&v).unwrap();
    assert!(matches!(
        lower(&ir, &ir.functions[0]),
        Err(EmitError::Instruction { index: 3, .. })
    ));
}

#[test]
fn non_finite_constant_is_rejected() {
    // JSON has no NaN, but a huge exponent overflows to infinity when parsed.
    let text = ir().to_string().replace("2.5", "1e999");
    match Ir::parse(&text) {
        Err(EmitError::Json(_)) => {}
        Ok(ir) => assert!(matches!(
            lower(&ir, &ir.functions[0]),
            Err(EmitError::Instruction { .. })
        )),
        Err(e) => panic!("unexpected error {e}"),
    }
}

#[test]
fn other_ir_versions_are_rejected() {
    for version in [1, 2, 4] {
        let mut v = ir();
        v["version"] = json!(version);
        assert!(matches!(parse(&v), Err(EmitError::Version { .. })));
    }
}

#[test]
fn unknown_keys_are_rejected() {
    let mut v = ir();
    v["functions"][0]["surprise"] = json!(1);
    assert!(matches!(parse(&v), Err(EmitError::Json(_))));
}

#[test]
fn literals_round_trip_exactly() {
    for x in [
        0.1,
        1.0 / 3.0,
        -2.5e-300,
        6.02214076e23,
        f64::MIN_POSITIVE,
        0.0,
        -0.0,
        1e-5,
    ] {
        let s = literal(x).unwrap();
        assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
        assert!(
            s.contains('.') || s.contains('e'),
            "{s} must be a float literal"
        );
    }
    assert!(literal(f64::NAN).is_none());
    assert!(literal(f64::INFINITY).is_none());
}
