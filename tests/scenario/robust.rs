//! Issue 14: the paper's three pushes recover by the recovery criteria (docs/method.md, section 6) on the compliant plant when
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
    s.controller_settings
        .set("integral.gain", vec![0.0; 6])
        .unwrap();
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

#[test]
fn the_slip_reaction_keeps_a_robot_on_a_slippery_ground_standing() {
    // The oblique push on a ground with 70 % of the friction the controller assumes: without
    // the reaction the feet slide on and a leg goes singular; with it they stop within a few
    // centimetres and the body settles (the 1 mm slip criterion itself is out of reach).
    let p = Perturbation {
        ground_friction_scale: 0.7,
        ..Perturbation::default()
    };
    let mut off = perturbed("oblique-push", p);
    off.controller_settings.set("slip.speed", 0.0).unwrap();
    let r = run(&off).unwrap();
    assert!(r.info.failure.is_some(), "it stood without the reaction");
    let s = summary(&perturbed("oblique-push", p));
    assert_eq!(s.failure, None);
    assert!(
        s.settle_time_s.is_some_and(|t| t < 1.5),
        "{:?}",
        s.settle_time_s
    );
    assert!(s.max_foot_slip_m < 0.1, "{}", s.max_foot_slip_m);
}

#[test]
fn without_error_the_integral_and_the_slip_reaction_change_little() {
    // The paper's three pushes on the compliant plant: the real-robot defaults settle within
    // 10 ms of the same controller without the integral and the slip reaction.
    for name in ["standing-push", "oblique-push", "walking-push"] {
        let mut plain = Scenario::resolve(name).unwrap();
        plain.plant = PlantKind::Compliant;
        let with = summary(&plain);
        plain
            .controller_settings
            .set("integral.gain", vec![0.0; 6])
            .unwrap();
        plain.controller_settings.set("slip.speed", 0.0).unwrap();
        let without = summary(&plain);
        assert!(with.recovered && without.recovered, "{name}");
        let (a, b) = (with.settle_time_s.unwrap(), without.settle_time_s.unwrap());
        assert!((a - b).abs() <= 0.010, "{name}: {a} vs {b}");
    }
}

#[test]
fn the_shipped_robust_scenarios_do_what_the_readme_says() {
    // Every file in scenarios/robust/ recovers with the defaults, but the mu x0.7 oblique
    // push, which stands (no failure, settled) with feet that slid more than 1 mm.
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/robust");
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let s = summary(&Scenario::from_file(&path).unwrap());
        if s.scenario == "friction-0.7-oblique" {
            assert_eq!(s.failure, None);
            assert!(s.settle_time_s.is_some());
            assert!(!s.recovered);
        } else {
            assert!(s.recovered, "{}: {:?}", s.scenario, s.not_recovered_because);
        }
    }
}
