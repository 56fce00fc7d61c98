//! A forward camera with a phenomenological vessel detector, and the fusion of its
//! detections into the radar's tracks (section 3.D, last part; the paper's YOLOX-S and
//! `Camera.ScreenPointToRay`).

use glam::{DVec2, DVec3};
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use crate::error::check;
use crate::{RadarState, SensorError, SensorScene, Weather};

/// The camera: a pinhole looking along the bow, stabilised in roll and pitch. Every field
/// has a default.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct CameraSpec {
    /// Horizontal field of view, degrees. Default 90; allowed (1, 170].
    pub fov_deg: f64,
    /// Image width, pixels. Default 1280.
    pub width: u32,
    /// Image height, pixels. Default 720.
    pub height: u32,
    /// Mounting point above the centre of gravity, m (x forward, y port, z up).
    /// Default [1.0, 0.0, 1.5].
    pub mount: [f64; 3],
    /// Detections scoring below this are discarded, O_conf. Default 0.5 (Table 1).
    pub confidence_threshold: f64,
    /// Farthest distance at which anything is reported, m. Default 2000.
    pub range: f64,
}

impl Default for CameraSpec {
    fn default() -> Self {
        Self {
            fov_deg: 90.0,
            width: 1280,
            height: 720,
            mount: [1.0, 0.0, 1.5],
            confidence_threshold: 0.5,
            range: 2000.0,
        }
    }
}

impl CameraSpec {
    /// Checks every field; the error names it (under `prefix`, such as `camera`).
    pub fn validate(&self, prefix: &str) -> Result<(), SensorError> {
        let f = |k: &str| format!("{prefix}.{k}");
        check(&f("fov_deg"), self.fov_deg, 1.0, 170.0, "degrees")?;
        check(&f("width"), self.width as f64, 16.0, 16384.0, "pixels")?;
        check(&f("height"), self.height as f64, 16.0, 16384.0, "pixels")?;
        check(
            &f("confidence_threshold"),
            self.confidence_threshold,
            0.0,
            1.0,
            "",
        )?;
        check(&f("range"), self.range, 1.0, 1e5, "m")?;
        if !self.mount.iter().all(|v| v.is_finite()) {
            return Err(SensorError::invalid(
                f("mount"),
                format!("{:?}", self.mount),
                "finite coordinates, m",
            ));
        }
        Ok(())
    }

    /// Focal length, pixels: (width/2)/tan(fov/2).
    pub fn focal_px(&self) -> f64 {
        0.5 * self.width as f64 / (0.5 * self.fov_deg.to_radians()).tan()
    }
}

/// Where the camera is and which way it looks: stabilised in roll, turned to a heading and
/// tilted down by `tilt` (0 for the vessels' level forward cameras).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CameraPose {
    /// Optical centre, world frame, m.
    pub position: DVec3,
    /// Heading of the optical axis, rad counterclockwise from east.
    pub heading: f64,
    /// Depression of the optical axis below the horizontal, rad (positive looks down).
    pub tilt: f64,
}

impl CameraPose {
    /// The camera of `spec` on a vessel whose centre of gravity is at `cog` with `heading`.
    pub fn mounted(spec: &CameraSpec, cog: DVec3, heading: f64) -> Self {
        let (s, c) = heading.sin_cos();
        let m = spec.mount;
        Self {
            position: cog + DVec3::new(c * m[0] - s * m[1], s * m[0] + c * m[1], m[2]),
            heading,
            tilt: 0.0,
        }
    }

    /// The camera's axes in the world frame: right, down and forward (the optical axis).
    pub fn axes(&self) -> [DVec3; 3] {
        let (s, c) = self.heading.sin_cos();
        let (st, ct) = self.tilt.sin_cos();
        let level = DVec3::new(c, s, 0.0);
        let right = DVec3::new(s, -c, 0.0);
        let down = -ct * DVec3::Z - st * level;
        let forward = ct * level - st * DVec3::Z;
        [right, down, forward]
    }

    /// Camera-frame coordinates of a world point: (right, down, forward), m.
    pub fn camera_coordinates(&self, p: DVec3) -> DVec3 {
        let d = p - self.position;
        let (s, c) = self.heading.sin_cos();
        let forward = c * d.x + s * d.y;
        let left = -s * d.x + c * d.y;
        if self.tilt == 0.0 {
            return DVec3::new(-left, -d.z, forward);
        }
        let (st, ct) = self.tilt.sin_cos();
        DVec3::new(-left, -ct * d.z - st * forward, ct * forward - st * d.z)
    }

    /// The pixel (u right, v down from the top-left corner) of a world point, if in front.
    pub fn project(&self, spec: &CameraSpec, p: DVec3) -> Option<DVec2> {
        let q = self.camera_coordinates(p);
        if q.z <= 1e-6 {
            return None;
        }
        let f = spec.focal_px();
        Some(DVec2::new(
            0.5 * spec.width as f64 + f * q.x / q.z,
            0.5 * spec.height as f64 + f * q.y / q.z,
        ))
    }

    /// The unit world ray through pixel `px` (the inverse of [`CameraPose::project`];
    /// Unity's `Camera.ScreenPointToRay`).
    pub fn pixel_ray(&self, spec: &CameraSpec, px: DVec2) -> DVec3 {
        let f = spec.focal_px();
        let right = (px.x - 0.5 * spec.width as f64) / f;
        let down = (px.y - 0.5 * spec.height as f64) / f;
        let [r, d, forward] = self.axes();
        (forward + r * right + d * down).normalize()
    }
}

/// A vessel's hull in the image, before any detector decides on it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VisibleVessel {
    /// Index in the scene's vessels.
    pub target: usize,
    /// Bounding box in pixels, [u_min, v_min, u_max, v_max], clipped to the image.
    pub bbox: [f64; 4],
    /// Distance from the camera to the target's centre of gravity, m.
    pub distance: f64,
}

/// A detection: a box with a confidence, as a detector (YOLOX in the paper) reports it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Detection {
    /// The vessel it came from (ground truth, for datasets and evaluation; fusion does not
    /// use it).
    pub target: usize,
    /// Box in pixels, [u_min, v_min, u_max, v_max].
    pub bbox: [f64; 4],
    /// Confidence score in [0, 1].
    pub confidence: f64,
}

/// Every other vessel whose hull projects into the image within range and is not hidden
/// behind terrain (line of sight to its centre): its box from the eight corners of its
/// collider's bounding box.
pub fn visible_vessels(
    spec: &CameraSpec,
    camera: &CameraPose,
    scene: &SensorScene<'_>,
    ego: usize,
    out: &mut Vec<VisibleVessel>,
) {
    out.clear();
    let (w, h) = (spec.width as f64, spec.height as f64);
    for (i, v) in scene.vessels.iter().enumerate() {
        if i == ego {
            continue;
        }
        let to = v.position - camera.position;
        let distance = to.length();
        if distance > spec.range || distance <= 0.0 {
            continue;
        }
        let aabb = v.shape.compute_aabb(&v.pose);
        let (lo, hi) = (aabb.mins.as_dvec3(), aabb.maxs.as_dvec3());
        let mut bbox = [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ];
        let mut behind = false;
        for k in 0..8 {
            let corner = DVec3::new(
                if k & 1 == 0 { lo.x } else { hi.x },
                if k & 2 == 0 { lo.y } else { hi.y },
                if k & 4 == 0 { lo.z } else { hi.z },
            );
            match camera.project(spec, corner) {
                Some(p) => {
                    bbox = [
                        bbox[0].min(p.x),
                        bbox[1].min(p.y),
                        bbox[2].max(p.x),
                        bbox[3].max(p.y),
                    ];
                }
                None => behind = true,
            }
        }
        if behind {
            continue; // straddling or behind the camera plane
        }
        let clipped = [
            bbox[0].max(0.0),
            bbox[1].max(0.0),
            bbox[2].min(w),
            bbox[3].min(h),
        ];
        if clipped[0] >= clipped[2] || clipped[1] >= clipped[3] {
            continue;
        }
        if scene
            .cast_obstacles(camera.position, to / distance, distance)
            .is_some()
        {
            continue;
        }
        out.push(VisibleVessel {
            target: i,
            bbox: clipped,
            distance,
        });
    }
}

/// Turns visible vessels into detections: the seam where a learned detector replaces the
/// phenomenological one.
pub trait Detector {
    /// Appends the detections of `visible` under `weather` to `out` (cleared first),
    /// drawing any noise from `rng`.
    fn detect(
        &self,
        spec: &CameraSpec,
        weather: &Weather,
        visible: &[VisibleVessel],
        rng: &mut dyn rand::RngCore,
        out: &mut Vec<Detection>,
    );
}

/// A detector that behaves like a trained one on average, with its dependence on the
/// conditions stated as formulas rather than learned (every coefficient a field).
///
/// The expected confidence of a vessel is p = p_max·f_size·f_fog·f_light·f_precip:
/// - f_size = 1/(1 + e^{−(h − h₅₀)/w_h}), h the box height in pixels (small objects are what
///   one-stage detectors miss first);
/// - f_fog = 1 − e^{−C/C₀}, C = e^{−3.912·d/V} Koschmieder's contrast at distance d;
/// - f_light = l_night + (1 − l_night)/(1 + e^{−e_sun/5°}) times (1 − k_cloud·cloud cover);
/// - f_precip = 1 − k_rain·rain − k_snow·snow, at least 0.
///
/// The reported confidence is p plus Gaussian noise of σ_conf, clamped to [0, 1], and the
/// detection is kept when it reaches the camera's O_conf. Each box edge moves by Gaussian
/// noise of σ = σ_rel·(box size) + σ_px.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PhenomenologicalDetector {
    /// Best confidence p_max. Default 0.95.
    pub max_confidence: f64,
    /// Box height of half confidence h₅₀, pixels. Default 12.
    pub half_size_px: f64,
    /// Width of the size roll-off w_h, pixels. Default 4.
    pub size_width_px: f64,
    /// Contrast scale C₀ of f_fog. Default 0.05.
    pub contrast_scale: f64,
    /// Relative confidence at night l_night. Default 0.3.
    pub night_level: f64,
    /// Loss of confidence under full cloud k_cloud. Default 0.2.
    pub cloud_loss: f64,
    /// Loss under heavy rain k_rain. Default 0.3.
    pub rain_loss: f64,
    /// Loss under heavy snow k_snow. Default 0.5.
    pub snow_loss: f64,
    /// Confidence noise σ_conf. Default 0.05.
    pub confidence_noise: f64,
    /// Box-edge noise relative to the box size σ_rel. Default 0.03.
    pub box_noise_relative: f64,
    /// Box-edge noise floor σ_px, pixels. Default 0.5.
    pub box_noise_px: f64,
}

impl PhenomenologicalDetector {
    /// Checks every constant against its bounds; the error names it under `prefix`
    /// (`detector`).
    pub fn validate(&self, prefix: &str) -> Result<(), SensorError> {
        let f = |k: &str| format!("{prefix}.{k}");
        check(&f("max_confidence"), self.max_confidence, 0.0, 1.0, "")?;
        check(&f("half_size_px"), self.half_size_px, 0.0, 1e4, "px")?;
        check(&f("size_width_px"), self.size_width_px, 1e-3, 1e4, "px")?;
        check(&f("contrast_scale"), self.contrast_scale, 1e-6, 1.0, "")?;
        check(&f("night_level"), self.night_level, 0.0, 1.0, "")?;
        check(&f("cloud_loss"), self.cloud_loss, 0.0, 1.0, "")?;
        check(&f("rain_loss"), self.rain_loss, 0.0, 1.0, "")?;
        check(&f("snow_loss"), self.snow_loss, 0.0, 1.0, "")?;
        check(&f("confidence_noise"), self.confidence_noise, 0.0, 1.0, "")?;
        check(
            &f("box_noise_relative"),
            self.box_noise_relative,
            0.0,
            1.0,
            "",
        )?;
        check(&f("box_noise_px"), self.box_noise_px, 0.0, 1e3, "px")
    }
}

impl Default for PhenomenologicalDetector {
    fn default() -> Self {
        Self {
            max_confidence: 0.95,
            half_size_px: 12.0,
            size_width_px: 4.0,
            contrast_scale: 0.05,
            night_level: 0.3,
            cloud_loss: 0.2,
            rain_loss: 0.3,
            snow_loss: 0.5,
            confidence_noise: 0.05,
            box_noise_relative: 0.03,
            box_noise_px: 0.5,
        }
    }
}

impl PhenomenologicalDetector {
    /// The expected confidence p of a box `height_px` tall at `distance` m under `weather`.
    pub fn expected_confidence(&self, height_px: f64, distance: f64, weather: &Weather) -> f64 {
        let size = 1.0 / (1.0 + (-(height_px - self.half_size_px) / self.size_width_px).exp());
        let fog = 1.0 - (-weather.contrast(distance) / self.contrast_scale).exp();
        let day = 1.0 / (1.0 + (-weather.sun_elevation_deg() / 5.0).exp());
        let light = (self.night_level + (1.0 - self.night_level) * day)
            * (1.0 - self.cloud_loss * weather.cloud_cover);
        let precip = (1.0 - self.rain_loss * weather.rain - self.snow_loss * weather.snow).max(0.0);
        self.max_confidence * size * fog * light * precip
    }
}

impl Detector for PhenomenologicalDetector {
    fn detect(
        &self,
        spec: &CameraSpec,
        weather: &Weather,
        visible: &[VisibleVessel],
        rng: &mut dyn rand::RngCore,
        out: &mut Vec<Detection>,
    ) {
        out.clear();
        let mut normal = || -> f64 { StandardNormal.sample(&mut *rng) };
        for v in visible {
            let [u0, v0, u1, v1] = v.bbox;
            let p = self.expected_confidence(v1 - v0, v.distance, weather);
            let confidence = (p + self.confidence_noise * normal()).clamp(0.0, 1.0);
            let (sw, sh) = (
                self.box_noise_relative * (u1 - u0) + self.box_noise_px,
                self.box_noise_relative * (v1 - v0) + self.box_noise_px,
            );
            let mut bbox = [
                u0 + sw * normal(),
                v0 + sh * normal(),
                u1 + sw * normal(),
                v1 + sh * normal(),
            ];
            if bbox[0] > bbox[2] {
                bbox.swap(0, 2);
            }
            if bbox[1] > bbox[3] {
                bbox.swap(1, 3);
            }
            if confidence >= spec.confidence_threshold {
                out.push(Detection {
                    target: v.target,
                    bbox,
                    confidence,
                });
            }
        }
    }
}

/// Fuses `detections` into the radar tracks of vessel `ego`: a ray through each box centre
/// (ScreenPointToRay) that meets a vessel before any terrain refreshes that vessel's track
/// with the hit's distance and bearing from the ego's centre of gravity and the vessel's
/// velocity. Returns how many tracks were refreshed.
pub fn fuse_detections(
    spec: &CameraSpec,
    camera: &CameraPose,
    detections: &[Detection],
    scene: &SensorScene<'_>,
    ego: usize,
    radar: &mut RadarState,
) -> usize {
    let me = &scene.vessels[ego];
    let mut refreshed = 0;
    for d in detections {
        let centre = DVec2::new(0.5 * (d.bbox[0] + d.bbox[2]), 0.5 * (d.bbox[1] + d.bbox[3]));
        let dir = camera.pixel_ray(spec, centre);
        let blocked = scene
            .cast_obstacles(camera.position, dir, spec.range)
            .unwrap_or(spec.range);
        let mut nearest: Option<(usize, f64)> = None;
        for i in 0..scene.vessels.len() {
            if i == ego {
                continue;
            }
            if let Some(t) = scene.cast_vessel(i, camera.position, dir, blocked) {
                if nearest.is_none_or(|(_, n)| t < n) {
                    nearest = Some((i, t));
                }
            }
        }
        let Some((i, t)) = nearest else { continue };
        let hit = camera.position + dir * t;
        let rel = (hit - me.position).truncate();
        crate::radar::refresh(radar, scene, ego, i, rel, rel.length());
        refreshed += 1;
    }
    refreshed
}
