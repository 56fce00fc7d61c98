//! # aeolus-colav
//!
//! Classical collision avoidance that obeys the COLREGs, as pure functions of what the own
//! ship knows: its state, the other vessels' positions and velocities (from its radar or
//! from ground truth), and the velocity its guidance wants. Each returns the velocity to
//! steer for; the simulator's pilots track it with a heading and speed loop.
//!
//! - [`vo`]: COLREG-constrained velocity obstacles after Kuwata et al. (2014, IEEE J.
//!   Oceanic Eng. 39(1)): candidate velocities that would bring a vessel inside the safety
//!   radius within the horizon, or pass a give-way target on the wrong side, are ruled out;
//!   the nearest remaining one to the preferred velocity is chosen.
//! - [`sbmpc`]: scenario-based model predictive control after Johansen et al. (2016, IEEE
//!   T. Control Syst. Technol. 24(6)): a fixed set of course offsets and speed factors is
//!   each simulated over the horizon against every target's straight-line prediction, and
//!   the offset of least cost (collision risk, grounding risk on a [`Chart`], COLREG
//!   violation, deviation, change) wins.
//!
//! Angles follow the project's convention (radians counterclockwise from east; a turn to
//! starboard is clockwise, negative).

#![warn(missing_docs)]

pub mod sbmpc;
pub mod vo;

use glam::DVec2;

/// What a planner knows of the land: a nautical chart, asked how far a point is from water
/// too shallow to sail (the chart's safety contour) or from a fixed structure.
pub trait Chart: Sync {
    /// Distance from `p` (east, north, m) to the nearest hazard, m: 0 on or inside one,
    /// `f64::INFINITY` where the chart has none.
    fn clearance(&self, p: DVec2) -> f64;
}

/// A vessel as collision avoidance sees it, world frame, SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Vessel {
    /// Position of its centre (east, north), m.
    pub position: DVec2,
    /// Velocity over ground, m/s.
    pub velocity: DVec2,
    /// Heading, rad counterclockwise from east.
    pub heading: f64,
}

impl Vessel {
    /// As a sample for `aeolus_colreg` at time 0.
    pub fn sample(&self) -> aeolus_colreg::Sample {
        aeolus_colreg::Sample {
            t: 0.0,
            position: self.position,
            velocity: self.velocity,
            heading: self.heading,
        }
    }

    /// The direction it is going: its course over ground, or its heading when nearly
    /// stopped (below 0.2 m/s).
    pub fn course(&self) -> f64 {
        if self.velocity.length() > 0.2 {
            self.velocity.y.atan2(self.velocity.x)
        } else {
            self.heading
        }
    }
}

/// The first time in [0, horizon] at which two points moving apart at relative velocity
/// `v` from relative position `d` come within `radius`; 0 if already inside, None if
/// never within the horizon.
pub fn time_to_enter(d: DVec2, v: DVec2, radius: f64, horizon: f64) -> Option<f64> {
    // |d + v t| = radius: (v·v) t² + 2 (d·v) t + (d·d − r²) = 0.
    let c = d.length_squared() - radius * radius;
    if c <= 0.0 {
        return Some(0.0);
    }
    let a = v.length_squared();
    let b = d.dot(v);
    if a <= 0.0 || b >= 0.0 {
        return None;
    }
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let t = (-b - disc.sqrt()) / a;
    (t <= horizon).then_some(t)
}
