use std::path::PathBuf;

/// Why the IR could not be rendered. Nothing is written when any of these occurs.
#[derive(Debug, thiserror::Error)]
pub enum EmitError {
    #[error("cannot read {path}: {source}")]
    Read {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("cannot write {path}: {source}")]
    Write {
        path: PathBuf,
        #[source]
        source: std::io::Error,
    },
    #[error("generated crate index: {0}")]
    Index(String),
    /// The model file given to `render` cannot be the robot's: another file than the IR's, or a
    /// name the generated tree reserves.
    #[error("{0}")]
    Model(String),
    #[error("malformed IR JSON: {0}")]
    Json(#[source] serde_json::Error),
    #[error("IR is `{found}`, this emitter reads `{expected}`")]
    Version { found: String, expected: String },
    #[error("inconsistent IR dimensions: {0}")]
    Dims(String),
    #[error("function `{0}` appears twice in the IR")]
    Duplicate(String),
    #[error("function `{function}`: shape mismatch: {detail}")]
    Shape { function: String, detail: String },
    #[error("function `{function}`: kind {kind} belongs in module `{expected}`, not `{found}`")]
    Module {
        function: String,
        kind: String,
        found: String,
        expected: &'static str,
    },
    #[error(
        "function `{function}` names its ports {names}, but `{other}` of the same kind names \
         them {expected}: one dispatch function serves both"
    )]
    PortNamesDiffer {
        function: String,
        names: String,
        other: String,
        expected: String,
    },
    #[error("function `{function}`: port name `{name}` {reason}")]
    PortName {
        function: String,
        name: String,
        reason: String,
    },
    #[error("function `{function}`, instruction {index}: unknown op {op}")]
    UnknownOp {
        function: String,
        index: usize,
        op: String,
    },
    #[error("function `{function}`, instruction {index}: {detail}")]
    Instruction {
        function: String,
        index: usize,
        detail: String,
    },
    #[error("the IR has no `{kind}` function for contact set {bits:#06b}")]
    MissingContactFunction { kind: String, bits: u8 },
    #[error("the IR lacks the function `{0}`")]
    MissingFunction(String),
    #[error("template {template}: {source}")]
    Template {
        template: &'static str,
        #[source]
        source: askama::Error,
    },
}
