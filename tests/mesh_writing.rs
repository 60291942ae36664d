//! Writing OBJ and STL: the text format, exact round trips through the loader, atomic saves.

mod common;

use common::shared_data;
use graspmc::geometry::{MeshErrorKind, TriangleMesh};
use nalgebra::Vector3;

fn unit() -> Vector3<f64> {
    Vector3::repeat(1.0)
}

fn tetrahedron() -> TriangleMesh {
    TriangleMesh::from_arrays(
        &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.25],
        &[0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3],
    )
    .unwrap()
}

#[test]
fn obj_text_has_vertices_then_one_based_faces() {
    let mut text = Vec::new();
    tetrahedron().write_obj(&mut text).unwrap();
    let expected = "# graspmc: 4 vertices, 4 triangles\n\
                    v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 0.25\n\
                    f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    assert_eq!(String::from_utf8(text).unwrap(), expected);
}

#[test]
fn the_ycb_pitcher_round_trips_exactly_through_obj_and_stl() {
    let Some(data) = shared_data() else { return };
    let pitcher = TriangleMesh::load(&data.join("objects/019_pitcher_base.obj"), unit()).unwrap();
    let dir = tempfile::tempdir().unwrap();
    // Its coordinates came from f32, so writing and reading them again loses nothing.
    for name in ["pitcher.obj", "pitcher.stl"] {
        let path = dir.path().join(name);
        if name.ends_with(".obj") {
            pitcher.save_obj(&path).unwrap();
        } else {
            pitcher.save_stl(&path).unwrap();
        }
        let loaded = TriangleMesh::load(&path, unit()).unwrap();
        assert_eq!(loaded, pitcher, "{name}");
    }
}

#[test]
fn saving_is_atomic_and_replaces_an_existing_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mesh.obj");
    std::fs::write(&path, "old content").unwrap();
    tetrahedron().save_obj(&path).unwrap();
    assert_eq!(
        TriangleMesh::load(&path, unit()).unwrap(),
        tetrahedron().welded().unwrap()
    );
    let leftovers: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(leftovers, ["mesh.obj"], "no temporary file is left behind");
}

#[test]
fn saving_into_a_missing_folder_fails_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("no/such/folder/mesh.stl");
    let error = tetrahedron().save_stl(&path).unwrap_err();
    assert!(matches!(error.kind(), MeshErrorKind::Write(_)));
    assert!(error.to_string().contains("no/such/folder/mesh.stl"), "{error}");
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}

#[test]
fn binary_stl_holds_84_plus_50_bytes_per_triangle() {
    let mut bytes = Vec::new();
    tetrahedron().write_stl(&mut bytes).unwrap();
    assert_eq!(bytes.len(), 84 + 50 * 4);
    assert_eq!(u32::from_le_bytes(bytes[80..84].try_into().unwrap()), 4);
    // The first facet's normal: triangle (0, 2, 1) lies in z = 0 and faces −z.
    let normal: Vec<f32> = bytes[84..96]
        .chunks(4)
        .map(|c| f32::from_le_bytes(c.try_into().unwrap()))
        .collect();
    assert_eq!(normal, [0.0, 0.0, -1.0]);
}
