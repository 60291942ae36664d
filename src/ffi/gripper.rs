//! `gmc_gripper`: a gripper loaded from URDF with its grasp spec.

use std::ffi::c_char;
use std::sync::Arc;

use super::error::FfiError;
use super::gmc_status;
use super::object::write_mesh;
use super::pointer::{
    Output, first_layout_size, item_at, read_options, read_path, read_slice, read_str, write_items,
    write_sized, write_str,
};
use super::pose::gmc_pose;
use super::shared::SharedHandle;
use crate::gripper::{
    ClosingJoint, CollisionGeometry, CollisionShape, FingerSpec, FrameOrigin, GraspSpec, Gripper,
    GripperError, JointKind, UrdfOptions,
};

/// A gripper: its URDF model and grasp spec. Immutable and shareable between threads; an
/// evaluator made from it keeps its own reference, so it may be freed at any time.
pub struct gmc_gripper {
    _private: [u8; 0],
}

impl SharedHandle for gmc_gripper {
    type Target = Gripper;
}

/// One joint of a finger in a grasp spec given through `gmc_gripper_options`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_closing_joint {
    /// The URDF joint name (UTF-8, NUL-terminated).
    pub joint: *const c_char,
    /// Which finger it belongs to (0-based; joints of one finger close together).
    pub finger: u32,
    /// Its value with the gripper open.
    pub open: f64,
    /// Its value with the finger fully closed.
    pub closed: f64,
}

/// How to load a gripper: mesh search paths and the grasp spec.
///
/// The spec comes from, in this order: `closing_joints` when `closing_joint_count > 0` (with
/// `frame_link`, `approach_axis` and `frame_origin`), else the TOML sidecar `spec_path` when
/// not NULL, else the spec inferred from the URDF (fingers as the chains that leave the palm,
/// each joint's closing direction, a TCP-like link or a frame between the fingertips, the
/// approach axis from the palm into the fingers; `gmc_gripper_spec_toml` shows it).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_gripper_options {
    /// `sizeof(gmc_gripper_options)`, set by `gmc_gripper_options_default`.
    pub struct_size: u32,
    /// Folders searched for `package://` and relative mesh URIs after the URDF's folder.
    pub search_paths: *const *const c_char,
    /// Number of `search_paths`.
    pub search_path_count: usize,
    /// A TOML grasp-spec file, or NULL.
    pub spec_path: *const c_char,
    /// The gripper-frame link of an inline spec (required with `closing_joints`).
    pub frame_link: *const c_char,
    /// The approach axis of an inline spec, gripper frame.
    pub approach_axis: [f64; 3],
    /// The joints of an inline spec, or NULL.
    pub closing_joints: *const gmc_closing_joint,
    /// Number of `closing_joints`; 0 = no inline spec.
    pub closing_joint_count: usize,
    /// The gripper frame of an inline spec in its `frame_link`'s frame (identity by default).
    pub frame_origin: gmc_pose,
}

impl Default for gmc_gripper_options {
    fn default() -> Self {
        Self {
            struct_size: std::mem::size_of::<Self>() as u32,
            search_paths: std::ptr::null(),
            search_path_count: 0,
            spec_path: std::ptr::null(),
            frame_link: std::ptr::null(),
            approach_axis: [0.0, 0.0, 1.0],
            closing_joints: std::ptr::null(),
            closing_joint_count: 0,
            frame_origin: crate::pose::Pose::identity().into(),
        }
    }
}

/// A joint of a loaded gripper, as `gmc_gripper_joint` reports it.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_joint_info {
    /// `GMC_JOINT_FIXED`, `GMC_JOINT_PRISMATIC`, `GMC_JOINT_REVOLUTE` or `GMC_JOINT_CONTINUOUS`.
    pub kind: u32,
    /// Lower limit (−infinity for continuous and fixed joints).
    pub lower: f64,
    /// Upper limit (+infinity for continuous and fixed joints).
    pub upper: f64,
    /// Index of the joint it follows (`mimic`), or -1.
    pub mimic_leader: i64,
    /// The mimic multiplier (1 without mimic).
    pub mimic_multiplier: f64,
    /// The mimic offset (0 without mimic).
    pub mimic_offset: f64,
    /// Index of the parent link.
    pub parent_link: usize,
    /// Index of the child link.
    pub child_link: usize,
}

/// A fixed joint.
pub const GMC_JOINT_FIXED: u32 = 0;
/// A prismatic joint.
pub const GMC_JOINT_PRISMATIC: u32 = 1;
/// A revolute joint.
pub const GMC_JOINT_REVOLUTE: u32 = 2;
/// A continuous joint.
pub const GMC_JOINT_CONTINUOUS: u32 = 3;

/// The frame and axis of a joint, as `gmc_gripper_joint_frame` reports them.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_joint_frame {
    /// The joint frame in its parent link's frame: the URDF `<origin>`, which is also the
    /// child link's frame at joint value 0. At value `v` the child frame is
    /// `origin ∘ Trans(v·axis)` for a prismatic joint, `origin ∘ Rot(axis, v)` for a revolute
    /// or continuous one.
    pub origin: gmc_pose,
    /// The unit axis in the joint frame (URDF `<axis>`, normalised; +x when the URDF gives
    /// none, and meaningless for a fixed joint).
    pub axis: [f64; 3],
}

/// A box (`gmc_collision_shape.kind`).
pub const GMC_SHAPE_BOX: u32 = 0;
/// A cylinder along the shape frame's z axis.
pub const GMC_SHAPE_CYLINDER: u32 = 1;
/// A capsule along the shape frame's z axis.
pub const GMC_SHAPE_CAPSULE: u32 = 2;
/// A sphere.
pub const GMC_SHAPE_SPHERE: u32 = 3;
/// A triangle mesh (`gmc_gripper_collision_mesh` copies it).
pub const GMC_SHAPE_MESH: u32 = 4;

/// A collision shape of a link, as `gmc_gripper_link_collisions` reports it (metres).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_collision_shape {
    /// `GMC_SHAPE_BOX`, `GMC_SHAPE_CYLINDER`, `GMC_SHAPE_CAPSULE`, `GMC_SHAPE_SPHERE` or
    /// `GMC_SHAPE_MESH`.
    pub kind: u32,
    /// Box: the full side lengths along the shape frame's x, y, z. Cylinder: radius, full
    /// length, 0. Capsule: radius, length of the cylindrical part (without the caps), 0.
    /// Sphere: radius, 0, 0. Mesh: 0, 0, 0 (the URDF scale is already in its vertices).
    pub dimensions: [f64; 3],
    /// The shape frame in the link frame (the URDF collision `<origin>`): boxes, cylinders,
    /// capsules and spheres are centred on it, cylinders and capsules run along its z axis;
    /// mesh vertices are in it.
    pub origin: gmc_pose,
    /// A mesh's vertex count (after welding); 0 for the other kinds.
    pub mesh_vertex_count: usize,
    /// A mesh's triangle count; 0 for the other kinds.
    pub mesh_triangle_count: usize,
}

impl From<&CollisionShape> for gmc_collision_shape {
    fn from(shape: &CollisionShape) -> Self {
        let (kind, dimensions) = match &shape.geometry {
            CollisionGeometry::Box { size } => (GMC_SHAPE_BOX, (*size).into()),
            CollisionGeometry::Cylinder { radius, length } => (GMC_SHAPE_CYLINDER, [*radius, *length, 0.0]),
            CollisionGeometry::Capsule { radius, length } => (GMC_SHAPE_CAPSULE, [*radius, *length, 0.0]),
            CollisionGeometry::Sphere { radius } => (GMC_SHAPE_SPHERE, [*radius, 0.0, 0.0]),
            CollisionGeometry::Mesh { .. } => (GMC_SHAPE_MESH, [0.0; 3]),
        };
        let (mesh_vertex_count, mesh_triangle_count) = shape
            .shape
            .as_trimesh()
            .map_or((0, 0), |mesh| (mesh.vertices().len(), mesh.indices().len()));
        gmc_collision_shape {
            kind,
            dimensions,
            origin: shape.geometry_origin.into(),
            mesh_vertex_count,
            mesh_triangle_count,
        }
    }
}

/// The minimum `struct_size` of `gmc_gripper_options`: its first published layout ended at
/// `closing_joint_count`; `frame_origin` came after it.
const GRIPPER_OPTIONS_MINIMUM_SIZE: usize = first_layout_size!(gmc_gripper_options, closing_joint_count);

/// The `FfiError` of a gripper load failure: `GMC_STATUS_IO_ERROR` for unreachable files,
/// `GMC_STATUS_PARSE_ERROR` for malformed content, `GMC_STATUS_INVALID_ARGUMENT` for a spec
/// that does not fit.
pub(crate) fn gripper_error(error: GripperError) -> FfiError {
    let status = if error.is_io() {
        gmc_status::IoError
    } else if matches!(error.kind, crate::gripper::GripperErrorKind::BadSpec(_)) {
        gmc_status::InvalidArgument
    } else {
        gmc_status::ParseError
    };
    FfiError {
        status,
        message: error.to_string(),
    }
}

/// The inline spec of the options, if any.
///
/// # Safety
/// The pointers of `options` are valid as documented on `gmc_gripper_options`.
unsafe fn inline_spec(options: &gmc_gripper_options) -> Result<Option<GraspSpec>, FfiError> {
    // SAFETY: per the contract.
    let joints = unsafe {
        read_slice(
            options.closing_joints,
            options.closing_joint_count,
            "options.closing_joints",
        )
    }?;
    if joints.is_empty() {
        return Ok(None);
    }
    // SAFETY: per the contract.
    let frame_link = unsafe { read_str(options.frame_link, "options.frame_link") }?.to_owned();
    let mut fingers: Vec<FingerSpec> = Vec::new();
    for (index, joint) in joints.iter().enumerate() {
        let argument = format!("options.closing_joints[{index}].joint");
        // SAFETY: per the contract.
        let name = unsafe { read_str(joint.joint, &argument) }?.to_owned();
        let finger = joint.finger as usize;
        if finger > fingers.len() {
            return Err(FfiError::invalid_argument(
                &format!("options.closing_joints[{index}].finger"),
                format!(
                    "finger {finger} skips finger {}: number the fingers 0, 1, 2, ...",
                    fingers.len()
                ),
            ));
        }
        if finger == fingers.len() {
            fingers.push(FingerSpec {
                name: format!("finger {finger}"),
                joints: Vec::new(),
            });
        }
        fingers[finger].joints.push(ClosingJoint {
            joint: name,
            open: joint.open,
            closed: joint.closed,
        });
    }
    let mut spec = GraspSpec::new(frame_link, options.approach_axis, fingers);
    let raw = options.frame_origin;
    let origin = crate::pose::Pose::try_from_arrays(raw.position, raw.orientation)
        .map_err(|error| FfiError::invalid_argument("options.frame_origin", error))?;
    let (roll, pitch, yaw) = origin.orientation().euler_angles();
    spec.frame_origin = FrameOrigin {
        xyz: origin.position_array(),
        rpy: [roll, pitch, yaw],
    };
    Ok(Some(spec))
}

/// Fills `options` with the defaults: no search paths, no spec (the inferred one), approach
/// axis +z and an identity frame origin for an inline spec, and `struct_size`.
///
/// `size` is the caller's `sizeof(gmc_gripper_options)`: only that many bytes are written and
/// `struct_size` is set to them (the fields a newer library has and the caller's header lacks
/// are left out). Call it through the header's `gmc_gripper_options_default`, which passes the size.
/// Fails with `GMC_STATUS_NULL_POINTER` for a NULL `options`, and with
/// `GMC_STATUS_INVALID_ARGUMENT` for a `size` below the struct's first published layout.
///
/// # Safety
/// `options` is NULL or valid for writing `size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_options_default_sized(
    options: *mut gmc_gripper_options,
    size: usize,
) -> gmc_status {
    // SAFETY: per the contract.
    ffi_guard!({
        unsafe {
            write_sized(
                options,
                gmc_gripper_options::default(),
                size,
                GRIPPER_OPTIONS_MINIMUM_SIZE,
                "options",
            )
        }
    })
}

/// Loads a gripper from the URDF file `path` with `options` (NULL = the defaults).
///
/// Meshes (STL, OBJ, DAE) are resolved against the URDF's folder, then the search paths.
/// Errors name the file and the element: `GMC_STATUS_IO_ERROR` for a missing URDF or mesh file
/// or an unknown package, `GMC_STATUS_PARSE_ERROR` for malformed XML, a mesh without
/// triangles, a joint tree with a loop or two roots, `GMC_STATUS_INVALID_ARGUMENT` for a grasp
/// spec that does not fit the gripper. `*out` is written only on success; free it with
/// `gmc_gripper_free`.
///
/// # Safety
/// `path` is NULL or a NUL-terminated string; `options` NULL or a filled
/// `gmc_gripper_options`; `out` NULL or valid for writing one pointer.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_load_urdf(
    path: *const c_char,
    options: *const gmc_gripper_options,
    out: *mut *const gmc_gripper,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let path = unsafe { read_path(path, "path") }?;
        // SAFETY: per the contract.
        let options = unsafe { read_options(options, GRIPPER_OPTIONS_MINIMUM_SIZE) }?;
        // SAFETY: per the contract.
        let search_paths = unsafe {
            read_slice(
                options.search_paths,
                options.search_path_count,
                "options.search_paths",
            )
        }?
        .iter()
        .enumerate()
        // SAFETY: per the contract.
        .map(|(index, path)| unsafe { read_path(*path, &format!("options.search_paths[{index}]")) })
        .collect::<Result<Vec<_>, _>>()?;
        // SAFETY: per the contract.
        let spec = match unsafe { inline_spec(&options) }? {
            Some(spec) => Some(spec),
            None if !options.spec_path.is_null() => {
                // SAFETY: per the contract.
                let spec_path = unsafe { read_path(options.spec_path, "options.spec_path") }?;
                Some(GraspSpec::from_toml_file(&spec_path).map_err(gripper_error)?)
            }
            None => None,
        };
        let gripper =
            Gripper::from_urdf_file(&path, spec, &UrdfOptions { search_paths }).map_err(gripper_error)?;
        // SAFETY: per the contract.
        unsafe { out.write(gmc_gripper::into_handle(Arc::new(gripper))) };
        Ok(())
    })
}

/// Makes the bundled parallel-jaw gripper (a URDF of boxes built into the library: palm, two
/// prismatic fingers closing along ±y, approach along +z, the grasp frame `gripper_frame`
/// midway between the pads; 0.085 m open) with its default grasp spec. `*out` is written only
/// on success; free it with `gmc_gripper_free`.
///
/// # Safety
/// `out` is NULL or valid for writing one pointer.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_new_bundled(out: *mut *const gmc_gripper) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        let gripper = crate::assets::parallel_jaw_gripper().map_err(gripper_error)?;
        // SAFETY: per the contract.
        unsafe { out.write(gmc_gripper::into_handle(Arc::new(gripper))) };
        Ok(())
    })
}

/// Releases a gripper handle; NULL is fine. Evaluators made from it keep working. Must not be
/// called twice for one handle.
///
/// # Safety
/// `gripper` is NULL or a handle from `gmc_gripper_load_urdf` or `gmc_gripper_new_bundled`
/// not freed before.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gmc_gripper_free(gripper: *const gmc_gripper) {
    // SAFETY: per the contract.
    ffi_guard!((), { unsafe { gmc_gripper::free(gripper) } })
}

/// Writes the numbers of links, joints and fingers of `gripper` (each output may be NULL).
///
/// # Safety
/// `gripper` is NULL or a live handle; each output NULL or valid for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_counts(
    gripper: *const gmc_gripper,
    out_links: *mut usize,
    out_joints: *mut usize,
    out_fingers: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let counts = [
            gripper.model().links().len(),
            gripper.model().joints().len(),
            gripper.fingers().len(),
        ];
        for (pointer, count) in [out_links, out_joints, out_fingers].into_iter().zip(counts) {
            if !pointer.is_null() {
                // SAFETY: non-null and valid per the contract.
                unsafe { pointer.write(count) };
            }
        }
        Ok(())
    })
}

/// Copies the name of link `index` into `buffer` (`capacity` bytes, NUL included) and its
/// length into `*out_length`. `GMC_STATUS_BUFFER_TOO_SMALL` when it does not fit (the length
/// is still written), `GMC_STATUS_INVALID_ARGUMENT` for an index out of range.
///
/// # Safety
/// `gripper` is NULL or a live handle; `buffer` valid for `capacity` bytes (or NULL with 0);
/// `out_length` NULL or valid for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_link_name(
    gripper: *const gmc_gripper,
    index: usize,
    buffer: *mut c_char,
    capacity: usize,
    out_length: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let link = item_at(gripper.model().links(), index, "link")?;
        // SAFETY: per the contract.
        unsafe { write_str(&link.name, buffer, capacity, out_length) }
    })
}

/// Copies the name of joint `index` into `buffer`, as `gmc_gripper_link_name` does for links.
///
/// # Safety
/// As `gmc_gripper_link_name`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_joint_name(
    gripper: *const gmc_gripper,
    index: usize,
    buffer: *mut c_char,
    capacity: usize,
    out_length: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let joint = item_at(gripper.model().joints(), index, "joint")?;
        // SAFETY: per the contract.
        unsafe { write_str(&joint.name, buffer, capacity, out_length) }
    })
}

/// Describes joint `index` (joints are numbered parents first). `*out` is written only on
/// success; `GMC_STATUS_INVALID_ARGUMENT` for an index out of range.
///
/// # Safety
/// `gripper` is NULL or a live handle; `out` NULL or valid for one `gmc_joint_info`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_joint(
    gripper: *const gmc_gripper,
    index: usize,
    out: *mut gmc_joint_info,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let joint = item_at(gripper.model().joints(), index, "joint")?;
        let kind = match joint.kind {
            JointKind::Fixed => GMC_JOINT_FIXED,
            JointKind::Prismatic => GMC_JOINT_PRISMATIC,
            JointKind::Revolute => GMC_JOINT_REVOLUTE,
            JointKind::Continuous => GMC_JOINT_CONTINUOUS,
        };
        let info = gmc_joint_info {
            kind,
            lower: joint.limits.0,
            upper: joint.limits.1,
            mimic_leader: joint.mimic.map_or(-1, |m| m.leader as i64),
            mimic_multiplier: joint.mimic.map_or(1.0, |m| m.multiplier),
            mimic_offset: joint.mimic.map_or(0.0, |m| m.offset),
            parent_link: joint.parent,
            child_link: joint.child,
        };
        // SAFETY: per the contract.
        unsafe { out.write(info) };
        Ok(())
    })
}

/// Writes the origin and axis of joint `index` into `*out` (joints are numbered as in
/// `gmc_gripper_joint`, whose `parent_link` and `child_link` name the links it joins). With
/// them and the collision shapes of `gmc_gripper_link_collisions`, a contact callback places
/// every link without reading the URDF itself. `*out` is written only on success;
/// `GMC_STATUS_INVALID_ARGUMENT` for an index out of range.
///
/// # Safety
/// `gripper` is NULL or a live handle; `out` NULL or valid for one `gmc_joint_frame`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_joint_frame(
    gripper: *const gmc_gripper,
    index: usize,
    out: *mut gmc_joint_frame,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let joint = item_at(gripper.model().joints(), index, "joint")?;
        let frame = gmc_joint_frame {
            origin: joint.origin.into(),
            axis: joint.axis.into_inner().into(),
        };
        // SAFETY: per the contract.
        unsafe { out.write(frame) };
        Ok(())
    })
}

/// Copies the collision shapes of link `link` (in URDF order) into `shapes`, which has room
/// for `capacity` of them, and their number into `*out_count` in any case. When they do not
/// fit nothing is copied and the result is `GMC_STATUS_BUFFER_TOO_SMALL`, so a call with NULL
/// and a capacity of 0 learns the count (and returns `GMC_STATUS_OK` only for a link without
/// shapes). A link without collision geometry (a TCP frame) has
/// none. `GMC_STATUS_INVALID_ARGUMENT` for a link index out of range.
///
/// # Safety
/// `gripper` is NULL or a live handle; `shapes` NULL (with capacity 0) or valid for
/// `capacity` `gmc_collision_shape`s; `out_count` NULL or valid for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_link_collisions(
    gripper: *const gmc_gripper,
    link: usize,
    shapes: *mut gmc_collision_shape,
    capacity: usize,
    out_count: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let link = item_at(gripper.model().links(), link, "link")?;
        let described = link.collisions.iter().map(gmc_collision_shape::from);
        // SAFETY: per the contract.
        unsafe { write_items(described, shapes, capacity, out_count, "shapes", "shapes") }
    })
}

/// Copies the triangle mesh of collision shape `shape` of link `link` (a `GMC_SHAPE_MESH`) in
/// the shape frame, metres, URDF scale applied: x y z of each vertex into `vertices` (room for
/// `vertex_capacity` vertices, `3 × vertex_capacity` doubles) and three vertex indices per
/// triangle into `indices` (room for `triangle_capacity` triangles), the counts into
/// `*out_vertex_count` and `*out_triangle_count` in any case, as `gmc_object_mesh` does; when
/// either array is too small nothing is copied and the result is
/// `GMC_STATUS_BUFFER_TOO_SMALL`. `GMC_STATUS_INVALID_ARGUMENT` for an index out of range or a
/// shape that is not a mesh.
///
/// # Safety
/// `gripper` is NULL or a live handle; `vertices` NULL (with capacity 0) or valid for
/// `3 × vertex_capacity` doubles; `indices` NULL (with capacity 0) or valid for
/// `3 × triangle_capacity` values; the counts NULL or valid for one `size_t` each.
#[unsafe(no_mangle)]
#[must_use]
#[allow(clippy::too_many_arguments)]
pub unsafe extern "C" fn gmc_gripper_collision_mesh(
    gripper: *const gmc_gripper,
    link: usize,
    shape: usize,
    vertices: *mut f64,
    vertex_capacity: usize,
    indices: *mut u32,
    triangle_capacity: usize,
    out_vertex_count: *mut usize,
    out_triangle_count: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let collision = item_at(
            &item_at(gripper.model().links(), link, "link")?.collisions,
            shape,
            "shape",
        )?;
        let mesh = collision
            .shape
            .as_trimesh()
            .ok_or_else(|| FfiError::invalid_argument("shape", "is not a mesh"))?;
        // SAFETY: per the contract.
        unsafe {
            write_mesh(
                mesh.vertices().iter().map(|v| [v.x, v.y, v.z]),
                mesh.indices(),
                vertices,
                vertex_capacity,
                indices,
                triangle_capacity,
                out_vertex_count,
                out_triangle_count,
            )
        }
    })
}

/// The grasp spec of a gripper, as `gmc_gripper_spec` reports it.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_grasp_spec_info {
    /// Index of the frame link (see `gmc_gripper_link_name`).
    pub frame_link: usize,
    /// The gripper frame in the frame link's frame (identity unless the spec moves it, as an
    /// inferred spec does for a gripper without a TCP-like link).
    pub frame_origin: gmc_pose,
    /// The approach direction in the gripper frame, unit length.
    pub approach_axis: [f64; 3],
    /// Number of fingers.
    pub finger_count: usize,
}

/// One joint a finger drives, as `gmc_gripper_finger_joints` reports it.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_finger_joint {
    /// Index of the joint (see `gmc_gripper_joint`).
    pub joint: usize,
    /// Its value with the gripper open.
    pub open: f64,
    /// Its value with the finger fully closed.
    pub closed: f64,
}

/// Writes the grasp spec in use into `*out`: the spec given at load, or the one inferred from
/// the URDF. `*out` is written only on success.
///
/// # Safety
/// `gripper` is NULL or a live handle; `out` NULL or valid for one `gmc_grasp_spec_info`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_spec(
    gripper: *const gmc_gripper,
    out: *mut gmc_grasp_spec_info,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let spec = gripper.spec();
        let info = gmc_grasp_spec_info {
            frame_link: gripper.frame_link(),
            frame_origin: spec
                .frame_origin
                .pose()
                .unwrap_or_else(crate::pose::Pose::identity)
                .into(),
            approach_axis: gripper.approach_axis().into_inner().into(),
            finger_count: gripper.fingers().len(),
        };
        // SAFETY: per the contract.
        unsafe { out.write(info) };
        Ok(())
    })
}

/// Copies the name of finger `finger` into `buffer`, as `gmc_gripper_link_name` does for links.
///
/// # Safety
/// As `gmc_gripper_link_name`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_finger_name(
    gripper: *const gmc_gripper,
    finger: usize,
    buffer: *mut c_char,
    capacity: usize,
    out_length: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let finger = item_at(gripper.fingers(), finger, "finger")?;
        // SAFETY: per the contract.
        unsafe { write_str(&finger.name, buffer, capacity, out_length) }
    })
}

/// Copies the joints finger `finger` drives, with their open and closed values, into `joints`
/// (room for `capacity`) and their number into `*out_count`, following the array convention of
/// `gmc_gripper_link_collisions`. Mimic joints that follow a joint of the finger move with it
/// and are not listed. `GMC_STATUS_INVALID_ARGUMENT` for a finger out of range.
///
/// # Safety
/// `gripper` is NULL or a live handle; `joints` NULL (with capacity 0) or valid for `capacity`
/// `gmc_finger_joint`s; `out_count` NULL or valid for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_finger_joints(
    gripper: *const gmc_gripper,
    finger: usize,
    joints: *mut gmc_finger_joint,
    capacity: usize,
    out_count: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        let finger = item_at(gripper.fingers(), finger, "finger")?;
        let listed = finger
            .joints
            .iter()
            .map(|&(joint, open, closed)| gmc_finger_joint { joint, open, closed });
        // SAFETY: per the contract.
        unsafe { write_items(listed, joints, capacity, out_count, "joints", "joints") }
    })
}

/// Copies the grasp spec in use as TOML text (the sidecar format `gmc_gripper_options.spec_path`
/// reads; an inferred spec written out to edit) into `buffer`, as `gmc_gripper_link_name`
/// does for names.
///
/// # Safety
/// As `gmc_gripper_link_name`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_spec_toml(
    gripper: *const gmc_gripper,
    buffer: *mut c_char,
    capacity: usize,
    out_length: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        // SAFETY: per the contract.
        unsafe { write_str(&gripper.spec().to_toml_string(), buffer, capacity, out_length) }
    })
}

/// Every joint value of the gripper with its fingers closed by `closure` (`finger_count`
/// values, one per finger, each in [0, 1]: 0 open, 1 fully closed): the fingers' joints
/// interpolated, mimic joints of no finger following their leaders, the others at rest.
/// Copied into `values` (room for `capacity`, one per joint) with their number into
/// `*out_count`, following the array convention of `gmc_gripper_link_collisions`.
/// `GMC_STATUS_INVALID_ARGUMENT` when `finger_count` is not the finger count or a closure is
/// outside [0, 1].
///
/// # Safety
/// `gripper` is NULL or a live handle; `closure` valid for `finger_count` doubles (NULL with
/// 0); `values` NULL (with capacity 0) or valid for `capacity` doubles; `out_count` NULL or
/// valid for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_joint_values(
    gripper: *const gmc_gripper,
    closure: *const f64,
    finger_count: usize,
    values: *mut f64,
    capacity: usize,
    out_count: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        // SAFETY: per the contract.
        let closure = unsafe {
            read_values(
                closure,
                finger_count,
                (gripper.fingers().len(), "fingers"),
                ("closure", "finger_count"),
                (|t: f64| (0.0..=1.0).contains(&t), "lie in [0, 1]"),
            )
        }?;
        let joint_values = gripper.joint_values(closure);
        // SAFETY: per the contract.
        unsafe {
            write_items(
                joint_values.into_iter(),
                values,
                capacity,
                out_count,
                "values",
                "values",
            )
        }
    })
}

/// The pose of every link in the gripper frame for the joint values `joint_values` (one per
/// joint, `joint_count` of them, used as given: mimic relations are not applied, so pass the
/// values of `gmc_gripper_joint_values` for a closure of the fingers; fixed joints ignore
/// theirs). Copied into `poses` (room for `capacity`, one per link, in link order) with their
/// number into `*out_count`, following the array convention of `gmc_gripper_link_collisions`.
/// `GMC_STATUS_INVALID_ARGUMENT` when `joint_count` is not the joint count or a value is not
/// finite.
///
/// # Safety
/// `gripper` is NULL or a live handle; `joint_values` valid for `joint_count` doubles (NULL
/// with 0); `poses` NULL (with capacity 0) or valid for `capacity` `gmc_pose`s; `out_count`
/// NULL or valid for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gripper_link_poses(
    gripper: *const gmc_gripper,
    joint_values: *const f64,
    joint_count: usize,
    poses: *mut gmc_pose,
    capacity: usize,
    out_count: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let gripper = unsafe { gmc_gripper::borrow(gripper, "gripper") }?;
        // SAFETY: per the contract.
        let values = unsafe {
            read_values(
                joint_values,
                joint_count,
                (gripper.model().joints().len(), "joints"),
                ("joint_values", "joint_count"),
                (f64::is_finite, "be finite"),
            )
        }?;
        let link_poses = gripper
            .link_poses_in_frame(values)
            .into_iter()
            .map(gmc_pose::from);
        // SAFETY: per the contract.
        unsafe { write_items(link_poses, poses, capacity, out_count, "poses", "poses") }
    })
}

/// Borrows the caller's array of `count` values, refused unless `count` is `expected.0` (the
/// gripper's number of `expected.1`) and every value passes `valid.0` (`valid.1` says how).
/// `names` are the array's and the count's argument names.
///
/// # Safety
/// `pointer` is NULL or valid for reading `count` doubles during the call.
unsafe fn read_values<'a>(
    pointer: *const f64,
    count: usize,
    expected: (usize, &str),
    names: (&str, &str),
    valid: (impl Fn(f64) -> bool, &str),
) -> Result<&'a [f64], FfiError> {
    // SAFETY: forwarded contract.
    let values = unsafe { read_slice(pointer, count, names.0) }?;
    if values.len() != expected.0 {
        return Err(FfiError::invalid_argument(
            names.1,
            format!(
                "is {}; the gripper has {} {}",
                values.len(),
                expected.0,
                expected.1
            ),
        ));
    }
    if let Some(index) = values.iter().position(|&v| !(valid.0)(v)) {
        return Err(FfiError::invalid_argument(
            &format!("{}[{index}]", names.0),
            format!("is {}; it must {}", values[index], valid.1),
        ));
    }
    Ok(values)
}
