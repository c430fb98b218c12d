//! The functions every robot's generated crate exports, in one list: `render` writes each
//! robot's table of them (`FUNCTIONS`) and `index` the shared `RobotFunctions` type and the
//! dispatch over the robots, from the same entries.

/// The generated functions every robot has, in the order of `RobotFunctions`' fields: (what it
/// computes, its name, its parameters, the arguments passed on). The `chidot` matrices are not
/// among them: only `derive --with-chidot` derives them, and nothing calls them.
pub(crate) const DISPATCH: [(&str, &str, &[&str], &str); 12] = [
    (
        "M(q) (NV x NV, column-major).",
        "mass_matrix",
        &["q: &[f64; NQ]", "m: &mut [f64; NV * NV]"],
        "q, m",
    ),
    (
        "h(q, v) = C(q, v) v + G(q).",
        "nonlinear_effects",
        &["q: &[f64; NQ]", "v: &[f64; NV]", "h: &mut [f64; NV]"],
        "q, v, h",
    ),
    (
        "G(q).",
        "gravity",
        &["q: &[f64; NQ]", "g: &mut [f64; NV]"],
        "q, g",
    ),
    (
        "The world positions of the four foot points (3 x N_LEGS).",
        "foot_positions",
        &["q: &[f64; NQ]", "p: &mut [f64; 3 * N_LEGS]"],
        "q, p",
    ),
    (
        "The world-frame foot Jacobians (3 N_LEGS x NV).",
        "foot_jacobians",
        &["q: &[f64; NQ]", "j: &mut [f64; 3 * N_LEGS * NV]"],
        "q, j",
    ),
    (
        "Jdot(q, v) v of the four feet, in the world frame.",
        "foot_jdot_v",
        &[
            "q: &[f64; NQ]",
            "v: &[f64; NV]",
            "a: &mut [f64; 3 * N_LEGS]",
        ],
        "q, v, a",
    ),
    (
        "det J_L of each leg's 3 x 3 Jacobian.",
        "leg_jacobian_determinants",
        &["q: &[f64; NQ]", "det: &mut [f64; N_LEGS]"],
        "q, det",
    ),
    (
        "M, h, foot positions, foot Jacobians and det J_L in one call.",
        "all_terms",
        &[
            "q: &[f64; NQ]",
            "v: &[f64; NV]",
            "m: &mut [f64; NV * NV]",
            "h: &mut [f64; NV]",
            "p: &mut [f64; 3 * N_LEGS]",
            "j: &mut [f64; 3 * N_LEGS * NV]",
            "det: &mut [f64; N_LEGS]",
        ],
        "q, v, m, h, p, j, det",
    ),
    (
        "chi(q) of the contact set (NV x n_ind, the rest zeroed).",
        "chi",
        &[
            "set: ContactSet",
            "q: &[f64; NQ]",
            "chi: &mut [f64; NV * NV]",
        ],
        "set, q, chi",
    ),
    (
        "chidot(q, chi v_ind) v_ind of the contact set.",
        "chidot_v",
        &[
            "set: ContactSet",
            "q: &[f64; NQ]",
            "v_ind: &[f64; NV]",
            "chidot_v: &mut [f64; NV]",
        ],
        "set, q, v_ind, chidot_v",
    ),
    (
        "chi and chidot v_ind of the contact set in one call.",
        "contact_terms",
        &[
            "set: ContactSet",
            "q: &[f64; NQ]",
            "v_ind: &[f64; NV]",
            "chi: &mut [f64; NV * NV]",
            "chidot_v: &mut [f64; NV]",
        ],
        "set, q, v_ind, chi, chidot_v",
    ),
    (
        "What a control tick needs, in one call: all_terms, and the contact set's chi and chidot v_ind with v_ind taken from v.",
        "tick_terms",
        &[
            "set: ContactSet",
            "q: &[f64; NQ]",
            "v: &[f64; NV]",
            "m: &mut [f64; NV * NV]",
            "h: &mut [f64; NV]",
            "p: &mut [f64; 3 * N_LEGS]",
            "j: &mut [f64; 3 * N_LEGS * NV]",
            "det: &mut [f64; N_LEGS]",
            "chi: &mut [f64; NV * NV]",
            "chidot_v: &mut [f64; NV]",
        ],
        "set, q, v, m, h, p, j, det, chi, chidot_v",
    ),
];

/// Where a robot's crate has the function `name`: at its root (re-exported from `dynamics` or
/// `kinematics`) or, for the per-contact-set dispatch, in `contact`.
pub(crate) fn function_path(name: &str) -> &str {
    match name {
        "chi" => "contact::chi",
        "chidot_v" => "contact::chidot_v",
        "chidot" => "contact::chidot",
        "contact_terms" => "contact::contact_terms",
        "tick_terms" => "contact::tick_terms",
        other => other,
    }
}
