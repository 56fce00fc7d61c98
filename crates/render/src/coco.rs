//! Labels as a COCO dataset (`annotations.json`): the format the paper stores its
//! synthetic and real images' labels in, and that detectors' training code reads
//! (pycocotools, torchvision, YOLOX).
//!
//! Vessels are COCO's own category 9, "boat", so that the synthetic images mix with the
//! real ones of COCO and Pascal VOC as in the paper. Each annotation carries its box
//! (`[x, y, width, height]`, pixels from the top-left corner), its visible pixels as an
//! uncompressed run-length mask (`segmentation`, column-major as COCO counts), and the
//! simulator's own fields: whether the box is truncated by the image's edge, the
//! distance and the fog's contrast, and which vessel it is.

use serde::{Deserialize, Serialize};

/// COCO's category id of boats.
pub const BOAT_CATEGORY: u32 = 9;

/// A COCO dataset: what `annotations.json` holds.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CocoDataset {
    /// What made it.
    pub info: CocoInfo,
    /// The images, in order.
    pub images: Vec<CocoImage>,
    /// Every label of every image.
    pub annotations: Vec<CocoAnnotation>,
    /// The categories: boats.
    pub categories: Vec<CocoCategory>,
}

/// The dataset's description.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CocoInfo {
    /// What it is.
    pub description: String,
    /// The simulator's version.
    pub version: String,
}

/// One image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CocoImage {
    /// Its id, from 1.
    pub id: u64,
    /// Its file, relative to the dataset's folder.
    pub file_name: String,
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// The simulated time it shows, s (not COCO's).
    pub sim_time_s: f64,
    /// The curriculum's shot it is, for a synthetic dataset (not COCO's).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shot: Option<crate::Shot>,
}

/// One vessel in one image.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CocoAnnotation {
    /// Its id, from 1.
    pub id: u64,
    /// The image it is in.
    pub image_id: u64,
    /// [`BOAT_CATEGORY`].
    pub category_id: u32,
    /// [x, y, width, height], pixels.
    pub bbox: [f64; 4],
    /// Its visible pixels.
    pub area: f64,
    /// Its visible pixels as an uncompressed RLE mask.
    pub segmentation: Rle,
    /// 0: one object.
    pub iscrowd: u8,
    /// The box is cut by the image's edge (not COCO's).
    pub truncated: bool,
    /// Distance from the camera to the vessel's nearest vertex, m (not COCO's).
    pub distance_m: f64,
    /// Share of its contrast the fog leaves, e^{−β·d} (not COCO's).
    pub contrast: f64,
    /// The vessel's name in the scenario (not COCO's).
    pub vessel: String,
}

/// COCO's uncompressed run-length encoding of a mask: alternate runs of 0 and 1 down the
/// columns (column-major), starting with a run of 0.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Rle {
    /// The runs.
    pub counts: Vec<u32>,
    /// [height, width].
    pub size: [u32; 2],
}

/// A category.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CocoCategory {
    /// Its id.
    pub id: u32,
    /// Its name.
    pub name: String,
    /// COCO's supercategory.
    pub supercategory: String,
}

impl CocoDataset {
    /// An empty dataset with the boat category.
    pub fn new(description: impl Into<String>) -> Self {
        Self {
            info: CocoInfo {
                description: description.into(),
                version: env!("CARGO_PKG_VERSION").into(),
            },
            images: Vec::new(),
            annotations: Vec::new(),
            categories: vec![CocoCategory {
                id: BOAT_CATEGORY,
                name: "boat".into(),
                supercategory: "vehicle".into(),
            }],
        }
    }

    /// Adds an image; returns its id.
    pub fn add_image(
        &mut self,
        file_name: impl Into<String>,
        width: u32,
        height: u32,
        sim_time_s: f64,
    ) -> u64 {
        let id = self.images.len() as u64 + 1;
        self.images.push(CocoImage {
            id,
            file_name: file_name.into(),
            width,
            height,
            sim_time_s,
            shot: None,
        });
        id
    }

    /// Adds the annotation of `label`, a vessel called `vessel` in `frame` (its box, its
    /// mask from the frame's ids, its visible pixels as the area); returns its id.
    #[cfg(feature = "gpu")]
    pub fn add_label(
        &mut self,
        image_id: u64,
        label: &crate::Label,
        frame: &crate::Frame,
        vessel: impl Into<String>,
    ) -> u64 {
        let b = label.bbox;
        self.add_annotation(CocoAnnotation {
            id: 0,
            image_id,
            category_id: BOAT_CATEGORY,
            bbox: [b.min.x, b.min.y, b.max.x - b.min.x, b.max.y - b.min.y],
            area: f64::from(label.visible_pixels),
            segmentation: rle_of(&frame.ids, frame.width, frame.height, label.id),
            iscrowd: 0,
            truncated: b.truncated,
            distance_m: label.distance,
            contrast: label.contrast,
            vessel: vessel.into(),
        })
    }

    /// Adds an annotation (its `id` is set here); returns its id.
    pub fn add_annotation(&mut self, mut annotation: CocoAnnotation) -> u64 {
        annotation.id = self.annotations.len() as u64 + 1;
        let id = annotation.id;
        self.annotations.push(annotation);
        id
    }
}

/// The mask of the pixels of `ids` (row-major, `width` × `height`) equal to `id`, as
/// COCO's uncompressed RLE.
pub fn rle_of(ids: &[u32], width: u32, height: u32, id: u32) -> Rle {
    let mut counts = Vec::new();
    let (mut current, mut run) = (false, 0u32);
    for x in 0..width as usize {
        for y in 0..height as usize {
            let on = ids[y * width as usize + x] == id;
            if on != current {
                counts.push(run);
                current = on;
                run = 0;
            }
            run += 1;
        }
    }
    counts.push(run);
    Rle {
        counts,
        size: [height, width],
    }
}
