//! The reference generator: for each control tick, the contact set, the desired body pose,
//! velocity and feed-forward acceleration, and the swing-foot targets, in the form the
//! controller's [`Reference`] takes them.
//!
//! A crawl ([`CrawlSpec`]) is planned once, at construction, as a list of phases on the planned
//! foot positions (the initial ones, then each swinging foot's touch-down point):
//!
//! - a *shift* (four feet down): the body's horizontal position moves along a quintic in time
//!   (at rest at both ends) to the point nearest to it that lies `body_margin` inside the
//!   triangle of the three feet that stay down during the next swing, so that the centre of
//!   pressure of a body at rest (the projection of the centre of mass) is inside that triangle
//!   with margin before the foot lifts;
//! - a *swing* (three feet down): the body stays where the shift left it; the foot follows a
//!   quintic from its lift-off to its touch-down point (zero velocity and acceleration at both
//!   ends) plus a vertical bump 64 u^3 (1-u)^3 `step_height` (also with zero velocity and
//!   acceleration at both ends);
//! - a final shift back over the centroid of the four feet.
//!
//! Choice: the body position stands in for the whole robot's centre of mass in the stability
//! margin. The legs carry a fifth of the mass and mostly stay put, so the centre of mass moves
//! by about 0.8 times the body; the margin of the scenario files allows for it.
//!
//! [`sample`](Gait::sample) does not allocate.

use nalgebra::{Vector2, Vector3};

use super::file::{CrawlSpec, GaitSpec};
use crate::controller::{FootTarget, Reference, SupportPolygon};
use crate::dynamics::{FootPositions, VectorQ};
use crate::{ContactSet, Leg, N_LEGS};

/// A plan that cannot be made (the field of the scenario file, and why).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("field `{field}`: {message}")]
pub struct GaitError {
    /// Dotted path of the scenario-file field to change, e.g. `gait.body_margin`.
    pub field: &'static str,
    /// Why the plan cannot be made with it.
    pub message: String,
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum PhaseKind {
    Shift,
    Swing {
        leg: Leg,
        from: Vector3<f64>,
        to: Vector3<f64>,
        height: f64,
    },
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Phase {
    start: f64,
    end: f64,
    contacts: ContactSet,
    body_from: Vector2<f64>,
    body_to: Vector2<f64>,
    kind: PhaseKind,
}

/// What the gait asks for at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaitSample {
    /// The feet that should be on the ground.
    pub contacts: ContactSet,
    /// The controller's reference (body pose, rates and feed-forward; swing-foot targets).
    pub reference: Reference,
    /// The swinging leg and its target, if one swings.
    pub swing: Option<(Leg, FootTarget)>,
}

/// The planned motion of a scenario.
#[derive(Debug, Clone, PartialEq)]
pub struct Gait {
    q0: VectorQ,
    phases: Vec<Phase>,
    /// Planned foot positions at the end of the plan.
    final_feet: FootPositions,
}

/// s(u) = 10u^3 - 15u^4 + 6u^5 and its first two derivatives in u.
fn quintic(u: f64) -> (f64, f64, f64) {
    let u = u.clamp(0.0, 1.0);
    let (u2, u3) = (u * u, u * u * u);
    (
        u3 * (10.0 - 15.0 * u + 6.0 * u2),
        30.0 * u2 * (1.0 - u) * (1.0 - u),
        60.0 * u * (1.0 - u) * (1.0 - 2.0 * u),
    )
}

/// b(u) = 64 u^3 (1-u)^3 (1 at u = 1/2) and its first two derivatives in u.
fn bump(u: f64) -> (f64, f64, f64) {
    let u = u.clamp(0.0, 1.0);
    let w = 1.0 - u;
    (
        64.0 * u.powi(3) * w.powi(3),
        192.0 * u * u * w * w * (w - u),
        384.0 * u * w * ((w - u) * (w - u) - u * w),
    )
}

/// The point nearest to `p` of the stance polygon of `contacts` at `feet`, shrunk by
/// `margin`; `None` when the shrunk polygon is empty.
pub fn nearest_inside(
    contacts: ContactSet,
    feet: &FootPositions,
    margin: f64,
    p: &Vector2<f64>,
) -> Option<Vector2<f64>> {
    let poly = SupportPolygon::new(contacts, feet, margin);
    let edges = poly.edges();
    const TOL: f64 = 1e-12;
    if poly.violation(p) <= TOL {
        return Some(*p);
    }
    let inside = |x: &Vector2<f64>| poly.violation(x) <= 1e-9;
    let mut best: Option<Vector2<f64>> = None;
    let mut consider = |x: Vector2<f64>| {
        if inside(&x) && best.map_or(true, |b| (b - p).norm() > (x - p).norm()) {
            best = Some(x);
        }
    };
    for e in edges {
        consider(p - e.normal * e.distance(p));
    }
    for (i, a) in edges.iter().enumerate() {
        for b in &edges[i + 1..] {
            let det = a.normal.x * b.normal.y - a.normal.y * b.normal.x;
            if det.abs() > 1e-12 {
                // a.n . x = -a.c, b.n . x = -b.c
                let x = Vector2::new(
                    (-a.offset * b.normal.y + b.offset * a.normal.y) / det,
                    (-b.offset * a.normal.x + a.offset * b.normal.x) / det,
                );
                consider(x);
            }
        }
    }
    best
}

impl Gait {
    /// Plans `spec` from the initial configuration `q0`, whose feet are at `feet0`, for a robot
    /// whose body's centre of mass is `com` (m, horizontal, in the level body frame) from the body
    /// frame's origin: a crawl keeps the centre of mass, not the origin, inside the support.
    pub fn new(
        spec: &GaitSpec,
        q0: &VectorQ,
        feet0: &FootPositions,
        com: Vector2<f64>,
    ) -> Result<Self, GaitError> {
        let mut gait = Gait {
            q0: *q0,
            phases: Vec::new(),
            final_feet: *feet0,
        };
        let GaitSpec::Crawl(c) = spec else {
            return Ok(gait);
        };
        gait.plan_crawl(c, com)?;
        Ok(gait)
    }

    fn plan_crawl(&mut self, c: &CrawlSpec, com: Vector2<f64>) -> Result<(), GaitError> {
        let mut feet = self.final_feet;
        let mut body = Vector2::new(self.q0[0], self.q0[1]);
        let mut t = c.start;
        for &leg in &c.sequence {
            let support = ContactSet::ALL.without(leg);
            let target = nearest_inside(support, &feet, c.body_margin, &(body + com))
                .map(|at| at - com)
                .ok_or_else(|| GaitError {
                    field: "gait.body_margin",
                    message: format!(
                        "the support triangle of {support} has no point {} m inside its edges",
                        c.body_margin
                    ),
                })?;
            self.phases.push(Phase {
                start: t,
                end: t + c.shift_duration,
                contacts: ContactSet::ALL,
                body_from: body,
                body_to: target,
                kind: PhaseKind::Shift,
            });
            t += c.shift_duration;
            body = target;
            let from: Vector3<f64> = feet.column(leg.index()).into_owned();
            let to = from + Vector3::new(c.step.x, c.step.y, c.touchdown_offset);
            self.phases.push(Phase {
                start: t,
                end: t + c.swing_duration,
                contacts: support,
                body_from: body,
                body_to: body,
                kind: PhaseKind::Swing {
                    leg,
                    from,
                    to,
                    height: c.step_height,
                },
            });
            t += c.swing_duration;
            feet.set_column(leg.index(), &to);
        }
        if c.final_shift_duration > 0.0 {
            let mut centroid = Vector2::zeros();
            for j in 0..N_LEGS {
                centroid += Vector2::new(feet[(0, j)], feet[(1, j)]);
            }
            centroid /= N_LEGS as f64;
            // The initial body offset from the feet's centroid is kept.
            let mut c0 = Vector2::zeros();
            for j in 0..N_LEGS {
                c0 += Vector2::new(self.final_feet[(0, j)], self.final_feet[(1, j)]);
            }
            c0 /= N_LEGS as f64;
            let target = centroid + (Vector2::new(self.q0[0], self.q0[1]) - c0);
            self.phases.push(Phase {
                start: t,
                end: t + c.final_shift_duration,
                contacts: ContactSet::ALL,
                body_from: body,
                body_to: target,
                kind: PhaseKind::Shift,
            });
        }
        self.final_feet = feet;
        Ok(())
    }

    /// The planned foot positions after the last swing.
    pub fn final_feet(&self) -> &FootPositions {
        &self.final_feet
    }

    /// The times at which the contact set changes (lift-offs and touch-downs).
    pub fn contact_changes(&self) -> impl Iterator<Item = f64> + '_ {
        self.phases.iter().filter_map(|p| match p.kind {
            PhaseKind::Swing { .. } => Some(p.start),
            PhaseKind::Shift => None,
        })
    }

    /// The planned touch-down point of `leg`'s last swing that ended at or before `t`, with
    /// the time it ended.
    pub fn last_touchdown(&self, leg: Leg, t: f64) -> Option<(Vector3<f64>, f64)> {
        self.phases
            .iter()
            .rev()
            .filter(|p| p.end <= t)
            .find_map(|p| match p.kind {
                PhaseKind::Swing { leg: l, to, .. } if l == leg => Some((to, p.end)),
                _ => None,
            })
    }

    /// Whether any leg swings in the plan.
    pub fn has_swing(&self) -> bool {
        self.phases
            .iter()
            .any(|p| matches!(p.kind, PhaseKind::Swing { .. }))
    }

    /// The reference at time `t`.
    pub fn sample(&self, t: f64) -> GaitSample {
        let mut reference = Reference::at_rest(self.q0);
        // The phase containing t (half-open [start, end)), or the last one that ended before t.
        let mut current: Option<&Phase> = None;
        for p in &self.phases {
            if p.start <= t {
                current = Some(p);
            } else {
                break;
            }
        }
        let Some(phase) = current else {
            if let Some(first) = self.phases.first() {
                reference.q[0] = first.body_from.x;
                reference.q[1] = first.body_from.y;
            }
            return GaitSample {
                contacts: ContactSet::ALL,
                reference,
                swing: None,
            };
        };
        let length = phase.end - phase.start;
        if t >= phase.end {
            reference.q[0] = phase.body_to.x;
            reference.q[1] = phase.body_to.y;
            return GaitSample {
                contacts: ContactSet::ALL,
                reference,
                swing: None,
            };
        }
        let u = (t - phase.start) / length;
        let (s, ds, dds) = quintic(u);
        let d = phase.body_to - phase.body_from;
        let body = phase.body_from + d * s;
        let vel = d * (ds / length);
        let acc = d * (dds / (length * length));
        reference.q[0] = body.x;
        reference.q[1] = body.y;
        reference.v[0] = vel.x;
        reference.v[1] = vel.y;
        reference.feedforward[0] = acc.x;
        reference.feedforward[1] = acc.y;
        let mut swing = None;
        if let PhaseKind::Swing {
            leg,
            from,
            to,
            height,
        } = phase.kind
        {
            let (b, db, ddb) = bump(u);
            let line = to - from;
            let mut target = FootTarget {
                position: from + line * s,
                velocity: line * (ds / length),
                acceleration: line * (dds / (length * length)),
            };
            target.position.z += height * b;
            target.velocity.z += height * db / length;
            target.acceleration.z += height * ddb / (length * length);
            reference.swing_feet[leg.index()] = Some(target);
            swing = Some((leg, target));
        }
        GaitSample {
            contacts: phase.contacts,
            reference,
            swing,
        }
    }
}
