//! A force and a torque about a reference point.

use std::ops::{Add, AddAssign};

use glam::DVec3;

/// Force (N) and torque (N·m) about a stated point, world frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wrench {
    /// Force, N.
    pub force: DVec3,
    /// Torque about the reference point, N·m.
    pub torque: DVec3,
}

impl Wrench {
    /// The wrench of `force` applied at `point`, about `reference`.
    pub fn at(force: DVec3, point: DVec3, reference: DVec3) -> Self {
        Self {
            force,
            torque: (point - reference).cross(force),
        }
    }

    /// Whether every component is finite.
    pub fn is_finite(&self) -> bool {
        self.force.is_finite() && self.torque.is_finite()
    }
}

impl Add for Wrench {
    type Output = Wrench;
    fn add(self, o: Wrench) -> Wrench {
        Wrench {
            force: self.force + o.force,
            torque: self.torque + o.torque,
        }
    }
}

impl AddAssign for Wrench {
    fn add_assign(&mut self, o: Wrench) {
        self.force += o.force;
        self.torque += o.torque;
    }
}
