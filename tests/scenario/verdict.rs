//! The one-line verdict says when and why a run stopped, gives QP timing only for the QP
//! controller, and never prints "-0.0"; the summary carries the stop time for the plots.

use quadbal::report::summary::pose_errors;
use quadbal::report::{timeseries, Summary};
use quadbal::scenario::simulation::{FALL_HEIGHT_FRACTION, FALL_TILT};
use quadbal::scenario::{run, ControllerKind, PlantKind, Scenario, Simulation, Stop};

fn summary(name: &str, plant: PlantKind, controller: ControllerKind) -> Summary {
    let mut s = Scenario::resolve(name).unwrap();
    s.plant = plant;
    s.controller = controller;
    let r = run(&s).unwrap();
    Summary::new(&r.info, &r.samples)
}

/// The pseudo-inverse standing push on the compliant plant, with strict errors, stops at
/// 0.684 s on a singular stance leg.
#[test]
fn a_stopped_run_says_when_and_why() {
    let mut scenario = Scenario::resolve("standing-push").unwrap();
    scenario.plant = PlantKind::Compliant;
    scenario.controller = ControllerKind::PseudoInverse;
    scenario.controller_settings.set("strict", true).unwrap();
    let r = run(&scenario).unwrap();
    let s = Summary::new(&r.info, &r.samples);
    let v = s.verdict();
    let stop = s.stopped_at_s.expect("the run stops early");
    assert!((stop - 0.684).abs() < 1e-9, "{stop}");
    assert!((s.duration_s - stop).abs() < 1e-9, "{}", s.duration_s);
    // The record ends with the state the controller failed on, after the 684 ticks done.
    assert_eq!(s.ticks, 684);
    assert_eq!(r.samples.len(), 685);
    let last = r.samples.last().unwrap();
    assert!(last.is_stop() && last.t == stop, "{}", last.t);
    assert!(last.tau.iter().all(|x| x.is_nan()));
    assert!(
        v.contains("NOT recovered, the run stopped early (controller at t = 0.684 s: stance leg"),
        "{v}"
    );
    assert!(v.contains("is singular"), "{v}");
    assert!(!v.contains("QP"), "{v}");
    assert!(v.contains("controller tick median"), "{v}");
    assert!(!v.contains("-0.0"), "{v}");
    assert!(
        s.to_json().contains("\"stopped_at_s\": 0.684"),
        "{}",
        s.to_json()
    );
}

/// Without strict errors the same run holds on the ticks whose stance leg is singular, goes on
/// to its end, and the verdict counts the holds.
#[test]
fn a_run_with_singular_leg_holds_goes_on_and_counts_them() {
    let s = summary(
        "standing-push",
        PlantKind::Compliant,
        ControllerKind::PseudoInverse,
    );
    assert_eq!(s.stopped_at_s, None);
    let holds = s.qp_status.singular_leg_hold;
    assert!(holds > 0, "{}", s.to_json());
    let v = s.verdict();
    assert!(
        v.contains(&format!("NOT recovered, {holds} singular-leg hold tick")),
        "{v}"
    );
    assert!(s
        .to_json()
        .contains(&format!("\"singular_leg_hold\": {holds}")));
}

/// The baseline's oblique push on the compliant plant ends with the robot on its side: the run
/// stops there, saying so, instead of integrating a falling (and then diverging) robot.
#[test]
fn a_fallen_robot_stops_the_run() {
    let s = summary(
        "oblique-push",
        PlantKind::Compliant,
        ControllerKind::PseudoInverse,
    );
    let stop = s.stopped_at_s.expect("the run stops early");
    let v = s.verdict();
    assert!(
        v.contains(&format!("the robot fell at t = {stop:.3} s")),
        "{v}"
    );
    // The record ends on the fallen state, and the errors are measured up to it.
    assert!((s.duration_s - stop).abs() < 1e-9, "{}", s.duration_s);
    assert!(s.max_angle_error_rad >= s.final_angle_error_rad);
    assert!(
        s.final_angle_error_rad > FALL_TILT,
        "{}",
        s.final_angle_error_rad
    );
}

/// Issue 20: the baseline's walking push on the compliant plant fell inside one tick (under
/// torques 14,438 times the model's limits) and the record ended on the tick before, 0.366 m
/// up and tilted 0.15 rad, with a verdict's max error of 0.157 rad. The fallen state is now the
/// record's last sample, at the stop time, in the CSV too, and every figure of the verdict
/// that is about the pose is measured up to it; the others stay over the ticks done.
#[test]
fn the_fall_that_stops_a_run_is_the_last_sample() {
    let mut scenario = Scenario::resolve("walking-push").unwrap();
    scenario.plant = PlantKind::Compliant;
    scenario.controller = ControllerKind::PseudoInverse;
    let mut sim = Simulation::new(&scenario).unwrap();
    let mut samples = Vec::new();
    let stop = sim.run_to_end(&mut samples).unwrap();
    let message = stop.to_string();
    let Stop::Fell {
        t,
        height,
        tilt,
        speed,
        torque_ratio,
    } = stop
    else {
        panic!("{stop:?}");
    };
    let n = samples.len();
    let last = samples[n - 1];
    assert!(last.is_stop() && samples[..n - 1].iter().all(|s| !s.is_stop()));
    let kept = sim.stop_sample().expect("kept after the stop");
    assert!(kept.t == last.t && kept.q == last.q && kept.v == last.v);
    assert_eq!(last.t, t);
    assert_eq!(samples[n - 2].t + sim.control_period(), t);
    // The last sample is the state the stop describes: fallen, where the tick before was not.
    assert_eq!(last.q[2] - sim.ground_height(), height);
    assert_eq!((last.q[4].cos() * last.q[5].cos()).acos(), tilt);
    assert_eq!(last.v.fixed_rows::<3>(0).norm(), speed);
    let standing = sim.model().nominal.base_height;
    assert!(height < FALL_HEIGHT_FRACTION * standing || tilt > FALL_TILT);
    let before = &samples[n - 2];
    assert!(before.q[2] - sim.ground_height() > FALL_HEIGHT_FRACTION * standing);
    assert!((before.q[4].cos() * before.q[5].cos()).acos() < FALL_TILT);
    // The stop says what threw it: the tick before had torques far beyond the limits.
    let ratio = torque_ratio.expect("a tick was done");
    assert!(ratio > 1000.0, "{ratio}");
    assert!(message.contains("times the model's limits"), "{message}");
    assert!(
        message.contains(&format!("moving at {speed:.2} m/s")),
        "{message}"
    );

    // The summary: the ticks done, the pose errors up to the fallen state.
    let info = sim.into_info();
    let s = Summary::new(&info, &samples);
    assert_eq!(s.ticks, n - 1);
    assert_eq!(s.stopped_at_s, Some(t));
    assert!((s.duration_s - t).abs() < 1e-12, "{}", s.duration_s);
    let (dp, da) = pose_errors(&last);
    assert_eq!(
        (s.final_position_error_m, s.final_angle_error_rad),
        (dp, da)
    );
    assert!(s.max_position_error_m >= dp && s.max_angle_error_rad >= da);
    assert!(da > FALL_TILT, "{da}");
    let torque_ratio_of = |s: &quadbal::report::Sample| {
        s.tau
            .iter()
            .zip(&info.torque_limits)
            .fold(0.0_f64, |r, (x, l)| r.max(x.abs() / l))
    };
    assert_eq!(s.max_torque_ratio, torque_ratio_of(before));
    assert_eq!(s.max_torque_ratio, ratio);
    let v = s.verdict();
    assert!(v.contains(&message), "{v}");
    assert!(s.lift_off && v.contains("lift-off yes,"), "{v}");
    let max_error = format!(
        "max error {:.1} mm / {:.4} rad",
        s.max_position_error_m * 1e3,
        s.max_angle_error_rad
    );
    assert!(v.contains(&max_error), "{v}");

    // The CSV's last row is the fallen state, with nothing of a tick.
    let csv = timeseries::to_csv(&samples);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.last().unwrap().split(',').collect();
    assert_eq!(row.len(), header.len());
    let field = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(field("t").parse::<f64>().unwrap(), t);
    assert_eq!(field("q_z").parse::<f64>().unwrap(), last.q[2]);
    assert_eq!(field("q_roll").parse::<f64>().unwrap(), last.q[5]);
    for empty in [
        "tau_LF_HAA",
        "F_RH_z",
        "Fcmd_LH_z",
        "cop_x",
        "qp_status",
        "qp_solve_us",
    ] {
        assert_eq!(field(empty), "", "{empty}");
    }
}

#[test]
fn a_finished_qp_run_has_qp_timing_and_no_stop() {
    let s = summary("standing-push", PlantKind::Rigid, ControllerKind::Qp);
    let v = s.verdict();
    assert_eq!(s.stopped_at_s, None);
    assert!(v.contains(": recovered ("), "{v}");
    assert!(v.contains("QP median"), "{v}");
    assert!(!v.contains("stopped"), "{v}");
    assert!(!v.contains("-0.0"), "{v}");
    // Lift-off as the tables say it.
    assert!(!s.lift_off && v.contains("lift-off no,"), "{v}");
}

/// A plant that integrates like the rigid one but fails its step from `fail_at` (s) on, as
/// MuJoCo's plant does when MuJoCo finds its state unstable.
struct FailsAt {
    inner: quadbal::sim::RigidPlant<quadbal::GeneratedDynamics>,
    fail_at: f64,
}

impl quadbal::sim::Plant for FailsAt {
    fn name(&self) -> &'static str {
        "fails-at"
    }
    fn q(&self) -> &quadbal::VectorQ {
        self.inner.q()
    }
    fn v(&self) -> &quadbal::VectorQ {
        self.inner.v()
    }
    fn time(&self) -> f64 {
        self.inner.time()
    }
    fn contacts(&self) -> quadbal::ContactSet {
        self.inner.contacts()
    }
    fn anchors(&self) -> [Option<nalgebra::Vector3<f64>>; 4] {
        self.inner.anchors()
    }
    fn set_stance(&mut self, set: quadbal::ContactSet) -> Result<(), quadbal::sim::SimError> {
        self.inner.set_stance(set)
    }
    fn step(
        &mut self,
        tau: &quadbal::sim::JointTorques,
        push: &quadbal::sim::Push,
        dt: f64,
    ) -> Result<quadbal::sim::StepReport, quadbal::sim::SimError> {
        if self.inner.time() >= self.fail_at - 1e-9 {
            return Err(quadbal::sim::SimError::External {
                plant: "fails-at",
                time: self.inner.time(),
                message: "unstable".to_owned(),
            });
        }
        self.inner.step(tau, push, dt)
    }
}

/// When the plant's step is what fails, the stop's sample has the command it failed under (the
/// torques, the controller's forces, the status), no plant figures, and the summary's torque
/// figure counts it; the tick is not one of the ticks done.
#[test]
fn a_failed_plant_step_records_the_command_it_failed_under() {
    let scenario = Scenario::resolve("standing-push").unwrap();
    let sim = Simulation::new(&scenario).unwrap();
    let start = sim.state();
    let rigid =
        quadbal::sim::RigidPlant::new(quadbal::builtin::dynamics(), start.q, start.v, sim.stance())
            .unwrap()
            .with_ground(sim.ground_height())
            .unwrap();
    let mut sim = sim.with_plant(FailsAt {
        inner: rigid,
        fail_at: 0.55,
    });
    let mut samples = Vec::new();
    let stop = sim.run_to_end(&mut samples).unwrap();
    assert!(
        matches!(stop, Stop::Plant { t, .. } if (t - 0.55).abs() < 1e-9),
        "{stop:?}"
    );
    let last = samples.last().unwrap();
    assert!(last.is_stop() && (last.t - 0.55).abs() < 1e-9);
    assert!(last.status.is_some(), "the command is recorded");
    assert!(last.tau.iter().all(|x| x.is_finite()));
    assert!(last.force_cmd.iter().all(|x| x.is_finite()));
    assert!(last.force.iter().all(|x| x.is_nan()) && last.cop_margin.is_nan());
    let info = sim.into_info();
    let s = Summary::new(&info, &samples);
    assert_eq!(s.ticks, samples.len() - 1);
    let status_total =
        s.qp_status.solved + s.qp_status.almost_solved + s.qp_status.singular_leg_hold;
    assert_eq!(status_total, s.ticks);
    let ratio = last
        .tau
        .iter()
        .zip(&info.torque_limits)
        .fold(0.0_f64, |r, (x, l)| r.max(x.abs() / l));
    assert!(s.max_torque_ratio >= ratio);
    // The CSV row has the command and nothing of the plant.
    let csv = timeseries::to_csv(&samples);
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let row: Vec<&str> = lines.last().unwrap().split(',').collect();
    let field = |name: &str| row[header.iter().position(|h| *h == name).unwrap()];
    assert_eq!(field("qp_status"), "solved");
    assert!(field("tau_LF_KFE").parse::<f64>().unwrap().is_finite());
    assert_eq!(field("F_LF_z"), "");
    assert_eq!(field("ratio_LF"), "");
}
