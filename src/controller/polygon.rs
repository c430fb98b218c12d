//! The support polygon of the stance feet, shrunk by the stability margin, and the centre of
//! pressure (docs/method.md section 4; the paper's eq. 23-27).

use nalgebra::Vector2;

use crate::dynamics::FootPositions;
use crate::{ContactSet, Leg, N_LEGS};

/// Most edges a support polygon can have (four feet).
pub const MAX_EDGES: usize = N_LEGS;

/// The half-plane `normal . p + offset <= 0` (`normal` a unit vector pointing out).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct HalfPlane {
    /// Outward unit normal, in the ground plane (world x, y).
    pub normal: Vector2<f64>,
    /// Offset (m): minus the distance of the boundary line from the world origin along
    /// `normal`.
    pub offset: f64,
}

impl HalfPlane {
    /// Signed distance of `p` outside this half-plane (negative inside).
    pub fn distance(&self, p: &Vector2<f64>) -> f64 {
        self.normal.dot(p) + self.offset
    }
}

/// The support polygon of the stance feet (the convex hull of their ground projections,
/// counter-clockwise) and its edges shrunk inwards by the margin.
///
/// With three or four feet the constraint region is the polygon shrunk by the margin; with two
/// the segment between the feet, shortened by the margin at both ends (the COP of two point feet
/// is always on that segment); with one foot or none there is no COP constraint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SupportPolygon {
    vertices: [Vector2<f64>; N_LEGS],
    n_vertices: usize,
    edges: [HalfPlane; MAX_EDGES],
    n_edges: usize,
    margin: f64,
}

impl Default for SupportPolygon {
    fn default() -> Self {
        SupportPolygon {
            vertices: [Vector2::zeros(); N_LEGS],
            n_vertices: 0,
            edges: [HalfPlane::default(); MAX_EDGES],
            n_edges: 0,
            margin: 0.0,
        }
    }
}

/// The number of COP rows the QP has for `contacts` (fixed per contact set, so the sparsity
/// pattern is): one per polygon edge with three or four feet, two with two feet, none else.
pub const fn cop_rows(contacts: ContactSet) -> usize {
    match contacts.n_stance() {
        0 | 1 => 0,
        2 => 2,
        n => n,
    }
}

fn cross(o: &Vector2<f64>, a: &Vector2<f64>, b: &Vector2<f64>) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

impl SupportPolygon {
    /// The polygon of the stance feet of `contacts` at the world foot positions `feet`, shrunk
    /// by `margin`. Always has exactly [`cop_rows`]`(contacts)` edges: a degenerate hull (a
    /// foot inside the triangle of the others, coincident feet) repeats its first edge; a hull
    /// with no edge at all (all feet at one point) gets edges `0 <= 0`.
    pub fn new(contacts: ContactSet, feet: &FootPositions, margin: f64) -> Self {
        let mut poly = SupportPolygon {
            margin,
            ..SupportPolygon::default()
        };
        let mut pts = [Vector2::zeros(); N_LEGS];
        let mut n = 0;
        for leg in contacts.stance_legs() {
            let c = feet.column(leg.index());
            pts[n] = Vector2::new(c[0], c[1]);
            n += 1;
        }
        // Andrew's monotone chain on at most four points, counter-clockwise.
        pts[..n].sort_unstable_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
        let mut hull = [Vector2::zeros(); 2 * N_LEGS];
        let mut k = 0;
        for p in &pts[..n] {
            while k >= 2 && cross(&hull[k - 2], &hull[k - 1], p) <= 0.0 {
                k -= 1;
            }
            hull[k] = *p;
            k += 1;
        }
        let lower = k + 1;
        for p in pts[..n.saturating_sub(1)].iter().rev() {
            while k >= lower && cross(&hull[k - 2], &hull[k - 1], p) <= 0.0 {
                k -= 1;
            }
            hull[k] = *p;
            k += 1;
        }
        let n_hull = if n <= 1 { n } else { k - 1 };
        poly.n_vertices = n_hull;
        poly.vertices[..n_hull].copy_from_slice(&hull[..n_hull]);

        let wanted = cop_rows(contacts);
        poly.n_edges = wanted;
        let mut made = 0;
        if n == 2 {
            let d = pts[1] - pts[0];
            let len = d.norm();
            if len > 1e-12 {
                let u = d / len;
                poly.edges[0] = HalfPlane {
                    normal: u,
                    offset: -u.dot(&pts[1]) + margin,
                };
                poly.edges[1] = HalfPlane {
                    normal: -u,
                    offset: u.dot(&pts[0]) + margin,
                };
                made = 2;
            }
        } else if n >= 3 && n_hull >= 2 {
            for i in 0..n_hull {
                let a = poly.vertices[i];
                let b = poly.vertices[(i + 1) % n_hull];
                let d = b - a;
                let len = d.norm();
                if len <= 1e-12 || made == wanted {
                    continue;
                }
                // Counter-clockwise: the outward normal is the edge direction turned clockwise.
                let normal = Vector2::new(d.y, -d.x) / len;
                poly.edges[made] = HalfPlane {
                    normal,
                    offset: -normal.dot(&a) + margin,
                };
                made += 1;
            }
        }
        if made > 0 {
            for i in made..wanted {
                poly.edges[i] = poly.edges[0];
            }
        }
        poly
    }

    /// The hull vertices, counter-clockwise.
    pub fn vertices(&self) -> &[Vector2<f64>] {
        &self.vertices[..self.n_vertices]
    }

    /// The edges shrunk by the margin (the COP rows of the QP).
    pub fn edges(&self) -> &[HalfPlane] {
        &self.edges[..self.n_edges]
    }

    /// The stability margin (m).
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// How far `p` lies outside the shrunk polygon (negative: inside, by that distance from the
    /// nearest edge line); `-inf` when there are no edges.
    pub fn violation(&self, p: &Vector2<f64>) -> f64 {
        self.edges()
            .iter()
            .map(|e| e.distance(p))
            .fold(f64::NEG_INFINITY, f64::max)
    }
}

/// The centre of pressure sum_i P_i F_z,i / sum_i F_z,i of the stance feet, or `None` when the
/// total normal force is not above `min_total` (N): the ratio of forces at the solver's
/// rounding level means nothing. `forces` columns are per leg (swing legs ignored).
pub fn centre_of_pressure(
    contacts: ContactSet,
    feet: &FootPositions,
    forces: &FootPositions,
    min_total: f64,
) -> Option<Vector2<f64>> {
    let mut sum = 0.0;
    let mut moment = Vector2::zeros();
    for leg in contacts.stance_legs() {
        let j = leg.index();
        let fz = forces[(2, j)];
        sum += fz;
        moment += Vector2::new(feet[(0, j)], feet[(1, j)]) * fz;
    }
    if sum > min_total && sum > 0.0 && sum.is_finite() {
        Some(moment / sum)
    } else {
        None
    }
}

/// The coefficient of foot `leg`'s normal force in the COP row of `edge`:
/// `a_k P^x + b_k P^y + c_k` (eq. 26 multiplied through by sum F_z).
pub fn cop_coefficient(edge: &HalfPlane, feet: &FootPositions, leg: Leg) -> f64 {
    let j = leg.index();
    edge.distance(&Vector2::new(feet[(0, j)], feet[(1, j)]))
}
