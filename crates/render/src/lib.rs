//! Camera images of the world and their labels (the paper's Fig. 3 and Fig. 5; issue 18).
//!
//! This crate holds, so far:
//! - the labels of a frame: for every vessel, the 2-D box of its hull as the camera
//!   projects it ([`hull_box`]), clipped to the image and flagged where it is truncated;
//! - the sky, the sun and the fog of the sensors' weather ([`Atmosphere`]);
//! - the sea surface a camera sees, from the physics' water surface out to the horizon of
//!   eq. (31) ([`WaterGrid`]);
//! - with the feature `gpu`, an offscreen rasteriser (`Rasteriser`) that draws a `Scene` —
//!   the sky, the sea with its Fresnel reflection, sun glitter and foam, the hulls, lamps,
//!   fog, rain and snow ([`precipitate`]) — into a colour image and an id image, against whose ids a label is tested for
//!   occlusion (`labels`).
//!
//! The camera is the sensors' ([`aeolus_sensors::CameraSpec`] for the intrinsics,
//! [`aeolus_sensors::CameraPose`] for where it is), so that the pictures and labels are of
//! the camera the phenomenological detector models. Pixels: u right, v down, from the
//! image's top-left corner; pixel (i, j) covers [i, i + 1) × [j, j + 1).

mod atmosphere;
mod coco;
mod dataset;
mod error;
mod labels;
mod precipitation;
#[cfg(feature = "gpu")]
mod raster;
mod water;

/// Hull paints, linear RGB: white, orange, red, navy, grey, ochre, green (the world's
/// vessels take them in turn, the dataset's at random).
pub const HULL_PAINTS: [[f32; 3]; 7] = [
    [0.85, 0.85, 0.82],
    [0.80, 0.32, 0.08],
    [0.55, 0.08, 0.06],
    [0.10, 0.18, 0.40],
    [0.45, 0.45, 0.45],
    [0.75, 0.62, 0.15],
    [0.08, 0.30, 0.15],
];

pub use atmosphere::{
    Atmosphere, NIGHT_ELEVATION_DEG, OPTICAL_DEPTH, air_mass, sun_direction, sun_transmittance,
};
pub use coco::{
    BOAT_CATEGORY, CocoAnnotation, CocoCategory, CocoDataset, CocoImage, CocoInfo, Rle, rle_of,
};
pub use dataset::{
    AZIMUTHS_DEG, BEAUFORT, Condition, DISTANCES_IN_LENGTHS, INCLINATIONS_DEG, Shot, Split,
    beaufort_wind_speed, paper_curriculum,
};
pub use error::RenderError;
pub use labels::{ImageBox, NEAR_PLANE, hull_box};
pub use precipitation::{
    LENS_DROPS_PER_MPX, RAIN_STREAKS_PER_MPX, SNOWFLAKES_PER_MPX, precipitate,
};
#[cfg(feature = "gpu")]
pub use raster::{
    FOAM_FULL, FOAM_START, Frame, Label, Lamp, MIN_CONTRAST, Mesh, Rasteriser, RenderTimings,
    SEA_COLOUR, SEA_ID, Scene, Sea, labels,
};
pub use water::{
    EARTH_RADIUS, WaterGrid, WaterMesh, WaterVertex, curvature_drop, horizon_dip, horizon_distance,
};
