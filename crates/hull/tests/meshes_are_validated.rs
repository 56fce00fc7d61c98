//! Broken meshes give clear errors, never panics; good ones load from OBJ and STL.

use aeolus_hull::load::{UpAxis, load_mesh, write_obj};
use aeolus_hull::mass::volume_integrals;
use aeolus_hull::{HullMesh, HullShape, Resolution};
use glam::DVec3;

fn cube() -> HullMesh {
    HullShape::Box {
        length: 2.0,
        beam: 2.0,
        depth: 2.0,
    }
    .mesh(Resolution {
        stations: 2,
        section_points: 8,
    })
    .unwrap()
}

fn reason(mesh: &HullMesh) -> String {
    mesh.validate(Some("test")).unwrap_err().to_string()
}

#[test]
fn each_defect_is_named() {
    let mut open = cube();
    open.triangles.pop();
    assert!(reason(&open).contains("open"), "{}", reason(&open));

    let mut flipped_one = cube();
    flipped_one.triangles[3].swap(1, 2);
    assert!(
        reason(&flipped_one).contains("winding"),
        "{}",
        reason(&flipped_one)
    );

    let mut inward = cube();
    inward.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    assert!(reason(&inward).contains("inward"), "{}", reason(&inward));

    let mut nan = cube();
    nan.vertices[2].y = f64::NAN;
    assert!(reason(&nan).contains("vertex 2"), "{}", reason(&nan));

    let mut out_of_range = cube();
    out_of_range.triangles[0][1] = 999;
    assert!(
        reason(&out_of_range).contains("999"),
        "{}",
        reason(&out_of_range)
    );

    let mut degenerate = cube();
    let t = degenerate.triangles[0];
    degenerate.vertices[t[1] as usize] = degenerate.vertices[t[0] as usize];
    assert!(
        reason(&degenerate).contains("degenerate"),
        "{}",
        reason(&degenerate)
    );
}

#[test]
fn absurd_scales_warn() {
    let tiny = cube().map(|v| v * 1e-3);
    let report = tiny.validate(None).unwrap();
    assert!(
        report.warnings.iter().any(|w| w.contains("unit")),
        "{:?}",
        report.warnings
    );
    assert!(cube().validate(None).unwrap().warnings.is_empty());
}

#[test]
fn obj_and_stl_round_trip_and_broken_files_fail_cleanly() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    let mesh = HullShape::Wigley {
        length: 12.0,
        beam: 4.0,
        draft: 1.2,
        depth: 2.5,
    }
    .mesh(Resolution::about(800))
    .unwrap();
    let obj = dir.join("w.obj");
    write_obj(&mesh, &obj, "test hull").unwrap();
    let back = load_mesh(&obj, UpAxis::Z, 1.0).unwrap();
    assert_eq!(back.len(), mesh.len());
    assert!((back.signed_volume() - mesh.signed_volume()).abs() < 1e-4 * mesh.signed_volume());

    // The same hull as a Y-up STL, in millimetres.
    let stl = dir.join("w.stl");
    let tris: Vec<stl_io::Triangle> = (0..mesh.len())
        .map(|t| {
            let c = mesh.corners(t).map(|v| {
                let y_up = DVec3::new(v.x, v.z, -v.y) * 1000.0;
                stl_io::Vertex::new([y_up.x as f32, y_up.y as f32, y_up.z as f32])
            });
            stl_io::Triangle {
                normal: stl_io::Normal::new([0.0, 0.0, 0.0]),
                vertices: c,
            }
        })
        .collect();
    stl_io::write_stl(&mut std::fs::File::create(&stl).unwrap(), tris.iter()).unwrap();
    let from_stl = load_mesh(&stl, UpAxis::Y, 1e-3).unwrap();
    let (a, b) = (volume_integrals(&from_stl), volume_integrals(&mesh));
    assert!((a.volume - b.volume).abs() < 1e-4 * b.volume);
    assert!((a.centroid - b.centroid).length() < 1e-4);

    std::fs::write(dir.join("bad.obj"), "v 0 0 0\nv 1 0 0\nf 1 2 3\n").unwrap();
    let err = load_mesh(&dir.join("bad.obj"), UpAxis::Z, 1.0)
        .unwrap_err()
        .to_string();
    assert!(err.contains("bad.obj"), "{err}");
    std::fs::write(dir.join("garbage.stl"), "solid nothing\nfacet oops\n").unwrap();
    assert!(load_mesh(&dir.join("garbage.stl"), UpAxis::Z, 1.0).is_err());
    assert!(load_mesh(&dir.join("missing.obj"), UpAxis::Z, 1.0).is_err());
    assert!(
        load_mesh(&dir.join("w.ply"), UpAxis::Z, 1.0)
            .unwrap_err()
            .to_string()
            .contains(".obj")
    );
}

#[test]
fn the_wigley_hull_displaces_four_ninths_of_lbt() {
    let (l, b, t) = (100.0, 16.0, 6.0);
    let mesh = HullShape::Wigley {
        length: l,
        beam: b,
        draft: t,
        depth: 10.0,
    }
    .mesh(Resolution {
        stations: 60,
        section_points: 40,
    })
    .unwrap();
    let wp = aeolus_hull::hydrostatics::waterplane(&mesh, t);
    let exact = 4.0 / 9.0 * l * b * t;
    // Polygonal sections and the 2 % end clamp cut a little volume.
    assert!(
        (wp.volume - exact).abs() < 0.02 * exact,
        "{} vs {exact}",
        wp.volume
    );
    // Waterplane of y = B/2·(1 − ξ²): area 2/3·L·B.
    assert!(
        (wp.area - 2.0 / 3.0 * l * b).abs() < 0.02 * l * b,
        "{}",
        wp.area
    );
}

#[test]
fn broken_files_say_what_is_wrong_and_where() {
    let scratch = tempfile::tempdir().unwrap();
    let dir = scratch.path().to_path_buf();
    let load = |name: &str, bytes: &[u8]| {
        let path = dir.join(name);
        std::fs::write(&path, bytes).unwrap();
        load_mesh(&path, UpAxis::Z, 1.0).unwrap_err().to_string()
    };
    // The cube as OBJ, with its eighth vertex (line 9, after the comment lines) NaN: the
    // error numbers the vertex as the file does, not as the loader reorders it.
    let cube_path = dir.join("cube.obj");
    write_obj(&cube(), &cube_path, "cube").unwrap();
    let text = std::fs::read_to_string(&cube_path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    let eighth = lines
        .iter()
        .enumerate()
        .filter(|(_, l)| l.starts_with("v "))
        .nth(7)
        .map(|(i, _)| i)
        .unwrap();
    lines[eighth] = "v 1.0 nan 0.5".into();
    let err = load("nan.obj", lines.join("\n").as_bytes());
    assert!(
        err.contains(&format!("line {}", eighth + 1)) && err.contains("vertex 8 is not finite"),
        "{err}"
    );
    // A face that names a vertex not defined, a vertex with two coordinates, binary bytes.
    let err = load("face.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 7\n");
    assert!(err.contains("line 4") && err.contains("vertex 7"), "{err}");
    let err = load("short.obj", b"v 0 0 0\nv 1 0\n");
    assert!(err.contains("line 2") && err.contains("vertex 2"), "{err}");
    let garbage: Vec<u8> = (0..4096u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 24) as u8)
        .collect();
    let err = load("garbage.obj", &garbage);
    assert!(err.contains("UTF-8") || err.contains("line"), "{err}");
    // A binary STL cut short: how many triangles it declares and how many bytes it has.
    let stl = dir.join("w.stl");
    let tris: Vec<stl_io::Triangle> = (0..cube().len())
        .map(|t| stl_io::Triangle {
            normal: stl_io::Normal::new([0.0, 0.0, 0.0]),
            vertices: cube()
                .corners(t)
                .map(|v| stl_io::Vertex::new([v.x as f32, v.y as f32, v.z as f32])),
        })
        .collect();
    stl_io::write_stl(&mut std::fs::File::create(&stl).unwrap(), tris.iter()).unwrap();
    let whole = std::fs::read(&stl).unwrap();
    let err = load("cut.stl", &whole[..whole.len() - 30]);
    let count = tris.len();
    assert!(
        err.contains("truncated") && err.contains(&format!("{count} triangles")),
        "{err}"
    );
    let err = load("tiny.stl", b"\x00\x01");
    assert!(err.contains("84-byte header"), "{err}");
}
