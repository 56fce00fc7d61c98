//! Camera images of the world and their labels (the paper's Fig. 3 and Fig. 5; issue 18).
//!
//! This crate holds, so far:
//! - the labels of a frame: for every vessel, the 2-D box of its hull as the camera
//!   projects it ([`hull_box`]), clipped to the image and flagged where it is truncated;
//! - with the feature `gpu`, an offscreen rasteriser (`Rasteriser`) that draws meshes and
//!   the still water flat-shaded into a colour image and an id image, against whose ids a
//!   label is tested for occlusion (`labels`). The ocean surface, sky and weather of
//!   issue 18 are to come.
//!
//! The camera is the sensors' ([`aeolus_sensors::CameraSpec`] for the intrinsics,
//! [`aeolus_sensors::CameraPose`] for where it is), so that the pictures and labels are of
//! the camera the phenomenological detector models. Pixels: u right, v down, from the
//! image's top-left corner; pixel (i, j) covers [i, i + 1) × [j, j + 1).

mod error;
mod labels;
#[cfg(feature = "gpu")]
mod raster;

pub use error::RenderError;
pub use labels::{ImageBox, NEAR_PLANE, hull_box};
#[cfg(feature = "gpu")]
pub use raster::{Frame, Label, Lighting, Mesh, Rasteriser, labels};
