//! The paper's deterministic curriculum of synthetic detection images (its Fig. 5): which
//! vessel is seen from where, on which sea, in which light — one [`Shot`] per image, in
//! the paper's order, and each image's split.
//!
//! The stages, from the innermost (varied fastest) out, as the paper lists them: the
//! azimuth of the view about the vessel (every 45°), its inclination (5° and 25°), the
//! distance (5, 20 and 50 hull lengths), the sea state (Beaufort 1, 3, 6.5 and 9) and the
//! time of day (dawn, midday, evening); "each variation step is repeated by the number of
//! combinations of the stage below it". Two stages are added here: the vessel (every
//! model of the built-in library, innermost, as the paper's Fig. 5 spawns several models)
//! and, after the three times of day, four conditions of the issue: fog, rain, snow
//! (at midday) and night. The images are split 0.8 / 0.1 / 0.1 into train, validation and
//! test sets by a seeded shuffle, as the paper splits its dataset.

use aeolus_sensors::Weather;
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Azimuths of the view about the vessel, degrees from its bow, counterclockwise.
pub const AZIMUTHS_DEG: [f64; 8] = [0.0, 45.0, 90.0, 135.0, 180.0, 225.0, 270.0, 315.0];
/// Inclinations of the view above the horizontal, degrees.
pub const INCLINATIONS_DEG: [f64; 2] = [5.0, 25.0];
/// Distances from the camera to the vessel, in its lengths overall.
pub const DISTANCES_IN_LENGTHS: [f64; 3] = [5.0, 20.0, 50.0];
/// Sea states, Beaufort numbers.
pub const BEAUFORT: [f64; 4] = [1.0, 3.0, 6.5, 9.0];

/// The light and weather of a shot.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Condition {
    /// Clear, 6.4 h (the sun 6° up, in the east).
    Dawn,
    /// Clear, noon.
    Midday,
    /// Clear, 17.6 h (the sun 9° up, in the west).
    Evening,
    /// Midday in fog: 300 m visibility.
    Fog,
    /// Midday, overcast, rain at 0.7, 2 km visibility.
    Rain,
    /// Midday, overcast, snow at 0.7, 800 m visibility.
    Snow,
    /// Half past midnight, clear: the vessels' lamps.
    Night,
}

impl Condition {
    /// Every condition, in the curriculum's order.
    pub const ALL: [Condition; 7] = [
        Condition::Dawn,
        Condition::Midday,
        Condition::Evening,
        Condition::Fog,
        Condition::Rain,
        Condition::Snow,
        Condition::Night,
    ];

    /// The sensors' weather of this condition (what the camera detector would see).
    pub fn weather(self) -> Weather {
        let midday = Weather::default();
        match self {
            Condition::Dawn => Weather {
                time_of_day: 6.4,
                ..midday
            },
            Condition::Midday => midday,
            Condition::Evening => Weather {
                time_of_day: 17.6,
                ..midday
            },
            Condition::Fog => Weather {
                fog_visibility: 300.0,
                cloud_cover: 0.6,
                ..midday
            },
            Condition::Rain => Weather {
                fog_visibility: 2_000.0,
                cloud_cover: 1.0,
                rain: 0.7,
                ..midday
            },
            Condition::Snow => Weather {
                fog_visibility: 800.0,
                cloud_cover: 1.0,
                snow: 0.7,
                ..midday
            },
            Condition::Night => Weather {
                time_of_day: 0.5,
                ..midday
            },
        }
    }
}

/// Which part of the dataset an image is in.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Split {
    /// The training set (80 %).
    Train,
    /// The validation set (10 %).
    Val,
    /// The test set (10 %).
    Test,
}

impl Split {
    /// Its name: `train`, `val` or `test`.
    pub fn name(self) -> &'static str {
        match self {
            Split::Train => "train",
            Split::Val => "val",
            Split::Test => "test",
        }
    }
}

/// One image of the curriculum.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Shot {
    /// Its place in the curriculum, from 0.
    pub index: usize,
    /// The vessel (a built-in model's name).
    pub vessel: String,
    /// Where the camera is about the vessel, degrees from its bow, counterclockwise.
    pub azimuth_deg: f64,
    /// How far above the horizontal the camera looks down at it, degrees.
    pub inclination_deg: f64,
    /// Distance, in the vessel's lengths.
    pub distance_lengths: f64,
    /// Sea state, Beaufort.
    pub beaufort: f64,
    /// U10 of that sea state, m/s ([`beaufort_wind_speed`]).
    pub wind_speed: f64,
    /// Light and weather.
    pub condition: Condition,
    /// The vessel's heading on the sea, rad counterclockwise from east (random).
    pub heading: f64,
    /// The sea's time, s (random: each image its own waves).
    pub sea_time: f64,
    /// The seed of the shot's rain and snow.
    pub seed: u64,
    /// Its split.
    pub split: Split,
}

/// U10 at Beaufort number `b`, m/s: the WMO's empirical v = 0.836·B^{3/2} (about 0.8,
/// 4.3, 13.9 and 22.6 m/s at 1, 3, 6.5 and 9).
pub fn beaufort_wind_speed(b: f64) -> f64 {
    0.836 * b.max(0.0).powf(1.5)
}

/// The whole curriculum for `vessels`, its random parts (headings, sea times, the split)
/// drawn from `seed`.
pub fn paper_curriculum(vessels: &[String], seed: u64) -> Vec<Shot> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut shots = Vec::new();
    for &condition in &Condition::ALL {
        for &beaufort in &BEAUFORT {
            for &distance_lengths in &DISTANCES_IN_LENGTHS {
                for &inclination_deg in &INCLINATIONS_DEG {
                    for &azimuth_deg in &AZIMUTHS_DEG {
                        for vessel in vessels {
                            shots.push(Shot {
                                index: shots.len(),
                                vessel: vessel.clone(),
                                azimuth_deg,
                                inclination_deg,
                                distance_lengths,
                                beaufort,
                                wind_speed: beaufort_wind_speed(beaufort),
                                condition,
                                heading: rng.random::<f64>() * std::f64::consts::TAU,
                                sea_time: rng.random::<f64>() * 600.0,
                                seed: rng.random(),
                                split: Split::Train,
                            });
                        }
                    }
                }
            }
        }
    }
    // 0.8 / 0.1 / 0.1 of a seeded permutation.
    let mut order: Vec<usize> = (0..shots.len()).collect();
    order.shuffle(&mut rng);
    let n = shots.len();
    let (train, val) = (
        (0.8 * n as f64).round() as usize,
        (0.9 * n as f64).round() as usize,
    );
    for (rank, &i) in order.iter().enumerate() {
        shots[i].split = if rank < train {
            Split::Train
        } else if rank < val {
            Split::Val
        } else {
            Split::Test
        };
    }
    shots
}
