//! `quadbal solve`: one control tick of the QP controller (or the pseudo-inverse baseline) at
//! a given state, printed as JSON.

use std::path::PathBuf;

use serde::Serialize;

use crate::args::{configuration, velocity, ArgError};
use quadbal::controller::{
    BalanceController, Command, ControlError, PseudoInverseController, QpController, Reference,
    Settings, State, TickStatus,
};
use quadbal::dynamics::VectorQ;
use quadbal::scenario::ControllerKind;
use quadbal::{ContactSet, GeneratedDynamics};

#[derive(Debug, clap::Args)]
pub struct SolveArgs {
    /// Model file (default: the built-in model, `models/starleth.toml` as compiled in).
    #[arg(long, conflicts_with = "robot")]
    pub model: Option<PathBuf>,
    /// A robot compiled into quadbal, by name, instead of a model file.
    #[arg(long, value_parser = crate::args::robot_parser())]
    pub robot: Option<String>,
    /// Configuration q (18 comma-separated numbers); default: the nominal stance.
    #[arg(long, allow_hyphen_values = true)]
    pub q: Option<String>,
    /// Velocity v = dq/dt (18 numbers); default: at rest.
    #[arg(long, allow_hyphen_values = true)]
    pub v: Option<String>,
    /// Stance legs, e.g. `LF,RF,LH,RH`.
    #[arg(long, default_value = "LF,RF,LH,RH")]
    pub stance: String,
    /// Desired q (the body pose and swing-leg joints are tracked); default: the nominal stance.
    #[arg(long, allow_hyphen_values = true)]
    pub q_ref: Option<String>,
    /// Desired v; default: zero.
    #[arg(long, allow_hyphen_values = true)]
    pub v_ref: Option<String>,
    /// The controller.
    #[arg(long, default_value = "qp", value_parser = crate::args::controller_parser())]
    pub controller: ControllerKind,
    /// The friction coefficient the controller assumes; default: the model's.
    #[arg(long)]
    pub friction: Option<f64>,
    /// The fraction of it the QP keeps in reserve, in [0, 1); default 0.1 (0: the paper's QP,
    /// planning on the limit).
    #[arg(long)]
    pub friction_margin: Option<f64>,
    /// Leave out the QP's torque-limit rows (the paper has none); by default the model's
    /// torque limits are rows of the QP.
    #[arg(long)]
    pub no_torque_limits: bool,
    /// A singular stance leg is an error (exit 1, no torques) instead of a hold: by default the
    /// tick holds, zero accelerations under the least-norm static forces, with status
    /// `singular_leg_hold`.
    #[arg(long)]
    pub strict: bool,
}

#[derive(Debug, thiserror::Error)]
pub enum SolveCliError {
    #[error(transparent)]
    Model(#[from] quadbal::ModelError),
    #[error(transparent)]
    Mismatch(#[from] quadbal::ModelMismatch),
    #[error(transparent)]
    Arg(#[from] ArgError),
    #[error("--stance: {0}")]
    Stance(#[from] quadbal::UnknownLeg),
    #[error(transparent)]
    Control(#[from] ControlError),
}

/// What `quadbal solve` prints.
#[derive(Debug, Serialize)]
pub struct SolveReport {
    pub controller: &'static str,
    pub stance: String,
    /// Joint torques (N m), LF RF LH RH x HAA HFE KFE.
    pub tau: Vec<f64>,
    /// PD accelerations of the independent coordinates (eq. 22).
    pub qdd_ind_desired: Vec<f64>,
    /// Admissible accelerations the QP chose.
    pub qdd_ind: Vec<f64>,
    /// [Fx, Fy, Fz] of the ground on each stance foot (world frame), in leg order.
    pub forces: Vec<[f64; 3]>,
    /// Centre of pressure (world x, y); null without normal force.
    pub cop: Option<[f64; 2]>,
    /// Vertices of the support polygon (world x, y), and its margin (m).
    pub support_polygon: Vec<[f64; 2]>,
    pub margin_m: f64,
    pub status: TickStatus,
    pub iterations: u32,
    pub solve_time_us: f64,
    pub tick_time_us: f64,
}

fn report(name: &'static str, c: &Command) -> SolveReport {
    SolveReport {
        controller: name,
        stance: c.contacts.to_string(),
        tau: c.tau.iter().copied().collect(),
        qdd_ind_desired: c.qdd_ind_desired_slice().to_vec(),
        qdd_ind: c.qdd_ind_slice().to_vec(),
        forces: c.stance_forces().map(|(_, f)| [f.x, f.y, f.z]).collect(),
        cop: c.cop.map(|p| [p.x, p.y]),
        support_polygon: c.support.vertices().iter().map(|p| [p.x, p.y]).collect(),
        margin_m: c.support.margin(),
        status: c.status,
        iterations: c.iterations,
        solve_time_us: c.solve_time.as_secs_f64() * 1e6,
        tick_time_us: c.tick_time.as_secs_f64() * 1e6,
    }
}

pub fn run(args: &SolveArgs) -> Result<String, SolveCliError> {
    let model = crate::args::model(args.model.as_deref(), args.robot.as_deref())?;
    let nominal = model.nominal_configuration();
    type Parse = fn(&'static str, &str) -> Result<VectorQ, ArgError>;
    let parse = |parse: Parse, flag, text: &Option<String>, default: VectorQ| match text {
        Some(t) => parse(flag, t),
        None => Ok(default),
    };
    let state = State {
        q: parse(configuration, "q", &args.q, nominal)?,
        v: parse(velocity, "v", &args.v, VectorQ::zeros())?,
    };
    let mut reference = Reference::at_rest(parse(configuration, "q-ref", &args.q_ref, nominal)?);
    reference.v = parse(velocity, "v-ref", &args.v_ref, VectorQ::zeros())?;
    let contacts: ContactSet = args.stance.parse()?;
    let mut settings = Settings::for_model(&model);
    if let Some(mu) = args.friction {
        let max = quadbal::bounds::MAX_FRICTION_COEFFICIENT;
        if mu > max {
            return Err(ArgError {
                flag: "friction",
                message: format!("{mu} is more than {max}"),
            }
            .into());
        }
        settings.friction_coefficient = mu;
    }
    if let Some(margin) = args.friction_margin {
        settings.friction_margin = margin;
    }
    settings.torque_limits &= !args.no_torque_limits;
    settings.strict = args.strict;
    // Checked here so that a bad value names its flag (the controller would name the field).
    settings.validate().map_err(|e| match e {
        ControlError::InvalidSettings { field, reason } => match field.as_str() {
            "friction_coefficient" => ArgError {
                flag: "friction",
                message: reason,
            },
            "friction_margin" => ArgError {
                flag: "friction-margin",
                message: reason,
            },
            _ => ArgError {
                flag: "settings",
                message: format!("`{field}` {reason}"),
            },
        },
        other => ArgError {
            flag: "settings",
            message: other.to_string(),
        },
    })?;
    let dynamics = GeneratedDynamics::new(model)?;
    let out = match args.controller {
        ControllerKind::Qp => {
            let mut c = QpController::new(dynamics, settings)?;
            report("qp", &c.step(&state, &reference, contacts)?)
        }
        ControllerKind::PseudoInverse => {
            let mut c = PseudoInverseController::new(dynamics, settings)?;
            report("pseudo-inverse", &c.step(&state, &reference, contacts)?)
        }
    };
    Ok(serde_json::to_string_pretty(&out).expect("plain numbers and strings serialize"))
}
