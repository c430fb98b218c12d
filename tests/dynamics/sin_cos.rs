//! The generated code's sine and cosine (`quadbal_generated::sin_cos`, one argument reduction
//! for both, plain IEEE-754 arithmetic so that every CPU gets the same bits) against the
//! standard library's `f64::sin` and `f64::cos`.
//!
//! Tolerance: 1 ulp apart. Both are within 1 ulp of the exact value (fdlibm's kernels and
//! reduction: under 1 ulp; the C library's: correctly rounded in practice), so two doubles that
//! differ by more than one step would mean a wrong constant, a wrong quadrant or a lost tail;
//! such an error is thousands of ulps or a sign.

use quadbal_generated::sin_cos;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Steps between two doubles of the same sign on the float grid (`u64::MAX` across signs).
fn ulps_apart(a: f64, b: f64) -> u64 {
    if a == b {
        return 0;
    }
    if a.is_sign_negative() != b.is_sign_negative() {
        return u64::MAX;
    }
    a.to_bits().abs_diff(b.to_bits())
}

fn check(x: f64) {
    let (s, c) = sin_cos(x);
    assert!(
        ulps_apart(s, x.sin()) <= 1,
        "sin({x:e}) = {s:e}, std {:e}",
        x.sin()
    );
    assert!(
        ulps_apart(c, x.cos()) <= 1,
        "cos({x:e}) = {c:e}, std {:e}",
        x.cos()
    );
}

#[test]
fn within_one_ulp_of_the_standard_library() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    // Joint angles and Euler angles, their multiples, the reduction's whole range and beyond.
    for half_width in [0.8, 4.0, 40.0, 4.0e3, 1.0e5, 1.0e7] {
        for _ in 0..400_000 {
            check(rng.gen_range(-half_width..half_width));
        }
    }
    for _ in 0..100_000 {
        check(rng.gen_range(-30.0f64..0.0).exp2());
    }
}

#[test]
fn near_the_multiples_of_pi_over_two_where_the_reduction_cancels() {
    for k in 1..=60_000i32 {
        let x = f64::from(k) * std::f64::consts::FRAC_PI_2;
        for x in [x, -x, x.next_up(), x.next_down()] {
            check(x);
        }
    }
}

#[test]
fn special_values() {
    assert_eq!(sin_cos(0.0), (0.0, 1.0));
    let (s, c) = sin_cos(-0.0);
    assert!(
        s == 0.0 && s.is_sign_negative() && c == 1.0,
        "sin(-0) must be -0"
    );
    for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let (s, c) = sin_cos(x);
        assert!(s.is_nan() && c.is_nan(), "{x}");
    }
    for x in [
        1e-300,
        1e-20,
        1.0e5,
        -1.0e5,
        1e300,
        f64::MAX,
        f64::MIN_POSITIVE,
    ] {
        check(x);
    }
}
