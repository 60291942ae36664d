//! `gmc_object`: the object to grasp, from a mesh file or from the caller's arrays.

use std::ffi::c_char;
use std::sync::Arc;

use super::error::FfiError;
use super::gmc_status;
use super::pointer::{
    Output, OutputArray, first_layout_size, item_at, read_options, read_path, read_slice, read_str,
    write_sized, write_str,
};
use super::shared::SharedHandle;
use crate::geometry::{MeshErrorKind, TriangleMesh};
use crate::object::{GraspObject, ObjectError, ObjectOptions};

/// An object to grasp: its welded surface, collision mesh and mass properties. Immutable and
/// shareable between threads; evaluators keep their own reference.
pub struct gmc_object {
    _private: [u8; 0],
}

impl SharedHandle for gmc_object {
    type Target = GraspObject;
}

/// How to read an object mesh.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_object_options {
    /// `sizeof(gmc_object_options)`, set by `gmc_object_options_default`.
    pub struct_size: u32,
    /// Metres per mesh unit: 1 (default) for metres, 0.001 for millimetres.
    pub unit_scale: f64,
}

impl Default for gmc_object_options {
    fn default() -> Self {
        gmc_object_options {
            struct_size: std::mem::size_of::<Self>() as u32,
            unit_scale: ObjectOptions::default().unit_scale,
        }
    }
}

/// What `gmc_object_properties` reports (object frame, metres).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_object_info {
    /// Vertices after welding.
    pub vertex_count: usize,
    /// Triangles after dropping degenerate ones.
    pub triangle_count: usize,
    /// Whether the surface is closed and consistently oriented.
    pub watertight: bool,
    /// The enclosed volume (m³); NAN when the surface is not watertight.
    pub volume: f64,
    /// Centre of mass of the enclosed solid (or of the surface area when not watertight): the
    /// torque reference of the grasp quality.
    pub center_of_mass: [f64; 3],
    /// ρ, the largest distance from the centre of mass to the surface: the torque scale.
    pub torque_scale: f64,
    /// Lower corner of the axis-aligned bounds.
    pub bounds_min: [f64; 3],
    /// Upper corner of the axis-aligned bounds.
    pub bounds_max: [f64; 3],
    /// How many warnings `gmc_object_warning` has (e.g. "not watertight").
    pub warning_count: usize,
}

/// The minimum `struct_size` of `gmc_object_options` (its only layout so far).
const OBJECT_OPTIONS_MINIMUM_SIZE: usize = first_layout_size!(gmc_object_options, unit_scale);

fn options_of(options: *const gmc_object_options) -> Result<ObjectOptions, FfiError> {
    // SAFETY: per the contract.
    let raw = unsafe { read_options(options, OBJECT_OPTIONS_MINIMUM_SIZE) }?;
    Ok(ObjectOptions {
        unit_scale: raw.unit_scale,
    })
}

/// The status of an object failure: unreadable files are I/O errors, bad content parse
/// errors, a bad unit scale or caller array an invalid argument.
fn object_error(error: ObjectError, from_arrays: bool) -> FfiError {
    let status = match &error {
        ObjectError::Mesh(mesh) => match mesh.kind() {
            MeshErrorKind::Read(_) | MeshErrorKind::Write(_) => gmc_status::IoError,
            _ if from_arrays => gmc_status::InvalidArgument,
            _ => gmc_status::ParseError,
        },
        ObjectError::InvalidUnitScale(_) => gmc_status::InvalidArgument,
        ObjectError::CollisionMesh(_) => gmc_status::ParseError,
    };
    FfiError {
        status,
        message: error.to_string(),
    }
}

/// Fills `options` with the defaults (metres) and `struct_size`.
///
/// `size` is the caller's `sizeof(gmc_object_options)`: only that many bytes are written and
/// `struct_size` is set to them (the fields a newer library has and the caller's header lacks
/// are left out). Call it through the header's `gmc_object_options_default`, which passes the size.
/// Fails with `GMC_STATUS_NULL_POINTER` for a NULL `options`, and with
/// `GMC_STATUS_INVALID_ARGUMENT` for a `size` below the struct's first published layout.
///
/// # Safety
/// `options` is NULL or valid for writing `size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_object_options_default_sized(
    options: *mut gmc_object_options,
    size: usize,
) -> gmc_status {
    // SAFETY: per the contract.
    ffi_guard!({
        unsafe {
            write_sized(
                options,
                gmc_object_options::default(),
                size,
                OBJECT_OPTIONS_MINIMUM_SIZE,
                "options",
            )
        }
    })
}

/// Loads an object from a mesh file: STL (ASCII or binary), OBJ (`v x y z r g b` lines and a
/// missing .mtl are fine) or DAE, by extension. Vertices are welded; a surface that is not
/// watertight is accepted with a warning (`gmc_object_warning`).
///
/// `GMC_STATUS_IO_ERROR` for a missing or unreadable file, `GMC_STATUS_PARSE_ERROR` for
/// malformed content or a mesh without triangles, `GMC_STATUS_INVALID_ARGUMENT` for a bad unit
/// scale; the message names the file. `*out` is written only on success; free it with
/// `gmc_object_free`.
///
/// # Safety
/// `path` is NULL or a NUL-terminated string; `options` NULL or filled; `out` NULL or valid
/// for writing one pointer.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_object_load_mesh(
    path: *const c_char,
    options: *const gmc_object_options,
    out: *mut *const gmc_object,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let path = unsafe { read_path(path, "path") }?;
        let object = GraspObject::load(&path, &options_of(options)?).map_err(|e| object_error(e, false))?;
        // SAFETY: per the contract.
        unsafe { out.write(gmc_object::into_handle(Arc::new(object))) };
        Ok(())
    })
}

/// Makes one of the bundled objects, by `name`: `"pitcher"`, `"pan"` or `"plate"` (closed
/// meshes built into the library, in metres, z up, origin at the centre of the base), read
/// with `options` (NULL = the defaults). `GMC_STATUS_INVALID_ARGUMENT` for another name.
/// `*out` is written only on success; free it with `gmc_object_free`.
///
/// # Safety
/// `name` is NULL or a NUL-terminated string; `options` NULL or filled; `out` NULL or valid
/// for writing one pointer.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_object_new_bundled(
    name: *const c_char,
    options: *const gmc_object_options,
    out: *mut *const gmc_object,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let name = unsafe { read_str(name, "name") }?;
        let mesh = crate::assets::object_mesh(name).ok_or_else(|| {
            FfiError::invalid_argument(
                "name",
                format!(
                    "no bundled object is called {name:?} (there are {})",
                    crate::assets::OBJECT_NAMES.join(", ")
                ),
            )
        })?;
        let object =
            GraspObject::from_mesh(mesh, &options_of(options)?).map_err(|e| object_error(e, true))?;
        // SAFETY: per the contract.
        unsafe { out.write(gmc_object::into_handle(Arc::new(object))) };
        Ok(())
    })
}

/// Builds an object from the caller's arrays: `vertex_count` vertices (`3 × vertex_count`
/// doubles, x y z each) and `triangle_count` triangles (`3 × triangle_count` vertex indices,
/// counter-clockwise seen from outside), in `options->unit_scale` units. The arrays are copied.
///
/// `GMC_STATUS_INVALID_ARGUMENT` for NaN or infinite coordinates, an index out of range (the
/// message names the triangle), no triangles, or a bad unit scale. `*out` is written only on
/// success.
///
/// # Safety
/// `vertices` is valid for `3 × vertex_count` doubles and `indices` for `3 × triangle_count`
/// values (each may be NULL with a count of 0); `options` NULL or filled; `out` NULL or valid
/// for writing one pointer.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_object_from_triangles(
    vertices: *const f64,
    vertex_count: usize,
    indices: *const u32,
    triangle_count: usize,
    options: *const gmc_object_options,
    out: *mut *const gmc_object,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        let too_many =
            |argument: &str| FfiError::invalid_argument(argument, "count overflows the address space");
        let vertex_values = vertex_count
            .checked_mul(3)
            .ok_or_else(|| too_many("vertex_count"))?;
        let index_values = triangle_count
            .checked_mul(3)
            .ok_or_else(|| too_many("triangle_count"))?;
        // SAFETY: per the contract.
        let (vertices, indices) = unsafe {
            (
                read_slice(vertices, vertex_values, "vertices")?,
                read_slice(indices, index_values, "indices")?,
            )
        };
        let options = options_of(options)?;
        let mesh = TriangleMesh::from_arrays(vertices, indices).map_err(|e| object_error(e.into(), true))?;
        let object = GraspObject::from_mesh(mesh, &options).map_err(|e| object_error(e, true))?;
        // SAFETY: per the contract.
        unsafe { out.write(gmc_object::into_handle(Arc::new(object))) };
        Ok(())
    })
}

/// Releases an object handle; NULL is fine. Evaluators made from it keep working. Must not be
/// called twice for one handle.
///
/// # Safety
/// `object` is NULL or a handle from `gmc_object_load_mesh`, `gmc_object_from_triangles` or
/// `gmc_object_new_bundled` not freed before.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gmc_object_free(object: *const gmc_object) {
    // SAFETY: per the contract.
    ffi_guard!((), { unsafe { gmc_object::free(object) } })
}

/// Writes the object's properties into `*out`.
///
/// # Safety
/// `object` is NULL or a live handle; `out` NULL or valid for one `gmc_object_info`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_object_properties(
    object: *const gmc_object,
    out: *mut gmc_object_info,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let object = unsafe { gmc_object::borrow(object, "object") }?;
        let bounds = object.bounds();
        let info = gmc_object_info {
            vertex_count: object.mesh().vertices().len(),
            triangle_count: object.mesh().triangles().len(),
            watertight: object.topology().is_watertight(),
            volume: object.volume().unwrap_or(f64::NAN),
            center_of_mass: object.center_of_mass().into(),
            torque_scale: object.torque_scale(),
            bounds_min: bounds.min.into(),
            bounds_max: bounds.max.into(),
            warning_count: object.warnings().len(),
        };
        // SAFETY: per the contract.
        unsafe { out.write(info) };
        Ok(())
    })
}

/// Copies warning `index` of the object (below `warning_count`) into `buffer`, as
/// `gmc_gripper_link_name` copies names.
///
/// # Safety
/// `object` is NULL or a live handle; `buffer` valid for `capacity` bytes (or NULL with 0);
/// `out_length` NULL or valid for one `size_t`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_object_warning(
    object: *const gmc_object,
    index: usize,
    buffer: *mut c_char,
    capacity: usize,
    out_length: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let object = unsafe { gmc_object::borrow(object, "object") }?;
        let warning = item_at(object.warnings(), index, "warning")?;
        // SAFETY: per the contract.
        unsafe { write_str(warning, buffer, capacity, out_length) }
    })
}

/// Copies a triangle mesh into the caller's arrays: x y z of each vertex into `vertices`
/// (room for `vertex_capacity` vertices, `3 × vertex_capacity` doubles) and the three vertex
/// indices of each triangle into `indices` (room for `triangle_capacity` triangles), their
/// numbers into `*out_vertex_count` and `*out_triangle_count` in any case. When either array
/// is too small nothing is copied and the result is `GMC_STATUS_BUFFER_TOO_SMALL`.
///
/// # Safety
/// `vertices` is NULL or valid for `3 × vertex_capacity` doubles, `indices` for
/// `3 × triangle_capacity` values; the counts NULL or valid for one `size_t` each.
#[allow(clippy::too_many_arguments)]
pub(crate) unsafe fn write_mesh(
    mesh_vertices: impl ExactSizeIterator<Item = [f64; 3]>,
    mesh_triangles: &[[u32; 3]],
    vertices: *mut f64,
    vertex_capacity: usize,
    indices: *mut u32,
    triangle_capacity: usize,
    out_vertex_count: *mut usize,
    out_triangle_count: *mut usize,
) -> Result<(), FfiError> {
    let out_vertex_count = Output::new(out_vertex_count, "out_vertex_count")?;
    let out_triangle_count = Output::new(out_triangle_count, "out_triangle_count")?;
    // Whole vertices and triangles: `[f64; 3]` and `[u32; 3]` have the alignment of their
    // element, so the caller's arrays are arrays of them.
    let vertex_array = OutputArray::new(vertices.cast::<[f64; 3]>(), vertex_capacity, "vertices")?;
    let index_array = OutputArray::new(indices.cast::<[u32; 3]>(), triangle_capacity, "indices")?;
    // SAFETY: per the contract.
    unsafe {
        out_vertex_count.write(mesh_vertices.len());
        out_triangle_count.write(mesh_triangles.len());
    }
    vertex_array.check_room(mesh_vertices.len(), "vertices")?;
    index_array.check_room(mesh_triangles.len(), "triangles")?;
    // SAFETY: per the contract, the arrays hold their capacities.
    unsafe {
        vertex_array.write(mesh_vertices);
        index_array.write(mesh_triangles.iter().copied());
    }
    Ok(())
}

/// Copies the object's surface as graspmc uses it (welded vertices, degenerate triangles
/// dropped; object frame, metres, after `unit_scale`): x y z of each vertex into `vertices`,
/// which has room for `vertex_capacity` vertices (`3 × vertex_capacity` doubles), and the
/// three vertex indices of each triangle (counter-clockwise seen from outside when the
/// surface is consistently oriented) into `indices`, room for `triangle_capacity` triangles.
///
/// `*out_vertex_count` and `*out_triangle_count` receive the full counts (`vertex_count` and
/// `triangle_count` of `gmc_object_properties`) in any case. When either array is too small,
/// nothing is copied and the result is `GMC_STATUS_BUFFER_TOO_SMALL`, so a call with NULL
/// arrays and capacities of 0 learns the counts. The arrays may then be handed to a collision
/// library (a Bullet `btTriangleIndexVertexArray`, for example) for a contact callback.
///
/// # Safety
/// `object` is NULL or a live handle; `vertices` NULL (with capacity 0) or valid for
/// `3 × vertex_capacity` doubles; `indices` NULL (with capacity 0) or valid for
/// `3 × triangle_capacity` values; `out_vertex_count` and `out_triangle_count` NULL or valid
/// for one `size_t` each.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_object_mesh(
    object: *const gmc_object,
    vertices: *mut f64,
    vertex_capacity: usize,
    indices: *mut u32,
    triangle_capacity: usize,
    out_vertex_count: *mut usize,
    out_triangle_count: *mut usize,
) -> gmc_status {
    ffi_guard!({
        // SAFETY: per the contract.
        let object = unsafe { gmc_object::borrow(object, "object") }?;
        let mesh = object.mesh();
        // SAFETY: per the contract.
        unsafe {
            write_mesh(
                mesh.vertices().iter().map(|v| [v.x, v.y, v.z]),
                mesh.triangles(),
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
