//! The paper's Fig. 5 curriculum: every combination once, in the paper's order (the
//! azimuth fastest, the time of day slowest), seeded, split 0.8 / 0.1 / 0.1.

use aeolus_render::{
    AZIMUTHS_DEG, BEAUFORT, Condition, DISTANCES_IN_LENGTHS, INCLINATIONS_DEG, Split,
    beaufort_wind_speed, paper_curriculum,
};

fn vessels() -> Vec<String> {
    vec!["motorboat".into(), "cargo".into()]
}

#[test]
fn every_combination_comes_once_in_the_papers_order() {
    let shots = paper_curriculum(&vessels(), 4);
    assert_eq!(shots.len(), 7 * 4 * 3 * 2 * 8 * 2);
    for (i, s) in shots.iter().enumerate() {
        assert_eq!(s.index, i);
        // Mixed-radix digits, fastest first: vessel, azimuth, inclination, distance,
        // sea state, condition.
        let mut k = i;
        let mut digit = |n: usize| {
            let d = k % n;
            k /= n;
            d
        };
        assert_eq!(s.vessel, vessels()[digit(2)]);
        assert_eq!(s.azimuth_deg, AZIMUTHS_DEG[digit(8)]);
        assert_eq!(s.inclination_deg, INCLINATIONS_DEG[digit(2)]);
        assert_eq!(s.distance_lengths, DISTANCES_IN_LENGTHS[digit(3)]);
        assert_eq!(s.beaufort, BEAUFORT[digit(4)]);
        assert_eq!(s.condition, Condition::ALL[digit(7)]);
        assert_eq!(s.wind_speed, beaufort_wind_speed(s.beaufort));
        assert!((0.0..std::f64::consts::TAU).contains(&s.heading));
    }
}

#[test]
fn the_split_is_80_10_10_and_the_seed_decides_it() {
    let a = paper_curriculum(&vessels(), 4);
    let n = a.len() as f64;
    for (split, share) in [(Split::Train, 0.8), (Split::Val, 0.1), (Split::Test, 0.1)] {
        let count = a.iter().filter(|s| s.split == split).count() as f64;
        assert!(
            (count - share * n).abs() <= 1.0,
            "{split:?}: {count} of {n}"
        );
    }
    assert_eq!(a, paper_curriculum(&vessels(), 4));
    let b = paper_curriculum(&vessels(), 5);
    assert_ne!(
        a.iter().map(|s| s.split).collect::<Vec<_>>(),
        b.iter().map(|s| s.split).collect::<Vec<_>>()
    );
}

#[test]
fn beaufort_numbers_have_the_wmo_wind_speeds() {
    // The WMO scale's bands (m/s): Beaufort 1 is 0.3-1.5, 3 is 3.4-5.4, 6 is 10.8-13.8,
    // 7 is 13.9-17.1 (6.5 between them), 9 is 20.8-24.4.
    let within = |b: f64, lo: f64, hi: f64| {
        let v = beaufort_wind_speed(b);
        assert!((lo..=hi).contains(&v), "Beaufort {b}: {v} m/s");
    };
    within(1.0, 0.3, 1.5);
    within(3.0, 3.4, 5.4);
    within(6.5, 12.0, 15.0);
    within(9.0, 20.8, 24.4);
    // Night is night, the others are day.
    for c in Condition::ALL {
        let w = c.weather();
        assert!(w.validate("weather").is_ok());
        let night = w.sun_elevation_deg() < -6.0;
        assert_eq!(night, c == Condition::Night, "{c:?}");
    }
}
