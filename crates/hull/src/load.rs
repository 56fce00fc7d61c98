//! Reading hull meshes from OBJ (tobj) and STL (stl_io), and writing OBJ.

use std::io::Write;
use std::path::Path;

use glam::DVec3;
use serde::{Deserialize, Serialize};

use crate::{HullError, HullMesh};

/// Which axis of a mesh file points up. The project's body frame is z up; files made for
/// Y-up tools (Unity, glTF, many OBJ exports) are converted at load, rotating +90° about x:
/// (x, y, z)_file ↦ (x, −z, y).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum UpAxis {
    /// The file is already in the body frame. Default.
    #[default]
    Z,
    /// The file is Y-up.
    Y,
}

impl UpAxis {
    fn convert(self, v: DVec3) -> DVec3 {
        match self {
            Self::Z => v,
            Self::Y => DVec3::new(v.x, -v.z, v.y),
        }
    }
}

fn load_error(path: &Path, reason: impl std::fmt::Display) -> HullError {
    HullError::Load {
        path: path.display().to_string(),
        reason: reason.to_string(),
    }
}

/// Loads an OBJ or STL file (by extension) and validates it; `scale` multiplies every
/// coordinate (1 for metres).
pub fn load_mesh(path: &Path, up: UpAxis, scale: f64) -> Result<HullMesh, HullError> {
    if !(scale.is_finite() && scale > 0.0) {
        return Err(HullError::invalid("scale", scale, "a finite factor > 0"));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let raw = match ext.as_deref() {
        Some("obj") => load_obj(path)?,
        Some("stl") => load_stl(path)?,
        _ => {
            return Err(load_error(
                path,
                "unknown mesh format: expected .obj or .stl",
            ));
        }
    };
    let mesh = raw.map(|v| up.convert(v) * scale);
    mesh.validate(Some(&path.display().to_string()))?;
    Ok(mesh)
}

fn load_obj(path: &Path) -> Result<HullMesh, HullError> {
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    let (models, _) = tobj::load_obj(path, &options).map_err(|e| load_error(path, e))?;
    let mut mesh = HullMesh {
        vertices: Vec::new(),
        triangles: Vec::new(),
    };
    for model in models {
        let base = mesh.vertices.len() as u32;
        let m = model.mesh;
        mesh.vertices.extend(
            m.positions
                .chunks_exact(3)
                .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64)),
        );
        mesh.triangles.extend(
            m.indices
                .chunks_exact(3)
                .map(|t| [t[0] + base, t[1] + base, t[2] + base]),
        );
    }
    Ok(mesh)
}

fn load_stl(path: &Path) -> Result<HullMesh, HullError> {
    let mut file = std::fs::File::open(path).map_err(|e| load_error(path, e))?;
    let stl = stl_io::read_stl(&mut file).map_err(|e| load_error(path, e))?;
    Ok(HullMesh {
        vertices: stl
            .vertices
            .iter()
            .map(|v| DVec3::new(v[0] as f64, v[1] as f64, v[2] as f64))
            .collect(),
        triangles: stl
            .faces
            .iter()
            .map(|f| f.vertices.map(|i| i as u32))
            .collect(),
    })
}

/// `mesh` as Wavefront OBJ text (z up, metres), with `comment` as a header.
pub fn obj_text(mesh: &HullMesh, comment: &str) -> String {
    let mut out = String::new();
    for line in comment.lines() {
        out.push_str(&format!("# {line}\n"));
    }
    out.push_str("# body frame: x forward, y to port, z up; metres\n");
    for v in &mesh.vertices {
        out.push_str(&format!("v {:.6} {:.6} {:.6}\n", v.x, v.y, v.z));
    }
    for t in &mesh.triangles {
        out.push_str(&format!("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1));
    }
    out
}

/// Writes `mesh` as a Wavefront OBJ file (see [`obj_text`]).
pub fn write_obj(mesh: &HullMesh, path: &Path, comment: &str) -> Result<(), HullError> {
    std::fs::File::create(path)
        .and_then(|mut f| f.write_all(obj_text(mesh, comment).as_bytes()))
        .map_err(|e| load_error(path, e))
}
