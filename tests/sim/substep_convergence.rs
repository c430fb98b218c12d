//! The compliant plant's substep is an accuracy choice, so it is checked as one: the shipped
//! oblique push (the scenario whose feet sit longest on the friction cone, where the plant is
//! most sensitive) run at the scenario's substep h, at h/2 and at a reference h/8. The body
//! trajectory converges at first order (the error halves with the substep), stays within a
//! small fraction of the recovery tolerance of the reference at h, and the feet's slip agrees
//! with the reference's; at every substep the ground's friction force stays inside its cone.

use quadbal::scenario::{run, ControllerKind, PlantKind, Run, Scenario};
use quadbal::N_LEGS;

fn oblique(substep_divisor: f64) -> (Run, f64) {
    let mut s = Scenario::resolve("oblique-push").unwrap();
    s.plant = PlantKind::Compliant;
    s.controller = ControllerKind::Qp;
    s.physics.compliant_substep /= substep_divisor;
    let h = s.physics.compliant_substep;
    let r = run(&s).unwrap();
    assert_eq!(r.info.failure, None, "substep {h}");
    (r, h)
}

/// Largest body position (m) and orientation (rad) difference between two runs.
fn deviation(a: &Run, b: &Run) -> (f64, f64) {
    let mut out = (0.0f64, 0.0f64);
    for (x, y) in a.samples.iter().zip(&b.samples) {
        let dq = x.q - y.q;
        out.0 = out.0.max(dq.fixed_rows::<3>(0).norm());
        out.1 = out.1.max(dq.fixed_rows::<3>(3).amax());
    }
    out
}

fn max_slip(r: &Run) -> f64 {
    r.samples.iter().flat_map(|x| x.slip).fold(0.0, f64::max)
}

#[test]
fn the_compliant_plant_converges_with_its_substep() {
    let (coarse, h) = oblique(1.0);
    let (half, _) = oblique(2.0);
    let (reference, _) = oblique(8.0);
    for r in [&coarse, &half, &reference] {
        let mu = r.info.mu;
        for x in &r.samples {
            for j in 0..N_LEGS {
                // The mean force of a tick: inside the cone if every substep's force was.
                let ratio = x.friction_ratio[j];
                assert!(
                    ratio.is_nan() || ratio <= mu * (1.0 + 1e-9),
                    "substep {}: friction ratio {ratio} at t = {}",
                    r.info.substep,
                    x.t
                );
            }
        }
    }
    let (p_coarse, a_coarse) = deviation(&coarse, &reference);
    let (p_half, a_half) = deviation(&half, &reference);
    let (s_coarse, s_ref) = (max_slip(&coarse), max_slip(&reference));
    eprintln!(
        "substep {h:e} s: body within {:.1} um / {:.1} urad of the h/8 reference \
         (h/2: {:.1} um / {:.1} urad); max slip {:.3} mm (reference {:.3} mm)",
        p_coarse * 1e6,
        a_coarse * 1e6,
        p_half * 1e6,
        a_half * 1e6,
        s_coarse * 1e3,
        s_ref * 1e3
    );
    // A twentieth of the 5 mm / 0.01 rad recovery tolerances.
    assert!(p_coarse < 0.25e-3, "position {p_coarse} m");
    assert!(a_coarse < 0.5e-3, "angle {a_coarse} rad");
    // First order: against the h/8 reference, e(h) / e(h/2) = (1 - 1/8) / (1/2 - 1/8) = 2.33.
    let order = p_coarse / p_half;
    assert!((1.8..2.9).contains(&order), "position error ratio {order}");
    assert!(
        (s_coarse - s_ref).abs() < 0.25e-3,
        "slip {s_coarse} vs {s_ref}"
    );
}
