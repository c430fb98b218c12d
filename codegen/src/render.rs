//! View-models and templates. Every decision (file layout, names, signatures, which constants a
//! module imports) is made here in Rust; the askama templates only lay the strings out.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use askama::Template;

use crate::ir::{Function, Ir, Kind};
use crate::lower::{lower, Body};
use crate::EmitError;

/// One file of the generated crate, relative to its `src/`.
#[derive(Debug, Clone, PartialEq)]
pub struct RenderedFile {
    pub path: PathBuf,
    pub text: String,
}

/// What a rendered function cost, for the emitter's report.
#[derive(Debug, Clone, PartialEq)]
pub struct FunctionReport {
    pub path: String,
    pub n_instructions: usize,
    pub n_ops: usize,
    pub n_lines: usize,
}

struct FunctionView {
    doc: Vec<String>,
    name: String,
    params: String,
    lines: Vec<String>,
}

#[derive(Template)]
#[template(path = "module.rs", escape = "none")]
struct ModuleTemplate<'a> {
    banner: &'a str,
    doc: Vec<String>,
    imports: String,
    consts: Vec<String>,
    functions: Vec<FunctionView>,
}

struct NamedView {
    name: String,
    doc: String,
    index: usize,
}

#[derive(Template)]
#[template(path = "types.rs", escape = "none")]
struct TypesTemplate<'a> {
    banner: &'a str,
    legs: Vec<NamedView>,
    joints: Vec<NamedView>,
    leg_list: String,
    joint_list: String,
    leg_names: String,
}

struct ReexportView {
    module: String,
    names: String,
}

#[derive(Template)]
#[template(path = "lib.rs", escape = "none")]
struct LibTemplate<'a> {
    banner: &'a str,
    model_name: &'a str,
    model_path: &'a str,
    model_sha256: &'a str,
    generator: String,
    ir_version: u32,
    dims: Vec<(String, usize, String)>,
    reexports: Vec<ReexportView>,
    table: Vec<String>,
}

struct DispatchView {
    doc: Vec<String>,
    name: String,
    params: String,
    prologue: Vec<String>,
    arms: Vec<String>,
}

#[derive(Template)]
#[template(path = "contact.rs", escape = "none")]
struct ContactTemplate<'a> {
    banner: &'a str,
    modules: Vec<String>,
    dispatch: Vec<DispatchView>,
}

/// Rust names of a function's ports, and the lengths of their arrays as constant expressions.
fn signature(
    kind: Kind,
) -> (
    &'static str,
    Vec<(&'static str, &'static str)>,
    (&'static str, &'static str),
) {
    let (q, v, vi) = (("q", "NQ"), ("v", "NV"), ("v_ind", "N_IND"));
    match kind {
        Kind::MassMatrix => ("mass_matrix", vec![q], ("m", "NV * NV")),
        Kind::NonlinearEffects => ("nonlinear_effects", vec![q, v], ("h", "NV")),
        Kind::Gravity => ("gravity", vec![q], ("g", "NV")),
        Kind::FootPositions => ("foot_positions", vec![q], ("p", "3 * N_LEGS")),
        Kind::FootJacobians => ("foot_jacobians", vec![q], ("j", "3 * N_LEGS * NV")),
        Kind::FootJdotV => ("foot_jdot_v", vec![q, v], ("a", "3 * N_LEGS")),
        Kind::LegJacobianDeterminants => ("leg_jacobian_determinants", vec![q], ("det", "N_LEGS")),
        Kind::Chi => ("chi", vec![q], ("chi", "NV * N_IND")),
        Kind::ChidotV => ("chidot_v", vec![q, vi], ("chidot_v", "NV")),
        Kind::Chidot => ("chidot", vec![q, vi], ("chidot", "NV * N_IND")),
    }
}

const CRATE_CONSTS: [&str; 4] = ["NQ", "NV", "N_LEGS", "N_BASE"];

fn imports(lengths: &[&str]) -> String {
    let used: BTreeSet<&str> = CRATE_CONSTS
        .into_iter()
        .filter(|c| {
            lengths.iter().any(|l| {
                l.split(|ch: char| !ch.is_ascii_alphanumeric() && ch != '_')
                    .any(|w| w == *c)
            })
        })
        .collect();
    match used.len() {
        0 => String::new(),
        1 => format!(
            "use crate::{};",
            used.into_iter().next().unwrap_or_default()
        ),
        _ => format!(
            "use crate::{{{}}};",
            used.into_iter().collect::<Vec<_>>().join(", ")
        ),
    }
}

/// Module name of a contact set: `stance_` and its stance legs, or `flight`.
pub fn set_module(ir: &Ir, bits: u8) -> String {
    let legs: Vec<String> = ir
        .legs
        .iter()
        .enumerate()
        .filter(|(i, _)| bits & (1 << i) != 0)
        .map(|(_, l)| l.name.to_lowercase())
        .collect();
    if legs.is_empty() {
        "flight".into()
    } else {
        format!("stance_{}", legs.join("_"))
    }
}

fn doc_lines(text: &str) -> Vec<String> {
    text.lines()
        .map(|l| {
            if l.is_empty() {
                "///".into()
            } else {
                format!("/// {l}")
            }
        })
        .collect()
}

fn function_view(
    ir: &Ir,
    f: &Function,
    report: &mut Vec<FunctionReport>,
    file: &str,
) -> Result<(FunctionView, Vec<&'static str>), EmitError> {
    let (name, ins, (out_name, out_len)) = signature(f.kind);
    let mut f = f.clone();
    for (port, (rust_name, _)) in f.inputs.iter_mut().zip(&ins) {
        port.name = (*rust_name).to_owned();
    }
    f.outputs[0].name = out_name.to_owned();
    let Body {
        lines,
        n_ops,
        inputs_used,
    } = lower(ir, &f)?;
    report.push(FunctionReport {
        path: format!("{file}::{name}"),
        n_instructions: f.n_instructions,
        n_ops,
        n_lines: lines.len(),
    });
    let mut params: Vec<String> = ins
        .iter()
        .zip(&inputs_used)
        .map(|((n, len), used)| format!("{}{n}: &[f64; {len}]", if *used { "" } else { "_" }))
        .collect();
    params.push(format!("{out_name}: &mut [f64; {out_len}]"));
    let out = &f.outputs[0];
    let mut doc = doc_lines(&f.doc);
    doc.push("///".into());
    doc.push(format!(
        "/// `{out_name}` is {} x {}, column-major; every element is written.",
        out.nrow, out.ncol
    ));
    doc.push(format!(
        "/// CasADi instructions: {}; arithmetic operations emitted: {n_ops}.",
        f.n_instructions
    ));
    let mut lengths: Vec<&'static str> = ins.iter().map(|(_, l)| *l).collect();
    lengths.push(out_len);
    Ok((
        FunctionView {
            doc,
            name: name.to_owned(),
            params: params.join(", "),
            lines,
        },
        lengths,
    ))
}

fn banner(ir: &Ir, template: &str) -> String {
    format!(
        "// @generated by quadbal-codegen {} from {}\n\
         // (sha256 {}),\n\
         // template codegen/templates/{template}.\n\
         // DO NOT EDIT: change the model or the templates and run `make codegen`.",
        env!("CARGO_PKG_VERSION"),
        ir.model.path,
        ir.model.sha256
    )
}

fn rendered(
    path: impl Into<PathBuf>,
    template: &'static str,
    t: &impl Template,
) -> Result<RenderedFile, EmitError> {
    let mut text = t
        .render()
        .map_err(|source| EmitError::Template { template, source })?;
    if !text.ends_with('\n') {
        text.push('\n');
    }
    Ok(RenderedFile {
        path: path.into(),
        text,
    })
}

const TOP_MODULES: [(&str, &str); 2] = [
    ("dynamics", "Joint-space dynamics: M(q), h(q, v) = V + G, G(q)."),
    (
        "kinematics",
        "Foot kinematics in the world frame: positions, Jacobians, Jdot v, leg Jacobian determinants.",
    ),
];

const PER_SET: [Kind; 3] = [Kind::Chi, Kind::ChidotV, Kind::Chidot];

/// Renders the whole generated crate; also returns the per-function cost report.
pub fn render(ir: &Ir) -> Result<(Vec<RenderedFile>, Vec<FunctionReport>), EmitError> {
    let mut files = Vec::new();
    let mut report = Vec::new();
    let mut reexports = Vec::new();

    for (module, about) in TOP_MODULES {
        let mut fns: Vec<&Function> = ir.functions.iter().filter(|f| f.module == module).collect();
        fns.sort_by_key(|f| f.kind);
        let mut views = Vec::new();
        let mut lengths = Vec::new();
        for f in &fns {
            let (v, l) = function_view(ir, f, &mut report, module)?;
            views.push(v);
            lengths.extend(l);
        }
        let b = banner(ir, "module.rs");
        reexports.push(ReexportView {
            module: module.to_owned(),
            names: {
                let mut names: Vec<&str> = views.iter().map(|v| v.name.as_str()).collect();
                names.sort_unstable();
                names.join(", ")
            },
        });
        let t = ModuleTemplate {
            banner: &b,
            doc: vec![format!("//! {about}")],
            imports: imports(&lengths),
            consts: vec![],
            functions: views,
        };
        files.push(rendered(format!("{module}.rs"), "module.rs", &t)?);
    }
    for required in [
        Kind::MassMatrix,
        Kind::NonlinearEffects,
        Kind::Gravity,
        Kind::FootPositions,
        Kind::FootJacobians,
        Kind::FootJdotV,
        Kind::LegJacobianDeterminants,
    ] {
        if !ir.functions.iter().any(|f| f.kind == required) {
            return Err(EmitError::MissingFunction(signature(required).0.to_owned()));
        }
    }

    // Per contact set: one module each, and a dispatch over all sets.
    let n_sets = 1u16 << ir.dims.n_legs;
    let kinds: Vec<Kind> = PER_SET
        .into_iter()
        .filter(|k| ir.functions.iter().any(|f| f.kind == *k))
        .collect();
    let mut modules = Vec::new();
    for bits in 0..n_sets {
        let bits = bits as u8;
        let module = set_module(ir, bits);
        let mut views = Vec::new();
        let mut lengths = Vec::new();
        for kind in &kinds {
            let f = ir
                .functions
                .iter()
                .find(|f| f.kind == *kind && f.contact_set == Some(bits))
                .ok_or_else(|| EmitError::MissingContactFunction {
                    kind: signature(*kind).0.to_owned(),
                    bits,
                })?;
            let (v, l) = function_view(ir, f, &mut report, &format!("contact::{module}"))?;
            views.push(v);
            lengths.extend(l);
        }
        let b = banner(ir, "module.rs");
        let stance = ir
            .legs
            .iter()
            .enumerate()
            .filter(|(i, _)| bits & (1 << i) != 0)
            .map(|(_, l)| l.name.as_str())
            .collect::<Vec<_>>();
        let about = if stance.is_empty() {
            "//! Contact set: no foot on the ground (flight).".to_owned()
        } else {
            format!("//! Contact set: stance legs {}.", stance.join(", "))
        };
        let t = ModuleTemplate {
            banner: &b,
            doc: vec![about],
            imports: imports(&lengths),
            consts: vec![format!(
                "/// Number of independent coordinates: the body and the swing-leg joints.\npub const N_IND: usize = {};",
                ir.n_ind(bits)
            )],
            functions: views,
        };
        files.push(rendered(format!("contact/{module}.rs"), "module.rs", &t)?);
        modules.push(module);
    }
    let mut dispatch = Vec::new();
    for kind in &kinds {
        let (name, ins, (out_name, _)) = signature(*kind);
        let (v_param, v_arg) = if ins.len() == 2 {
            ("v_ind: &[f64; NV], ", "as_array(&v_ind[..set.n_ind()]), ")
        } else {
            ("", "")
        };
        let (params, prologue, call) = if *kind == Kind::ChidotV {
            (
                format!("set: ContactSet, q: &[f64; NQ], {v_param}{out_name}: &mut [f64; NV]"),
                vec![],
                format!("(q, {v_arg}{out_name})"),
            )
        } else {
            (
                format!("set: ContactSet, q: &[f64; NQ], {v_param}{out_name}: &mut [f64; NV * NV]"),
                vec![
                    format!("let (head, tail) = {out_name}.split_at_mut(NV * set.n_ind());"),
                    "tail.fill(0.0);".to_owned(),
                ],
                format!("(q, {v_arg}as_array_mut(head))"),
            )
        };
        let arms = (0..n_sets)
            .map(|bits| format!("{bits} => {}::{name}{call},", set_module(ir, bits as u8)))
            .collect();
        let what = match kind {
            Kind::Chi => "chi(q) (NV x n_ind) into the first NV * n_ind entries of `chi` and zeroes the rest",
            Kind::Chidot => "chidot(q, chi v_ind) (NV x n_ind) into the first NV * n_ind entries and zeroes the rest",
            _ => "chidot(q, chi v_ind) v_ind into `chidot_v`",
        };
        dispatch.push(DispatchView {
            doc: vec![
                format!("/// Writes {what},"),
                "/// for the contact set `set` (column-major). Reads the first n_ind entries of `v_ind`.".to_owned(),
            ],
            name: name.to_owned(),
            params,
            prologue,
            arms,
        });
    }
    modules.sort();
    let b = banner(ir, "contact.rs");
    files.push(rendered(
        "contact/mod.rs",
        "contact.rs",
        &ContactTemplate {
            banner: &b,
            modules,
            dispatch,
        },
    )?);

    let b = banner(ir, "types.rs");
    let named = |v: &[crate::ir::Named]| -> Vec<NamedView> {
        v.iter()
            .enumerate()
            .map(|(index, n)| NamedView {
                name: n.name.clone(),
                doc: n.doc.clone(),
                index,
            })
            .collect()
    };
    files.push(rendered(
        "types.rs",
        "types.rs",
        &TypesTemplate {
            banner: &b,
            legs: named(&ir.legs),
            joints: named(&ir.joints),
            leg_list: ir
                .legs
                .iter()
                .map(|l| format!("Leg::{}", l.name))
                .collect::<Vec<_>>()
                .join(", "),
            joint_list: ir
                .joints
                .iter()
                .map(|j| format!("Joint::{}", j.name))
                .collect::<Vec<_>>()
                .join(", "),
            leg_names: ir
                .legs
                .iter()
                .map(|l| l.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        },
    )?);

    let b = banner(ir, "lib.rs");
    let d = ir.dims;
    let table = report
        .iter()
        .map(|r| format!("//! | `{}` | {} | {} |", r.path, r.n_instructions, r.n_ops))
        .collect();
    files.push(rendered(
        "lib.rs",
        "lib.rs",
        &LibTemplate {
            banner: &b,
            model_name: &ir.model.name,
            model_path: &ir.model.path,
            model_sha256: &ir.model.sha256,
            generator: ir
                .generator
                .iter()
                .map(|(k, v)| format!("\"{k} {v}\""))
                .collect::<Vec<_>>()
                .join(", "),
            ir_version: ir.version,
            dims: vec![
                ("NQ".into(), d.nq, "Size of the configuration q.".into()),
                ("NV".into(), d.nv, "Size of the velocity v = dq/dt.".into()),
                (
                    "N_BASE".into(),
                    d.n_base,
                    "Coordinates of the floating body: x, y, z, yaw, pitch, roll.".into(),
                ),
                ("N_LEGS".into(), d.n_legs, "Number of legs.".into()),
                (
                    "JOINTS_PER_LEG".into(),
                    d.joints_per_leg,
                    "Joints per leg.".into(),
                ),
            ],
            reexports,
            table,
        },
    )?);
    Ok((files, report))
}

/// Replaces the contents of `out` by `files`: everything is written to a staging directory
/// beside it first, so a failure leaves the previous crate intact.
pub fn write_atomically(out: &Path, files: &[RenderedFile]) -> Result<(), EmitError> {
    let parent = out.parent().unwrap_or(Path::new("."));
    let name = out
        .file_name()
        .map_or_else(|| "src".into(), |n| n.to_string_lossy().into_owned());
    let staging = parent.join(format!(".{name}.staging"));
    let old = parent.join(format!(".{name}.old"));
    let werr = |path: &Path| {
        let path = path.to_owned();
        move |source| EmitError::Write { path, source }
    };
    for dir in [&staging, &old] {
        if dir.exists() {
            std::fs::remove_dir_all(dir).map_err(werr(dir))?;
        }
    }
    for f in files {
        let p = staging.join(&f.path);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).map_err(werr(d))?;
        }
        std::fs::write(&p, &f.text).map_err(werr(&p))?;
    }
    if out.exists() {
        std::fs::rename(out, &old).map_err(werr(out))?;
    }
    std::fs::rename(&staging, out).map_err(werr(out))?;
    if old.exists() {
        std::fs::remove_dir_all(&old).map_err(werr(&old))?;
    }
    Ok(())
}
