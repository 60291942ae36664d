//! The bundled pitcher, pan and plate: closed, outward, one piece, not self-intersecting, of the
//! documented size, and solid where the geometry says so.

mod common;

use common::assert_close;
use graspmc::assets::{self, Resolution};
use graspmc::geometry::TriangleMesh;
use graspmc::object::{GraspObject, ObjectOptions};
use nalgebra::Vector3;
use parry3d_f64::bounding_volume::Aabb;

/// Whether segment `p`–`q` passes through the interior of triangle `abc` (Möller–Trumbore,
/// with a margin so that touching does not count).
fn segment_crosses_triangle(p: &Vector3<f64>, q: &Vector3<f64>, [a, b, c]: &[Vector3<f64>; 3]) -> bool {
    const MARGIN: f64 = 1e-9;
    let direction = q - p;
    let (ab, ac) = (b - a, c - a);
    let h = direction.cross(&ac);
    let determinant = ab.dot(&h);
    if determinant.abs() < 1e-18 {
        return false; // parallel
    }
    let s = p - a;
    let u = s.dot(&h) / determinant;
    let k = s.cross(&ab);
    let v = direction.dot(&k) / determinant;
    let t = ac.dot(&k) / determinant;
    u > MARGIN && v > MARGIN && u + v < 1.0 - MARGIN && t > MARGIN && t < 1.0 - MARGIN
}

/// The pairs of triangles that share no vertex and yet cross each other.
fn self_intersections(mesh: &TriangleMesh) -> usize {
    let object = GraspObject::from_mesh(mesh.clone(), &ObjectOptions::default()).unwrap();
    let bvh = object.trimesh().bvh();
    let corners = |t: usize| mesh.triangle_corners(t);
    let mut crossings = 0;
    for (i, triangle) in mesh.triangles().iter().enumerate() {
        let here = corners(i);
        let bounds = Aabb::from_points(here.iter().map(|v| parry3d_f64::math::Vector::new(v.x, v.y, v.z)));
        for j in bvh.intersect_aabb(&bounds).map(|j| j as usize).filter(|&j| j > i) {
            let other = mesh.triangles()[j];
            if triangle.iter().any(|v| other.contains(v)) {
                continue;
            }
            let there = corners(j);
            let edges_cross = |from: &[Vector3<f64>; 3], into: &[Vector3<f64>; 3]| {
                (0..3).any(|e| segment_crosses_triangle(&from[e], &from[(e + 1) % 3], into))
            };
            if edges_cross(&here, &there) || edges_cross(&there, &here) {
                crossings += 1;
            }
        }
    }
    crossings
}

/// Closed, outward, one piece, no crossing triangles.
fn assert_sound(name: &str, mesh: &TriangleMesh) {
    let topology = mesh.topology();
    assert!(topology.is_watertight(), "{name}: {topology:?}");
    assert_eq!(topology.shells, 1, "{name}");
    assert!(mesh.signed_volume() > 0.0, "{name}");
    let welded = mesh.welded().unwrap();
    assert_eq!(
        (welded.vertices().len(), welded.triangles().len()),
        (mesh.vertices().len(), mesh.triangles().len()),
        "{name}: no duplicate vertex, no degenerate triangle"
    );
    assert_eq!(self_intersections(mesh), 0, "{name}");
}

fn check_points(name: &str, mesh: TriangleMesh, inside: &[[f64; 3]], outside: &[[f64; 3]]) {
    let object = GraspObject::from_mesh(mesh, &ObjectOptions::default()).unwrap();
    assert!(object.warnings().is_empty(), "{name}: {:?}", object.warnings());
    for point in inside {
        assert!(
            object.contains_point(&Vector3::from(*point)),
            "{name}: {point:?} should be inside"
        );
    }
    for point in outside {
        assert!(
            !object.contains_point(&Vector3::from(*point)),
            "{name}: {point:?} should be outside"
        );
    }
}

fn describe(name: &str, mesh: &TriangleMesh) {
    let bounds = mesh.bounds();
    eprintln!(
        "{name}: {} vertices, {} triangles, volume {:.4e} m³, bounds {:?} .. {:?}, centre of mass {:?}",
        mesh.vertices().len(),
        mesh.triangles().len(),
        mesh.signed_volume(),
        bounds.min.as_slice(),
        bounds.max.as_slice(),
        mesh.volume_centroid().unwrap().as_slice()
    );
}

#[test]
fn the_pitcher_is_a_sound_solid_of_the_documented_size() {
    let pitcher = assets::pitcher();
    describe("pitcher", &pitcher);
    assert_sound("pitcher", &pitcher);
    let bounds = pitcher.bounds();
    assert_close("pitcher base", bounds.min.z, 0.0, 0.0);
    assert_close(
        "pitcher height (rim lifted at the spout)",
        bounds.max.z,
        0.228,
        1e-4,
    );
    assert_close("pitcher belly (y)", bounds.extent().y, 0.136, 1e-4);
    assert_close("pitcher spout (+x)", bounds.max.x, 0.084, 1e-3);
    assert_close("pitcher handle (−x)", bounds.min.x, -0.111, 3e-3);
    assert!((2_000..=12_000).contains(&pitcher.triangles().len()));
    check_points(
        "pitcher",
        pitcher,
        &[
            [0.0, 0.066, 0.1],    // in the wall at the belly
            [0.0, 0.0, 0.004],    // in the bottom
            [0.0, -0.060, 0.2],   // in the wall at the neck
            [-0.1035, 0.0, 0.11], // in the middle of the handle
            [-0.064, 0.0, 0.165], // where the handle's upper root meets the wall
        ],
        &[
            [0.0, 0.0, 0.1],    // in the cavity
            [0.05, 0.0, 0.2],   // in the cavity under the spout
            [0.0, 0.0, -0.001], // below the base
            [-0.08, 0.0, 0.11], // between the handle and the wall
            [0.09, 0.0, 0.2],   // beyond the spout
            [0.0, 0.075, 0.1],  // beside the belly
        ],
    );
}

#[test]
fn the_pan_is_a_sound_solid_of_the_documented_size() {
    let pan = assets::pan();
    describe("pan", &pan);
    assert_sound("pan", &pan);
    let bounds = pan.bounds();
    assert_close("pan base", bounds.min.z, 0.0, 0.0);
    assert_close("pan diameter (y)", bounds.extent().y, 0.26, 1e-4);
    assert_close("pan rim (+x)", bounds.max.x, 0.13, 1e-4);
    // The handle leaves the wall 0.036 up, tilted 12°, 0.2 long.
    assert_close(
        "pan handle end (−x)",
        bounds.min.x,
        -0.13 - 0.2 * 12f64.to_radians().cos(),
        2e-3,
    );
    assert_close(
        "pan handle top",
        bounds.max.z,
        0.036 + 0.2 * 12f64.to_radians().sin(),
        8e-3,
    );
    assert!((2_000..=12_000).contains(&pan.triangles().len()));
    let handle_middle = [
        -0.13 - 0.1 * 12f64.to_radians().cos(),
        0.0,
        0.036 + 0.1 * 12f64.to_radians().sin(),
    ];
    check_points(
        "pan",
        pan,
        &[[0.05, 0.0, 0.0025], [0.0, 0.128, 0.03], handle_middle],
        &[
            [0.05, 0.0, 0.02],
            [0.0, 0.0, -0.001],
            [handle_middle[0], 0.0, handle_middle[2] + 0.012],
            [-0.2, 0.0, 0.0],
        ],
    );
}

#[test]
fn the_plate_is_a_sound_solid_of_the_documented_size() {
    let plate = assets::plate();
    describe("plate", &plate);
    assert_sound("plate", &plate);
    let bounds = plate.bounds();
    assert_close("plate base", bounds.min.z, 0.0, 0.0);
    assert_close("plate height", bounds.max.z, 0.019, 1e-4);
    assert_close("plate diameter", bounds.extent().x, 0.256, 1e-4);
    assert!((2_000..=12_000).contains(&plate.triangles().len()));
    check_points(
        "plate",
        plate,
        &[[0.03, 0.0, 0.002], [0.0, 0.126, 0.017], [-0.1, 0.0, 0.0103]],
        &[
            [0.03, 0.0, 0.005],
            [0.0, 0.0, -0.001],
            [-0.1, 0.0, 0.005],
            [0.0, 0.0, 0.01],
        ],
    );
}

#[test]
fn coarse_and_fine_resolutions_are_sound_too() {
    for resolution in [
        Resolution {
            segments: 3,
            step: 1.0,
        },
        Resolution {
            segments: 30,
            step: 0.005,
        },
        Resolution {
            segments: 100,
            step: f64::NAN,
        },
    ] {
        for (name, mesh) in [
            ("pitcher", assets::pitcher_with(&resolution)),
            ("pan", assets::pan_with(&resolution)),
            ("plate", assets::plate_with(&resolution)),
        ] {
            let topology = mesh.topology();
            assert!(
                topology.is_watertight() && topology.shells == 1,
                "{name} {resolution:?}: {topology:?}"
            );
            assert!(mesh.signed_volume() > 0.0, "{name} {resolution:?}");
        }
    }
    let coarsest = assets::plate_with(&Resolution {
        segments: 3,
        step: 1.0,
    });
    let clamped = assets::plate_with(&Resolution {
        segments: 16,
        step: 0.02,
    });
    assert_eq!(coarsest, clamped, "out-of-range values are clamped");
}

#[test]
fn the_meshes_are_written_as_obj_files_that_load_back() {
    let dir = tempfile::tempdir().unwrap();
    let written = assets::write_meshes(dir.path()).unwrap();
    let names: Vec<_> = written
        .iter()
        .map(|p| p.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["pitcher.obj", "pan.obj", "plate.obj"]);
    let loaded = TriangleMesh::load(&written[0], Vector3::repeat(1.0)).unwrap();
    let pitcher = assets::pitcher();
    assert_eq!(loaded.triangles(), pitcher.triangles());
    for (a, b) in loaded.vertices().iter().zip(pitcher.vertices()) {
        assert!((a - b).norm() < 1e-7);
    }
}
