//! Embeds the shipped policies (`assets/policies/NAME.safetensors`) so that a scenario can
//! name one as `builtin:NAME` wherever the crate runs, with no file beside it.

use std::io::Write;
use std::path::{Path, PathBuf};

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("set by cargo"));
    let dir = manifest.join("../../assets/policies");
    println!("cargo:rerun-if-changed={}", dir.display());
    let mut policies: Vec<(String, PathBuf)> = std::fs::read_dir(&dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "safetensors"))
        .filter_map(|p| Some((p.file_stem()?.to_str()?.to_owned(), p.canonicalize().ok()?)))
        .collect();
    policies.sort();
    let out =
        Path::new(&std::env::var("OUT_DIR").expect("set by cargo")).join("builtin_policies.rs");
    let mut f = std::fs::File::create(out).expect("OUT_DIR is writable");
    writeln!(
        f,
        "/// The shipped policies, (name, safetensors bytes), by name."
    )
    .unwrap();
    writeln!(f, "pub static BUILTIN_POLICIES: &[(&str, &[u8])] = &[").unwrap();
    for (name, path) in &policies {
        println!("cargo:rerun-if-changed={}", path.display());
        writeln!(
            f,
            "    ({name:?}, include_bytes!({:?})),",
            path.display().to_string()
        )
        .unwrap();
    }
    writeln!(f, "];").unwrap();
}
