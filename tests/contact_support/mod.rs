//! Helpers of the contact tests: the real grippers with their hand-written specs, a gripper with
//! mesh fingers, seeded grasp poses near an object's surface, and the check of a contact normal
//! against the surface.
// Each test crate compiles this module on its own and uses only part of it.
#![allow(dead_code)]

use std::path::Path;
use std::sync::Arc;

use graspmc::geometry::{from_parry_vector, to_parry_vector};
use graspmc::gripper::{GraspSpec, Gripper, UrdfOptions};
use graspmc::object::GraspObject;
use graspmc::pose::Pose;
use graspmc::quality::Contact;
use nalgebra::{UnitQuaternion, Vector3};
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::query::PointQuery;
use rand::{Rng, RngExt};

use tempfile::TempDir;

/// The gripper `name` of the shared data (`grippers/<name>/<name>.urdf`) with its grasp spec
/// `tests/data/specs/<name>.toml`.
pub fn real_gripper(data: &Path, name: &str) -> Arc<Gripper> {
    let spec_path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("tests/data/specs/{name}.toml"));
    let spec = GraspSpec::from_toml_file(&spec_path).unwrap();
    let urdf = data.join(format!("grippers/{name}/{name}.urdf"));
    Arc::new(Gripper::from_urdf_file(&urdf, Some(spec), &UrdfOptions::default()).unwrap())
}

/// `count` grasp poses near the surface of `object`, from `rng`: a surface point drawn by area,
/// the gripper's approach axis along the inward normal there tilted by up to 30°, a random
/// roll about it, and the gripper frame placed between `depth.0` and `depth.1` metres along the
/// approach direction from the point (negative: outside).
pub fn poses_near_surface(
    object: &GraspObject,
    gripper: &Gripper,
    depth: (f64, f64),
    count: usize,
    rng: &mut impl Rng,
) -> Vec<Pose> {
    let mesh = object.mesh();
    let areas: Vec<f64> = (0..mesh.triangles().len())
        .scan(0.0, |total, t| {
            let [a, b, c] = mesh.triangle_corners(t);
            *total += 0.5 * (b - a).cross(&(c - a)).norm();
            Some(*total)
        })
        .collect();
    let total = areas[areas.len() - 1];
    let approach = gripper.approach_axis().into_inner();
    (0..count)
        .map(|_| {
            let pick = rng.random::<f64>() * total;
            let t = areas.partition_point(|area| *area < pick).min(areas.len() - 1);
            let [a, b, c] = mesh.triangle_corners(t);
            let (mut u, mut v) = (rng.random::<f64>(), rng.random::<f64>());
            if u + v > 1.0 {
                (u, v) = (1.0 - u, 1.0 - v);
            }
            let point = a + (b - a) * u + (c - a) * v;
            let inward = -(b - a).cross(&(c - a)).normalize();
            let tilt_axis = inward
                .cross(&random_unit(rng))
                .try_normalize(1e-9)
                .unwrap_or(Vector3::x());
            let tilt = UnitQuaternion::from_axis_angle(
                &nalgebra::Unit::new_normalize(tilt_axis),
                rng.random::<f64>() * 30f64.to_radians(),
            );
            let direction = tilt * inward;
            let aim = UnitQuaternion::rotation_between(&approach, &direction)
                .unwrap_or_else(|| UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::PI));
            let roll = UnitQuaternion::from_axis_angle(
                &nalgebra::Unit::new_normalize(direction),
                rng.random::<f64>() * std::f64::consts::TAU,
            );
            let offset = depth.0 + (depth.1 - depth.0) * rng.random::<f64>();
            Pose::new(point + direction * offset, roll * aim)
        })
        .collect()
}

/// A uniformly random unit vector.
pub fn random_unit(rng: &mut impl Rng) -> Vector3<f64> {
    loop {
        let v = Vector3::new(
            rng.random::<f64>() * 2.0 - 1.0,
            rng.random::<f64>() * 2.0 - 1.0,
            rng.random::<f64>() * 2.0 - 1.0,
        );
        if let Some(unit) = v.try_normalize(1e-3).filter(|_| v.norm() <= 1.0) {
            return unit;
        }
    }
}

/// How a contact normal compares with the object's surface around the contact point.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceAgreement {
    /// The angle between the contact's outward-negated normal and the area-weighted normal of
    /// the object triangles within [`NEIGHBOURHOOD`] of the contact point (radians).
    pub angle: f64,
    /// The largest angle between that mean and the normal of one of those triangles: the spread
    /// of the surface's normals there (0 on a face, half the dihedral angle on an edge).
    pub spread: f64,
}

/// Triangles this close to a contact point (metres) are the surface around it: those meeting
/// at the feature touched, with room for the single-precision vertices of mesh files.
pub const NEIGHBOURHOOD: f64 = 1e-5;

/// How far a contact normal may lie beyond the spread of the surface normals (radians): 20°,
/// the most a finger face resting on an edge or vertex may tilt against the object's normals
/// there (where the object passes beyond the face's border at the contact), and 1e-6 more for
/// rounding. A normal from the wrong face, or one that pushes out of the object or along it,
/// lies farther out.
pub const NORMAL_TOLERANCE: f64 = 20.0 * std::f64::consts::PI / 180.0 + 1e-6;

impl SurfaceAgreement {
    /// Whether the contact normal lies within [`NORMAL_TOLERANCE`] of the spread of the surface
    /// normals around it. A direction in the cone of the normals of the triangles meeting at a
    /// feature is no farther from their mean than the farthest of them, so a normal of that
    /// cone passes whatever the feature.
    pub fn agrees(&self) -> bool {
        self.angle <= self.spread + NORMAL_TOLERANCE
    }
}

/// How `contact`'s normal agrees with `object`'s surface (see [`SurfaceAgreement`]); `None`
/// when no triangle is within [`NEIGHBOURHOOD`] (the point is not on the surface).
pub fn surface_agreement(object: &GraspObject, contact: &Contact) -> Option<SurfaceAgreement> {
    let mesh = object.trimesh();
    let point = to_parry_vector(&contact.point);
    let reach = parry3d_f64::math::Vector::splat(NEIGHBOURHOOD);
    let aabb = Aabb::new(point - reach, point + reach);
    let normals: Vec<(f64, Vector3<f64>)> = mesh
        .bvh()
        .intersect_aabb(&aabb)
        .filter(|&t| (t as usize) < mesh.indices().len())
        .filter_map(|t| {
            let triangle = mesh.triangle(t);
            let near = triangle.distance_to_local_point(point, true) <= NEIGHBOURHOOD;
            let scaled = from_parry_vector(triangle.scaled_normal());
            near.then(|| scaled.try_normalize(0.0).map(|n| (scaled.norm(), n)))
                .flatten()
        })
        .collect();
    if normals.is_empty() {
        return None;
    }
    let mean = normals
        .iter()
        .map(|(area, normal)| normal * *area)
        .sum::<Vector3<f64>>()
        .try_normalize(0.0)?;
    let spread = normals.iter().map(|(_, n)| n.angle(&mean)).fold(0.0, f64::max);
    Some(SurfaceAgreement {
        angle: (-contact.normal).angle(&mean),
        spread,
    })
}

/// The box gripper of the C tests (a 2 cm palm whose top is 3.5 cm below the TCP, two fingers
/// 2 × 1 × 5 cm whose inner faces sit at y = ±(joint value), 5 cm open to 0 closed).
const BOX_GRIPPER: &str = include_str!("../../ffi-tests/data/box_gripper.urdf");

/// The box gripper with fingers that are triangle meshes of the same boxes, each face a grid of
/// 4 × 4 squares, the pad (the face y = 0 of the finger's frame) listed last: a normal taken
/// from the wrong triangle of the mesh is not the pad's.
pub fn mesh_finger_gripper(scratch: &TempDir) -> Arc<Gripper> {
    let (a, t, h) = (0.01, 0.01, 0.025);
    // (corner, u, v) of each face, u × v outward.
    let faces = [
        ([-a, 0.0, -h], [0.0, 0.0, 2.0 * h], [0.0, t, 0.0]),
        ([a, 0.0, -h], [0.0, t, 0.0], [0.0, 0.0, 2.0 * h]),
        ([-a, 0.0, -h], [0.0, t, 0.0], [2.0 * a, 0.0, 0.0]),
        ([-a, 0.0, h], [2.0 * a, 0.0, 0.0], [0.0, t, 0.0]),
        ([-a, t, -h], [0.0, 0.0, 2.0 * h], [2.0 * a, 0.0, 0.0]),
        ([-a, 0.0, -h], [2.0 * a, 0.0, 0.0], [0.0, 0.0, 2.0 * h]),
    ];
    const N: usize = 4;
    let mut obj = String::new();
    let mut vertex_count = 0;
    for (corner, u, v) in faces {
        let (corner, u, v) = (Vector3::from(corner), Vector3::from(u), Vector3::from(v));
        for i in 0..=N {
            for j in 0..=N {
                let p = corner + u * (i as f64 / N as f64) + v * (j as f64 / N as f64);
                obj += &format!("v {} {} {}\n", p.x, p.y, p.z);
            }
        }
        let at = |i: usize, j: usize| vertex_count + i * (N + 1) + j + 1;
        for i in 0..N {
            for j in 0..N {
                let (p00, p10, p11, p01) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
                obj += &format!("f {p00} {p10} {p11}\nf {p00} {p11} {p01}\n");
            }
        }
        vertex_count += (N + 1) * (N + 1);
    }
    std::fs::write(scratch.path().join("finger.obj"), obj).unwrap();
    let box_finger = r#"<origin xyz="0 0.005 0"/><geometry><box size="0.02 0.01 0.05"/></geometry>"#;
    assert_eq!(BOX_GRIPPER.matches(box_finger).count(), 2);
    let urdf = BOX_GRIPPER.replace(
        box_finger,
        r#"<geometry><mesh filename="finger.obj"/></geometry>"#,
    );
    std::fs::write(scratch.path().join("mesh_gripper.urdf"), urdf).unwrap();
    let gripper = Gripper::from_urdf_file(
        &scratch.path().join("mesh_gripper.urdf"),
        None,
        &UrdfOptions::default(),
    );
    Arc::new(gripper.unwrap())
}
