//! Actuation delay: the torques reach the joints a whole number of control ticks after the
//! controller computed them (bus latency, the motor drivers' own loop).

use crate::sim::JointTorques;

/// A first-in, first-out line of torques, `ticks` long, allocated once: [`push`](Self::push)
/// hands back the torques of `ticks` calls before. The first push fills the whole line with
/// its torques: a scenario starts with the robot standing under control, its drivers holding
/// the command of the standing pose, not with the joints limp for the length of the delay.
#[derive(Debug, Clone, PartialEq)]
pub struct ActuationDelay {
    line: Vec<JointTorques>,
    /// Whether anything was pushed yet.
    primed: bool,
    /// The slot of the oldest torques, which the next push replaces.
    next: usize,
}

impl ActuationDelay {
    /// A delay of `ticks` control ticks (0: none).
    pub fn new(ticks: usize) -> Self {
        ActuationDelay {
            line: vec![JointTorques::zeros(); ticks],
            primed: false,
            next: 0,
        }
    }

    /// The delay in ticks.
    pub fn ticks(&self) -> usize {
        self.line.len()
    }

    /// Puts `tau` into the line and returns what leaves it: `tau` itself without a delay.
    /// Does not allocate.
    pub fn push(&mut self, tau: &JointTorques) -> JointTorques {
        if self.line.is_empty() {
            return *tau;
        }
        if !self.primed {
            self.line.fill(*tau);
            self.primed = true;
        }
        let out = std::mem::replace(&mut self.line[self.next], *tau);
        self.next = (self.next + 1) % self.line.len();
        out
    }
}

#[cfg(test)]
mod tests {
    use super::ActuationDelay;
    use crate::sim::JointTorques;

    #[test]
    fn torques_come_out_after_the_delay() {
        let mut d = ActuationDelay::new(2);
        let t = |x: f64| JointTorques::from_element(x);
        assert_eq!(d.push(&t(1.0)), t(1.0));
        assert_eq!(d.push(&t(2.0)), t(1.0));
        assert_eq!(d.push(&t(3.0)), t(1.0));
        assert_eq!(d.push(&t(4.0)), t(2.0));
        let mut none = ActuationDelay::new(0);
        assert_eq!(none.push(&t(5.0)), t(5.0));
    }
}
