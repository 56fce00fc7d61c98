//! Propulsion, eq. (41): thrust from power and speed, bollard pull, steering and lag.

use aeolus_hull::propulsion::HORSEPOWER;
use aeolus_hull::{Action, ThrusterSpec, ThrusterState};

fn outboard() -> ThrusterSpec {
    ThrusterSpec {
        position: [-4.0, 0.0, 0.0],
        power: 300.0 * HORSEPOWER,
        efficiency: 0.75,
        bollard_pull: Some(15_000.0),
        reverse_fraction: 0.5,
        max_steering_deg: 30.0,
        thrust_time_constant: 0.0,
        steering_time_constant: 0.0,
        foil_area: 0.1,
        foil_aspect_ratio: 1.5,
    }
}

#[test]
fn thrust_is_efficiency_times_power_over_speed_up_to_the_bollard_pull() {
    let t = outboard();
    // 300 HP at 25 m/s: 0.75 · 223.7 kW / 25 = 6.71 kN.
    assert!((t.available_thrust(25.0) - 0.75 * 223_709.96 / 25.0).abs() < 0.1);
    assert_eq!(t.available_thrust(0.0), 15_000.0);
    assert_eq!(t.available_thrust(1.0), 15_000.0);
    let (f, p) = t.body_force(
        &ThrusterState {
            thrust: 1.0,
            yaw: 0.0,
        },
        20.0,
    );
    assert!((f.x - 0.75 * 300.0 * HORSEPOWER / 20.0).abs() < 1e-9 && f.y == 0.0);
    assert_eq!(p.x, -4.0);
    let (astern, _) = t.body_force(
        &ThrusterState {
            thrust: -1.0,
            yaw: 0.0,
        },
        20.0,
    );
    assert!((astern.x + 0.5 * f.x).abs() < 1e-9);
}

#[test]
fn a_positive_yaw_command_turns_the_bow_to_port() {
    let t = outboard();
    let (f, p) = t.body_force(
        &ThrusterState {
            thrust: 1.0,
            yaw: 1.0,
        },
        10.0,
    );
    let torque_z = p.x * f.y - p.y * f.x;
    assert!(torque_z > 0.0);
    assert!((f.y.atan2(f.x).abs() - 30f64.to_radians()).abs() < 1e-12);
}

#[test]
fn bad_actions_are_errors() {
    for (thrust, yaw, field) in [
        (f64::NAN, 0.0, "thrust"),
        (0.0, 1.5, "yaw"),
        (-1.01, 0.0, "thrust"),
        (0.0, f64::INFINITY, "yaw"),
    ] {
        let err = Action::new(thrust, yaw).unwrap_err().to_string();
        assert!(err.contains(field) && err.contains("[-1, 1]"), "{err}");
    }
    assert!(Action::new(1.0, -1.0).is_ok());
}

#[test]
fn actuator_lag_is_first_order() {
    let t = ThrusterSpec {
        thrust_time_constant: 2.0,
        steering_time_constant: 0.5,
        ..outboard()
    };
    let mut s = ThrusterState::default();
    let a = Action::new(1.0, 1.0).unwrap();
    for _ in 0..100 {
        t.step(&mut s, a, 0.02);
    }
    // After 2 s: 1 − e^{−1} of the thrust, 1 − e^{−4} of the steering.
    assert!((s.thrust - (1.0 - (-1.0f64).exp())).abs() < 1e-9);
    assert!((s.yaw - (1.0 - (-4.0f64).exp())).abs() < 1e-9);
}

#[test]
fn bad_specs_name_the_field() {
    let t = ThrusterSpec {
        efficiency: 1.5,
        ..outboard()
    };
    let err = t.validate("thrusters[0]").unwrap_err().to_string();
    assert!(err.contains("thrusters[0].efficiency"), "{err}");
}

#[test]
fn the_foil_gives_mmg_lift_at_small_angles_and_plate_drag_broadside() {
    use aeolus_hull::propulsion::FOIL_CROSSFLOW_DRAG;
    use glam::DVec3;
    let t = outboard();
    let centred = ThrusterState::default();
    let (rho, a, speed) = (1025.0, 0.1, 10.0);
    let q = 0.5 * rho * a * speed * speed;
    // Along the chord: no force.
    let f = t.foil_force(&centred, DVec3::new(speed, 0.0, 0.0), rho);
    assert!(f.length() < 1e-9, "{f}");
    // A small drift angle β (stern sliding to starboard, −y): lift ≈ q·f_α·β toward +y,
    // with Fujii's f_α = 6.13·Λ/(Λ + 2.25) = 2.452 for Λ = 1.5.
    let beta: f64 = 0.02;
    let f = t.foil_force(
        &centred,
        speed * DVec3::new(beta.cos(), -beta.sin(), 0.0),
        rho,
    );
    let f_alpha = 6.13 * 1.5 / (1.5 + 2.25);
    let expected =
        q * (f_alpha * beta.sin() * beta.cos() + FOIL_CROSSFLOW_DRAG * beta.sin().powi(2));
    assert!(
        (f.y - expected).abs() < 1e-9 * expected && f.x.abs() < 1e-9,
        "{f} vs {expected}"
    );
    // Broadside: a flat plate's normal force, C_D90·q, against the motion.
    let f = t.foil_force(&centred, DVec3::new(0.0, speed, 0.0), rho);
    assert!(
        (f.y + FOIL_CROSSFLOW_DRAG * q).abs() < 1e-6 && f.x.abs() < 1e-9,
        "{f}"
    );
    // It always opposes the cross-flow, whatever the direction of travel: never does work
    // on the water's behalf.
    for i in 0..72 {
        let angle = (i as f64 * 5.0).to_radians();
        let v = speed * DVec3::new(angle.cos(), angle.sin(), 0.0);
        for yaw in [-1.0, 0.0, 0.6] {
            let s = ThrusterState { thrust: 0.0, yaw };
            assert!(t.foil_force(&s, v, rho).dot(v) <= 1e-9);
        }
    }
    // Turned by δ with the boat going straight: the rudder's side force pushes the stern
    // to starboard (−y) for a positive (port) helm: the turning moment adds to the thrust's.
    let port = ThrusterState {
        thrust: 0.0,
        yaw: 1.0,
    };
    let f = t.foil_force(&port, DVec3::new(speed, 0.0, 0.0), rho);
    assert!(f.y < 0.0, "{f}");
    // No area, no force.
    let bare = ThrusterSpec {
        foil_area: 0.0,
        ..outboard()
    };
    assert_eq!(
        bare.foil_force(&port, DVec3::new(0.0, speed, 0.0), rho),
        DVec3::ZERO
    );
}
