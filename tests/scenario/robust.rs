//! Issue 14: the paper's three pushes recover by the SPEC criteria on the compliant plant when
//! the plant differs from the controller's model (a +10 kg payload, the COM 2 cm off along x
//! and along y, the body 20 % lighter or heavier, the ground 10 % more slippery than the
//! controller assumes), with the controller's real-robot defaults (`Settings::for_model`: the
//! integral action, the friction margin, the minimum normal force); and without the integral
//! the payload and the COM error leave the steady error the issue reports.

use quadbal::report::Summary;
use quadbal::scenario::{run, Perturbation, PlantKind, Scenario};

fn perturbed(name: &str, p: Perturbation) -> Scenario {
    let mut s = Scenario::resolve(name).unwrap();
    s.plant = PlantKind::Compliant;
    s.perturbation = p;
    s
}

fn summary(s: &Scenario) -> Summary {
    let r = run(s).unwrap();
    Summary::new(&r.info, &r.samples)
}

/// The perturbations, named.
fn cases() -> Vec<(&'static str, Perturbation)> {
    let d = Perturbation::default();
    vec![
        (
            "payload +10 kg",
            Perturbation {
                payload_mass: 10.0,
                ..d
            },
        ),
        (
            "COM +2 cm x",
            Perturbation {
                com_offset: [0.02, 0.0, 0.0],
                ..d
            },
        ),
        (
            "COM +2 cm y",
            Perturbation {
                com_offset: [0.0, 0.02, 0.0],
                ..d
            },
        ),
        (
            "body mass x0.8",
            Perturbation {
                body_mass_scale: 0.8,
                ..d
            },
        ),
        (
            "body mass x1.2",
            Perturbation {
                body_mass_scale: 1.2,
                ..d
            },
        ),
        (
            "ground mu -10 %",
            Perturbation {
                ground_friction_scale: 0.9,
                ..d
            },
        ),
    ]
}

fn all_recover(name: &str) {
    let mut failed = Vec::new();
    for (tag, p) in cases() {
        let s = summary(&perturbed(name, p));
        if !s.recovered {
            failed.push(format!("{tag}: {:?}", s.not_recovered_because));
        }
    }
    assert!(failed.is_empty(), "{name}: {failed:#?}");
}

#[test]
fn the_standing_push_recovers_on_perturbed_plants() {
    all_recover("standing-push");
}

#[test]
fn the_oblique_push_recovers_on_perturbed_plants() {
    all_recover("oblique-push");
}

#[test]
fn the_walking_push_recovers_on_perturbed_plants() {
    all_recover("walking-push");
}

#[test]
fn without_the_integral_a_payload_leaves_a_steady_sag() {
    let p = cases()[0].1;
    let mut s = perturbed("standing-push", p);
    s.controller_settings.integral_gain = Some([0.0; 6]);
    let r = run(&s).unwrap();
    let last = r.samples.last().unwrap();
    // dm g / (m kp) = 10 g / (50 100) = 20 mm.
    let sag = last.q_des[2] - last.q[2];
    assert!((sag - 0.020).abs() < 0.003, "{sag}");
    assert!(!Summary::new(&r.info, &r.samples).recovered);
    // With it (the default) the sag is gone.
    let r = run(&perturbed("standing-push", p)).unwrap();
    let last = r.samples.last().unwrap();
    assert!((last.q_des[2] - last.q[2]).abs() < 5e-4, "{}", last.q[2]);
}
