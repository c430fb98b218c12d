//! The real-robot terms around the QP: the integral action (zero without error, clamped,
//! reset in flight, gated by speed), the velocity filter, the slip reaction, and the wrapper
//! that is the wrapped controller when they are off.

use crate::support::*;
use quadbal::controller::slip::friction_scales;
use quadbal::controller::{
    BalanceController, BodyIntegral, QpController, Robust, Settings, State, VelocityFilter,
};
use quadbal::dynamics::FootJacobians;
use quadbal::{ContactSet, Dynamics, VectorQ};

fn rest_state() -> State {
    State {
        q: nominal(),
        v: VectorQ::zeros(),
    }
}

fn real() -> Settings {
    Settings::for_model(&model())
}

#[test]
fn the_integral_is_zero_without_error_and_clamped_with_one() {
    let mut i = BodyIntegral::new(&real(), 1e-3);
    assert!(i.is_active());
    for _ in 0..1000 {
        i.update(&rest_state(), &at_rest(), four_feet());
    }
    assert_eq!(i.value(), &[0.0; 6]);
    // 5 cm low (beyond the 2 cm band): it integrates k_i band per second ...
    let mut low = rest_state();
    low.q[2] -= 0.05;
    i.update(&low, &at_rest(), four_feet());
    assert!(
        (i.value()[2] - 300.0 * 0.02 * 1e-3).abs() < 1e-15,
        "{:?}",
        i.value()
    );
    assert_eq!(i.value()[0], 0.0, "no gain on x");
    // ... up to its limit (anti-windup).
    for _ in 0..5000 {
        i.update(&low, &at_rest(), four_feet());
    }
    assert_eq!(i.value()[2], real().integral.limit[2]);
    // In flight it resets.
    i.update(&low, &at_rest(), ContactSet::NONE);
    assert_eq!(i.value(), &[0.0; 6]);
    // A moving body's error is not integrated.
    let mut moving = low;
    moving.v[0] = 0.2;
    i.update(&moving, &at_rest(), four_feet());
    assert_eq!(i.value(), &[0.0; 6]);
}

#[test]
fn the_velocity_filter_smooths_the_base_velocity_only() {
    let mut f = VelocityFilter::new(20.0, 1e-3);
    assert!(f.is_active());
    let mut rng = rng(3);
    let (mut raw, mut seen) = (0.0, 0.0);
    let n = 5000;
    for _ in 0..n {
        let mut s = rest_state();
        let x: f64 = rand::Rng::gen_range(&mut rng, -0.1..0.1);
        s.v[0] = x;
        s.v[10] = x;
        let out = f.filter(&s);
        assert_eq!(out.v[10], x, "a joint velocity passed as is");
        assert_eq!(out.q, s.q);
        raw += x * x;
        seen += out.v[0] * out.v[0];
    }
    assert!(seen < 0.2 * raw, "{seen} vs {raw}");
    assert!(!VelocityFilter::new(0.0, 1e-3).is_active());
}

#[test]
fn a_fast_stance_foot_gets_a_tighter_friction_bound() {
    let d = dynamics();
    let mut jac = FootJacobians::zeros();
    let mut s = rest_state();
    d.foot_jacobians(&s.q, &mut jac);
    assert_eq!(friction_scales(&real(), four_feet(), &jac, &s), [1.0; 4]);
    // The body moving at 0.2 m/s with the joints still: every foot moves with it.
    s.v[0] = 0.2;
    assert_eq!(friction_scales(&real(), four_feet(), &jac, &s), [0.5; 4]);
    assert_eq!(
        friction_scales(&settings(), four_feet(), &jac, &s),
        [1.0; 4]
    );
    // Three feet: the scales are in stance order, the fourth slot unused.
    assert_eq!(
        friction_scales(&real(), three_feet(), &jac, &s),
        [0.5, 0.5, 0.5, 1.0]
    );
}

#[test]
fn the_wrapper_without_its_terms_is_the_wrapped_controller() {
    let s = settings();
    let mut plain = QpController::new(dynamics(), s.clone()).unwrap();
    let mut wrapped = Robust::new(QpController::new(dynamics(), s.clone()).unwrap(), &s, 1e-3);
    assert!(!wrapped.is_active());
    let mut rng = rng(11);
    for _ in 0..50 {
        let state = random_state(&mut rng);
        let a = plain.step(&state, &at_rest(), four_feet()).unwrap();
        let b = wrapped.step(&state, &at_rest(), four_feet()).unwrap();
        assert_eq!(a.tau, b.tau);
        assert_eq!(a.forces, b.forces);
    }
}

/// A field's name and how to make it invalid.
type BadField = (&'static str, fn(&mut Settings));

#[test]
fn bad_terms_name_their_field() {
    let cases: [BadField; 5] = [
        ("integral.gain[2]", |s| s.integral.gain[2] = 1000.0),
        ("integral.band[4]", |s| s.integral.band[4] = -1.0),
        ("integral.limit[0]", |s| s.integral.limit[0] = f64::NAN),
        ("slip.friction_scale", |s| s.slip.friction_scale = 0.0),
        ("velocity_filter", |s| s.velocity_filter = -1.0),
    ];
    for (field, set) in cases {
        let mut s = real();
        set(&mut s);
        let e = s.validate().unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    }
}

#[test]
fn the_integral_carries_over_stance_changes_unless_told_otherwise() {
    let mut low = rest_state();
    low.q[2] -= 0.01;
    for reset in [false, true] {
        let mut s = real();
        s.integral.reset_on_contact_change = reset;
        let mut i = BodyIntegral::new(&s, 1e-3);
        for _ in 0..10 {
            i.update(&low, &at_rest(), four_feet());
        }
        let before = i.value()[2];
        i.update(&low, &at_rest(), three_feet());
        if reset {
            assert_eq!(i.value(), &[0.0; 6]);
        } else {
            assert!(i.value()[2] > before, "{:?}", i.value());
        }
    }
}
