//! Building grasp objects: mass properties against hand values and parry's, warnings for the
//! meshes that are accepted with reservations, errors for those that are not, thread sharing.

mod common;

use std::sync::Arc;

use common::{cube_mesh, shared_data};
use graspmc::geometry::{TriangleMesh, from_parry_vector};
use graspmc::object::{GraspObject, ObjectError, ObjectOptions};
use graspmc::pose::Pose;
use nalgebra::Vector3;
use parry3d_f64::shape::{Shape, TriMeshFlags};

/// The cube [0, side]³ as 8 vertices and 12 outward triangles, the first two its bottom face.
fn cube(side: f64) -> TriangleMesh {
    cube_mesh(side, &Pose::from_translation(Vector3::repeat(side / 2.0)))
}

/// parry's mesh is index for index the object's.
fn assert_same_as_parry(object: &GraspObject) {
    let parry_vertices: Vec<Vector3<f64>> = object
        .trimesh()
        .vertices()
        .iter()
        .map(|v| from_parry_vector(*v))
        .collect();
    assert_eq!(parry_vertices, object.mesh().vertices());
    assert_eq!(object.trimesh().indices(), object.mesh().triangles());
}

fn build(mesh: TriangleMesh) -> GraspObject {
    let object = GraspObject::from_mesh(mesh, &ObjectOptions::default()).unwrap();
    assert_same_as_parry(&object);
    object
}

fn close(a: &Vector3<f64>, b: &Vector3<f64>, tolerance: f64) -> bool {
    (a - b).norm() <= tolerance
}

#[test]
fn the_unit_cube_by_hand() {
    let object = build(cube(1.0));
    assert!(object.warnings().is_empty(), "{:?}", object.warnings());
    assert!((object.volume().unwrap() - 1.0).abs() < 1e-15);
    assert!(close(&object.center_of_mass(), &Vector3::repeat(0.5), 1e-15));
    assert!((object.torque_scale() - 3f64.sqrt() / 2.0).abs() < 1e-15);
    assert!((object.bounding_radius() - 3f64.sqrt()).abs() < 1e-15);
    assert_eq!(object.bounds().extent(), Vector3::repeat(1.0));
    assert!(object.contains_point(&Vector3::new(0.5, 0.5, 0.5)));
    assert!(object.contains_point(&Vector3::new(0.99, 0.01, 0.5)));
    assert!(!object.contains_point(&Vector3::new(1.5, 0.5, 0.5)));
    assert!(!object.contains_point(&Vector3::new(0.5, -0.01, 0.5)));
    let flags = object.trimesh().flags();
    assert!(flags.contains(TriMeshFlags::ORIENTED | TriMeshFlags::FIX_INTERNAL_EDGES));
}

#[test]
fn the_unit_scale_converts_to_metres() {
    let in_millimetres = GraspObject::from_mesh(cube(100.0), &ObjectOptions { unit_scale: 0.001 }).unwrap();
    assert!((in_millimetres.volume().unwrap() - 1e-3).abs() < 1e-15);
    assert!(close(
        &in_millimetres.center_of_mass(),
        &Vector3::repeat(0.05),
        1e-15
    ));
    for unit_scale in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let error = GraspObject::from_mesh(cube(1.0), &ObjectOptions { unit_scale }).unwrap_err();
        assert!(matches!(error, ObjectError::InvalidUnitScale(_)), "{error}");
    }
}

#[test]
fn a_triangle_soup_is_welded_before_anything_else() {
    let (vertices, triangles) = cube(1.0).into_parts();
    let soup: Vec<Vector3<f64>> = triangles
        .iter()
        .flatten()
        .map(|&i| vertices[i as usize])
        .collect();
    let indices = (0..soup.len() as u32).collect::<Vec<_>>();
    let soup_triangles = indices.chunks(3).map(|t| [t[0], t[1], t[2]]).collect();
    let object = build(TriangleMesh::from_parts(soup, soup_triangles).unwrap());
    assert!(object.warnings().is_empty(), "{:?}", object.warnings());
    assert_eq!(object.mesh().vertices().len(), 8);
    assert!(object.contains_point(&Vector3::new(0.25, 0.5, 0.75)));
}

#[test]
fn a_cube_with_a_face_removed_is_accepted_with_a_warning() {
    let (vertices, triangles) = cube(1.0).into_parts();
    let open = TriangleMesh::from_parts(vertices, triangles[2..].to_vec()).unwrap();
    let object = build(open);
    assert_eq!(object.warnings().len(), 1);
    assert!(
        object.warnings()[0].contains("mesh is not watertight: 4 boundary edges"),
        "{:?}",
        object.warnings()
    );
    assert_eq!(object.volume(), None);
    // Without the bottom face: the centroid of five unit squares.
    assert!(close(
        &object.center_of_mass(),
        &Vector3::new(0.5, 0.5, 0.6),
        1e-15
    ));
    assert!((object.torque_scale() - 0.86f64.sqrt()).abs() < 1e-15);
}

#[test]
fn an_inside_out_cube_is_reversed_with_a_warning() {
    let mut inverted = cube(1.0);
    inverted.flip_orientation();
    let object = build(inverted);
    assert!(
        object.warnings()[0].contains("oriented inwards"),
        "{:?}",
        object.warnings()
    );
    assert!((object.volume().unwrap() - 1.0).abs() < 1e-15);
    assert!(object.mesh().signed_volume() > 0.0);
    assert!(object.contains_point(&Vector3::new(0.5, 0.5, 0.5)));
}

#[test]
fn separate_shells_and_a_volumeless_closed_surface_are_warned_about() {
    let (mut vertices, mut triangles) = cube(1.0).into_parts();
    triangles.extend(cube(1.0).triangles().iter().map(|t| t.map(|i| i + 8)));
    vertices.extend(
        cube(1.0)
            .vertices()
            .iter()
            .map(|v| v + Vector3::new(2.0, 0.0, 0.0)),
    );
    let pair = build(TriangleMesh::from_parts(vertices, triangles).unwrap());
    assert!(
        pair.warnings()[0].contains("2 separate closed shells"),
        "{:?}",
        pair.warnings()
    );
    assert!(close(&pair.center_of_mass(), &Vector3::new(1.5, 0.5, 0.5), 1e-14));

    let two_sided =
        TriangleMesh::from_arrays(&[0., 0., 0., 1., 0., 0., 0., 1., 0.], &[0, 1, 2, 0, 2, 1]).unwrap();
    let sheet = build(two_sided);
    assert!(sheet.topology().is_watertight());
    assert_eq!(sheet.volume(), None);
    assert!(
        sheet.warnings()[0].contains("encloses no volume"),
        "{:?}",
        sheet.warnings()
    );
    assert!(close(
        &sheet.center_of_mass(),
        &Vector3::new(1.0 / 3.0, 1.0 / 3.0, 0.0),
        1e-15
    ));
}

#[test]
fn a_mesh_of_degenerate_triangles_only_is_an_error() {
    let flat = TriangleMesh::from_arrays(&[0., 0., 0., 1., 0., 0., 2., 0., 0.], &[0, 1, 2]).unwrap();
    let error = GraspObject::from_mesh(flat, &ObjectOptions::default()).unwrap_err();
    assert!(matches!(error, ObjectError::Mesh(_)), "{error}");
    assert!(
        error.to_string().contains("no (non-degenerate) triangles"),
        "{error}"
    );
}

#[test]
fn a_missing_file_is_an_error_naming_it() {
    let error = GraspObject::load("/nonexistent/object.obj".as_ref(), &ObjectOptions::default()).unwrap_err();
    assert!(error.to_string().contains("/nonexistent/object.obj"), "{error}");
    assert!(std::error::Error::source(&error).is_some());
}

#[test]
fn the_ycb_pitcher_agrees_with_the_measurements_and_with_parry() {
    let Some(data) = shared_data() else { return };
    let object = GraspObject::load(
        &data.join("objects/019_pitcher_base.obj"),
        &ObjectOptions::default(),
    )
    .unwrap();
    assert_same_as_parry(&object);
    assert!(object.warnings().is_empty(), "{:?}", object.warnings());
    let volume = object.volume().unwrap();
    assert!(((volume - 2.547e-3) / 2.547e-3).abs() < 1e-3, "{volume}");
    let center = object.center_of_mass();
    assert!(
        close(&center, &Vector3::new(-0.01297, -0.01283, -0.02139), 2e-5),
        "{center:?}"
    );
    // parry's own mass properties of the same mesh: the same solid.
    let mass = object.trimesh().mass_properties(1.0);
    assert!(((mass.mass() - volume) / volume).abs() < 1e-9);
    assert!(close(&from_parry_vector(mass.local_com), &center, 1e-9));
    // ρ is the largest distance to a vertex; the bounds are the vertices'.
    let farthest = object
        .mesh()
        .vertices()
        .iter()
        .map(|v| (v - center).norm())
        .fold(0.0, f64::max);
    assert_eq!(object.torque_scale(), farthest);
    for (extent, listed) in object.bounds().extent().iter().zip([0.149, 0.145, 0.243]) {
        assert!((extent - listed).abs() < 1e-3, "{:?}", object.bounds());
    }
    // The scan is a closed solid: its centre of mass is inside, a point beyond the bounds is not.
    assert!(object.contains_point(&center));
    assert!(!object.contains_point(&(object.bounds().max + Vector3::repeat(0.01))));
}

#[test]
fn an_object_is_shared_between_threads() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<GraspObject>();
    let object = Arc::new(build(cube(1.0)));
    let handles: Vec<_> = (0..4)
        .map(|k| {
            let object = Arc::clone(&object);
            std::thread::spawn(move || object.contains_point(&Vector3::new(0.2 * k as f64 + 0.1, 0.5, 0.5)))
        })
        .collect();
    assert!(handles.into_iter().all(|h| h.join().unwrap()));
}
