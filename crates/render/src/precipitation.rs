//! Rain and snow between the camera and the scene: streaks and flakes drawn over a
//! finished image, where falling water is seen (it is nearer than anything else), and the
//! drops that rain leaves on the lens.
//!
//! Drawn on the CPU over the read-back image from a seeded generator, so that a frame is
//! the same bit for bit on any adapter. The particles fall in the camera's image plane:
//! rain as streaks of a 1/60 s exposure, snow as flakes; how many follows the weather's
//! intensity in [0, 1].

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Rain streaks per megapixel at full intensity.
pub const RAIN_STREAKS_PER_MPX: f64 = 2_500.0;
/// Snowflakes per megapixel at full intensity.
pub const SNOWFLAKES_PER_MPX: f64 = 4_000.0;
/// Drops on the lens per megapixel at full rain.
pub const LENS_DROPS_PER_MPX: f64 = 40.0;

/// Draws the rain (`rain` in [0, 1]) and snow (`snow`) of a frame over its `rgba` image
/// (sRGB, 4 bytes a pixel, `width` × `height`), seeded by `seed`.
pub fn precipitate(rgba: &mut [u8], width: u32, height: u32, rain: f64, snow: f64, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let megapixels = f64::from(width) * f64::from(height) / 1e6;
    let (w, h) = (f64::from(width), f64::from(height));
    let scale = h / 480.0;
    let streaks = (RAIN_STREAKS_PER_MPX * megapixels * rain.clamp(0.0, 1.0)).round() as usize;
    for _ in 0..streaks {
        // A drop nearer the camera is longer and fainter (out of focus).
        let near: f64 = rng.random();
        let length = scale * (8.0 + 30.0 * near);
        let (x, y) = (rng.random::<f64>() * w, rng.random::<f64>() * h);
        // The wind slants them a little.
        let (dx, dy) = (0.18 * length, length);
        let alpha = 0.18 + 0.2 * (1.0 - near);
        let steps = length.ceil() as usize;
        for s in 0..=steps {
            let t = s as f64 / steps as f64;
            blend(
                rgba,
                width,
                height,
                x + dx * t,
                y + dy * t,
                [200, 205, 215],
                alpha,
            );
        }
    }
    let drops = (LENS_DROPS_PER_MPX * megapixels * rain.clamp(0.0, 1.0)).round() as usize;
    // Each drop shows the image as the drops before it left it: a copy of it, one
    // buffer for all of them.
    let mut source = Vec::with_capacity(if drops > 0 { rgba.len() } else { 0 });
    for _ in 0..drops {
        let (x, y) = (rng.random::<f64>() * w, rng.random::<f64>() * h);
        let radius = scale * (4.0 + 10.0 * rng.random::<f64>());
        source.clear();
        source.extend_from_slice(rgba);
        lens_drop(rgba, &source, width, height, x, y, radius);
    }
    let flakes = (SNOWFLAKES_PER_MPX * megapixels * snow.clamp(0.0, 1.0)).round() as usize;
    for _ in 0..flakes {
        let near: f64 = rng.random();
        let radius = scale * (0.6 + 2.4 * near * near);
        let (x, y) = (rng.random::<f64>() * w, rng.random::<f64>() * h);
        let alpha = 0.55 + 0.35 * (1.0 - near);
        disc(rgba, width, height, x, y, radius, [240, 242, 245], alpha);
    }
}

/// Mixes `colour` into the pixel under (x, y) with weight `alpha`.
fn blend(rgba: &mut [u8], width: u32, height: u32, x: f64, y: f64, colour: [u8; 3], alpha: f64) {
    if x < 0.0 || y < 0.0 || x >= f64::from(width) || y >= f64::from(height) {
        return;
    }
    let k = 4 * (y as usize * width as usize + x as usize);
    for c in 0..3 {
        let old = f64::from(rgba[k + c]);
        rgba[k + c] = (old + (f64::from(colour[c]) - old) * alpha).round() as u8;
    }
}

/// A soft disc of `colour` at (x, y).
#[allow(clippy::too_many_arguments)]
fn disc(
    rgba: &mut [u8],
    width: u32,
    height: u32,
    x: f64,
    y: f64,
    r: f64,
    colour: [u8; 3],
    alpha: f64,
) {
    let reach = r.ceil() as i64 + 1;
    for j in -reach..=reach {
        for i in -reach..=reach {
            let (px, py) = (x.floor() + i as f64 + 0.5, y.floor() + j as f64 + 0.5);
            let d = ((px - x).powi(2) + (py - y).powi(2)).sqrt();
            let cover = (r + 0.5 - d).clamp(0.0, 1.0);
            if cover > 0.0 {
                blend(rgba, width, height, px, py, colour, alpha * cover);
            }
        }
    }
}

/// A drop on the lens: a small lens of its own, showing the image around it (`source`, a
/// copy of `rgba`) blurred and turned over, brighter at its rim.
fn lens_drop(rgba: &mut [u8], source: &[u8], width: u32, height: u32, x: f64, y: f64, r: f64) {
    let reach = r.ceil() as i64;
    let at = |px: f64, py: f64| -> [f64; 3] {
        let (u, v) = (
            px.clamp(0.0, f64::from(width) - 1.0) as usize,
            py.clamp(0.0, f64::from(height) - 1.0) as usize,
        );
        let k = 4 * (v * width as usize + u);
        [0, 1, 2].map(|c| f64::from(source[k + c]))
    };
    for j in -reach..=reach {
        for i in -reach..=reach {
            let d = ((i * i + j * j) as f64).sqrt() / r;
            if d > 1.0 {
                continue;
            }
            // What the drop shows: the scene 2r away, mirrored through its centre, averaged
            // over a few samples (the drop is out of focus).
            let mut c = [0.0; 3];
            for (a, b) in [(0.0, 0.0), (1.5, 0.0), (-1.5, 0.0), (0.0, 1.5), (0.0, -1.5)] {
                let s = at(
                    x - 2.0 * i as f64 + a * r * 0.3,
                    y - 2.0 * j as f64 + b * r * 0.3,
                );
                for k in 0..3 {
                    c[k] += s[k] / 5.0;
                }
            }
            let rim = 1.0 + 0.25 * d.powi(4);
            let colour = c.map(|v| (v * rim).min(255.0) as u8);
            blend(
                rgba,
                width,
                height,
                x + i as f64,
                y + j as f64,
                colour,
                0.8 * (1.0 - d.powi(8)),
            );
        }
    }
}
