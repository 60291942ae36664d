//! The hostile-file corpus of `tests/data/hostile` (also read by `ffi-tests/test_hostile_files.c`)
//! through the Rust loaders, the gripper URDF loader and the mesh loader, plus files generated
//! here: XML nested 100,000 elements deep. Each must be an error naming the file and the fault,
//! returned fast, without a panic, an abort or a stack overflow.

use std::path::{Path, PathBuf};

use graspmc::geometry::{MAX_XML_DEPTH, TriangleMesh};
use graspmc::gripper::{GripperModel, UrdfOptions};
use nalgebra::Vector3;

fn hostile(name: &str) -> PathBuf {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/hostile")).join(name)
}

/// The error of loading `path` (a URDF by its extension, else a mesh), which must fail.
fn load_error(path: &Path) -> String {
    let result = if path.extension().is_some_and(|e| e == "urdf") {
        GripperModel::from_urdf_file(path, &UrdfOptions::default())
            .map(drop)
            .map_err(|e| e.to_string())
    } else {
        TriangleMesh::load(path, Vector3::repeat(1.0))
            .map(drop)
            .map_err(|e| e.to_string())
    };
    result.expect_err(&format!("{} loaded", path.display()))
}

/// Every file of the corpus that must fail, with a phrase its error must contain.
const CORPUS: [(&str, &str); 32] = [
    ("garbage.stl", "binary STL header announces"),
    ("garbage.obj", "no (non-degenerate) triangles"),
    ("garbage.dae", "malformed"),
    ("garbage.urdf", "not UTF-8 text"),
    ("empty.stl", "too short for a binary STL"),
    ("empty.obj", "no (non-degenerate) triangles"),
    ("empty.dae", "malformed"),
    ("empty.urdf", "malformed"),
    ("stl_claims_1gib.stl", "announces 21474836 triangles"),
    (
        "stl_claims_2pow32_triangles.stl",
        "announces 4294967295 triangles",
    ),
    ("stl_shorter_than_header.stl", "too short for a binary STL"),
    ("stl_ascii_truncated.stl", "malformed"),
    ("obj_index_out_of_range.obj", "face index out of bounds"),
    ("obj_negative_index.obj", "face index out of bounds"),
    ("obj_zero_index.obj", "face index out of bounds"),
    ("obj_nan_vertex.obj", "NaN or infinite"),
    ("obj_infinite_vertex.obj", "NaN or infinite"),
    ("obj_no_faces.obj", "no (non-degenerate) triangles"),
    ("dae_truncated.dae", "malformed"),
    ("dae_mismatched_tags.dae", "malformed"),
    ("urdf_truncated.urdf", "malformed"),
    ("urdf_not_a_robot.urdf", "no links"),
    ("urdf_missing_mesh.urdf", "meshes/no_such_finger.stl"),
    (
        "urdf_escaping_missing_mesh.urdf",
        "hostile/../../escaped/no_such_finger.stl",
    ),
    ("urdf_garbage_mesh.urdf", "garbage.stl"),
    ("urdf_lying_stl_mesh.urdf", "announces 4294967295 triangles"),
    ("urdf_unknown_link.urdf", "unknown child link `ghost`"),
    ("urdf_cycle.urdf", "loop"),
    ("urdf_detached_cycle.urdf", "loop"),
    ("urdf_nan_origin.urdf", "NaN or infinite"),
    ("urdf_infinite_box.urdf", "box size"),
    ("urdf_mimic_cycle.urdf", "cycle"),
];

#[test]
fn every_hostile_file_is_an_error_naming_the_file_and_the_fault() {
    for (name, reason) in CORPUS {
        let error = load_error(&hostile(name));
        assert!(error.contains(name) && error.contains(reason), "{name}: {error}");
    }
}

#[test]
fn a_mesh_path_escaping_the_urdf_folder_is_resolved_as_written() {
    let model = GripperModel::from_urdf_file(&hostile("urdf_escaping_mesh.urdf"), &UrdfOptions::default());
    assert!(model.is_ok(), "{:?}", model.err());
}

/// `prefix`, `depth` nested `<element>`s and their end tags, `suffix`.
fn nested(prefix: &str, element: &str, depth: usize, suffix: &str) -> String {
    format!(
        "{prefix}{}{}{suffix}",
        format!("<{element}>").repeat(depth),
        format!("</{element}>").repeat(depth)
    )
}

#[test]
fn xml_nested_100000_deep_is_refused_without_overflowing_the_stack() {
    let folder = tempfile::tempdir().unwrap();
    let urdf = folder.path().join("deep.urdf");
    let dae = folder.path().join("deep.dae");
    std::fs::write(
        &urdf,
        nested(
            "<robot name=\"deep\"><link name=\"palm\">",
            "x",
            100_000,
            "</link></robot>",
        ),
    )
    .unwrap();
    std::fs::write(
        &dae,
        nested("<COLLADA version=\"1.4.1\">", "node", 100_000, "</COLLADA>"),
    )
    .unwrap();
    for path in [&urdf, &dae] {
        let error = load_error(path);
        assert!(
            error.contains(&format!("nested more than {MAX_XML_DEPTH} deep")),
            "{error}"
        );
    }
    // At the bound, nesting alone is no error: the parser reports what it finds.
    std::fs::write(
        &urdf,
        nested(
            "<robot name=\"deep\"><link name=\"palm\">",
            "x",
            MAX_XML_DEPTH - 2,
            "</link></robot>",
        ),
    )
    .unwrap();
    let model = GripperModel::from_urdf_file(&urdf, &UrdfOptions::default());
    assert!(model.is_ok(), "{:?}", model.err());
}
