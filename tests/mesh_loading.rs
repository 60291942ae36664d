//! Loading real and hand-made mesh files: welding, scale, formats, and every kind of bad input.

mod common;

use std::path::Path;
use std::time::{Duration, Instant};

use common::shared_data;
use graspmc::geometry::{MeshErrorKind, TriangleMesh};
use nalgebra::Vector3;
use tempfile::TempDir;

fn unit() -> Vector3<f64> {
    Vector3::repeat(1.0)
}

fn relative_error(value: f64, expected: f64) -> f64 {
    ((value - expected) / expected).abs()
}

/// One binary STL triangle record (normal, three corners, attribute bytes).
fn stl_triangle(corners: [[f32; 3]; 3]) -> Vec<u8> {
    let mut bytes = Vec::new();
    for v in [[0.0; 3]].iter().chain(&corners) {
        for c in v {
            bytes.extend_from_slice(&c.to_le_bytes());
        }
    }
    bytes.extend_from_slice(&[0, 0]);
    bytes
}

fn binary_stl(announced: u32, triangles: &[[[f32; 3]; 3]]) -> Vec<u8> {
    let mut bytes = vec![b' '; 80];
    bytes.extend_from_slice(&announced.to_le_bytes());
    for &t in triangles {
        bytes.extend(stl_triangle(t));
    }
    bytes
}

const TETRAHEDRON: [[[f32; 3]; 3]; 4] = [
    [[0.0, 0.0, 0.0], [0.0, 1.0, 0.0], [1.0, 0.0, 0.0]],
    [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]],
    [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, 1.0, 0.0]],
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
];

fn load_error(dir: &TempDir, name: &str, bytes: &[u8]) -> String {
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    let started = Instant::now();
    let error = TriangleMesh::load(&path, unit()).expect_err(name);
    assert!(
        started.elapsed() < Duration::from_secs(2),
        "{name} took {:?}",
        started.elapsed()
    );
    let message = error.to_string();
    eprintln!("{message}");
    assert!(message.contains(name), "the error names the file: {message}");
    message
}

#[test]
fn the_ycb_pitcher_welds_to_a_closed_manifold_with_the_measured_mass_properties() {
    let Some(data) = shared_data() else { return };
    let mesh = TriangleMesh::load(&data.join("objects/019_pitcher_base.obj"), unit()).unwrap();
    assert_eq!(mesh.vertices().len(), 7_864);
    assert_eq!(mesh.triangles().len(), 15_728);
    let topology = mesh.topology();
    assert!(topology.is_watertight(), "{topology:?}");
    assert_eq!(topology.shells, 1);
    assert!(
        relative_error(mesh.signed_volume(), 2.547e-3) < 1e-3,
        "{}",
        mesh.signed_volume()
    );
    let center = mesh.volume_centroid().unwrap();
    for (value, expected) in center.iter().zip([-0.01297, -0.01283, -0.02139]) {
        assert!(relative_error(*value, expected) < 1e-3, "{center:?}");
    }
}

#[test]
fn every_object_mesh_loads() {
    let Some(data) = shared_data() else { return };
    for (name, triangles) in [
        ("019_pitcher_base.obj", 15_728),
        ("024_bowl.obj", 15_728),
        ("drake_plate_8in.obj", 896),
    ] {
        let mesh = TriangleMesh::load(&data.join("objects").join(name), unit()).unwrap();
        assert_eq!(mesh.triangles().len(), triangles, "{name}");
        let topology = mesh.topology();
        assert!(topology.is_watertight(), "{name}: {topology:?}");
        assert_eq!(topology.shells, 1, "{name}");
        assert!(mesh.signed_volume() > 0.0, "{name}");
    }
    // The V-HACD decomposition: 32 convex parts, some touching along shared edges, so welding
    // joins them into 13 pieces with 25 edges of four triangles each; no border anywhere.
    let vhacd =
        TriangleMesh::load(&data.join("objects/019_pitcher_base_collision_vhacd.obj"), unit()).unwrap();
    assert_eq!(vhacd.triangles().len(), 2_476);
    let topology = vhacd.topology();
    assert_eq!(
        (
            topology.boundary_edges,
            topology.non_manifold_edges,
            topology.inconsistent_edges,
            topology.shells
        ),
        (0, 25, 0, 13)
    );
}

/// The triangles of a file as mesh-loader reads them, and how many of them are degenerate
/// once equal vertices are merged (a repeated corner or exactly zero area).
fn raw_and_degenerate_triangles(path: &Path) -> (usize, usize) {
    let scene = mesh_loader::Loader::default()
        .merge_meshes(true)
        .load(path)
        .unwrap();
    let mesh = &scene.meshes[0];
    let degenerate = mesh
        .faces
        .iter()
        .filter(|face| {
            let [a, b, c] = face.map(|i| Vector3::from(mesh.vertices[i as usize]).cast::<f64>());
            a == b || b == c || a == c || (b - a).cross(&(c - a)) == Vector3::zeros()
        })
        .count();
    (mesh.faces.len(), degenerate)
}

#[test]
fn every_gripper_mesh_in_meshes_tsv_loads_with_its_triangle_count() {
    let Some(data) = shared_data() else { return };
    let table = std::fs::read_to_string(data.join("MESHES.tsv")).unwrap();
    let mut checked = 0;
    for row in table.lines().skip(1).filter(|row| row.starts_with("grippers/")) {
        let fields: Vec<&str> = row.split('\t').collect();
        let (path, triangles) = (fields[0], fields[1].parse::<usize>().unwrap());
        let extent: Vec<f64> = fields[4].split(' ').map(|v| v.parse().unwrap()).collect();
        let mesh = TriangleMesh::load(&data.join(path), unit()).unwrap_or_else(|e| panic!("{e}"));
        let (raw, degenerate) = raw_and_degenerate_triangles(&data.join(path));
        assert_eq!(raw, triangles, "{path}");
        assert_eq!(
            mesh.triangles().len(),
            raw - degenerate,
            "{path}: only degenerate triangles are dropped"
        );
        if degenerate > 0 {
            eprintln!("{path}: {degenerate} degenerate triangles dropped");
        }
        let measured = mesh.bounds().extent();
        for (axis, listed) in extent.iter().enumerate() {
            // The table rounds to 3 significant digits.
            assert!(
                relative_error(measured[axis], *listed) < 6e-3,
                "{path}: {measured:?} vs {extent:?}"
            );
        }
        checked += 1;
    }
    assert_eq!(checked, 47);
}

#[test]
fn a_robotiq_collada_mesh_in_millimetres_is_scaled_to_metres() {
    let Some(data) = shared_data() else { return };
    let path = data.join("grippers/robotiq_2f_85/meshes/collision/robotiq_arg2f_85_inner_finger.dae");
    let in_file_units = TriangleMesh::load(&path, unit()).unwrap();
    let in_metres = TriangleMesh::load(&path, Vector3::repeat(0.001)).unwrap();
    let extent = in_metres.bounds().extent();
    for (axis, expected) in [0.015, 0.0299, 0.0505].into_iter().enumerate() {
        assert!(relative_error(extent[axis], expected) < 5e-3, "{extent:?}");
    }
    assert!((in_file_units.bounds().extent() * 0.001 - extent).norm() < 1e-9);
    assert_eq!(in_file_units.triangles(), in_metres.triangles());
}

#[test]
fn ascii_and_binary_stl_give_the_same_welded_tetrahedron() {
    let dir = tempfile::tempdir().unwrap();
    let mut ascii = String::from("solid tetrahedron\n");
    for corners in TETRAHEDRON {
        ascii.push_str("  facet normal 0 0 0\n    outer loop\n");
        for [x, y, z] in corners {
            ascii.push_str(&format!("      vertex {x} {y} {z}\n"));
        }
        ascii.push_str("    endloop\n  endfacet\n");
    }
    ascii.push_str("endsolid tetrahedron\n");
    let ascii_path = dir.path().join("tetrahedron.STL");
    std::fs::write(&ascii_path, ascii).unwrap();
    let binary_path = dir.path().join("tetrahedron_binary.stl");
    std::fs::write(&binary_path, binary_stl(4, &TETRAHEDRON)).unwrap();
    let from_ascii = TriangleMesh::load(&ascii_path, unit()).unwrap();
    let from_binary = TriangleMesh::load(&binary_path, unit()).unwrap();
    assert_eq!(from_ascii, from_binary);
    assert_eq!(
        (from_ascii.vertices().len(), from_ascii.triangles().len()),
        (4, 4)
    );
    assert!(from_ascii.topology().is_watertight());
    assert!((from_ascii.signed_volume() - 1.0 / 6.0).abs() < 1e-12);
}

#[test]
fn a_negative_scale_mirrors_and_keeps_the_mesh_outward() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("tetrahedron.stl");
    std::fs::write(&path, binary_stl(4, &TETRAHEDRON)).unwrap();
    let mirrored = TriangleMesh::load(&path, Vector3::new(-2.0, 1.0, 1.0)).unwrap();
    assert!((mirrored.signed_volume() - 2.0 / 6.0).abs() < 1e-12);
    assert!(mirrored.topology().is_watertight());
    assert_eq!(mirrored.bounds().min, Vector3::new(-2.0, 0.0, 0.0));
}

#[test]
fn an_obj_with_colours_and_missing_materials_loads() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("coloured.obj");
    // Materials are never read, not even an endless one.
    let text = "mtllib ./missing.mtl\nmtllib ../../../../../../../dev/zero\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 0 0 1 1 1 1\n\
                usemtl nowhere\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    std::fs::write(&path, text).unwrap();
    let mesh = TriangleMesh::load(&path, unit()).unwrap();
    assert_eq!((mesh.vertices().len(), mesh.triangles().len()), (4, 4));
    assert!((mesh.signed_volume() - 1.0 / 6.0).abs() < 1e-12);
}

#[test]
fn a_missing_file_names_the_path_and_the_system_reason() {
    let path = Path::new("/nonexistent/graspmc/part.stl");
    let error = TriangleMesh::load(path, unit()).unwrap_err();
    assert!(matches!(error.kind(), MeshErrorKind::Read(_)));
    assert_eq!(error.path(), Some(path));
    let message = error.to_string();
    assert!(
        message.contains("/nonexistent/graspmc/part.stl") && message.contains("No such file"),
        "{message}"
    );
}

#[test]
fn a_directory_and_an_unknown_extension_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let folder = dir.path().join("looks_like.stl");
    std::fs::create_dir(&folder).unwrap();
    let error = TriangleMesh::load(&folder, unit()).unwrap_err();
    assert!(error.to_string().contains("not a regular file"), "{error}");
    // A device behind a mesh-like name would never end: only regular files are read.
    #[cfg(unix)]
    {
        let endless = dir.path().join("endless.stl");
        std::os::unix::fs::symlink("/dev/zero", &endless).unwrap();
        let error = TriangleMesh::load(&endless, unit()).unwrap_err();
        assert!(error.to_string().contains("not a regular file"), "{error}");
    }
    let ply = dir.path().join("model.ply");
    std::fs::write(&ply, "ply\n").unwrap();
    let error = TriangleMesh::load(&ply, unit()).unwrap_err();
    assert!(error.to_string().contains("`.ply`"), "{error}");
}

#[test]
fn hostile_stl_files_fail_fast_with_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    // A header announcing a billion triangles in a 134-byte file.
    let message = load_error(&dir, "billion.stl", &binary_stl(1_000_000_000, &TETRAHEDRON[..1]));
    assert!(message.contains("1000000000 triangles"), "{message}");
    // Cut in the middle of the last triangle, and cut exactly after one of four.
    let mut truncated = binary_stl(4, &TETRAHEDRON);
    truncated.truncate(truncated.len() - 7);
    assert!(load_error(&dir, "truncated.stl", &truncated).contains("announces 4 triangles"));
    let mut short = binary_stl(4, &TETRAHEDRON);
    short.truncate(84 + 50);
    load_error(&dir, "short.stl", &short);
    // Random bytes, and bytes too short for a header.
    let garbage: Vec<u8> = (0..1000u32)
        .map(|i| (i.wrapping_mul(2_654_435_761) >> 13) as u8)
        .collect();
    load_error(&dir, "garbage.stl", &garbage);
    load_error(&dir, "tiny.stl", b"\x01\x02");
    // A malformed ASCII file.
    let message = load_error(
        &dir,
        "broken_ascii.stl",
        b"solid x\n facet normal 0 0 0\n outer loop\n vertex 1 2\n",
    );
    assert!(message.contains("malformed"), "{message}");
    // An empty but well-formed file has no triangles.
    assert!(load_error(&dir, "empty.stl", &binary_stl(0, &[])).contains("no (non-degenerate) triangles"));
}

#[test]
fn nan_and_infinite_coordinates_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let mut triangles = TETRAHEDRON;
    triangles[2][1][0] = f32::NAN;
    let message = load_error(&dir, "nan.stl", &binary_stl(4, &triangles));
    assert!(message.contains("vertex 7 has a NaN"), "{message}");
    triangles[2][1][0] = f32::INFINITY;
    load_error(&dir, "infinite.stl", &binary_stl(4, &triangles));
    let message = load_error(&dir, "nan.obj", b"v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
    assert!(message.contains("NaN") || message.contains("float"), "{message}");
    // Finite in the file, infinite once scaled.
    let path = dir.path().join("large.stl");
    let large = TETRAHEDRON.map(|t| t.map(|v| v.map(|c| 10.0 * c)));
    std::fs::write(&path, binary_stl(4, &large)).unwrap();
    let error = TriangleMesh::load(&path, Vector3::repeat(1e308)).unwrap_err();
    assert!(
        matches!(error.kind(), MeshErrorKind::NonFiniteVertex { .. }),
        "{error}"
    );
}

#[test]
fn bad_obj_files_are_errors() {
    let dir = tempfile::tempdir().unwrap();
    let message = load_error(&dir, "out_of_range.obj", b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
    assert!(message.contains("out of bounds"), "{message}");
    load_error(&dir, "no_faces.obj", b"v 0 0 0\nv 1 0 0\n");
    load_error(&dir, "bad_number.obj", b"v 0 zero 0\n");
    load_error(&dir, "binary.obj", &[0xff, 0xfe, 0x00, 0x76, 0x20, 0x80, 0x81]);
}

#[test]
fn hostile_collada_files_are_errors_not_aborts_or_panics() {
    let dir = tempfile::tempdir().unwrap();
    let document = |body: &str| {
        format!(
            r##"<?xml version="1.0"?><COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1"><library_geometries><geometry id="g"><mesh>{body}</mesh></geometry></library_geometries><library_visual_scenes><visual_scene id="s"><node><instance_geometry url="#g"/></node></visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>"##
        )
    };
    let positions = |count: &str, accessor: &str| {
        format!(
            r##"<source id="p"><float_array id="pa" count="{count}">0 0 0 1 0 0 0 1 0</float_array><technique_common><accessor source="#pa" count="{accessor}" stride="3"><param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common></source><vertices id="v"><input semantic="POSITION" source="#p"/></vertices>"##
        )
    };
    let triangles = |vertices: &str, p: &str| {
        format!(
            r##"<triangles count="1"><input semantic="VERTEX" source="#{vertices}" offset="0"/><p>{p}</p></triangles>"##
        )
    };
    let valid = document(&(positions("9", "3") + &triangles("v", "0 1 2")));
    let path = dir.path().join("valid.dae");
    std::fs::write(&path, &valid).unwrap();
    assert_eq!(TriangleMesh::load(&path, unit()).unwrap().triangles().len(), 1);

    let cases = [
        (
            "huge_array.dae",
            document(&(positions("4000000000", "3") + &triangles("v", "0 1 2"))),
        ),
        (
            "accessor_past_array.dae",
            document(&(positions("9", "300") + &triangles("v", "0 1 2"))),
        ),
        (
            "dangling_vertices.dae",
            document(&(positions("9", "3") + &triangles("elsewhere", "0 1 2"))),
        ),
        (
            "index_out_of_range.dae",
            document(&(positions("9", "3") + &triangles("v", "0 1 7"))),
        ),
        ("garbage.dae", "<COLLADA><<<>>>\u{0}".to_string()),
    ];
    for (name, text) in cases {
        load_error(&dir, name, text.as_bytes());
    }
}

#[test]
fn from_arrays_validates_its_input() {
    let vertices = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0];
    let mesh = TriangleMesh::from_arrays(&vertices, &[0, 1, 2]).unwrap();
    assert_eq!(mesh.vertices()[1], Vector3::new(1.0, 0.0, 0.0));
    assert_eq!(mesh.triangles(), &[[0, 1, 2]]);
    let kind_of = |vertices: &[f64], indices: &[u32]| {
        let error = TriangleMesh::from_arrays(vertices, indices).unwrap_err();
        assert!(error.path().is_none());
        error.kind().to_string()
    };
    assert!(kind_of(&vertices[..8], &[0, 1, 2]).contains("vertex array has 8 entries"));
    assert!(kind_of(&vertices, &[0, 1]).contains("index array has 2 entries"));
    assert!(kind_of(&vertices, &[]).contains("no (non-degenerate) triangles"));
    assert!(
        kind_of(&vertices, &[0, 1, 2, 2, 1, 3])
            .contains("triangle 1 refers to vertex 3, but there are only 3")
    );
    let mut nan = vertices;
    nan[4] = f64::NAN;
    assert!(kind_of(&nan, &[0, 1, 2]).contains("vertex 1 has a NaN"));
    nan[4] = f64::NEG_INFINITY;
    assert!(kind_of(&nan, &[0, 1, 2]).contains("vertex 1"));
}
