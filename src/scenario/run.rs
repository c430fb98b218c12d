//! The simulation loop: the controller at the scenario's rate (1 kHz), the plant integrating
//! with its substeps under the torques held over each tick (zero-order hold), the push, and a
//! [`Sample`] recorded per tick into storage allocated before the loop.
//!
//! Initial state: the nominal standing configuration at rest. On the compliant plant the body
//! starts lowered by the static sink of the ground (a quarter of the weight per foot), so the
//! feet start loaded and nothing falls; the reference is that initial pose.

use std::time::Instant;

use nalgebra::{Vector2, Vector3};

use super::file::{ControllerKind, PlantKind, Scenario, ScenarioError};
use super::gait::Gait;
use crate::controller::{
    BalanceController, FrictionModel, PseudoInverseController, QpController, Settings, State,
    SupportPolygon,
};
use crate::dynamics::{Dynamics, FootJacobians, FootPositions, FootVector, VectorQ};
use crate::report::record::{RunInfo, Sample};
use crate::sim::{CompliantPlant, GroundParams, Plant, RigidPlant};
use crate::{Leg, Model, NV, N_BASE, N_LEGS};

/// Why a run could not start.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    #[error("controller: {0}")]
    Controller(#[from] crate::controller::ControlError),
    #[error("plant: {0}")]
    Plant(#[from] crate::sim::SimError),
    #[error("{path}: {source}")]
    Gait {
        path: String,
        #[source]
        source: super::gait::GaitError,
    },
}

/// A finished run: the facts, the samples (one per tick done).
#[derive(Debug, Clone)]
pub struct Run {
    pub info: RunInfo,
    pub samples: Vec<Sample>,
}

/// The controller settings of `scenario` for `model`.
pub fn settings(scenario: &Scenario, model: &Model) -> Settings {
    scenario
        .controller_settings
        .apply(Settings::for_model(model))
}

/// The compliant ground of `scenario` for `model`.
pub fn ground(scenario: &Scenario, model: &Model) -> GroundParams {
    scenario.ground.apply(GroundParams::for_model(model))
}

/// Runs `scenario` to its end (or to the first controller or plant failure, which is recorded
/// in [`RunInfo::failure`]).
pub fn run(scenario: &Scenario) -> Result<Run, RunError> {
    let dynamics = crate::builtin::dynamics();
    let model = dynamics.model().clone();
    let settings = settings(scenario, &model);
    let mut q0 = model.nominal_configuration();
    let ground = ground(scenario, &model);
    if scenario.plant == PlantKind::Compliant {
        q0[2] -= ground.static_sink(model.total_mass() * model.gravity / N_LEGS as f64);
    }
    let mut feet0 = FootPositions::zeros();
    dynamics.foot_positions(&q0, &mut feet0);
    let gait = Gait::new(&scenario.gait, &q0, &feet0).map_err(|source| RunError::Gait {
        path: scenario.source.display().to_string(),
        source,
    })?;
    let first = gait.sample(0.0);

    let mut controller: Box<dyn BalanceController> = match scenario.controller {
        ControllerKind::Qp => Box::new(QpController::new(dynamics.clone(), settings.clone())?),
        ControllerKind::PseudoInverse => Box::new(PseudoInverseController::new(
            dynamics.clone(),
            settings.clone(),
        )?),
    };
    let mut plant: Box<dyn Plant> = match scenario.plant {
        PlantKind::Rigid => Box::new(
            RigidPlant::new(dynamics.clone(), q0, VectorQ::zeros(), first.contacts)?
                .with_substep(scenario.physics.rigid_substep)?,
        ),
        PlantKind::Compliant => Box::new(
            CompliantPlant::new(dynamics.clone(), q0, VectorQ::zeros(), ground)?
                .with_substep(scenario.physics.compliant_substep)?,
        ),
    };

    let push = scenario.push_or_none();
    let dt = scenario.control_period();
    let n = scenario.ticks();
    let mu_controller = match settings.friction_model {
        FrictionModel::Pyramid => settings.friction_coefficient / std::f64::consts::SQRT_2,
        FrictionModel::Cone => settings.friction_coefficient,
    };
    let mut info = RunInfo {
        scenario: scenario.name.clone(),
        description: scenario.description.clone(),
        plant: scenario.plant.name(),
        controller: scenario.controller.name(),
        duration: n as f64 * dt,
        control_period: dt,
        substep: scenario.substep(),
        mu: match scenario.plant {
            PlantKind::Rigid => model.friction_coefficient,
            PlantKind::Compliant => ground.friction_coefficient,
        },
        mu_controller,
        push: scenario.push.map(|p| (p.start, p.end())),
        push_force: push.force,
        window: scenario.recovery.window,
        position_tolerance: scenario.recovery.position_tolerance,
        angle_tolerance: scenario.recovery.angle_tolerance,
        max_slip: scenario.recovery.max_slip,
        walking: gait.has_swing(),
        wall_time: 0.0,
        failure: None,
    };

    let mut samples: Vec<Sample> = Vec::with_capacity(n);
    let mut stance = first.contacts;
    let mut jac = FootJacobians::zeros();
    let mut jdv = FootVector::zeros();
    let mut feet = FootPositions::zeros();
    let started = Instant::now();
    for k in 0..n {
        let t = k as f64 * dt;
        let mut g = gait.sample(t);
        if scenario.plant == PlantKind::Compliant {
            late_touchdown(&gait, &mut g, stance, plant.contacts(), t);
        }
        if g.contacts != stance {
            if let Err(e) = plant.set_stance(g.contacts) {
                info.failure = Some(format!("plant at t = {t:.3} s: {e}"));
                break;
            }
            stance = g.contacts;
        }
        let state = State {
            q: *plant.q(),
            v: *plant.v(),
        };
        let cmd = match controller.step(&state, &g.reference, g.contacts) {
            Ok(c) => c,
            Err(e) => {
                info.failure = Some(format!("controller at t = {t:.3} s: {e}"));
                break;
            }
        };
        let report = match plant.step(&cmd.tau, &push, dt) {
            Ok(r) => r,
            Err(e) => {
                info.failure = Some(format!("plant at t = {t:.3} s: {e}"));
                break;
            }
        };

        // Everything below only fills the preallocated sample.
        dynamics.foot_positions(&state.q, &mut feet);
        let mut force = FootPositions::zeros();
        let mut friction_ratio = [f64::NAN; N_LEGS];
        let mut slip = [0.0; N_LEGS];
        let mut slipping = [false; N_LEGS];
        let mut lift_off = [false; N_LEGS];
        for leg in Leg::ALL {
            let j = leg.index();
            let f = report.feet[j];
            force.set_column(j, &f.force);
            if g.contacts.contains(leg) {
                friction_ratio[j] = f.friction_ratio;
            }
            slip[j] = f.slip;
            slipping[j] = f.slipping;
            lift_off[j] = f.lift_off;
        }
        let polygon = SupportPolygon::new(g.contacts, &feet, 0.0);
        let cop = cop_of(&feet, &force, model.total_mass() * model.gravity * 1e-6);
        let cop_margin = match cop {
            Some(c) if polygon.edges().is_empty() => {
                let _ = c;
                f64::NAN
            }
            Some(c) => -polygon.violation(&c),
            None => f64::NAN,
        };
        let nan2 = Vector2::repeat(f64::NAN);
        let nan3 = Vector3::repeat(f64::NAN);
        let mut qdd_des = VectorQ::repeat(f64::NAN);
        let mut qdd_adm = VectorQ::repeat(f64::NAN);
        for i in 0..N_BASE {
            qdd_des[i] = cmd.qdd_ind_desired[i];
            qdd_adm[i] = cmd.qdd_ind[i];
        }
        let mut swing_target = [nan3; N_LEGS];
        let mut tip_acc_des = [nan3; N_LEGS];
        let mut tip_acc_adm = [nan3; N_LEGS];
        if g.contacts.n_swing() > 0 {
            dynamics.foot_jacobians(&state.q, &mut jac);
            dynamics.foot_jdot_v(&state.q, &state.v, &mut jdv);
        }
        for leg in g.contacts.swing_legs() {
            let j = leg.index();
            let Some(col) = g.contacts.independent_index(leg) else {
                continue;
            };
            let first = leg.first_coordinate();
            for c in 0..3 {
                qdd_des[first + c] = cmd.qdd_ind_desired[col + c];
                qdd_adm[first + c] = cmd.qdd_ind[col + c];
            }
            if let Some(target) = &g.reference.swing_feet[j] {
                swing_target[j] = target.position;
            }
            let jb = jac.fixed_view::<3, N_BASE>(3 * j, 0);
            let jl = jac.fixed_view::<3, 3>(3 * j, first);
            let bias: Vector3<f64> = jdv.fixed_rows::<3>(3 * j).into_owned();
            tip_acc_des[j] = jb * cmd.qdd_ind_desired.fixed_rows::<N_BASE>(0)
                + jl * cmd.qdd_ind_desired.fixed_rows::<3>(col)
                + bias;
            tip_acc_adm[j] = jb * cmd.qdd_ind.fixed_rows::<N_BASE>(0)
                + jl * cmd.qdd_ind.fixed_rows::<3>(col)
                + bias;
        }
        let solve_us = match scenario.controller {
            ControllerKind::Qp => cmd.solve_time.as_secs_f64() * 1e6,
            ControllerKind::PseudoInverse => cmd.tick_time.as_secs_f64() * 1e6,
        };
        samples.push(Sample {
            t,
            q: state.q,
            v: state.v,
            q_des: g.reference.q,
            v_des: g.reference.v,
            tau: cmd.tau,
            contacts: g.contacts,
            plant_contacts: report.contacts(),
            feet,
            force,
            force_cmd: cmd.forces,
            friction_ratio,
            slip,
            slipping,
            lift_off,
            cop: cop.unwrap_or(nan2),
            cop_cmd: cmd.cop.unwrap_or(nan2),
            cop_margin,
            support: cmd.support,
            qdd_des,
            qdd_adm,
            swing_target,
            tip_acc_des,
            tip_acc_adm,
            status: cmd.status,
            iterations: cmd.iterations,
            solve_us,
            tick_us: cmd.tick_time.as_secs_f64() * 1e6,
        });
    }
    info.wall_time = started.elapsed().as_secs_f64();
    debug_assert_eq!(NV, 18);
    Ok(Run { info, samples })
}

/// Speed (m/s) at which a swing foot that has not reached the ground at its planned
/// touch-down time keeps moving down.
pub const TOUCHDOWN_SEARCH_SPEED: f64 = 0.02;
/// Longest wait (s) for a late touch-down, after which the foot counts as down anyway.
pub const TOUCHDOWN_SEARCH_TIME: f64 = 0.1;

/// Late touch-down on the compliant plant: a foot that the gait puts down at `t` but that the
/// plant does not have on the ground yet (it was swinging in the previous tick, `previous`)
/// keeps swinging, its target moving down from the planned touch-down point at
/// [`TOUCHDOWN_SEARCH_SPEED`], until the ground is felt (or [`TOUCHDOWN_SEARCH_TIME`] passed).
fn late_touchdown(
    gait: &Gait,
    g: &mut super::gait::GaitSample,
    previous: crate::ContactSet,
    down: crate::ContactSet,
    t: f64,
) {
    for leg in Leg::ALL {
        if !g.contacts.contains(leg) || previous.contains(leg) || down.contains(leg) {
            continue;
        }
        let Some((point, at)) = gait.last_touchdown(leg, t) else {
            continue;
        };
        let waited = t - at;
        if waited > TOUCHDOWN_SEARCH_TIME {
            continue;
        }
        g.contacts = g.contacts.without(leg);
        let target = crate::controller::FootTarget {
            position: point - Vector3::z() * (TOUCHDOWN_SEARCH_SPEED * waited),
            velocity: -Vector3::z() * TOUCHDOWN_SEARCH_SPEED,
            acceleration: Vector3::zeros(),
        };
        g.reference.swing_feet[leg.index()] = Some(target);
        if g.swing.is_none() {
            g.swing = Some((leg, target));
        }
    }
}

/// The centre of pressure of all feet pressing on the ground, `None` below `min_total` (N).
fn cop_of(feet: &FootPositions, force: &FootPositions, min_total: f64) -> Option<Vector2<f64>> {
    let mut sum = 0.0;
    let mut moment = Vector2::zeros();
    for j in 0..N_LEGS {
        let fz = force[(2, j)].max(0.0);
        sum += fz;
        moment += Vector2::new(feet[(0, j)], feet[(1, j)]) * fz;
    }
    (sum > min_total).then(|| moment / sum)
}
