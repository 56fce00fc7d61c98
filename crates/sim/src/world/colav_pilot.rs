//! [`ControllerSpec::VelocityObstacle`](super::ControllerSpec::VelocityObstacle) and
//! [`ControllerSpec::Sbmpc`](super::ControllerSpec::Sbmpc): the classical collision
//! avoidance of `aeolus-colav` steering a vessel along its waypoints. The guidance asks
//! for the course to the next waypoint at the cruise speed; every decision period the
//! planner, shown the other vessels as the vessel's radar tracks them (or as they are),
//! picks the velocity to steer for; the helm tracks it at every step. SB-MPC also keeps
//! off the land on the world's chart (its `land_distance`; velocity obstacles do not).

use aeolus_colav::Vessel;
use aeolus_colav::sbmpc::{self, Behaviour, SbmpcParams};
use aeolus_colav::vo::{self, VoParams};
use aeolus_hull::Action;
use aeolus_sensors::{RadarSpec, RadarState, Track, radar_step};
use glam::DVec2;
use serde::{Deserialize, Serialize};

use super::controller::{Controller, ControllerInput, Helm, Perception, Route, bearing};

/// Where a planner learns of the other vessels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Sensing {
    /// The vessel's own radar (the default sector radar, 500 m): what an agent sees, with
    /// its delays and misses. A track's position is taken at the measured distance, which
    /// is to the hull, not the centre.
    #[default]
    Radar,
    /// Every other vessel's true position and velocity.
    Truth,
}

/// Which planner steers.
#[derive(Clone, Debug)]
pub enum Planner {
    /// Kuwata et al.'s COLREG-constrained velocity obstacles.
    VelocityObstacle(VoParams),
    /// Johansen et al.'s scenario-based MPC.
    Sbmpc(SbmpcParams),
}

/// Seconds between planner decisions (the helm steers every step).
pub const DECISION_PERIOD_S: f64 = 0.5;

/// A vessel steered by a collision-avoidance planner.
#[derive(Debug)]
pub struct ColavPilot {
    planner: Planner,
    sensing: Sensing,
    route: Route,
    speed: f64,
    helm: Helm,
    radar_spec: RadarSpec,
    radar: RadarState,
    since_decision: f64,
    /// The velocity steered for, world frame, m/s (None: not yet decided, or done).
    target_velocity: Option<DVec2>,
    last_behaviour: Behaviour,
}

impl ColavPilot {
    /// A pilot of `planner` along `waypoints` (switching within `radius` m) at `speed`
    /// (m/s), sensing by `sensing`.
    pub fn new(
        planner: Planner,
        sensing: Sensing,
        waypoints: Vec<[f64; 2]>,
        radius: f64,
        speed: f64,
    ) -> Self {
        Self {
            planner,
            sensing,
            route: Route::new(waypoints, radius),
            speed,
            helm: Helm::default(),
            radar_spec: RadarSpec::default(),
            radar: RadarState::default(),
            since_decision: f64::INFINITY,
            target_velocity: None,
            last_behaviour: Behaviour::default(),
        }
    }

    /// The other vessels as this pilot knows them.
    fn others(&self, p: &Perception<'_>, own: &Vessel) -> Vec<Vessel> {
        match self.sensing {
            Sensing::Truth => p
                .scene
                .vessels
                .iter()
                .enumerate()
                .filter(|&(j, _)| j != p.ego)
                .map(|(_, v)| Vessel {
                    position: v.position.truncate(),
                    velocity: v.velocity.truncate(),
                    heading: v.heading,
                })
                .collect(),
            Sensing::Radar => tracked_vessels(own, &self.radar.tracks),
        }
    }
}

/// The vessels `tracks` report, as collision avoidance sees them from `own`: each at its
/// measured distance along its bearing (to the hull, not the centre), with its velocity
/// over ground, and its course as its heading (the bearing when it is nearly stopped).
pub fn tracked_vessels(own: &Vessel, tracks: &[Track]) -> Vec<Vessel> {
    tracks
        .iter()
        .map(|t| {
            let velocity = t.velocity.truncate();
            let direction = DVec2::from_angle(own.heading + t.bearing);
            Vessel {
                position: own.position + direction * t.distance,
                velocity,
                heading: if velocity.length() > 0.2 {
                    velocity.y.atan2(velocity.x)
                } else {
                    own.heading + t.bearing
                },
            }
        })
        .collect()
}

impl Controller for ColavPilot {
    fn act(&mut self, input: &ControllerInput) -> Action {
        match self.target_velocity {
            Some(v) if v.length() > 1e-6 => self.helm.steer(input, v.y.atan2(v.x), v.length()),
            Some(_) => self.helm.steer(input, input.heading, 0.0),
            None => match self.route.next_from(input.position) {
                Some(wp) => self
                    .helm
                    .steer(input, bearing(input.position, wp), self.speed),
                None => Action::default(),
            },
        }
    }

    fn waypoints_reached(&self) -> usize {
        self.route.reached()
    }

    fn perceives(&self) -> bool {
        true
    }

    fn perceive(&mut self, p: &Perception<'_>) {
        if self.sensing == Sensing::Radar {
            radar_step(&self.radar_spec, &mut self.radar, p.scene, p.ego, p.dt);
        }
        self.since_decision += p.dt;
        if self.since_decision < DECISION_PERIOD_S - 1e-9 {
            return;
        }
        self.since_decision = 0.0;
        let me = &p.scene.vessels[p.ego];
        let own = Vessel {
            position: p.position,
            velocity: me.velocity.truncate(),
            heading: me.heading,
        };
        let Some(wp) = self.route.next_from(own.position.to_array()) else {
            self.target_velocity = Some(DVec2::ZERO);
            return;
        };
        let course = bearing(own.position.to_array(), wp);
        let preferred = DVec2::from_angle(course) * self.speed;
        let others = self.others(p, &own);
        let chosen = match &self.planner {
            Planner::VelocityObstacle(params) => {
                let last = self.target_velocity.unwrap_or(preferred);
                vo::choose(&own, &others, preferred, last, params)
            }
            Planner::Sbmpc(params) => {
                let chart = p
                    .chart
                    .near(own.position, sbmpc::land_reach(self.speed, params));
                let b = sbmpc::choose(
                    &own,
                    &others,
                    Some(&chart),
                    course,
                    self.speed,
                    self.last_behaviour,
                    params,
                );
                self.last_behaviour = b;
                b.velocity(course, self.speed)
            }
        };
        self.target_velocity = Some(chosen);
    }
}
