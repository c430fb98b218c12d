//! Perturbed plants and sensors (`[perturbation]`, `[sensors]`): the plant really is the
//! changed robot, seeded noise runs are deterministic, empty tables change nothing, and bad
//! values are errors naming their field.

use quadbal::report::Sample;
use quadbal::scenario::{run, PlantKind, Scenario};
use quadbal::Model;

/// `sample` without its wall times, for bit-for-bit comparisons.
fn exact(s: &Sample) -> String {
    let mut s = *s;
    s.solve_us = 0.0;
    s.tick_us = 0.0;
    format!("{s:?}")
}

fn same_run(a: &[Sample], b: &[Sample]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| exact(x) == exact(y))
}

/// The standing push with `tables` appended, `duration` s long, on `plant`.
fn standing(tables: &str, duration: f64, plant: &str) -> Scenario {
    let base = include_str!("../../scenarios/standing-push.toml")
        .replace("duration = 3.0 ", &format!("duration = {duration} "))
        .replace("plant = \"rigid\"", &format!("plant = \"{plant}\""));
    Scenario::from_toml_str(&format!("{base}\n{tables}\n"), "probe.toml").unwrap()
}

#[test]
fn empty_tables_are_bit_identical_to_none() {
    for plant in ["rigid", "compliant"] {
        let plain = run(&standing("", 1.0, plant)).unwrap();
        let empty = run(&standing(
            "[perturbation]\nbody_mass_scale = 1.0\n[sensors]\nseed = 5\nactuation_delay = 0.0",
            1.0,
            plant,
        ))
        .unwrap();
        assert!(same_run(&plain.samples, &empty.samples), "{plant}");
        assert_eq!(empty.info.perturbation, None);
        assert_eq!(empty.info.sensors, None);
    }
}

#[test]
fn seeded_noise_runs_are_deterministic() {
    let noisy = |seed: u64| {
        let s = standing(
            &format!(
                "[sensors]\nseed = {seed}\nbase_linear_velocity = 0.05\njoint_position = 0.001\n\
                 actuation_delay = 0.002"
            ),
            1.0,
            "compliant",
        );
        run(&s).unwrap()
    };
    let a = noisy(1);
    let b = noisy(1);
    let c = noisy(2);
    assert!(same_run(&a.samples, &b.samples));
    assert!(!same_run(&a.samples, &c.samples));
    assert_eq!(a.info.sensors.unwrap().delay_ticks, 2);
    // The recorded state is the plant's: its first sample is the exact initial state.
    let plain = run(&standing("", 1.0, "compliant")).unwrap();
    assert_eq!(a.samples[0].q, plain.samples[0].q);
}

/// Sum of the plant's normal forces at the last tick.
fn total_fz(s: &Sample) -> f64 {
    (0..4).map(|j| s.force[(2, j)]).sum()
}

#[test]
fn the_rigid_plant_carries_the_payload() {
    // No push: the robot stands with a 10 kg payload the controller does not know of; once
    // settled the ground carries (m + 10) g, not m g.
    let mut s = standing(
        "[perturbation]\npayload_mass = 10.0\npayload_position = [0.05, 0.0, 0.05]",
        2.0,
        "rigid",
    );
    s.push = None;
    let r = run(&s).unwrap();
    assert_eq!(r.info.failure, None);
    let model: Model = quadbal::builtin::model().clone();
    let weight = (model.total_mass() + 10.0) * model.gravity;
    let fz = total_fz(r.samples.last().unwrap());
    assert!((fz - weight).abs() < 1e-3 * weight, "{fz} vs {weight}");
    assert_eq!(r.info.perturbation.unwrap().payload_mass, 10.0);
    // The integral action (the default) has taken the sag out ...
    let last = r.samples.last().unwrap();
    let sag = last.q_des[2] - last.q[2];
    assert!(sag.abs() < 1e-3, "{sag}");
    // ... which without it is about dm g / (m kp), 20 mm.
    s.controller_settings
        .set("integral.gain", vec![0.0; 6])
        .unwrap();
    let r = run(&s).unwrap();
    let last = r.samples.last().unwrap();
    let sag = last.q_des[2] - last.q[2];
    assert!(sag > 0.015, "{sag}");
    let fz = total_fz(last);
    assert!((fz - weight).abs() < 1e-3 * weight, "{fz} vs {weight}");
}

#[test]
fn the_perturbed_model_is_the_changed_robot() {
    let model = quadbal::builtin::model().clone();
    let p = quadbal::scenario::Perturbation {
        body_mass_scale: 1.2,
        payload_mass: 5.0,
        payload_position: [0.1, 0.0, 0.0],
        com_offset: [0.0, 0.02, 0.0],
        link_mass_scale: 0.5,
        ground_friction_scale: 0.9,
    };
    let m = p.apply(&model);
    let body = &model.body.inertial;
    let mb = 1.2 * body.mass;
    assert!((m.body.inertial.mass - (mb + 5.0)).abs() < 1e-12);
    let com = (body.com + nalgebra::Vector3::new(0.0, 0.02, 0.0)) * mb
        + nalgebra::Vector3::new(0.1, 0.0, 0.0) * 5.0;
    assert!((m.body.inertial.com - com / (mb + 5.0)).norm() < 1e-12);
    let links: f64 = model
        .legs
        .iter()
        .flat_map(|l| &l.links)
        .map(|l| l.mass)
        .sum();
    assert!((m.total_mass() - (mb + 5.0 + 0.5 * links)).abs() < 1e-9);
    assert!((m.friction_coefficient - 0.9 * model.friction_coefficient).abs() < 1e-15);
    // The inertia about the new COM stays symmetric positive definite.
    let i = m.body.inertial.inertia;
    assert!((i - i.transpose()).norm() < 1e-12);
    assert!(i.symmetric_eigenvalues().min() > 0.0);
}

#[test]
fn the_ground_friction_scale_is_the_plants_mu() {
    let s = standing(
        "[perturbation]\nground_friction_scale = 0.9",
        1.0,
        "compliant",
    );
    assert_eq!(s.plant, PlantKind::Compliant);
    let r = run(&s).unwrap();
    assert!((r.info.mu - 0.225).abs() < 1e-12, "{}", r.info.mu);
}

#[test]
fn bad_values_name_their_field() {
    for (table, field) in [
        (
            "[perturbation]\nbody_mass_scale = 0.0",
            "perturbation.body_mass_scale",
        ),
        (
            "[perturbation]\nlink_mass_scale = 6.0",
            "perturbation.link_mass_scale",
        ),
        (
            "[perturbation]\npayload_mass = -1.0",
            "perturbation.payload_mass",
        ),
        (
            "[perturbation]\npayload_mass = 1000.0",
            "perturbation.payload_mass",
        ),
        (
            "[perturbation]\npayload_position = [0.1, 0.0, 0.0]",
            "perturbation.payload_position",
        ),
        (
            "[perturbation]\ncom_offset = [1.0, 0.0, 0.0]",
            "perturbation.com_offset",
        ),
        (
            "[perturbation]\nground_friction_scale = 0.0",
            "perturbation.ground_friction_scale",
        ),
        ("[perturbation]\nmass = 1.0", "perturbation.mass"),
        ("[sensors]\nbase_position = -0.1", "sensors.base_position"),
        ("[sensors]\njoint_velocity = 11.0", "sensors.joint_velocity"),
        (
            "[sensors]\nactuation_delay = 0.0015",
            "sensors.actuation_delay",
        ),
        (
            "[sensors]\nactuation_delay = 0.2",
            "sensors.actuation_delay",
        ),
        ("[sensors]\nseed = -1", "sensors.seed"),
    ] {
        let base = include_str!("../../scenarios/standing-push.toml");
        let e = Scenario::from_toml_str(&format!("{base}\n{table}\n"), "bad.toml")
            .expect_err(table)
            .to_string();
        assert!(e.contains(&format!("field `{field}`")), "{table}: {e}");
    }
}

#[test]
fn the_shipped_robust_scenarios_parse() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/robust");
    let mut n = 0;
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        let s = Scenario::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
        assert!(
            !s.perturbation.is_none() || !s.sensors.is_exact(),
            "{path:?}"
        );
        n += 1;
    }
    assert!(n >= 8, "{n}");
}

#[test]
fn a_perturbation_set_in_code_is_checked_when_the_run_starts() {
    let mut s = standing("", 1.0, "compliant");
    s.perturbation.body_mass_scale = 0.0;
    let e = run(&s).unwrap_err().to_string();
    assert!(e.contains("field `perturbation.body_mass_scale`"), "{e}");
    let mut s = standing("", 1.0, "compliant");
    s.sensors.delay_ticks = 1000;
    let e = run(&s).unwrap_err().to_string();
    assert!(e.contains("field `sensors.actuation_delay`"), "{e}");
}
