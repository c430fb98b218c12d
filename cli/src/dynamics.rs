//! `quadbal dynamics`: the rigid-body terms at one state, as JSON.

use std::path::PathBuf;

use serde::Serialize;

use crate::args::{configuration, velocity, ArgError};
use crate::rows::rows;
use quadbal::dynamics::{independent_velocity, singular_stance_leg, Dynamics, VectorQ};
use quadbal::{ContactSet, GeneratedDynamics, NumericDynamics};

#[derive(Debug, clap::Args)]
pub struct DynamicsArgs {
    /// Model file (default: the built-in model, `models/starleth.toml` as compiled in).
    #[arg(long, conflicts_with = "robot")]
    pub model: Option<PathBuf>,
    /// A robot compiled into quadbal, by name, instead of a model file.
    #[arg(long, value_parser = crate::args::robot_parser())]
    pub robot: Option<String>,
    /// Configuration q: 18 comma-separated numbers (x, y, z, yaw, pitch, roll, legs LF RF LH RH
    /// x HAA HFE KFE); default: the nominal stance.
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Velocity v = dq/dt: 18 comma-separated numbers; default: at rest.
    #[arg(long, allow_hyphen_values = true)]
    pub v: Option<String>,
    /// Many states instead of --q and --v: a file with one state per line, q then v (36
    /// comma-separated numbers); prints a JSON array with one report per line.
    #[arg(long, conflicts_with_all = ["q", "v"])]
    pub states: Option<PathBuf>,
    /// Stance legs, e.g. `LF,RF,LH,RH`, or `none`.
    #[arg(long, default_value = "LF,RF,LH,RH")]
    pub stance: String,
    /// Use the hand-written numeric RNEA/CRBA instead of the generated code.
    #[arg(long)]
    pub numeric: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum DynamicsCliError {
    #[error(transparent)]
    Model(#[from] quadbal::ModelError),
    #[error(transparent)]
    Mismatch(#[from] quadbal::ModelMismatch),
    #[error(transparent)]
    Arg(#[from] ArgError),
    #[error("--stance: {0}")]
    Stance(#[from] quadbal::UnknownLeg),
    #[error("stance leg {leg} is singular at this q (det J_L = {det:e}); chi is undefined")]
    Singular { leg: quadbal::Leg, det: f64 },
    #[error("--states {path}: {message}")]
    States { path: String, message: String },
}

/// What `quadbal dynamics` prints.
#[derive(Debug, Serialize)]
#[allow(non_snake_case)]
pub struct DynamicsReport {
    pub implementation: &'static str,
    pub stance: String,
    pub M: Vec<Vec<f64>>,
    pub h: Vec<f64>,
    pub G: Vec<f64>,
    /// One [x, y, z] row per leg, in leg order.
    pub foot_positions: Vec<Vec<f64>>,
    /// Stance-foot Jacobian (3 rows per stance leg, in leg order) x 18.
    pub J: Vec<Vec<f64>>,
    /// All four feet: 12 x 18.
    pub foot_jacobians: Vec<Vec<f64>>,
    pub foot_jdot_v: Vec<f64>,
    pub leg_jacobian_determinants: Vec<f64>,
    /// Independent velocities (body, then swing-leg joints) taken from v.
    pub v_ind: Vec<f64>,
    /// 18 x n_ind.
    pub chi: Vec<Vec<f64>>,
    pub chidot_v: Vec<f64>,
}

/// Evaluates every term with `dynamics`.
pub fn report(
    dynamics: &dyn Dynamics,
    implementation: &'static str,
    q: &VectorQ,
    v: &VectorQ,
    set: ContactSet,
) -> Result<DynamicsReport, DynamicsCliError> {
    let det = dynamics.leg_jacobian_determinants(q);
    if let Some((leg, det)) = singular_stance_leg(set, &det, quadbal::dynamics::SINGULAR_DET) {
        return Err(DynamicsCliError::Singular { leg, det });
    }
    let (mut m, mut h, mut g) = Default::default();
    dynamics.mass_matrix(q, &mut m);
    dynamics.nonlinear_effects(q, v, &mut h);
    dynamics.gravity(q, &mut g);
    let (mut p, mut j, mut jdv) = Default::default();
    dynamics.foot_positions(q, &mut p);
    dynamics.foot_jacobians(q, &mut j);
    dynamics.foot_jdot_v(q, v, &mut jdv);
    let v_ind = independent_velocity(set, v);
    let (mut chi, mut chidot_v) = Default::default();
    dynamics.chi(set, q, &mut chi);
    dynamics.chidot_v(set, q, &v_ind, &mut chidot_v);
    let n = set.n_ind();
    let all_j = rows(&j);
    Ok(DynamicsReport {
        implementation,
        stance: set.to_string(),
        M: rows(&m),
        h: h.iter().copied().collect(),
        G: g.iter().copied().collect(),
        foot_positions: rows(&p.transpose()),
        J: set
            .stance_legs()
            .flat_map(|leg| all_j[3 * leg.index()..3 * leg.index() + 3].to_vec())
            .collect(),
        foot_jacobians: all_j,
        foot_jdot_v: jdv.iter().copied().collect(),
        leg_jacobian_determinants: det.to_vec(),
        v_ind: v_ind.iter().take(n).copied().collect(),
        chi: rows(&chi).into_iter().map(|r| r[..n].to_vec()).collect(),
        chidot_v: chidot_v.iter().copied().collect(),
    })
}

/// The states of a `--states` file: one per non-empty line, q then v.
fn read_states(path: &std::path::Path) -> Result<Vec<(VectorQ, VectorQ)>, DynamicsCliError> {
    let fail = |message: String| DynamicsCliError::States {
        path: path.display().to_string(),
        message,
    };
    let text = std::fs::read_to_string(path).map_err(|e| fail(e.to_string()))?;
    let mut states = Vec::new();
    for (i, line) in text.lines().enumerate() {
        if line.trim().is_empty() {
            continue;
        }
        let at_line = |e: ArgError| fail(format!("line {}: {e}", i + 1));
        let fields: Vec<&str> = line.split(',').collect();
        if fields.len() != 2 * quadbal::NQ {
            return Err(fail(format!(
                "line {}: {} numbers, a state is {} (q then v)",
                i + 1,
                fields.len(),
                2 * quadbal::NQ
            )));
        }
        let (q, v) = fields.split_at(quadbal::NQ);
        states.push((
            configuration("q", &q.join(",")).map_err(at_line)?,
            velocity("v", &v.join(",")).map_err(at_line)?,
        ));
    }
    Ok(states)
}

pub fn run(args: &DynamicsArgs) -> Result<String, DynamicsCliError> {
    let model = crate::args::model(args.model.as_deref(), args.robot.as_deref())?;
    let nominal = model.nominal_configuration();
    let set: ContactSet = args.stance.parse()?;
    let dynamics: Box<dyn Dynamics> = if args.numeric {
        Box::new(NumericDynamics::new(model))
    } else {
        Box::new(GeneratedDynamics::new(model)?)
    };
    let implementation = if args.numeric { "numeric" } else { "generated" };
    if let Some(path) = &args.states {
        let reports = read_states(path)?
            .iter()
            .map(|(q, v)| report(dynamics.as_ref(), implementation, q, v, set))
            .collect::<Result<Vec<_>, _>>()?;
        return Ok(serde_json::to_string(&reports).expect("plain numbers and strings serialize"));
    }
    // As `quadbal solve`: the nominal stance at rest unless given.
    let q = match &args.q {
        Some(q) => configuration("q", q)?,
        None => nominal,
    };
    let v = match &args.v {
        Some(v) => velocity("v", v)?,
        None => VectorQ::zeros(),
    };
    let report = report(dynamics.as_ref(), implementation, &q, &v, set)?;
    Ok(serde_json::to_string_pretty(&report).expect("plain numbers and strings serialize"))
}
