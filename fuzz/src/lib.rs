//! The bodies of graspmc's fuzz targets, shared by the cargo-fuzz binaries (`fuzz_targets/`) and
//! the test that replays the committed crash inputs (`tests/fuzz_regressions.rs`).
//!
//! Each function feeds one input to one loader or entry point and returns its error message, if
//! any. A panic, a crash, a hang or a huge allocation is the bug a fuzzer looks for; an `Err` is
//! the expected answer to a bad input, and it must say something.

use std::path::Path;

use graspmc::ffi::{
    GMC_GWS_METHOD_FAST, GMC_GWS_METHOD_HULL, gmc_contact, gmc_gws_evaluate, gmc_gws_params, gmc_gws_result,
    gmc_last_error_message, gmc_status,
};
use graspmc::geometry::{MeshFormat, TriangleMesh};
use graspmc::gripper::{Gripper, GripperModel, UrdfOptions};
use graspmc::object::{GraspObject, ObjectOptions};
use nalgebra::Vector3;

/// A URDF document, as text: the model, then the gripper with its inferred spec.
/// Relative mesh URIs resolve against a folder that does not exist, so they are reported missing.
pub fn urdf(data: &[u8]) -> Result<(), String> {
    let text = std::str::from_utf8(data).map_err(|error| error.to_string())?;
    let model = GripperModel::from_urdf_str(
        text,
        "fuzz input",
        Path::new("no-such-folder"),
        &UrdfOptions::default(),
    )
    .map_err(|error| error.to_string())?;
    Gripper::new(model, None, "fuzz input").map_err(|error| error.to_string())?;
    Ok(())
}

/// The bytes of a mesh file of `format`: the mesh, then the object built from it (welding,
/// topology, mass properties, parry's collision mesh).
pub fn mesh(data: &[u8], format: MeshFormat) -> Result<(), String> {
    let mesh =
        TriangleMesh::from_bytes(data, format, Vector3::repeat(1.0)).map_err(|error| error.to_string())?;
    GraspObject::from_mesh(mesh, &ObjectOptions::default()).map_err(|error| error.to_string())?;
    Ok(())
}

/// Contacts and parameters decoded from the bytes, NaN, infinities and garbage included,
/// evaluated through the C entry point `gmc_gws_evaluate`.
///
/// The first bytes choose the parameters (or none), `struct_size` and the method (an unknown
/// one too); the rest are contacts, each with a flag byte that may normalise its normal so that
/// most sets get past validation to the hull. A `GMC_STATUS_PANIC` fails like a panic.
pub fn gws_evaluate(data: &[u8]) -> Result<(), String> {
    let mut input = Numbers(data);
    let pass_params = input.byte() % 8 != 0;
    let params = gmc_gws_params {
        struct_size: match input.byte() % 4 {
            0 => u32::from(input.byte() % 64),
            1 => 64,
            _ => std::mem::size_of::<gmc_gws_params>() as u32,
        },
        friction: input.float(),
        cone_edges: match input.byte() % 4 {
            0 => input.raw_u32(),
            flag => u32::from(flag) * 4 + u32::from(input.byte() % 8),
        },
        torque_reference: [input.float(), input.float(), input.float()],
        torque_scale: input.float(),
        torsional_friction: input.float(),
        method: match input.byte() % 4 {
            0 => input.raw_u32(),
            1 => GMC_GWS_METHOD_HULL,
            _ => GMC_GWS_METHOD_FAST,
        },
    };
    let mut contacts = Vec::new();
    while !input.0.is_empty() {
        let normalise = input.byte() % 4 != 0;
        let point = [input.float(), input.float(), input.float()];
        let mut normal = [input.float(), input.float(), input.float()];
        let norm = normal.iter().map(|v| v * v).sum::<f64>().sqrt();
        if normalise && norm.is_normal() {
            normal = normal.map(|v| v / norm);
        }
        contacts.push(gmc_contact { point, normal });
    }
    let mut out = gmc_gws_result {
        epsilon: 0.0,
        volume: 0.0,
        force_closure: false,
        rank: 0,
        min_signed_distance: 0.0,
        facet_count: 0,
    };
    let params_pointer = if pass_params {
        &params as *const gmc_gws_params
    } else {
        std::ptr::null()
    };
    // SAFETY: `contacts` holds `len()` contacts, `params` is a whole `gmc_gws_params` (its
    // `struct_size` is never larger), `out` is one result.
    let status = unsafe { gmc_gws_evaluate(contacts.as_ptr(), contacts.len(), params_pointer, &mut out) };
    assert_ne!(
        status,
        gmc_status::Panic,
        "gmc_gws_evaluate panicked: {}",
        last_error()
    );
    if status != gmc_status::Ok {
        return Err(last_error());
    }
    assert!(
        out.epsilon.is_finite() && out.epsilon >= 0.0,
        "ε = {} is not finite and >= 0",
        out.epsilon
    );
    Ok(())
}

/// The calling thread's last graspmc error message.
fn last_error() -> String {
    let mut message = [0u8; 1024];
    let mut length = 0usize;
    // SAFETY: the buffer holds `message.len()` bytes, `length` is one `usize`.
    let status = unsafe { gmc_last_error_message(message.as_mut_ptr().cast(), message.len(), &mut length) };
    let end = message.iter().position(|&b| b == 0).unwrap_or(message.len());
    match status {
        gmc_status::Ok => String::from_utf8_lossy(&message[..end]).into_owned(),
        other => format!("(no message: {other:?})"),
    }
}

/// Fuzz bytes read as numbers; past the end every byte reads as 0.
struct Numbers<'a>(&'a [u8]);

impl Numbers<'_> {
    fn byte(&mut self) -> u8 {
        let (&first, rest) = self.0.split_first().unwrap_or((&0, &[]));
        self.0 = rest;
        first
    }

    fn raw_u32(&mut self) -> u32 {
        u32::from_le_bytes(std::array::from_fn(|_| self.byte()))
    }

    /// A tag byte, then: raw IEEE bits (8 bytes), one of the values that break arithmetic, or
    /// a small multiple of 1/16 (one byte), so that plain geometry is common.
    fn float(&mut self) -> f64 {
        match self.byte() % 16 {
            0 => f64::from_le_bytes(std::array::from_fn(|_| self.byte())),
            1 => f64::NAN,
            2 => f64::INFINITY,
            3 => f64::NEG_INFINITY,
            4 => f64::MIN_POSITIVE / 4.0,
            5 => f64::MAX,
            6 => -0.0,
            _ => f64::from(self.byte() as i8) / 16.0,
        }
    }
}
