//! Reading hull meshes from OBJ (tobj) and STL (stl_io), and writing OBJ.

use std::io::{Read, Write};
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

/// The largest mesh file read, bytes: a million-triangle OBJ is about 60 MB.
pub const MAX_MESH_BYTES: u64 = 1 << 30;

/// The whole of `path`, refused with `InvalidData` once it is longer than `limit` bytes —
/// so that a device (`/dev/zero`) or a mistaken multi-gigabyte file given as an input
/// fails at once instead of filling the memory.
pub fn read_limited(path: &Path, limit: u64) -> std::io::Result<Vec<u8>> {
    let file = std::fs::File::open(path)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > limit {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("longer than the {limit} bytes allowed for this kind of file"),
        ));
    }
    Ok(bytes)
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
    let bytes = read_limited(path, MAX_MESH_BYTES).map_err(|e| load_error(path, e))?;
    let text = std::str::from_utf8(&bytes).map_err(|e| {
        load_error(
            path,
            format!("not a text OBJ file: byte {} is not UTF-8", e.valid_up_to()),
        )
    })?;
    check_obj(text).map_err(|reason| load_error(path, reason))?;
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ..Default::default()
    };
    // Materials are not read: a hull is its geometry.
    let (models, _) = tobj::load_obj_buf(&mut text.as_bytes(), &options, |_| {
        Err(tobj::LoadError::OpenFileFailed)
    })
    .map_err(|e| load_error(path, format!("OBJ: {e}")))?;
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

/// The geometry lines of an OBJ file, checked before tobj reads it (tobj renumbers the
/// vertices and says only "parse error"): every `v` has three finite numbers, every `f`
/// three or more corners whose vertex indices exist. Errors give the line, and the vertex
/// by its number in the file (1-based, as OBJ counts).
fn check_obj(text: &str) -> Result<(), String> {
    let mut vertices: i64 = 0;
    for (n, line) in text.lines().enumerate() {
        let at = n + 1;
        let mut words = line.split_whitespace();
        match words.next() {
            Some("v") => {
                vertices += 1;
                let xyz: Vec<&str> = words.take(3).collect();
                let values: Vec<f64> = xyz.iter().filter_map(|w| w.parse().ok()).collect();
                if values.len() < 3 {
                    return Err(format!(
                        "line {at}: vertex {vertices}: expected three numbers x y z, found `{}`",
                        line.trim()
                    ));
                }
                if !values.iter().all(|v| v.is_finite()) {
                    return Err(format!(
                        "line {at}: vertex {vertices} is not finite: ({}, {}, {})",
                        values[0], values[1], values[2]
                    ));
                }
            }
            Some("f") => {
                let corners: Vec<&str> = words.collect();
                if corners.len() < 3 {
                    return Err(format!(
                        "line {at}: a face needs three corners or more, found `{}`",
                        line.trim()
                    ));
                }
                for c in corners {
                    let index: i64 = c
                        .split('/')
                        .next()
                        .and_then(|i| i.parse().ok())
                        .ok_or_else(|| {
                            format!("line {at}: face corner `{c}` is not a vertex number")
                        })?;
                    // Negative indices count back from the last vertex defined.
                    let resolved = if index < 0 {
                        vertices + 1 + index
                    } else {
                        index
                    };
                    if !(1..=vertices).contains(&resolved) {
                        return Err(format!(
                            "line {at}: face corner `{c}` refers to vertex {resolved}, but vertices 1 to {vertices} are defined before it"
                        ));
                    }
                }
            }
            _ => {}
        }
    }
    Ok(())
}

/// The bytes of a binary STL file: an 80-byte header, a triangle count and 50 bytes per
/// triangle.
fn binary_stl_size(bytes: &[u8]) -> Option<(u32, usize)> {
    let count = u32::from_le_bytes(bytes.get(80..84)?.try_into().ok()?);
    Some((count, 84 + 50 * count as usize))
}

fn load_stl(path: &Path) -> Result<HullMesh, HullError> {
    let bytes = read_limited(path, MAX_MESH_BYTES).map_err(|e| load_error(path, e))?;
    let ascii = bytes.starts_with(b"solid") && bytes.windows(5).take(1024).any(|w| w == b"facet");
    if !ascii {
        match binary_stl_size(&bytes) {
            None => {
                return Err(load_error(
                    path,
                    format!(
                        "binary STL of {} bytes: shorter than its 84-byte header",
                        bytes.len()
                    ),
                ));
            }
            Some((count, expected)) if bytes.len() < expected => {
                return Err(load_error(
                    path,
                    format!(
                        "binary STL truncated: its header declares {count} triangles (84 + 50·{count} = {expected} bytes), the file has {} bytes",
                        bytes.len()
                    ),
                ));
            }
            Some(_) => {}
        }
    }
    let kind = if ascii { "ASCII STL" } else { "binary STL" };
    let stl = stl_io::read_stl(&mut std::io::Cursor::new(&bytes))
        .map_err(|e| load_error(path, format!("{kind}: {e}")))?;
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
