//! # aeolus-sensors
//!
//! What an agent perceives, as section 3.D of the Aeolus Ocean paper defines it: a sonar-like
//! ray fan for static obstacles (eq. 44, 46) and a rotating radar-like beam with a track
//! cache for other vessels (eq. 45, 47), cast against parry shapes — the terrain
//! heightfields and the vessels' colliders — through a borrowed [`SensorScene`] view; and a
//! forward camera whose phenomenological [`Detector`] reports boxes that depend on range,
//! apparent size and the [`Weather`], fused back into the radar's tracks by a ray through
//! each box. It sees no rigid-body engine and no Python.
//!
//! ```
//! use aeolus_sensors::{Obstacle, SensorScene, SonarSpec, sonar_scan};
//! use glam::DVec3;
//! use parry3d::math::Pose;
//! use parry3d::shape::Cuboid;
//!
//! // A wall 60 m east of a vessel heading east.
//! let wall = Cuboid::new(glam::Vec3::new(1.0, 50.0, 20.0));
//! let scene = SensorScene::new(vec![Obstacle::new(&wall, Pose::translation(61.0, 0.0, 0.0))], vec![]);
//! let mut returns = Vec::new();
//! sonar_scan(&SonarSpec::default(), &scene, DVec3::ZERO, 0.0, &mut returns);
//! assert!(returns[0].hit && (returns[0].fraction * 150.0 - 60.0 / 4f64.to_radians().cos()).abs() < 1e-3);
//! # let _ = &returns;
//! ```
//!
//! ## Frames
//!
//! The project's: world x east, y north, z up; angles counterclockwise from +x; body x
//! forward, y to port. Both sensors are stabilised in roll and pitch (as scanning sonars and
//! marine radars are), so they turn with the vessel's heading only; bearings are
//! counterclockwise from the bow (positive to port).

#![warn(missing_docs)]

mod camera;
mod error;
mod radar;
mod scene;
mod sonar;
mod terrain;
mod weather;

pub use camera::{
    CameraPose, CameraSpec, Detection, Detector, PhenomenologicalDetector, VisibleVessel,
    fuse_detections, visible_vessels,
};
pub use error::SensorError;
pub use radar::{RadarMode, RadarSpec, RadarState, Track, radar_step};
pub use scene::{Obstacle, SensorScene, VesselTarget};
pub use sonar::{SonarReturn, SonarSpec, nearest_hit, sonar_scan};
pub use terrain::TerrainCells;
pub use weather::Weather;
