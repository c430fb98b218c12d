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
