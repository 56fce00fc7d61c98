//! The reward terms of eq. (48)-(63) on simple geometries, against values computed by hand
//! (with a pocket calculator from the printed formulas and the readings documented in
//! `task::reward`), and their intended behaviour.

use std::f64::consts::{FRAC_PI_2, PI};

use aeolus_sensors::{SonarReturn, Track};
use aeolus_task::reward::{
    RewardInput, RewardParams, colreg_factor, distance_colreg_factor, land_heading_weight,
    orbital_colreg_factor, starboard_deg, static_reward, step_reward, velocity_factor,
    weighting_factor,
};
use glam::{DVec2, DVec3};
use proptest::prelude::*;

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1e-12)
}

fn track(distance: f64, bearing: f64, incoming: f64, orbital: f64) -> Track {
    Track {
        target: 1,
        distance,
        bearing,
        incoming,
        orbital,
        velocity: DVec3::ZERO,
        age: 0.0,
    }
}

fn ray(bearing: f64, hit: bool, fraction: f64) -> SonarReturn {
    SonarReturn {
        direction: DVec3::new(bearing.cos(), bearing.sin(), 0.0),
        bearing,
        hit,
        fraction,
    }
}

/// Heading east at 10 m/s toward a waypoint due east.
fn input<'a>(sonar: &'a [SonarReturn], tracks: &'a [Track]) -> RewardInput<'a> {
    RewardInput {
        velocity: DVec2::new(10.0, 0.0),
        forward: DVec2::X,
        to_waypoint: DVec2::X,
        collision: false,
        sonar,
        sonar_range: 150.0,
        tracks,
        max_speed: 25.0,
        max_steps: 10_000.0,
        encounters: &[],
    }
}

#[test]
fn a_target_dead_ahead_and_closing_takes_the_reward_from_navigation_to_avoidance() {
    // 100 m ahead, closing at 10 m/s: t_c = 100/(10 + 10) = 5 s.
    let tracks = [track(100.0, 0.0, 10.0, 0.0)];
    let terms = step_reward(&input(&[], &tracks), &RewardParams::default());
    // Ω = 1/(1 + e^{−½(5 − 20)}) = 1/(1 + e^{7.5}).
    assert!(
        close(terms.omega, 5.527_786_369e-4, 1e-8),
        "{}",
        terms.omega
    );
    // H_C(0) = 1 − 6e-13 + 1.75/(1 + e^{−1.25}) − 0.75/(1 + e^{−28.125}) = 1.610 275.
    assert!(close(terms.h_c, 1.610_274_757, 1e-8));
    // U_ψ = 10·cos 0 + 10 = 20; H_C,rd(0) = 2.966 536;
    // r_d = (1 − Ω)·0.05·20·e^{−0.5·100/(20·2.966 536)} = 0.430 294; H_C·r_d = 0.692 891.
    assert!(close(terms.distance_penalty, 0.692_891_450, 1e-7));
    // No anticlockwise orbit: r_o ≈ 0; r_D = −0.692 891.
    assert!(terms.orbital_reward.abs() < 1e-12);
    assert!(close(terms.r_d, -0.692_891_450, 1e-7));
    // r_N = 0.1·U_f·Ω·(10·1)·(1·1), U_f = 0.2/(1 + e^{10 − 20}) = 0.199 990 92.
    assert!(close(terms.u_f, 0.199_990_920_4, 1e-8));
    assert!(close(
        terms.r_n,
        0.1 * 0.199_990_920_4 * 5.527_786_369e-4 * 10.0,
        1e-7
    ));
    assert!(close(terms.r_x, -1e-4, 1e-12));
    assert!(close(
        terms.reward,
        terms.r_n + terms.r_s + terms.r_d + terms.r_x,
        1e-12
    ));
}

#[test]
fn omega_falls_to_zero_as_the_time_to_collision_drops_below_the_safety_time() {
    let v = DVec2::new(10.0, 0.0);
    let omega = |d: f64| weighting_factor(&[track(d, 0.0, 0.0, 0.0)], v, 0.0, 20.0);
    // t_c = d/10: 100 s, 20 s, 5 s.
    assert!(omega(1000.0) > 0.999_9);
    assert!(close(omega(200.0), 0.5, 1e-12));
    assert!(omega(50.0) < 6e-4);
    // Opening targets never lower it; no targets leave it at 1.
    assert_eq!(
        weighting_factor(&[track(10.0, PI, -3.0, 0.0)], v, 0.0, 20.0),
        1.0
    );
    assert_eq!(weighting_factor(&[], v, 0.0, 20.0), 1.0);
}

#[test]
fn the_velocity_factor_falls_as_the_speed_nears_the_margin() {
    // U_max = 25, U_up = 5: 0.2 at rest, 0.1 at 20 m/s, 0.2/(1 + e^5) = 0.001 339 at 25.
    assert!(close(velocity_factor(0.0, 25.0, 5.0), 0.2, 1e-8));
    assert!(close(velocity_factor(20.0, 25.0, 5.0), 0.1, 1e-12));
    assert!(close(
        velocity_factor(25.0, 25.0, 5.0),
        1.338_570_185e-3,
        1e-8
    ));
    let mut last = f64::INFINITY;
    for s in 0..=30 {
        let u = velocity_factor(s as f64, 25.0, 5.0);
        assert!(u < last);
        last = u;
    }
}

#[test]
fn colreg_factors_weigh_the_starboard_bow_above_the_port_quarter() {
    // Bearings counterclockwise from the bow (port positive) become the paper's degrees,
    // starboard positive.
    assert_eq!(starboard_deg(-FRAC_PI_2), 90.0);
    assert_eq!(starboard_deg(PI), 180.0);
    let starboard_bow = colreg_factor(starboard_deg(-45f64.to_radians()));
    let port_quarter = colreg_factor(starboard_deg(135f64.to_radians()));
    assert!(close(starboard_bow, 1.999_993_431, 1e-8));
    assert!(close(port_quarter, 0.997_304_798, 1e-8));
    assert!(close(colreg_factor(90.0), 1.996_406_397, 1e-8));
    assert!(close(colreg_factor(-90.0), 0.252_695_203, 1e-8));
    // The distance factor peaks dead ahead; the orbital one selects the port side.
    assert!(close(distance_colreg_factor(0.0), 2.966_535_745, 1e-8));
    assert!(close(distance_colreg_factor(90.0), 1.0, 1e-8));
    assert!(close(orbital_colreg_factor(-90.0), 0.996_406_397, 1e-8));
    assert!(orbital_colreg_factor(90.0) < 1e-10);
}

#[test]
fn a_target_on_the_starboard_beam_is_penalised_more_than_on_the_port_beam() {
    // 60 m abeam, closing at 4 m/s (t_c = 15 s): penalised on the starboard beam, nearly
    // free on the port beam, where H_C,rd ≈ 0.
    let starboard = [track(60.0, -FRAC_PI_2, 4.0, 0.0)];
    let port = [track(60.0, FRAC_PI_2, 4.0, 0.0)];
    let p = RewardParams::default();
    let s = step_reward(&input(&[], &starboard), &p);
    let q = step_reward(&input(&[], &port), &p);
    // Ω = 1/(1 + e^{2.5}) = 0.075 858; U_ψ = 10·cos 90° + 4 = 4;
    // H_C,rd(90°) = 1: r_d = 0.924 142·0.05·4·e^{−30/4} = 1.022 257e-4; H_C = 1.996 406.
    assert!(close(s.omega, 0.075_858_180, 1e-7));
    assert!(
        close(s.distance_penalty, 1.996_406_397 * 1.022_256_79e-4, 1e-7),
        "{}",
        s.distance_penalty
    );
    assert!(q.distance_penalty < 1e-30);
    assert!(s.r_d < q.r_d);
}

#[test]
fn a_port_to_port_passing_earns_the_orbital_reward() {
    // On the port beam 30 m away, passing anticlockwise at 5 m/s (v_o = −5 in Fig. 9's
    // clockwise-positive sign): r_o = 0.1·5·0.996 406·e^{−0.15·30/5} − 10/(5 + e^{7.5})
    // = 0.202 554 − 0.005 516 = 0.197 039.
    let t = track(30.0, FRAC_PI_2, 0.0, -5.0);
    let r = aeolus_task::reward::orbital_reward(&t, 0.1);
    assert!(close(r, 0.197_038_714, 1e-8), "{r}");
    // Clockwise (the wrong way round) earns nothing.
    let wrong = track(30.0, FRAC_PI_2, 0.0, 5.0);
    assert!(aeolus_task::reward::orbital_reward(&wrong, 0.1).abs() < 1e-4);
}

#[test]
fn land_ahead_costs_more_than_land_abeam_and_more_the_sooner() {
    assert_eq!(land_heading_weight(0.0), 2.0);
    assert!(close(land_heading_weight(90.0), 1.0, 1e-12));
    assert!(close(land_heading_weight(180.0), 1.5, 1e-12));
    assert!(close(land_heading_weight(-180.0), 1.5, 1e-12));
    // Land 75 m dead ahead at 10 m/s: U_Land = 10, t_Land = 7.5 s,
    // r_S = −0.05·10·e^{−0.75} = −0.236 183.
    let ahead = [ray(0.0, true, 0.5)];
    let (r, h) = static_reward(&ahead, 150.0, 10.0, 0.05);
    assert!(close(r, -0.236_183_276, 1e-8) && h == 2.0);
    // Abeam the vessel is not closing on it: U_Land is clamped to 10⁻³, r_S,ray ≈ 0; with
    // both, the weighted average −(2·0.236 183 + 1·0)/3 = −0.157 456.
    let (r_abeam, _) = static_reward(&[ray(FRAC_PI_2, true, 0.5)], 150.0, 10.0, 0.05);
    assert!(r_abeam.abs() < 1e-12);
    let both = [ray(0.0, true, 0.5), ray(FRAC_PI_2, true, 0.5)];
    assert!(close(
        static_reward(&both, 150.0, 10.0, 0.05).0,
        -0.157_455_518,
        1e-8
    ));
    // Nearer land, more negative; no hits, zero.
    let nearer = static_reward(&[ray(0.0, true, 0.2)], 150.0, 10.0, 0.05).0;
    assert!(nearer < r);
    assert_eq!(
        static_reward(&[ray(0.0, false, 1.0)], 150.0, 10.0, 0.05).0,
        0.0
    );
}

#[test]
fn navigation_rewards_progress_and_punishes_running_away_backwards() {
    let p = RewardParams::default();
    let mut i = input(&[], &[]);
    let toward = step_reward(&i, &p).r_n;
    assert!(close(toward, 0.1 * 0.199_990_920_4 * 10.0, 1e-8));
    // Case D of Fig. 10: pointing and moving away, Û·Ĥ > 0 is made negative.
    i.forward = -DVec2::X;
    i.velocity = DVec2::new(-10.0, 0.0);
    assert!(close(step_reward(&i, &p).r_n, -toward, 1e-12));
    // Case C: pointing toward it but drifting astern, negative.
    i.forward = DVec2::X;
    assert!(step_reward(&i, &p).r_n < 0.0);
}

#[test]
fn collisions_replace_the_step_reward() {
    let mut i = input(&[], &[]);
    i.collision = true;
    let t = step_reward(&i, &RewardParams::default());
    assert_eq!(t.reward, -0.25);
    assert_eq!(t.r_col, -0.25);
}

proptest! {
    #[test]
    fn every_term_is_finite_for_any_finite_state(
        vx in -40.0f64..40.0, vy in -40.0f64..40.0, heading in -7.0f64..7.0,
        wp in -7.0f64..7.0, d in 0.0f64..600.0, bearing in -7.0f64..7.0,
        incoming in -40.0f64..40.0, orbital in -40.0f64..40.0,
        frac in 0.0f64..1.0, ray_bearing in -7.0f64..7.0, collision: bool,
    ) {
        let sonar = [ray(ray_bearing, true, frac), ray(0.3, false, 1.0)];
        let tracks = [track(d, bearing, incoming, orbital), track(d * 0.5 + 1.0, -bearing, 0.0, 0.0)];
        let i = RewardInput {
            velocity: DVec2::new(vx, vy),
            forward: DVec2::from_angle(heading),
            to_waypoint: DVec2::from_angle(wp),
            collision,
            sonar: &sonar,
            sonar_range: 150.0,
            tracks: &tracks,
            max_speed: 25.0,
            max_steps: 10_000.0,
            encounters: &[],
        };
        let t = step_reward(&i, &RewardParams::default());
        for v in [t.r_n, t.r_s, t.r_d, t.r_x, t.r_total, t.reward, t.omega, t.u_f,
                  t.progress, t.h_land, t.h_c, t.distance_penalty, t.orbital_reward] {
            prop_assert!(v.is_finite());
        }
        prop_assert!((0.0..=1.0).contains(&t.omega));
        prop_assert!(t.r_s <= 0.0);
    }
}
