//! The points of a map (robot, controller, case, push start, direction) in their one fixed
//! order, and what was found at each.

use crate::scenario::ControllerKind;

use super::record::ConfigRecord;

/// One point of a map: where it is, not what was found there.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    /// The robot's name.
    pub robot: String,
    /// The controller.
    pub controller: ControllerKind,
    /// The case's name.
    pub case: String,
    /// When the push starts (s).
    pub push_start: f64,
    /// Push direction in the horizontal plane, counter-clockwise from +x (degrees).
    pub direction_deg: f64,
}

impl ConfigRecord {
    /// Every point of the map, in its one fixed order: robot, controller, case, push start,
    /// direction (the CSV's row order, and what the shards share out).
    pub fn points(&self) -> Vec<Point> {
        let mut points = Vec::new();
        for robot in &self.robots {
            for &controller in &self.controllers {
                for case in &self.cases {
                    for &push_start in &case.push_starts {
                        for k in 0..self.directions {
                            points.push(Point {
                                robot: robot.clone(),
                                controller,
                                case: case.name.clone(),
                                push_start,
                                direction_deg: 360.0 * k as f64 / self.directions as f64,
                            });
                        }
                    }
                }
            }
        }
        points
    }
}

/// The result at one [`Point`]: a row of the CSV.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepPoint {
    /// Where.
    pub point: Point,
    /// The robot's weight m g (N): a push of `w` weights is `w * weight_n` newtons.
    pub weight_n: f64,
    /// Largest push recovered from (weights): the lower end of the final bracket.
    pub max_push: f64,
    /// Smallest push found not recovered (weights), or `None` if even the bracket's upper end
    /// ([`SweepConfig::max_push`](super::SweepConfig::max_push)) was.
    pub failed_at: Option<f64>,
    /// Simulations run for this point.
    pub runs: usize,
}

impl SweepPoint {
    /// [`max_push`](Self::max_push) in newtons.
    pub fn max_push_n(&self) -> f64 {
        self.max_push * self.weight_n
    }
}
