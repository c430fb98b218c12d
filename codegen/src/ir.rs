//! The JSON IR written by the symbolic derivation (see `codegen/IR.md`): parsed, then checked
//! for everything the emitter relies on before a single line of Rust is rendered.

use std::collections::BTreeMap;

use serde::Deserialize;

use crate::EmitError;

/// (rows, cols) of each input or output of a function.
pub type Shapes = Vec<(usize, usize)>;

/// The IR format this emitter reads.
pub const FORMAT: &str = "quadbal-ir";
/// The IR version this emitter reads.
pub const VERSION: u32 = 3;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ir {
    pub format: String,
    pub version: u32,
    pub model: ModelInfo,
    pub generator: BTreeMap<String, String>,
    pub dims: Dims,
    pub legs: Vec<Named>,
    pub joints: Vec<Named>,
    /// CasADi op id -> CasADi op name (`OP_ADD`, ...).
    pub op_names: BTreeMap<String, String>,
    pub functions: Vec<Function>,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelInfo {
    pub name: String,
    pub path: String,
    pub sha256: String,
}

#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq)]
#[serde(deny_unknown_fields)]
pub struct Dims {
    pub nq: usize,
    pub nv: usize,
    pub n_base: usize,
    pub n_legs: usize,
    pub joints_per_leg: usize,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Named {
    pub name: String,
    pub doc: String,
}

/// What a function computes; fixes its module, its Rust signature and its expected shapes.
/// The order is the order of the functions in a generated module.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq, Eq, PartialOrd, Ord)]
#[serde(rename_all = "snake_case")]
pub enum Kind {
    MassMatrix,
    NonlinearEffects,
    Gravity,
    FootPositions,
    FootJacobians,
    FootJdotV,
    LegJacobianDeterminants,
    /// M, h, foot positions, foot Jacobians and det J_L in one function.
    AllTerms,
    Chi,
    ChidotV,
    Chidot,
    /// chi and chidot_v of one contact set in one function.
    ContactTerms,
    /// `all_terms` and `contact_terms` of one contact set in one function, from (q, v): what a
    /// control tick needs.
    TickTerms,
}

impl Kind {
    /// The module a function of this kind belongs to.
    pub fn module(self) -> &'static str {
        match self {
            Kind::MassMatrix | Kind::NonlinearEffects | Kind::Gravity | Kind::AllTerms => {
                "dynamics"
            }
            Kind::FootPositions
            | Kind::FootJacobians
            | Kind::FootJdotV
            | Kind::LegJacobianDeterminants => "kinematics",
            Kind::Chi | Kind::ChidotV | Kind::Chidot | Kind::ContactTerms | Kind::TickTerms => {
                "contact"
            }
        }
    }

    /// Whether there is one function of this kind per contact set.
    pub fn per_contact_set(self) -> bool {
        self.module() == "contact"
    }
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Function {
    pub name: String,
    pub module: String,
    pub doc: String,
    pub kind: Kind,
    pub contact_set: Option<u8>,
    pub inputs: Vec<Port>,
    pub outputs: Vec<Port>,
    pub n_instructions: usize,
    pub instruction_id: Vec<u32>,
    pub instruction_input: Vec<Vec<i64>>,
    pub instruction_output: Vec<Vec<i64>>,
    pub instruction_constant: Vec<f64>,
}

/// An input or output: a matrix with CasADi's compressed-column sparsity.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Port {
    pub name: String,
    pub nrow: usize,
    pub ncol: usize,
    pub colind: Vec<usize>,
    pub row: Vec<usize>,
}

impl Port {
    /// Dense column-major index of each structural non-zero.
    pub fn dense_indices(&self) -> Vec<usize> {
        let mut out = Vec::with_capacity(self.row.len());
        for c in 0..self.ncol {
            for k in self.colind[c]..self.colind[c + 1] {
                out.push(c * self.nrow + self.row[k]);
            }
        }
        out
    }

    /// Number of elements of the dense matrix.
    pub fn n_elements(&self) -> usize {
        self.nrow * self.ncol
    }

    pub fn is_dense(&self) -> bool {
        self.row.len() == self.n_elements()
    }
}

impl Ir {
    /// Parses IR text and checks its header, dimensions and every function's shapes.
    pub fn parse(text: &str) -> Result<Ir, EmitError> {
        let ir: Ir = serde_json::from_str(text).map_err(EmitError::Json)?;
        ir.check()?;
        Ok(ir)
    }

    fn check(&self) -> Result<(), EmitError> {
        if self.format != FORMAT || self.version != VERSION {
            return Err(EmitError::Version {
                found: format!("{} {}", self.format, self.version),
                expected: format!("{FORMAT} {VERSION}"),
            });
        }
        let d = self.dims;
        if d.nq != d.nv || d.nv != d.n_base + d.n_legs * d.joints_per_leg {
            return Err(EmitError::Dims(format!("{d:?}")));
        }
        if self.legs.len() != d.n_legs || self.joints.len() != d.joints_per_leg {
            return Err(EmitError::Dims(format!(
                "{} legs and {} joints listed for dims {d:?}",
                self.legs.len(),
                self.joints.len()
            )));
        }
        if d.n_legs > 8 {
            return Err(EmitError::Dims("a contact set holds at most 8 legs".into()));
        }
        let mut seen = std::collections::BTreeSet::new();
        for f in &self.functions {
            if !seen.insert(f.name.as_str()) {
                return Err(EmitError::Duplicate(f.name.clone()));
            }
            self.check_function(f)?;
        }
        // One dispatch function serves all contact sets of a kind, with one set of parameter
        // names: the sets' functions must agree on them.
        let mut names: BTreeMap<Kind, (&str, Vec<&str>)> = BTreeMap::new();
        for f in self.functions.iter().filter(|f| f.kind.per_contact_set()) {
            let ports: Vec<&str> = f
                .inputs
                .iter()
                .chain(&f.outputs)
                .map(|p| p.name.as_str())
                .collect();
            let (first, expected) = names
                .entry(f.kind)
                .or_insert((f.name.as_str(), ports.clone()));
            if *expected != ports {
                return Err(EmitError::PortNamesDiffer {
                    function: f.name.clone(),
                    names: ports.join(", "),
                    other: (*first).to_owned(),
                    expected: expected.join(", "),
                });
            }
        }
        Ok(())
    }

    /// Number of independent coordinates of the contact set with these bits.
    pub fn n_ind(&self, bits: u8) -> usize {
        let d = self.dims;
        d.n_base + d.joints_per_leg * (d.n_legs - bits.count_ones() as usize)
    }

    /// The (rows, cols) of each input and output that a function of this kind must have.
    pub fn expected_shapes(&self, kind: Kind, set: Option<u8>) -> (Shapes, Shapes) {
        let (nq, nv, nl) = (self.dims.nq, self.dims.nv, self.dims.n_legs);
        let ni = set.map(|s| self.n_ind(s)).unwrap_or(0);
        match kind {
            Kind::MassMatrix => (vec![(nq, 1)], vec![(nv, nv)]),
            Kind::NonlinearEffects => (vec![(nq, 1), (nv, 1)], vec![(nv, 1)]),
            Kind::Gravity => (vec![(nq, 1)], vec![(nv, 1)]),
            Kind::FootPositions => (vec![(nq, 1)], vec![(3, nl)]),
            Kind::FootJacobians => (vec![(nq, 1)], vec![(3 * nl, nv)]),
            Kind::FootJdotV => (vec![(nq, 1), (nv, 1)], vec![(3 * nl, 1)]),
            Kind::LegJacobianDeterminants => (vec![(nq, 1)], vec![(nl, 1)]),
            Kind::Chi => (vec![(nq, 1)], vec![(nv, ni)]),
            Kind::ChidotV => (vec![(nq, 1), (ni, 1)], vec![(nv, 1)]),
            Kind::Chidot => (vec![(nq, 1), (ni, 1)], vec![(nv, ni)]),
            Kind::AllTerms => (
                vec![(nq, 1), (nv, 1)],
                vec![(nv, nv), (nv, 1), (3, nl), (3 * nl, nv), (nl, 1)],
            ),
            Kind::ContactTerms => (vec![(nq, 1), (ni, 1)], vec![(nv, ni), (nv, 1)]),
            Kind::TickTerms => (
                vec![(nq, 1), (nv, 1)],
                vec![
                    (nv, nv),
                    (nv, 1),
                    (3, nl),
                    (3 * nl, nv),
                    (nl, 1),
                    (nv, ni),
                    (nv, 1),
                ],
            ),
        }
    }

    fn check_function(&self, f: &Function) -> Result<(), EmitError> {
        if f.module != f.kind.module() {
            return Err(EmitError::Module {
                function: f.name.clone(),
                kind: format!("{:?}", f.kind),
                found: f.module.clone(),
                expected: f.kind.module(),
            });
        }
        match (f.kind.per_contact_set(), f.contact_set) {
            (true, Some(bits)) if (bits as usize) < (1 << self.dims.n_legs) => {}
            (false, None) => {}
            _ => {
                return Err(EmitError::Shape {
                    function: f.name.clone(),
                    detail: format!("contact_set {:?} for kind {:?}", f.contact_set, f.kind),
                })
            }
        }
        let (ins, outs) = self.expected_shapes(f.kind, f.contact_set);
        for (what, ports, shapes) in [("input", &f.inputs, ins), ("output", &f.outputs, outs)] {
            let got: Vec<_> = ports.iter().map(|p| (p.nrow, p.ncol)).collect();
            if got != shapes {
                return Err(EmitError::Shape {
                    function: f.name.clone(),
                    detail: format!("{what}s are {got:?}, a {:?} needs {shapes:?}", f.kind),
                });
            }
            for p in ports.iter() {
                let ok = p.colind.len() == p.ncol + 1
                    && p.colind.first() == Some(&0)
                    && p.colind.windows(2).all(|w| w[0] <= w[1])
                    && p.colind.last() == Some(&p.row.len())
                    && p.row.iter().all(|&r| r < p.nrow);
                if !ok {
                    return Err(EmitError::Shape {
                        function: f.name.clone(),
                        detail: format!("{what} `{}` has an invalid sparsity pattern", p.name),
                    });
                }
            }
        }
        check_port_names(f)?;
        if let Some(p) = f.inputs.iter().find(|p| !p.is_dense()) {
            return Err(EmitError::Shape {
                function: f.name.clone(),
                detail: format!("input `{}` must be dense", p.name),
            });
        }
        let n = f.n_instructions;
        if [
            f.instruction_id.len(),
            f.instruction_input.len(),
            f.instruction_output.len(),
            f.instruction_constant.len(),
        ] != [n; 4]
        {
            return Err(EmitError::Shape {
                function: f.name.clone(),
                detail: format!("instruction arrays do not all have n_instructions = {n} entries"),
            });
        }
        Ok(())
    }
}

/// Rust's strict and reserved keywords: not usable as parameter names.
const KEYWORDS: [&str; 51] = [
    "as", "async", "await", "break", "const", "continue", "crate", "dyn", "else", "enum", "extern",
    "false", "fn", "for", "if", "impl", "in", "let", "loop", "match", "mod", "move", "mut", "pub",
    "ref", "return", "self", "static", "struct", "super", "trait", "true", "type", "unsafe", "use",
    "where", "while", "abstract", "become", "box", "do", "final", "macro", "override", "priv",
    "typeof", "unsized", "virtual", "yield", "try", "gen",
];

/// Port names become the Rust parameters of the function, and the lowering names its locals
/// after them (`q0`, `sin_q0`) next to temporaries `t0`, `t1`, ... A name is accepted if it is
/// lowercase snake case (`[a-z][a-z0-9_]*`), not a keyword, does not end in a digit, is not `t`
/// and does not start with `sin_` or `cos_`: then no two ports, locals or temporaries can
/// collide (every local ends in a digit, no parameter does). Ports of one function must differ.
fn check_port_names(f: &Function) -> Result<(), EmitError> {
    let mut seen = std::collections::BTreeSet::new();
    for p in f.inputs.iter().chain(&f.outputs) {
        let n = p.name.as_str();
        let reason = if !n.starts_with(|c: char| c.is_ascii_lowercase())
            || !n
                .bytes()
                .all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_')
        {
            Some("is not a lowercase snake_case identifier".to_owned())
        } else if KEYWORDS.contains(&n) {
            Some("is a Rust keyword".to_owned())
        } else if n.ends_with(|c: char| c.is_ascii_digit()) {
            Some("ends in a digit, like the generated locals".to_owned())
        } else if n == "t" || n.starts_with("sin_") || n.starts_with("cos_") {
            Some("collides with the generated locals (`t0`, `sin_q0`, ...)".to_owned())
        } else if !seen.insert(n) {
            Some("names two ports of the function".to_owned())
        } else {
            None
        };
        if let Some(reason) = reason {
            return Err(EmitError::PortName {
                function: f.name.clone(),
                name: n.to_owned(),
                reason,
            });
        }
    }
    Ok(())
}
