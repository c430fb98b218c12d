{{ banner }}
//! What the generated code of every quadbal robot shares: the sizes, and the fixed-order names
//! of the robot's parts and the contact configurations. One crate under every robot's crate
//! (and re-exported by `quadbal-generated`), so that one `ContactSet` passes to any robot's
//! code; it depends on no model file, so changing a robot leaves it, and the other robots'
//! crates above it, as they are.
#![forbid(unsafe_code)]

use core::fmt;
use core::str::FromStr;
{%- for (name, value, doc) in dims %}

/// {{ doc }}
pub const {{ name }}: usize = {{ value }};
{%- endfor %}

/// A leg, in the fixed order of the coordinates: `q[6 + 3 * leg.index() + joint.index()]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Leg {
{%- for leg in legs %}
    /// {{ leg.doc }}
    {{ leg.name }} = {{ leg.index }},
{%- endfor %}
}

impl Leg {
    /// All legs, in coordinate order.
    pub const ALL: [Leg; N_LEGS] = [{{ leg_list }}];

    /// Position of the leg in [`Leg::ALL`].
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The leg's short name, as used in model files and on the command line.
    pub const fn name(self) -> &'static str {
        match self {
{%- for leg in legs %}
            Leg::{{ leg.name }} => "{{ leg.name }}",
{%- endfor %}
        }
    }

    /// Index of this leg's first joint in q and v.
    pub const fn first_coordinate(self) -> usize {
        N_BASE + JOINTS_PER_LEG * self.index()
    }
}

impl fmt::Display for Leg {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A string that names no leg.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct UnknownLeg(pub String);

impl fmt::Display for UnknownLeg {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "unknown leg `{}` (expected one of {{ leg_names }})",
            self.0
        )
    }
}

impl std::error::Error for UnknownLeg {}

impl FromStr for Leg {
    type Err = UnknownLeg;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Leg::ALL
            .into_iter()
            .find(|leg| leg.name().eq_ignore_ascii_case(s.trim()))
            .ok_or_else(|| UnknownLeg(s.to_owned()))
    }
}

/// A joint of a leg, from the body outwards.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Joint {
{%- for joint in joints %}
    /// {{ joint.doc }}
    {{ joint.name }} = {{ joint.index }},
{%- endfor %}
}

impl Joint {
    /// All joints of a leg, from the body outwards.
    pub const ALL: [Joint; JOINTS_PER_LEG] = [{{ joint_list }}];

    /// Position of the joint within its leg.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// The joint's short name.
    pub const fn name(self) -> &'static str {
        match self {
{%- for joint in joints %}
            Joint::{{ joint.name }} => "{{ joint.name }}",
{%- endfor %}
        }
    }
}

impl fmt::Display for Joint {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Which legs are in stance (their feet held on the ground). Bit `i` stands for `Leg::ALL[i]`.
///
/// The independent coordinates of a contact set are the 6 body coordinates followed by the
/// joints of the swing legs, in leg order: `n_ind = 6 + 3 * n_swing`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Default)]
pub struct ContactSet(u8);

impl ContactSet {
    /// All feet on the ground.
    pub const ALL: ContactSet = ContactSet((1 << N_LEGS) - 1);
    /// No foot on the ground (flight).
    pub const NONE: ContactSet = ContactSet(0);

    /// The set with these bits, or `None` if a bit names no leg.
    pub const fn from_bits(bits: u8) -> Option<Self> {
        if bits < (1 << N_LEGS) {
            Some(ContactSet(bits))
        } else {
            None
        }
    }

    /// Bit `i` is set when `Leg::ALL[i]` is in stance.
    pub const fn bits(self) -> u8 {
        self.0
    }

    /// The set of the given stance legs.
    pub fn from_legs(legs: &[Leg]) -> Self {
        ContactSet(legs.iter().fold(0, |bits, leg| bits | (1 << leg.index())))
    }

    /// All 16 contact sets, from flight to full stance.
    pub fn all() -> impl Iterator<Item = ContactSet> {
        (0..(1u8 << N_LEGS)).map(ContactSet)
    }

    /// Whether `leg` is in stance.
    pub const fn contains(self, leg: Leg) -> bool {
        self.0 & (1 << leg.index()) != 0
    }

    /// This set with `leg` in stance.
    pub const fn with(self, leg: Leg) -> Self {
        ContactSet(self.0 | (1 << leg.index()))
    }

    /// This set with `leg` swinging.
    pub const fn without(self, leg: Leg) -> Self {
        ContactSet(self.0 & !(1 << leg.index()))
    }

    /// Number of stance legs.
    pub const fn n_stance(self) -> usize {
        self.0.count_ones() as usize
    }

    /// Number of swing legs.
    pub const fn n_swing(self) -> usize {
        N_LEGS - self.n_stance()
    }

    /// Number of independent coordinates: the body and the swing-leg joints.
    pub const fn n_ind(self) -> usize {
        N_BASE + JOINTS_PER_LEG * self.n_swing()
    }

    /// The stance legs, in leg order.
    pub fn stance_legs(self) -> impl Iterator<Item = Leg> {
        Leg::ALL.into_iter().filter(move |&leg| self.contains(leg))
    }

    /// The swing legs, in leg order.
    pub fn swing_legs(self) -> impl Iterator<Item = Leg> {
        Leg::ALL.into_iter().filter(move |&leg| !self.contains(leg))
    }

    /// Column of chi (and index of v_ind) where `leg`'s first joint is, if `leg` swings.
    pub fn independent_index(self, leg: Leg) -> Option<usize> {
        if self.contains(leg) {
            return None;
        }
        let before = self.swing_legs().take_while(|&l| l != leg).count();
        Some(N_BASE + JOINTS_PER_LEG * before)
    }
}

impl fmt::Display for ContactSet {
    /// Stance legs separated by commas (`LF,RF,LH,RH`), or `none`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0 == 0 {
            return f.write_str("none");
        }
        for (i, leg) in self.stance_legs().enumerate() {
            if i > 0 {
                f.write_str(",")?;
            }
            f.write_str(leg.name())?;
        }
        Ok(())
    }
}

impl FromStr for ContactSet {
    type Err = UnknownLeg;

    /// Parses `LF,RF,LH,RH` (any order, any case) or `none`.
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        if s.trim().eq_ignore_ascii_case("none") {
            return Ok(ContactSet::NONE);
        }
        let mut set = ContactSet::NONE;
        for name in s.split(',') {
            set = set.with(name.parse()?);
        }
        Ok(set)
    }
}

/// One robot's generated functions as a table of plain function pointers, with the model they
/// were generated from: every robot's crate has one (`FUNCTIONS`); `quadbal-generated` lists
/// those of a build (`ROBOTS`). The same type for every robot, in this crate that no robot
/// changes: a program that finds and holds robots through it (the library's
/// `GeneratedDynamics`) keeps its types, and so its compiled code, when a robot is added, which
/// holding a `Robot` (an enum that gains a variant) would not.
#[derive(Debug, Clone, Copy)]
// The fields' types are the generated functions' signatures, spelled out where they are read.
#[allow(clippy::type_complexity)]
pub struct RobotFunctions {
    /// The model's name.
    pub name: &'static str,
    /// The model file the code was generated from, relative to the repository.
    pub model_path: &'static str,
    /// SHA-256 of that file's bytes (lowercase hex).
    pub model_sha256: &'static str,
    /// The model file itself (a copy kept beside the code).
    pub model_text: &'static str,
{%- for (doc, field) in functions %}
    /// {{ doc }}
{%- for line in field %}
    {{ line }}
{%- endfor %}
{%- endfor %}
}

/// sin x and cos x, as the generated code takes every joint's: both from one argument
/// reduction, so a pair costs about half of `f64::sin` and `f64::cos` (15 pairs a tick), and by
/// plain IEEE-754 arithmetic alone, so the same bits on every CPU (the C library's `sin` picks
/// its code by the CPU's features). FreeBSD's msun (fdlibm) algorithm, as musl's
/// `__rem_pio2`, `__sin` and `__cos`: for |x| < 1e5 the Cody-Waite reduction by pi/2 in up to
/// three steps and the minimax polynomials on [-pi/4, pi/4], each result within 1 ulp of the
/// exact value; beyond (and NaN, infinities) `f64::sin` and `f64::cos`. Not inlined: a generated
/// function is larger than the instruction cache already, and 15 copies would make it more so.
#[inline(never)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let ax = x.abs();
    if ax < 1.4901161193847656e-8 {
        // |x| < 2^-26: sin x is x to the last bit (and keeps -0)
        return (x, kernel_cos(x, 0.0));
    }
    if ax < core::f64::consts::FRAC_PI_4 {
        return (kernel_sin(x, 0.0, false), kernel_cos(x, 0.0));
    }
    if ax.is_nan() || ax >= 1.0e5 {
        return (x.sin(), x.cos());
    }
    let (n, y0, y1) = rem_pio2(x);
    let (s, c) = (kernel_sin(y0, y1, true), kernel_cos(y0, y1));
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// x = n pi/2 + (y0 + y1) for 2^-26 <= |x| < 1e5 (musl's `__rem_pio2`, its medium case).
#[inline]
fn rem_pio2(x: f64) -> (i32, f64, f64) {
    const TO_INT: f64 = 6755399441055744.0; // 1.5 / f64::EPSILON: rounds to an integer
    const INV_PIO2: f64 = core::f64::consts::FRAC_2_PI;
    const PIO2_1: f64 = 1.5707963267341256; // the first 33 bits of pi/2
    const PIO2_1T: f64 = 6.077100506506192e-11; // pi/2 - PIO2_1
    const PIO2_2: f64 = 6.077100506303966e-11; // the next 33 bits
    const PIO2_2T: f64 = 2.0222662487959506e-21;
    const PIO2_3: f64 = 2.0222662487111665e-21; // the next 33 bits
    const PIO2_3T: f64 = 8.4784276603689e-32;
    let exponent = |v: f64| ((v.to_bits() >> 52) & 0x7ff) as i32;
    let f = (x * INV_PIO2 + TO_INT) - TO_INT;
    let n = f as i32;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        // cancellation: a second step with 33 more bits of pi/2
        let t = r;
        w = f * PIO2_2;
        r = t - w;
        w = f * PIO2_2T - ((t - r) - w);
        y0 = r - w;
        if ex - exponent(y0) > 49 {
            let t = r;
            w = f * PIO2_3;
            r = t - w;
            w = f * PIO2_3T - ((t - r) - w);
            y0 = r - w;
        }
    }
    (n, y0, (r - y0) - w)
}

/// sin(x + y) for |x + y| <= pi/4, y the tail of x (musl's `__sin`).
#[inline]
fn kernel_sin(x: f64, y: f64, has_tail: bool) -> f64 {
    const S1: f64 = -0.16666666666666632;
    const S2: f64 = 0.00833333333332249;
    const S3: f64 = -0.0001984126982985795;
    const S4: f64 = 2.7557313707070068e-6;
    const S5: f64 = -2.5050760253406863e-8;
    const S6: f64 = 1.58969099521155e-10;
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    if has_tail {
        x - ((z * (0.5 * y - v * r) - y) - v * S1)
    } else {
        x + v * (S1 + z * r)
    }
}

/// cos(x + y) for |x + y| <= pi/4, y the tail of x (musl's `__cos`).
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = 0.0416666666666666;
    const C2: f64 = -0.001388888888887411;
    const C3: f64 = 2.480158728947673e-5;
    const C4: f64 = -2.7557314351390663e-7;
    const C5: f64 = 2.087572321298175e-9;
    const C6: f64 = -1.1359647557788195e-11;
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}
