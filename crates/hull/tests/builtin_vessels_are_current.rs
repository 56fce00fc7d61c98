//! The committed `assets/hulls/` files are what the generator makes, and each loads, floats
//! upright with positive stability and (when powered) can be driven.

use std::path::PathBuf;

use aeolus_hull::hydrostatics::hydrostatic_report;
use aeolus_hull::library::{builtin_vessels, vessel_files};
use aeolus_hull::{HullForceParams, Vessel};

fn assets() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/hulls")
}

#[test]
fn committed_assets_match_the_generator() {
    for v in builtin_vessels() {
        let (obj, toml) = vessel_files(&v).unwrap();
        let name = &v.spec.name;
        let on_disk =
            |ext: &str| std::fs::read_to_string(assets().join(format!("{name}.{ext}"))).unwrap();
        assert!(
            on_disk("obj") == obj,
            "assets/hulls/{name}.obj is stale: run `aeolus hull generate`"
        );
        assert!(
            on_disk("toml") == toml,
            "assets/hulls/{name}.toml is stale: run `aeolus hull generate`"
        );
    }
}

#[test]
fn every_builtin_vessel_floats_upright_and_stable() {
    for v in builtin_vessels() {
        let vessel = Vessel::load(&assets().join(format!("{}.toml", v.spec.name))).unwrap();
        let r = hydrostatic_report(
            &vessel.mesh,
            vessel.spec.mass,
            vessel.cog,
            vessel.inertia,
            &HullForceParams::default(),
        )
        .unwrap();
        let name = &v.spec.name;
        assert!(
            r.gm_t_m > 0.1 && r.gm_l_m > r.gm_t_m,
            "{name}: GM_T {} GM_L {}",
            r.gm_t_m,
            r.gm_l_m
        );
        assert!(
            r.draft_m > 0.0
                && r.draft_m < 0.8 * vessel.mesh.vertices.iter().fold(0.0f64, |m, p| m.max(p.z)),
            "{name}"
        );
        assert!((r.displacement_kg - vessel.spec.mass).abs() < 1e-3 * vessel.spec.mass);
        for t in &vessel.spec.thrusters {
            // The propeller sits below the waterline.
            assert!(t.position[2] < r.draft_m, "{name}: thruster above water");
        }
    }
}
