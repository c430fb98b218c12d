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
pub const VERSION: u32 = 1;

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
    Chi,
    ChidotV,
    Chidot,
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
        }
    }

    fn check_function(&self, f: &Function) -> Result<(), EmitError> {
        let per_set = matches!(f.kind, Kind::Chi | Kind::ChidotV | Kind::Chidot);
        match (per_set, f.contact_set) {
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
