//! Rain and snow over a frame: seeded (the same seed, the same image), none without
//! precipitation, and more of the image covered as it grows heavier.

use aeolus_render::precipitate;

const W: u32 = 320;
const H: u32 = 240;

/// A grey-blue gradient, as a sea under a sky.
fn image() -> Vec<u8> {
    (0..W * H)
        .flat_map(|k| {
            let v = (k / W) as u8;
            [40 + v / 4, 60 + v / 4, 90 + v / 4, 255]
        })
        .collect()
}

fn changed(a: &[u8], b: &[u8]) -> usize {
    a.chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(p, q)| p != q)
        .count()
}

#[test]
fn precipitation_is_seeded_and_grows_with_its_intensity() {
    let clear = image();
    let mut none = image();
    precipitate(&mut none, W, H, 0.0, 0.0, 7);
    assert_eq!(none, clear);
    for (rain, snow) in [(1.0, 0.0), (0.0, 1.0)] {
        let run = |intensity: f64, seed: u64| {
            let mut img = image();
            precipitate(&mut img, W, H, rain * intensity, snow * intensity, seed);
            img
        };
        assert_eq!(run(0.5, 3), run(0.5, 3));
        assert_ne!(run(0.5, 3), run(0.5, 4));
        let covered: Vec<usize> = [0.1, 0.4, 1.0]
            .iter()
            .map(|&i| changed(&run(i, 3), &clear))
            .collect();
        assert!(
            covered[0] > 0 && covered[0] < covered[1] && covered[1] < covered[2],
            "{covered:?}"
        );
        // Particles, not a veil: a downpour or a blizzard leaves most of the scene seen.
        assert!(covered[2] < (W * H) as usize / 2, "{covered:?}");
    }
}
