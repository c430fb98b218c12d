{{ banner }}
//! Rigid-body dynamics of the quadbal robots, generated from their model files: one crate per
//! robot (`quadbal-generated-<robot>`, in `generated/robots/<robot>/`), re-exported here as a
//! module of the robot's name behind a Cargo feature of that name (all on by default), and
//! [`Robot`], which names them at run time and dispatches to their functions. A robot's own
//! crate, so that changing or adding one robot recompiles that robot's code only; this index
//! is small.
//!
//! Flat, allocation-free functions of fixed-size arrays, column-major, in the coordinates of
//! quadbal's docs/method.md, section 2: q = [x, y, z, yaw, pitch, roll, then per leg HAA, HFE,
//! KFE], v = dq/dt.
//! Every Jacobian is in the world frame.
//!
//! | robot | feature | model file | sha256 |
//! |---|---|---|---|
{%- for r in robots %}
//! | [`{{ r.module }}`] | `{{ r.module }}` | `{{ r.model_path }}` | `{{ r.sha256_short }}...` |
{%- endfor %}
#![forbid(unsafe_code)]
#![allow(
    clippy::approx_constant,
    clippy::excessive_precision,
    clippy::unreadable_literal,
    clippy::too_many_lines,
    clippy::similar_names,
    clippy::many_single_char_names,
    clippy::too_many_arguments
)]
{% for r in robots %}
#[cfg(feature = "{{ r.module }}")]
pub use quadbal_generated_{{ r.module }} as {{ r.module }};
{%- endfor %}

pub use quadbal_generated_types::{
    sin_cos, ContactSet, Joint, Leg, RobotFunctions, UnknownLeg, JOINTS_PER_LEG, NQ, NV, N_BASE,
    N_LEGS,
};

/// The robots of this build (their features on), in the order of their names, as tables of
/// their functions: the same type whatever the robots, so that a program that finds and holds
/// robots through it is not recompiled when one is added (a `static`, not a `const`: its value
/// is not copied into the program's code either). [`Robot`] names the same robots.
pub static ROBOTS: &[&RobotFunctions] = &[
{%- for r in robots %}
    #[cfg(feature = "{{ r.module }}")]
    &{{ r.module }}::FUNCTIONS,
{%- endfor %}
];

/// Every robot of the generated tree this index was written for, by name, its feature on or
/// off in this build ([`ROBOTS`] has those that are on): a message about a robot this build
/// lacks can then say whether it is a feature away or needs `make codegen`.
// One name per line, whatever their number and lengths (rustfmt would re-flow them by both).
#[rustfmt::skip]
pub static INDEXED: &[&str] = &[
{%- for r in robots %}
    "{{ r.module }}",
{%- endfor %}
];

/// A robot whose generated code this build contains (its feature is on).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Robot {
{%- for r in robots %}
    /// `{{ r.model_path }}`
    #[cfg(feature = "{{ r.module }}")]
    {{ r.variant }},
{%- endfor %}
}

impl Robot {
    /// Every robot of this build, in the order of their names.
    pub const ALL: &'static [Robot] = &[
{%- for r in robots %}
        #[cfg(feature = "{{ r.module }}")]
        Robot::{{ r.variant }},
{%- endfor %}
    ];

    /// The robot whose model file has this SHA-256 (lowercase hex), if its code is in this build.
    pub fn from_model_sha256(sha256: &str) -> Option<Robot> {
        Robot::ALL
            .iter()
            .copied()
            .find(|r| r.model_sha256() == sha256)
    }

    /// The robot of this name (the model's `name`), if its code is in this build.
    pub fn from_name(name: &str) -> Option<Robot> {
        Robot::ALL.iter().copied().find(|r| r.name() == name)
    }

    /// The robot's functions as a table of function pointers, the same type for every robot.
    pub fn functions(self) -> &'static RobotFunctions {
        match self {
{%- for r in robots %}
            #[cfg(feature = "{{ r.module }}")]
            Robot::{{ r.variant }} => &{{ r.module }}::FUNCTIONS,
{%- endfor %}
        }
    }

    /// The model file the code was generated from, as text (a copy kept beside the code).
    pub fn model_text(self) -> &'static str {
        match self {
{%- for r in robots %}
            #[cfg(feature = "{{ r.module }}")]
            Robot::{{ r.variant }} => {{ r.module }}::MODEL_TEXT,
{%- endfor %}
        }
    }
{%- for m in metadata %}

    /// {{ m.doc }}
    pub fn {{ m.name }}(self) -> {{ m.ty }} {
        match self {
{%- for r in robots %}
            #[cfg(feature = "{{ r.module }}")]
            Robot::{{ r.variant }} => {{ r.module }}::{{ m.constant }},
{%- endfor %}
        }
    }
{%- endfor %}

    // The dispatch functions below are deliberately not `#[inline]`: inlined, each caller in
    // the library and the command line would hold the match over the robots, and adding a
    // robot would recompile all of them; called, a new robot changes this small crate only.
    // It costs one direct call per generated function call, against the 0.1-2 us of the
    // function itself.
{%- for d in dispatch %}

    /// {{ d.doc }}
{%- for line in d.signature %}
    {{ line }}
{%- endfor %}
        match self {
{%- for arm in d.arms %}
            #[cfg(feature = "{{ arm.module }}")]
{%- for line in arm.lines %}
            {{ line }}
{%- endfor %}
{%- endfor %}
        }
    }
{%- endfor %}
}
