//! Lowers CasADi's work-vector instruction stream into SSA statements.
//!
//! CasADi reuses work slots; every assignment here gets a fresh name instead, so the Rust is a
//! straight sequence of `let` bindings the compiler can schedule freely. Instructions whose
//! value reaches no output are dropped, and a joint angle's sine and cosine get readable names
//! and come from one `sin_cos` call (the shared crate's) for both.

use crate::ir::{Function, Ir};
use crate::EmitError;

/// A function body ready to render.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    pub lines: Vec<String>,
    /// Arithmetic operations kept (inputs, constants and stores excluded).
    pub n_ops: usize,
    /// Whether each input is read at all (an unread one is named `_x` in the signature).
    pub inputs_used: Vec<bool>,
}

#[derive(Debug, Clone, Copy)]
enum Op {
    Input,
    Output,
    Const,
    Unary(&'static str),
    Binary(&'static str),
}

/// How each CasADi op is written in Rust. `{a}` and `{b}` are the operand names.
fn classify(name: &str) -> Option<Op> {
    use Op::{Binary, Unary};
    Some(match name {
        "OP_INPUT" => Op::Input,
        "OP_OUTPUT" => Op::Output,
        "OP_CONST" => Op::Const,
        "OP_ASSIGN" => Unary("{a}"),
        "OP_NEG" => Unary("-{a}"),
        "OP_SQ" => Unary("{a} * {a}"),
        "OP_TWICE" => Unary("2.0 * {a}"),
        "OP_INV" => Unary("1.0 / {a}"),
        "OP_SQRT" => Unary("{a}.sqrt()"),
        "OP_SIN" => Unary("{a}.sin()"),
        "OP_COS" => Unary("{a}.cos()"),
        "OP_TAN" => Unary("{a}.tan()"),
        "OP_EXP" => Unary("{a}.exp()"),
        "OP_LOG" => Unary("{a}.ln()"),
        "OP_FABS" => Unary("{a}.abs()"),
        "OP_ADD" => Binary("{a} + {b}"),
        "OP_SUB" => Binary("{a} - {b}"),
        "OP_MUL" => Binary("{a} * {b}"),
        "OP_DIV" => Binary("{a} / {b}"),
        "OP_POW" | "OP_CONSTPOW" => Binary("{a}.powf({b})"),
        "OP_ATAN2" => Binary("{a}.atan2({b})"),
        "OP_FMIN" => Binary("{a}.min({b})"),
        "OP_FMAX" => Binary("{a}.max({b})"),
        _ => return None,
    })
}

/// A float literal that parses back to exactly `x`.
pub fn literal(x: f64) -> Option<String> {
    if !x.is_finite() {
        return None;
    }
    // `{:?}` is the shortest representation that round-trips; it always has a `.` or an `e`.
    Some(format!("{x:?}"))
}

/// An operand as it appears in an expression.
#[derive(Debug, Clone)]
enum Value {
    Name(String),
    Literal(f64),
}

impl Value {
    fn render(&self, receiver: bool) -> String {
        match self {
            Value::Name(n) => n.clone(),
            Value::Literal(x) => {
                let s = literal(*x).expect("checked finite when read");
                if receiver || s.starts_with('-') {
                    format!("({s})")
                } else {
                    s
                }
            }
        }
    }
}

fn operand(
    f: &Function,
    k: usize,
    pos: usize,
    slots: &[Option<Value>],
) -> Result<Value, EmitError> {
    let slot = *f.instruction_input[k]
        .get(pos)
        .ok_or_else(|| bad(f, k, "missing operand"))?;
    usize::try_from(slot)
        .ok()
        .and_then(|s| slots.get(s).cloned().flatten())
        .ok_or_else(|| {
            bad(
                f,
                k,
                &format!("reads work slot {slot} before it is written"),
            )
        })
}

fn bad(f: &Function, k: usize, what: &str) -> EmitError {
    EmitError::Instruction {
        function: f.name.clone(),
        index: k,
        detail: what.to_owned(),
    }
}

fn index(f: &Function, k: usize, v: &[i64], pos: usize) -> Result<usize, EmitError> {
    v.get(pos)
        .and_then(|&x| usize::try_from(x).ok())
        .ok_or_else(|| bad(f, k, "missing or negative index"))
}

/// Lowers one function. `ir` supplies the op names.
pub fn lower(ir: &Ir, f: &Function) -> Result<Body, EmitError> {
    let n = f.n_instructions;
    let mut ops = Vec::with_capacity(n);
    for (k, id) in f.instruction_id.iter().enumerate() {
        let name = ir
            .op_names
            .get(&id.to_string())
            .ok_or_else(|| EmitError::UnknownOp {
                function: f.name.clone(),
                index: k,
                op: format!("id {id} (not in op_names)"),
            })?;
        let op = classify(name).ok_or_else(|| EmitError::UnknownOp {
            function: f.name.clone(),
            index: k,
            op: name.clone(),
        })?;
        if matches!(op, Op::Const) && literal(f.instruction_constant[k]).is_none() {
            return Err(bad(f, k, "constant is not finite"));
        }
        ops.push(op);
    }

    // Liveness, backwards: an instruction is kept if a later kept one reads its slot.
    let mut live_slot = std::collections::HashSet::new();
    let mut keep = vec![false; n];
    for k in (0..n).rev() {
        let out = &f.instruction_output[k];
        let used = match ops[k] {
            Op::Output => true,
            _ => {
                let s = index(f, k, out, 0)?;
                live_slot.remove(&s)
            }
        };
        if used {
            keep[k] = true;
            let reads = match ops[k] {
                Op::Output | Op::Unary(_) => 1,
                Op::Binary(_) => 2,
                Op::Input | Op::Const => 0,
            };
            for pos in 0..reads {
                live_slot.insert(index(f, k, &f.instruction_input[k], pos)?);
            }
        }
    }

    let outputs: Vec<Vec<usize>> = f.outputs.iter().map(|p| p.dense_indices()).collect();
    let mut written: Vec<Vec<bool>> = f
        .outputs
        .iter()
        .map(|p| vec![false; p.n_elements()])
        .collect();
    let max_slot = f
        .instruction_output
        .iter()
        .zip(&ops)
        .filter(|(_, op)| !matches!(op, Op::Output))
        .filter_map(|(o, _)| o.first().and_then(|&s| usize::try_from(s).ok()))
        .max()
        .map_or(0, |m| m + 1);
    let mut slots: Vec<Option<Value>> = vec![None; max_slot];
    let mut lines = Vec::new();
    let mut n_ops = 0;
    let mut inputs_used = vec![false; f.inputs.len()];
    // The sine-cosine pairs of inputs (by the name of the sine): the line that binds them, the
    // cosine's name and the argument; and the names the kept instructions bind.
    let mut pair_lines: std::collections::BTreeMap<String, (usize, String, String)> =
        std::collections::BTreeMap::new();
    let mut needed = std::collections::BTreeSet::new();
    let mut fresh = 0usize;
    let mut tmp = || {
        fresh += 1;
        format!("t{}", fresh - 1)
    };

    for k in 0..n {
        if !keep[k] {
            continue;
        }
        let (inp, out) = (&f.instruction_input[k], &f.instruction_output[k]);
        match ops[k] {
            Op::Input => {
                let (i, nz) = (index(f, k, inp, 0)?, index(f, k, inp, 1)?);
                let port = f.inputs.get(i).ok_or_else(|| bad(f, k, "no such input"))?;
                if nz >= port.n_elements() {
                    return Err(bad(f, k, "input element out of range"));
                }
                inputs_used[i] = true;
                let name = format!("{}{nz}", port.name);
                lines.push(format!("let {name} = {}[{nz}];", port.name));
                slots[index(f, k, out, 0)?] = Some(Value::Name(name));
            }
            Op::Const => {
                slots[index(f, k, out, 0)?] = Some(Value::Literal(f.instruction_constant[k]));
            }
            Op::Output => {
                let (o, nz) = (index(f, k, out, 0)?, index(f, k, out, 1)?);
                let dense = *outputs
                    .get(o)
                    .and_then(|d| d.get(nz))
                    .ok_or_else(|| bad(f, k, "output element out of range"))?;
                let v = operand(f, k, 0, &slots)?;
                written[o][dense] = true;
                lines.push(format!(
                    "{}[{dense}] = {};",
                    f.outputs[o].name,
                    v.render(false)
                ));
            }
            Op::Unary(pattern @ ("{a}.sin()" | "{a}.cos()")) => {
                // Sine and cosine come in pairs from `sin_cos` (one argument reduction, the
                // same bits on any CPU): the first of the two that is needed binds both.
                let a = operand(f, k, 0, &slots)?;
                let is_sin = pattern == "{a}.sin()";
                let (name, pair) = match &a {
                    Value::Name(q) if is_input_name(f, q) => {
                        let pair = (format!("sin_{q}"), format!("cos_{q}"));
                        (if is_sin { &pair.0 } else { &pair.1 }.clone(), Some(pair))
                    }
                    _ => (tmp(), None),
                };
                needed.insert(name.clone());
                match pair {
                    Some((s, c)) if !pair_lines.contains_key(&s) => {
                        pair_lines.insert(s.clone(), (lines.len(), c.clone(), a.render(false)));
                        lines.push(String::new()); // written below, once it is known which are read
                    }
                    Some(_) => {}
                    None => {
                        let part = if is_sin { 0 } else { 1 };
                        lines.push(format!(
                            "let {name} = crate::sin_cos({}).{part};",
                            a.render(false)
                        ));
                    }
                }
                n_ops += 1;
                slots[index(f, k, out, 0)?] = Some(Value::Name(name));
            }
            Op::Unary(pattern) => {
                let a = operand(f, k, 0, &slots)?;
                let name = tmp();
                let receiver = pattern.starts_with("{a}.");
                let expr = pattern.replace("{a}", &a.render(receiver));
                lines.push(format!("let {name} = {expr};"));
                n_ops += 1;
                slots[index(f, k, out, 0)?] = Some(Value::Name(name));
            }
            Op::Binary(pattern) => {
                let a = operand(f, k, 0, &slots)?;
                let b = operand(f, k, 1, &slots)?;
                let receiver = pattern.starts_with("{a}.");
                let expr = pattern
                    .replace("{a}", &a.render(receiver))
                    .replace("{b}", &b.render(false));
                let name = tmp();
                lines.push(format!("let {name} = {expr};"));
                n_ops += 1;
                slots[index(f, k, out, 0)?] = Some(Value::Name(name));
            }
        }
    }
    // A pair binds both only where both are read (an unread binding would be a warning).
    for (sin, (at, cos, arg)) in &pair_lines {
        lines[*at] = match (needed.contains(sin), needed.contains(cos)) {
            (true, true) => format!("let ({sin}, {cos}) = crate::sin_cos({arg});"),
            (true, false) => format!("let {sin} = crate::sin_cos({arg}).0;"),
            _ => format!("let {cos} = crate::sin_cos({arg}).1;"),
        };
    }
    // Structural zeros: every output element is written, so callers never see stale data.
    for (o, port) in f.outputs.iter().enumerate() {
        for (i, w) in written[o].iter().enumerate() {
            if !w {
                lines.push(format!("{}[{i}] = 0.0;", port.name));
            }
        }
    }
    Ok(Body {
        lines,
        n_ops,
        inputs_used,
    })
}

fn is_input_name(f: &Function, name: &str) -> bool {
    f.inputs.iter().any(|p| {
        name.strip_prefix(p.name.as_str())
            .is_some_and(|rest| !rest.is_empty() && rest.bytes().all(|b| b.is_ascii_digit()))
    })
}
