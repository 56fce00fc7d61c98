//! Property tests over hostile input: scenario TOML with any numbers in any field (NaN,
//! infinities, 1e300, negative, zero) and byte-level corruptions of a real scenario, and
//! mesh files of random text and bytes. Each must give an error or a world that steps to
//! finite states, never a panic.
//!
//! `PROPTEST_CASES` sets the number of cases (64 by default here, a second; the README
//! gives the figures of a longer campaign); `AEOLUS_FUZZ_LOG=1` prints every scenario that
//! was accepted and stepped.

use std::path::Path;

use aeolus_hull::load::{UpAxis, load_mesh};
use aeolus_sim::scenario_file::{DEFAULT_SCENARIO, parse_scenario};
use aeolus_sim::world::{Pilots, World, WorldModel};
use proptest::prelude::*;

/// What a hostile user types for a number: the bounds' neighbours and the non-finite.
const HOSTILE: [&str; 8] = [
    "nan", "inf", "-inf", "1e300", "-1e300", "0.0", "1e-300", "-1e12",
];

/// Draws for one scenario: each a (selector, fraction) pair that [`Draws::field`] and
/// [`Draws::pick`] turn into a value or a choice. A flat list keeps the strategy shallow.
struct Draws(std::vec::IntoIter<(u8, f64)>);

impl Draws {
    fn next(&mut self) -> (u8, f64) {
        self.0.next().unwrap_or((0, 0.5))
    }

    /// A field whose plausible values lie in [lo, hi): one of those, or one time in twenty
    /// a hostile one, so that a scenario of twenty fields is accepted about a third of the
    /// time and refused for one bad field otherwise.
    fn field(&mut self, lo: f64, hi: f64) -> String {
        let (selector, fraction) = self.next();
        if selector % 20 == 0 {
            HOSTILE[(fraction * HOSTILE.len() as f64) as usize % HOSTILE.len()].to_owned()
        } else {
            format!("{:?}", lo + fraction * (hi - lo))
        }
    }

    /// One of `n` choices.
    fn pick(&mut self, n: usize) -> usize {
        self.next().0 as usize % n
    }
}

fn draws() -> impl Strategy<Value = Vec<(u8, f64)>> {
    prop::collection::vec((any::<u8>(), 0.0f64..1.0), 48)
}

/// A scenario of one to three vessels on a calm or a wave-driven sea, every number drawn
/// by [`Draws::field`].
fn scenario_text(draws: Vec<(u8, f64)>) -> String {
    let mut d = Draws(draws.into_iter());
    let mut text = format!(
        "seed = 3\ndt = {}\nduration = {}\n",
        d.field(0.005, 0.05),
        d.field(0.0, 2.0)
    );
    text += &if d.pick(2) == 0 {
        format!(
            "[sea.calm]\nwind_speed = {}\nwind_direction_deg = {}\n",
            d.field(0.0, 30.0),
            d.field(-360.0, 360.0)
        )
    } else {
        format!(
            "[sea.waves]\nspectrum = \"tma\"\nwind_speed = {}\nfetch = {}\ngrid = 16\ncascade_sizes = [{}]\n",
            d.field(1.0, 25.0),
            d.field(100.0, 1e5),
            d.field(50.0, 500.0)
        )
    };
    text += &format!(
        "[weather]\nrain = {}\nfog_visibility = {}\n[hull_forces]\ndrag_scale = {}\n",
        d.field(0.0, 1.0),
        d.field(50.0, 1e5),
        d.field(0.0, 3.0)
    );
    for k in 0..=d.pick(3) {
        let hull = ["motorboat", "motorboat", "barge", "nonexistent"][d.pick(4)];
        let control = match d.pick(5) {
            0 => format!("kind = \"autopilot\", speed = {}", d.field(0.0, 15.0)),
            1 => format!(
                "kind = \"constant\", thrust = {}, yaw = {}",
                d.field(-1.0, 1.0),
                d.field(-1.0, 1.0)
            ),
            2 => format!(
                "kind = \"constant_velocity\", speed = {}",
                d.field(0.0, 15.0)
            ),
            3 => format!(
                "kind = \"velocity_obstacle\", speed = {}",
                d.field(0.0, 15.0)
            ),
            _ => format!("kind = \"sbmpc\", speed = {}", d.field(0.0, 15.0)),
        };
        text += &format!(
            "[[vessels]]\nname = \"v{k}\"\nvessel = \"{hull}\"\n\
             start = {{ x = {}, y = {}, z = {}, heading_deg = {}, speed = {} }}\n\
             controller = {{ {control} }}\nwaypoints = [[{}, {}]]\n",
            d.field(-2000.0, 2000.0),
            d.field(-2000.0, 2000.0),
            d.field(-1.0, 0.0),
            d.field(-720.0, 720.0),
            d.field(0.0, 20.0),
            d.field(-3000.0, 3000.0),
            d.field(-3000.0, 3000.0),
        );
    }
    text
}

/// Any number at all (for free-form mesh text).
fn number() -> impl Strategy<Value = String> {
    prop_oneof![
        3 => (-1e3f64..1e3).prop_map(|v| format!("{v:?}")),
        1 => (0..HOSTILE.len()).prop_map(|k| HOSTILE[k].to_owned()),
    ]
}

/// Builds and steps a world from `text` if it is a valid scenario; panics only if a world
/// that was accepted goes non-finite.
fn build_and_step(text: &str) {
    let Ok(spec) = parse_scenario(text, "fuzz") else {
        return;
    };
    let Ok(model) = WorldModel::compile(&spec, Path::new(".")) else {
        return;
    };
    if std::env::var_os("AEOLUS_FUZZ_LOG").is_some() {
        eprintln!("accepted:\n{text}");
    }
    let Ok(mut world) = World::new(model.clone(), spec.seed) else {
        return;
    };
    let mut pilots = Pilots::new(&model);
    for _ in 0..20 {
        pilots.act(&mut world);
        world.step();
    }
    for i in 0..world.vessels.len() {
        let s = world.body_state(i);
        assert!(
            s.position.is_finite() && s.linear_velocity.is_finite(),
            "an accepted scenario went non-finite:\n{text}\nvessel {i}: {s:?}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: std::env::var("PROPTEST_CASES").ok().and_then(|c| c.parse().ok()).unwrap_or(64),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn any_numbers_in_a_scenario_give_an_error_or_a_finite_world(draws in draws()) {
        build_and_step(&scenario_text(draws));
    }

    #[test]
    fn a_corrupted_scenario_gives_an_error_or_a_finite_world(
        edits in prop::collection::vec((0usize..2000, any::<u8>()), 1..8),
    ) {
        let mut bytes = DEFAULT_SCENARIO.as_bytes().to_vec();
        for (at, byte) in edits {
            let at = at % bytes.len();
            bytes[at] = byte;
        }
        if let Ok(text) = String::from_utf8(bytes) {
            build_and_step(&text.replace("duration = 60.0", "duration = 1.0"));
        }
    }

    #[test]
    fn any_obj_text_gives_an_error_or_a_valid_mesh(
        lines in prop::collection::vec(
            prop_oneof![
                (number(), number(), number()).prop_map(|(x, y, z)| format!("v {x} {y} {z}")),
                (-3i64..12, -3i64..12, -3i64..12).prop_map(|(a, b, c)| format!("f {a} {b} {c}")),
                "[ -~]{0,20}".prop_map(|s| s),
            ],
            0..40,
        ),
    ) {
        mesh_file("fuzz.obj", lines.join("\n").as_bytes());
    }

    #[test]
    fn any_bytes_as_a_mesh_give_an_error_or_a_valid_mesh(
        bytes in prop::collection::vec(any::<u8>(), 0..600),
        stl in prop::bool::ANY,
    ) {
        mesh_file(if stl { "fuzz.stl" } else { "fuzz.obj" }, &bytes);
    }
}

/// Loads `bytes` as the mesh file `name`: an error, or a mesh whose every vertex is finite.
fn mesh_file(name: &str, bytes: &[u8]) {
    let scratch = tempfile::tempdir().unwrap();
    let path = scratch.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    if let Ok(mesh) = load_mesh(&path, UpAxis::Z, 1.0) {
        assert!(mesh.vertices.iter().all(|v| v.is_finite()));
        assert!(mesh.signed_volume().is_finite());
    }
}

#[test]
fn the_generator_reaches_worlds_that_build_and_step() {
    // Plausible draws everywhere (no selector ≡ 0 mod 20): two motorboats on waves, apart.
    let draws: Vec<(u8, f64)> = (0..48).map(|k| (1, [0.1, 0.3, 0.7, 0.9][k % 4])).collect();
    let text = scenario_text(draws);
    let spec = parse_scenario(&text, "plausible").unwrap();
    assert_eq!(spec.vessels.len(), 2, "{text}");
    WorldModel::compile(&spec, Path::new(".")).unwrap_or_else(|e| panic!("{e}\n{text}"));
    build_and_step(&text);
}
