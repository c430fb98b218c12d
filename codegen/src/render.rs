//! View-models and templates. Every decision (file layout, names, signatures, which constants a
//! module imports) is made here in Rust; the askama templates only lay the strings out.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use askama::Template;

use crate::functions::{function_path, DISPATCH};
use crate::ir::{Function, Ir, Kind};
use crate::lower::{lower, Body};
use crate::robot_file::IndexedRobot;
use crate::EmitError;

/// One generated file, relative to the directory it is written to (a robot's crate, or the
/// generated tree for the index).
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
    /// The Rust name (for the crate's re-exports; the signature spells it too).
    name: &'static str,
    doc: Vec<String>,
    /// `pub fn name(params) {`, on one line or several (see [`wrapped`]).
    signature: Vec<String>,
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

struct ReexportView {
    module: String,
    names: String,
}

#[derive(Template)]
#[template(path = "robot-Cargo.toml", escape = "none")]
struct RobotManifestTemplate<'a> {
    banner: &'a str,
    model_name: &'a str,
    model_path: &'a str,
}

#[derive(Template)]
#[template(path = "robot.rs", escape = "none")]
struct RobotTemplate<'a> {
    banner: &'a str,
    model_name: &'a str,
    model_path: &'a str,
    model_sha256: &'a str,
    generator: String,
    ir_version: u32,
    reexports: Vec<ReexportView>,
    table: Vec<String>,
    /// The fields of `FUNCTIONS`: `name` or `name: path`.
    functions: Vec<String>,
}

struct DispatchView {
    doc: Vec<String>,
    signature: Vec<String>,
    prologue: Vec<String>,
    /// The lines of the match arms, relative to the arms' indentation.
    arms: Vec<String>,
}

#[derive(Template)]
#[template(path = "contact.rs", escape = "none")]
struct ContactTemplate<'a> {
    banner: &'a str,
    /// `use crate::{ContactSet, ...};` with the constants the dispatch's array lengths name.
    imports: String,
    modules: Vec<String>,
    dispatch: Vec<DispatchView>,
}

/// The Rust signature of a function of this kind: its name, and the lengths of its input and
/// output arrays as constant expressions, in port order (the shapes `Ir::expected_shapes`
/// checks). The parameters are named after the IR's ports.
struct Signature {
    name: &'static str,
    inputs: &'static [&'static str],
    outputs: &'static [&'static str],
}

fn signature(kind: Kind) -> Signature {
    let (name, inputs, outputs): (_, &[_], &[_]) = match kind {
        Kind::MassMatrix => ("mass_matrix", &["NQ"], &["NV * NV"]),
        Kind::NonlinearEffects => ("nonlinear_effects", &["NQ", "NV"], &["NV"]),
        Kind::Gravity => ("gravity", &["NQ"], &["NV"]),
        Kind::FootPositions => ("foot_positions", &["NQ"], &["3 * N_LEGS"]),
        Kind::FootJacobians => ("foot_jacobians", &["NQ"], &["3 * N_LEGS * NV"]),
        Kind::FootJdotV => ("foot_jdot_v", &["NQ", "NV"], &["3 * N_LEGS"]),
        Kind::LegJacobianDeterminants => ("leg_jacobian_determinants", &["NQ"], &["N_LEGS"]),
        Kind::AllTerms => (
            "all_terms",
            &["NQ", "NV"],
            &["NV * NV", "NV", "3 * N_LEGS", "3 * N_LEGS * NV", "N_LEGS"],
        ),
        Kind::Chi => ("chi", &["NQ"], &["NV * N_IND"]),
        Kind::ChidotV => ("chidot_v", &["NQ", "N_IND"], &["NV"]),
        Kind::Chidot => ("chidot", &["NQ", "N_IND"], &["NV * N_IND"]),
        Kind::ContactTerms => ("contact_terms", &["NQ", "N_IND"], &["NV * N_IND", "NV"]),
        Kind::TickTerms => (
            "tick_terms",
            &["NQ", "NV"],
            &[
                "NV * NV",
                "NV",
                "3 * N_LEGS",
                "3 * N_LEGS * NV",
                "N_LEGS",
                "NV * N_IND",
                "NV",
            ],
        ),
    };
    Signature {
        name,
        inputs,
        outputs,
    }
}

/// What the dispatch over contact sets says it writes, per kind.
fn dispatch_doc(kind: Kind) -> &'static str {
    match kind {
        Kind::Chi => "chi(q) (NV x n_ind) into the first NV * n_ind entries of `chi` and zeroes the rest",
        Kind::Chidot => "chidot(q, chi v_ind) (NV x n_ind) into the first NV * n_ind entries and zeroes the rest",
        Kind::ContactTerms => "chi(q) (NV x n_ind) into the first NV * n_ind entries of `chi`, zeroing the rest, and\nchidot(q, chi v_ind) v_ind into `chidot_v`, in one call that shares their common work",
        Kind::TickTerms => "M(q), h(q, v), the foot positions and Jacobians and det J_L (as `all_terms`), chi(q)\n(NV x n_ind) into the first NV * n_ind entries of `chi`, zeroing the rest, and\nchidot(q, chi v_ind) v_ind into `chidot_v` with v_ind taken from v (as `contact_terms`),\nin one call that shares their common work",
        _ => "chidot(q, chi v_ind) v_ind into `chidot_v`",
    }
}

/// A dispatch function's array length for a per-set length: n_ind is at most NV.
fn dispatch_len(len: &str) -> String {
    len.replace("N_IND", "NV")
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

/// The contact module's import: `ContactSet` and the constants its dispatch functions' array
/// lengths name (in the order rustfmt keeps them, `ContactSet` first).
fn contact_imports(lengths: &[&str]) -> String {
    let consts = imports(lengths);
    let names = consts
        .trim_start_matches("use crate::")
        .trim_end_matches(';')
        .trim_start_matches('{')
        .trim_end_matches('}');
    if names.is_empty() {
        "use crate::ContactSet;".to_owned()
    } else {
        format!("use crate::{{ContactSet, {names}}};")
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
    let sig = signature(f.kind);
    let name = sig.name;
    let Body {
        lines,
        n_ops,
        inputs_used,
    } = lower(ir, f)?;
    report.push(FunctionReport {
        path: format!("{file}::{name}"),
        n_instructions: f.n_instructions,
        n_ops,
        n_lines: lines.len(),
    });
    let mut params: Vec<String> = f
        .inputs
        .iter()
        .zip(sig.inputs)
        .zip(&inputs_used)
        .map(|((p, len), used)| {
            format!("{}{}: &[f64; {len}]", if *used { "" } else { "_" }, p.name)
        })
        .collect();
    params.extend(
        f.outputs
            .iter()
            .zip(sig.outputs)
            .map(|(p, len)| format!("{}: &mut [f64; {len}]", p.name)),
    );
    let shapes: Vec<String> = f
        .outputs
        .iter()
        .map(|p| format!("`{}` is {} x {}", p.name, p.nrow, p.ncol))
        .collect();
    let mut doc = doc_lines(&f.doc);
    doc.push("///".into());
    doc.push(format!(
        "/// {}, column-major; every element is written.",
        shapes.join(", ")
    ));
    doc.push(format!(
        "/// CasADi instructions: {}; arithmetic operations emitted: {n_ops}.",
        f.n_instructions
    ));
    let lengths: Vec<&'static str> = sig.inputs.iter().chain(sig.outputs).copied().collect();
    Ok((
        FunctionView {
            name,
            doc,
            signature: wrapped(0, &format!("pub fn {name}"), &params, " {", usize::MAX),
            lines,
        },
        lengths,
    ))
}

/// rustfmt's default maximum line width and its `fn_call_width` (the widest argument list it
/// keeps on one line): the generated code is laid out as rustfmt would lay it out, which
/// `make codegen-check` verifies.
pub(crate) const MAX_WIDTH: usize = 100;
pub(crate) const FN_CALL_WIDTH: usize = 60;
/// Indentation of the dispatch functions' match arms.
const ARM_INDENT: usize = 8;

/// `head(items)tail` on one line if it fits in [`MAX_WIDTH`] at `indent` and the items in
/// `items_width`; otherwise rustfmt's vertical layout, one item per line with a trailing comma,
/// indented by four more spaces (lines relative to `indent`).
pub(crate) fn wrapped(
    indent: usize,
    head: &str,
    items: &[String],
    tail: &str,
    items_width: usize,
) -> Vec<String> {
    let joined = items.join(", ");
    let line = format!("{head}({joined}){tail}");
    if indent + line.len() <= MAX_WIDTH && joined.len() <= items_width {
        return vec![line];
    }
    let mut out = vec![format!("{head}(")];
    out.extend(items.iter().map(|i| format!("    {i},")));
    out.push(format!("){tail}"));
    out
}

/// The dispatch over all contact sets of one per-set kind: it takes n_ind-sized arrays at their
/// largest (NV), passes the first n_ind entries of each on, and zeroes the rest of each output.
fn dispatch_view(ir: &Ir, kind: Kind, f: &Function, n_sets: u16) -> DispatchView {
    let sig = signature(kind);
    let mut params = vec!["set: ContactSet".to_owned()];
    let mut prologue = Vec::new();
    let mut args = Vec::new();
    for (p, len) in f.inputs.iter().zip(sig.inputs) {
        let name = &p.name;
        params.push(format!("{name}: &[f64; {}]", dispatch_len(len)));
        args.push(if len.contains("N_IND") {
            format!(
                "as_array(&{name}[..{}])",
                len.replace("N_IND", "set.n_ind()")
            )
        } else {
            name.clone()
        });
    }
    for (p, len) in f.outputs.iter().zip(sig.outputs) {
        let name = &p.name;
        params.push(format!("{name}: &mut [f64; {}]", dispatch_len(len)));
        if len.contains("N_IND") {
            prologue.push(format!(
                "let ({name}, {name}_rest) = {name}.split_at_mut({});",
                len.replace("N_IND", "set.n_ind()")
            ));
            prologue.push(format!("{name}_rest.fill(0.0);"));
            args.push(format!("as_array_mut({name})"));
        } else {
            args.push(name.clone());
        }
    }
    let reads = f
        .inputs
        .iter()
        .zip(sig.inputs)
        .filter(|(_, len)| len.contains("N_IND"))
        .map(|(p, _)| format!(" Reads the first n_ind entries of `{}`.", p.name))
        .collect::<String>();
    DispatchView {
        doc: doc_lines(&format!(
            "Writes {},\nfor the contact set `set` (column-major).{reads}",
            dispatch_doc(kind)
        )),
        signature: wrapped(
            0,
            &format!("pub fn {}", sig.name),
            &params,
            " {",
            usize::MAX,
        ),
        prologue,
        arms: (0..n_sets)
            .flat_map(|bits| {
                let callee = format!("{bits} => {}::{}", set_module(ir, bits as u8), sig.name);
                wrapped(ARM_INDENT, &callee, &args, ",", FN_CALL_WIDTH)
            })
            .collect(),
    }
}

fn banner(ir: &Ir, template: &str) -> String {
    banner_with(ir, template, "//")
}

/// The banner with the comment marker of the file's language (`//` or `#`).
fn banner_with(ir: &Ir, template: &str, marker: &str) -> String {
    format!(
        "{marker} @generated by quadbal-codegen {} from {}\n\
         {marker} (sha256 {}),\n\
         {marker} template codegen/templates/{template}.\n\
         {marker} DO NOT EDIT: change the model or the templates and run `make codegen`.",
        env!("CARGO_PKG_VERSION"),
        ir.model.path,
        ir.model.sha256
    )
}

pub(crate) fn rendered(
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
    (
        "dynamics",
        "Joint-space dynamics: M(q), h(q, v) = V + G, G(q); and `all_terms`, M and h with the foot kinematics in one call.",
    ),
    (
        "kinematics",
        "Foot kinematics in the world frame: positions, Jacobians, Jdot v, leg Jacobian determinants.",
    ),
];

const PER_SET: [Kind; 5] = [
    Kind::Chi,
    Kind::ChidotV,
    Kind::Chidot,
    Kind::ContactTerms,
    Kind::TickTerms,
];

/// The name of the shared crate of the generated tree (`generated/types/`,
/// `quadbal-generated-types`): no robot may take it, its crate would have the same package name.
pub const TYPES_CRATE: &str = "types";

/// Renders one robot's crate `quadbal-generated-<robot>` (`Cargo.toml`; in its `src/`:
/// `lib.rs`, `dynamics.rs`, `kinematics.rs`, `contact/`; and `model.toml`, the copy of the
/// model file `model`, which must be the very file the IR was derived from); also returns the
/// per-function cost report. [`crate::index`] writes what ties the robots' crates together.
pub fn render(
    ir: &Ir,
    model: &IndexedRobot,
) -> Result<(Vec<RenderedFile>, Vec<FunctionReport>), EmitError> {
    if model.sha256 != ir.model.sha256 || model.name != ir.model.name {
        return Err(EmitError::Model(format!(
            "{}: the model `{}` (sha256 {}) is not the file the IR was derived from \
             (`{}`, {}, sha256 {}): run `make codegen ROBOT={}`",
            model.model_path,
            model.name,
            model.sha256,
            ir.model.name,
            ir.model.path,
            ir.model.sha256,
            ir.model.name
        )));
    }
    if ir.model.name == TYPES_CRATE {
        return Err(EmitError::Model(format!(
            "{}: a robot may not be named `{TYPES_CRATE}`: that is the name of the generated \
             tree's shared crate (quadbal-generated-{TYPES_CRATE}); rename the model",
            model.model_path
        )));
    }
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
                let mut names: Vec<&str> = views.iter().map(|v| v.name).collect();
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
        files.push(rendered(format!("src/{module}.rs"), "module.rs", &t)?);
    }
    for required in [
        Kind::MassMatrix,
        Kind::NonlinearEffects,
        Kind::Gravity,
        Kind::FootPositions,
        Kind::FootJacobians,
        Kind::FootJdotV,
        Kind::LegJacobianDeterminants,
        Kind::AllTerms,
    ] {
        if !ir.functions.iter().any(|f| f.kind == required) {
            return Err(EmitError::MissingFunction(
                signature(required).name.to_owned(),
            ));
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
                    kind: signature(*kind).name.to_owned(),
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
        files.push(rendered(
            format!("src/contact/{module}.rs"),
            "module.rs",
            &t,
        )?);
        modules.push(module);
    }
    let mut dispatch = Vec::new();
    let mut dispatch_lengths = Vec::new();
    for kind in &kinds {
        let sig = signature(*kind);
        dispatch_lengths.extend(sig.inputs.iter().chain(sig.outputs).copied());
        // Port names agree across the sets (checked by `Ir::parse`): take the first set's.
        let f = ir
            .functions
            .iter()
            .find(|f| f.kind == *kind)
            .expect("kinds lists only kinds present");
        dispatch.push(dispatch_view(ir, *kind, f, n_sets));
    }
    modules.sort();
    let b = banner(ir, "contact.rs");
    files.push(rendered(
        "src/contact/mod.rs",
        "contact.rs",
        &ContactTemplate {
            banner: &b,
            imports: contact_imports(&dispatch_lengths),
            modules,
            dispatch,
        },
    )?);

    let b = banner(ir, "robot.rs");
    let table = report
        .iter()
        .map(|r| format!("//! | `{}` | {} | {} |", r.path, r.n_instructions, r.n_ops))
        .collect();
    files.push(rendered(
        "src/lib.rs",
        "robot.rs",
        &RobotTemplate {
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
            reexports,
            table,
            functions: DISPATCH
                .iter()
                .map(|(_, name, _, _)| match function_path(name) {
                    path if path == *name => (*name).to_owned(),
                    path => format!("{name}: {path}"),
                })
                .collect(),
        },
    )?);
    let b = banner_with(ir, "robot-Cargo.toml", "#");
    files.push(rendered(
        "Cargo.toml",
        "robot-Cargo.toml",
        &RobotManifestTemplate {
            banner: &b,
            model_name: &ir.model.name,
            model_path: &ir.model.path,
        },
    )?);
    files.push(RenderedFile {
        path: PathBuf::from("model.toml"),
        text: model.text.clone(),
    });
    Ok((files, report))
}

/// Replaces the contents of `out` by `files`: everything is written to a staging directory
/// beside it first, so a failure leaves the previous crate intact. Returns false, writing
/// nothing, when `out` already holds exactly these files: Cargo rebuilds a crate whose sources
/// are newer than its last build, so an unchanged robot's crate must keep its files' times.
pub fn write_atomically(out: &Path, files: &[RenderedFile]) -> Result<bool, EmitError> {
    if holds_exactly(out, files) {
        return Ok(false);
    }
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
    Ok(true)
}

/// Whether the directory `dir` holds these files with these contents, and no other file.
fn holds_exactly(dir: &Path, files: &[RenderedFile]) -> bool {
    fn count_files(dir: &Path) -> Option<usize> {
        let mut n = 0;
        for entry in std::fs::read_dir(dir).ok()? {
            let entry = entry.ok()?;
            let kind = entry.file_type().ok()?;
            n += if kind.is_dir() {
                count_files(&entry.path())?
            } else {
                1
            };
        }
        Some(n)
    }
    count_files(dir) == Some(files.len())
        && files
            .iter()
            .all(|f| std::fs::read(dir.join(&f.path)).is_ok_and(|bytes| bytes == f.text.as_bytes()))
}

/// [`write_file_atomically`] unless `path` already holds `text` (returns false then, and the
/// file keeps its modification time, so Cargo does not rebuild what depends on it).
pub fn write_file_if_changed(path: &Path, text: &str) -> Result<bool, EmitError> {
    if std::fs::read(path).is_ok_and(|bytes| bytes == text.as_bytes()) {
        return Ok(false);
    }
    write_file_atomically(path, text)?;
    Ok(true)
}

/// Writes `text` to the file `path` through a temporary file beside it that is then renamed
/// over `path`: a reader finds the previous file or the complete new one, never a half-written
/// one, and a failure leaves the previous file as it was. Creates the parent directory.
pub fn write_file_atomically(path: &Path, text: &str) -> Result<(), EmitError> {
    use std::io::Write;
    let werr = |source| EmitError::Write {
        path: path.to_owned(),
        source,
    };
    let name = path.file_name().ok_or_else(|| {
        werr(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
    let parent = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(parent).map_err(werr)?;
    let tmp = parent.join(format!(
        ".{}.{}.tmp",
        name.to_string_lossy(),
        std::process::id()
    ));
    let written = std::fs::File::create(&tmp).and_then(|mut f| {
        f.write_all(text.as_bytes())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    });
    written.map_err(|source| {
        // Best effort: the temporary file is ours and must not stay behind.
        let _ = std::fs::remove_file(&tmp);
        werr(source)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn items(v: &[&str]) -> Vec<String> {
        v.iter().map(|s| (*s).to_owned()).collect()
    }

    #[test]
    fn a_file_is_replaced_whole_and_a_failed_write_leaves_nothing_behind() {
        let dir =
            std::env::temp_dir().join(format!("quadbal-codegen-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let path = dir.join("a/model.json");
        write_file_atomically(&path, "one\n").unwrap();
        write_file_atomically(&path, "two\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "two\n");
        let names = |d: &Path| {
            let mut v: Vec<_> = std::fs::read_dir(d)
                .unwrap()
                .map(|e| e.unwrap().file_name())
                .collect();
            v.sort();
            v
        };
        assert_eq!(names(&dir.join("a")), ["model.json"]);
        // A directory in the way: the rename fails, the temporary file is removed.
        let blocked = dir.join("a/blocked");
        std::fs::create_dir_all(blocked.join("inside")).unwrap();
        let err = write_file_atomically(&blocked, "x").unwrap_err();
        assert!(matches!(err, EmitError::Write { .. }), "{err}");
        assert_eq!(names(&dir.join("a")), ["blocked", "model.json"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn unchanged_files_are_left_alone_so_cargo_does_not_rebuild_them() {
        let dir =
            std::env::temp_dir().join(format!("quadbal-codegen-unchanged-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        let file = |path: &str, text: &str| RenderedFile {
            path: PathBuf::from(path),
            text: text.to_owned(),
        };
        let krate = dir.join("robots/toy");
        let files = vec![file("Cargo.toml", "a\n"), file("src/lib.rs", "b\n")];
        assert!(write_atomically(&krate, &files).unwrap());
        let mtime = |p: &Path| std::fs::metadata(p).unwrap().modified().unwrap();
        let before = mtime(&krate.join("src/lib.rs"));
        std::thread::sleep(std::time::Duration::from_millis(20));
        assert!(!write_atomically(&krate, &files).unwrap());
        assert_eq!(mtime(&krate.join("src/lib.rs")), before);
        // A changed text, or a file more or less, replaces the directory.
        let changed = vec![file("Cargo.toml", "a\n"), file("src/lib.rs", "c\n")];
        assert!(write_atomically(&krate, &changed).unwrap());
        assert_eq!(
            std::fs::read_to_string(krate.join("src/lib.rs")).unwrap(),
            "c\n"
        );
        assert!(write_atomically(&krate, &changed[..1]).unwrap());
        assert!(!krate.join("src").exists());

        let index = dir.join("src/lib.rs");
        assert!(write_file_if_changed(&index, "x\n").unwrap());
        let before = mtime(&index);
        std::thread::sleep(std::time::Duration::from_millis(20));
        assert!(!write_file_if_changed(&index, "x\n").unwrap());
        assert_eq!(mtime(&index), before);
        assert!(write_file_if_changed(&index, "y\n").unwrap());
        assert_eq!(std::fs::read_to_string(&index).unwrap(), "y\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn short_lists_stay_on_one_line() {
        let got = wrapped(
            0,
            "pub fn f",
            &items(&["q: &[f64; NQ]", "m: &mut [f64; NV]"]),
            " {",
            usize::MAX,
        );
        assert_eq!(got, ["pub fn f(q: &[f64; NQ], m: &mut [f64; NV]) {"]);
    }

    #[test]
    fn lists_past_the_line_width_go_vertical_as_rustfmt_does() {
        let params = items(&["a: &[f64; 1000]"; 7]);
        let got = wrapped(0, "pub fn f", &params, " {", usize::MAX);
        assert_eq!(got.len(), 7 + 2);
        assert_eq!(got[0], "pub fn f(");
        assert!(got[1..8].iter().all(|l| l == "    a: &[f64; 1000],"));
        assert_eq!(got[8], ") {");
    }

    #[test]
    fn call_arguments_past_fn_call_width_go_vertical_even_if_the_line_fits() {
        let args = items(&[
            "q",
            "as_array(&v_ind[..set.n_ind()])",
            "as_array_mut(chi)",
            "chidot_v",
        ]);
        assert!(args.join(", ").len() > FN_CALL_WIDTH);
        let got = wrapped(ARM_INDENT, "0 => m::f", &args, ",", FN_CALL_WIDTH);
        assert_eq!(got.first().map(String::as_str), Some("0 => m::f("));
        assert_eq!(got.last().map(String::as_str), Some("),"));
        let got = wrapped(ARM_INDENT, "0 => m::f", &args[..3], ",", FN_CALL_WIDTH);
        assert_eq!(got.len(), 1);
    }
}
