//! A friction safety margin: the controller assuming less friction than the ground has. Planning
//! on the limit (the paper's QP: the model's mu, `friction_margin` 0) puts lightly loaded feet
//! exactly on the friction cone (its pyramid's corners touch it), and on the compliant plant they
//! slide a little during the oblique push; told mu = 0.2 on the same 0.25 ground, it keeps every
//! force inside the real cone and no foot slides at all (what slip remains is the stiction
//! spring's elastic deflection).

use quadbal::report::Summary;
use quadbal::scenario::{run, ControllerKind, PlantKind, Run, Scenario};

fn oblique(controller_mu: Option<f64>) -> (Run, Summary) {
    let mut s = Scenario::resolve("oblique-push").unwrap();
    s.plant = PlantKind::Compliant;
    s.controller = ControllerKind::Qp;
    if let Some(mu) = controller_mu {
        s.controller_settings
            .set("friction_coefficient", mu)
            .unwrap();
    }
    s.controller_settings.set("friction_margin", 0.0).unwrap();
    let r = run(&s).unwrap();
    assert_eq!(r.info.failure, None);
    let summary = Summary::new(&r.info, &r.samples);
    (r, summary)
}

fn any_foot_slid(r: &Run) -> bool {
    r.samples.iter().any(|x| x.slipping.iter().any(|&s| s))
}

#[test]
fn a_friction_margin_keeps_the_feet_from_sliding() {
    let (plain, plain_summary) = oblique(None);
    assert!(plain_summary.recovered);
    assert!(
        any_foot_slid(&plain),
        "with the model's mu some foot should reach the cone"
    );

    let (margin, summary) = oblique(Some(0.2));
    assert!(summary.recovered, "{:?}", summary.not_recovered_because);
    assert!(!any_foot_slid(&margin), "a foot slid despite the margin");
    // The plant's forces are its springs', not the QP's: they follow the commanded ones
    // closely but not exactly, and stay well inside the ground's cone.
    eprintln!(
        "max friction ratio with the margin: {}",
        summary.max_friction_ratio
    );
    assert!(
        summary.max_friction_ratio <= 0.2 * 1.02,
        "friction ratio {}",
        summary.max_friction_ratio
    );
    // Sticking feet only deflect their stiction springs: |F_t| / k_t, a few tenths of a mm.
    assert!(summary.max_foot_slip_m < plain_summary.max_foot_slip_m);
    eprintln!(
        "max slip {:.3} mm with the model's mu, {:.3} mm with a 20 % margin",
        plain_summary.max_foot_slip_m * 1e3,
        summary.max_foot_slip_m * 1e3
    );
}
