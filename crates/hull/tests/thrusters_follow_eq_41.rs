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
