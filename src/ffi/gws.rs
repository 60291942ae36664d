//! The Grasp Wrench Space quality of caller contacts: `gmc_gws_params`, `gmc_gws_evaluate`.

use nalgebra::Vector3;

use super::error::FfiError;
use super::gmc_status;
use super::pointer::{Output, first_layout_size, read_sized, read_slice, write_sized};
use crate::quality::{self, Contact, GwsError, GwsMethod, GwsParams, GwsResult};

/// A contact: a point on the object and the unit normal there pointing INTO the object (the
/// direction the finger pushes), both in the object frame. Metres.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct gmc_contact {
    /// Contact point.
    pub point: [f64; 3],
    /// Unit inward normal.
    pub normal: [f64; 3],
}

impl From<gmc_contact> for Contact {
    fn from(contact: gmc_contact) -> Self {
        Contact::new(Vector3::from(contact.point), Vector3::from(contact.normal))
    }
}

impl From<&Contact> for gmc_contact {
    fn from(contact: &Contact) -> Self {
        gmc_contact {
            point: contact.point.into(),
            normal: contact.normal.into(),
        }
    }
}

/// The fast exact computation (default): a force-closure pre-test, then an expanding polytope
/// from the origin; reports no volume or facet count.
pub const GMC_GWS_METHOD_FAST: u32 = 0;
/// The full Qhull hull: also reports the volume and facet count.
pub const GMC_GWS_METHOD_HULL: u32 = 1;
/// The largest number of primitive wrenches `gmc_gws_evaluate` accepts: contacts × (cone
/// edges, or 1 without friction, + 2 with torsional friction).
pub const GMC_GWS_MAX_WRENCHES: usize = 4096;
const _: () = assert!(GMC_GWS_MAX_WRENCHES == quality::MAX_WRENCHES);
/// The longest primitive wrench `gmc_gws_evaluate` accepts (a wrench's force has length at
/// least 1): a contact 10¹² torque scales from the torque reference, or a friction of 10¹².
pub const GMC_GWS_MAX_WRENCH_NORM: f64 = 1e12;
const _: () = assert!(GMC_GWS_MAX_WRENCH_NORM == quality::MAX_WRENCH_NORM);

/// The friction model and torque normalisation of the Grasp Wrench Space (docs/design.md,
/// "Grasp quality").
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct gmc_gws_params {
    /// `sizeof(gmc_gws_params)`, set by `gmc_gws_params_default`.
    pub struct_size: u32,
    /// Coulomb friction μ >= 0; 0 gives one wrench (the normal) per contact.
    pub friction: f64,
    /// Edges of the linearised friction cone, >= 3 when friction > 0.
    pub cone_edges: u32,
    /// Torque reference point (usually the object's centre of mass), object frame.
    pub torque_reference: [f64; 3],
    /// Torque scale ρ > 0 (usually the largest distance from the reference to the surface).
    pub torque_scale: f64,
    /// Torsional friction length γ_t >= 0 of the soft-finger model; 0 = off.
    pub torsional_friction: f64,
    /// `GMC_GWS_METHOD_FAST` (default) or `GMC_GWS_METHOD_HULL`.
    pub method: u32,
}

/// The minimum `struct_size` of `gmc_gws_params`: its first published layout ended at
/// `torsional_friction`; `method` came after it.
const GWS_PARAMS_MINIMUM_SIZE: usize = first_layout_size!(gmc_gws_params, torsional_friction);

impl Default for gmc_gws_params {
    fn default() -> Self {
        let rust = GwsParams::default();
        gmc_gws_params {
            struct_size: std::mem::size_of::<Self>() as u32,
            friction: rust.friction,
            cone_edges: rust.cone_edges,
            torque_reference: rust.torque_reference.into(),
            torque_scale: rust.torque_scale,
            torsional_friction: rust.torsional_friction,
            method: GMC_GWS_METHOD_FAST,
        }
    }
}

/// The quality of a contact set.
#[repr(C)]
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct gmc_gws_result {
    /// ε: the distance from the origin to the hull boundary when the origin is strictly
    /// inside (force closure), else 0.
    pub epsilon: f64,
    /// The 6-D hull volume; NAN when the hull was not built (the fast method, or fewer than 7
    /// wrenches or affine rank below 6).
    pub volume: f64,
    /// Whether the origin is strictly inside the hull.
    pub force_closure: bool,
    /// Affine rank of the primitive wrenches, 0 to 6.
    pub rank: u32,
    /// The smallest signed distance from the origin to a facet hyperplane (positive inside);
    /// NAN when unknown (no hull built and no force closure).
    pub min_signed_distance: f64,
    /// Number of hull facets; 0 when the hull was not built.
    pub facet_count: u32,
}

impl From<GwsResult> for gmc_gws_result {
    fn from(result: GwsResult) -> Self {
        gmc_gws_result {
            epsilon: result.epsilon,
            volume: result.hull.map_or(f64::NAN, |hull| hull.volume),
            force_closure: result.force_closure,
            rank: result.rank,
            min_signed_distance: result.min_signed_distance.unwrap_or(f64::NAN),
            facet_count: result.hull.map_or(0, |hull| hull.facet_count),
        }
    }
}

/// The status of a Rust GWS error: Qhull failures are numerical, the rest bad arguments.
pub(crate) fn gws_error(error: GwsError) -> FfiError {
    let status = match error {
        GwsError::Hull(_) => gmc_status::NumericalError,
        _ => gmc_status::InvalidArgument,
    };
    FfiError {
        status,
        message: error.to_string(),
    }
}

/// Reads caller GWS parameters (only the prefix its header declared).
///
/// # Safety
/// `params` is NULL or valid for `params->struct_size` bytes.
pub(crate) unsafe fn read_gws_params(
    params: *const gmc_gws_params,
    argument: &str,
) -> Result<GwsParams, FfiError> {
    // SAFETY: forwarded contract.
    let raw = unsafe {
        read_sized(
            params,
            gmc_gws_params::default(),
            GWS_PARAMS_MINIMUM_SIZE,
            argument,
        )
    }?;
    let method = match raw.method {
        GMC_GWS_METHOD_FAST => GwsMethod::Fast,
        GMC_GWS_METHOD_HULL => GwsMethod::Hull,
        other => {
            return Err(FfiError::invalid_argument(
                &format!("{argument}.method"),
                format!("{other} is not GMC_GWS_METHOD_FAST (0) or GMC_GWS_METHOD_HULL (1)"),
            ));
        }
    };
    Ok(GwsParams {
        friction: raw.friction,
        cone_edges: raw.cone_edges,
        torque_reference: Vector3::from(raw.torque_reference),
        torque_scale: raw.torque_scale,
        torsional_friction: raw.torsional_friction,
        method,
    })
}

/// Fills `params` with the defaults: μ = 0.5, 8 cone edges, torque reference at the origin,
/// ρ = 1, no torsional friction, the fast method, and `struct_size`.
///
/// `size` is the caller's `sizeof(gmc_gws_params)`: only that many bytes are written and
/// `struct_size` is set to them (the fields a newer library has and the caller's header lacks
/// are left out). Call it through the header's `gmc_gws_params_default`, which passes the size.
/// Fails with `GMC_STATUS_NULL_POINTER` for a NULL `params`, and with
/// `GMC_STATUS_INVALID_ARGUMENT` for a `size` below the struct's first published layout.
///
/// # Safety
/// `params` is NULL or valid for writing `size` bytes.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gws_params_default_sized(
    params: *mut gmc_gws_params,
    size: usize,
) -> gmc_status {
    // SAFETY: per the contract.
    ffi_guard!({
        unsafe {
            write_sized(
                params,
                gmc_gws_params::default(),
                size,
                GWS_PARAMS_MINIMUM_SIZE,
                "params",
            )
        }
    })
}

/// The Grasp Wrench Space quality of `count` contacts (docs/design.md, "Grasp quality"; the
/// values of GraspIt!, Dex-Net and RobWork).
///
/// `count = 0` is valid and gives ε = 0; so do fewer than 7 wrenches and rank-deficient sets.
/// `GMC_STATUS_INVALID_ARGUMENT` names the offending contact index or field: NaN or infinite
/// values, a zero or non-unit normal (beyond 1e-6), negative friction, fewer than 3 cone edges
/// with friction, a non-positive torque scale, an unknown method, more than
/// `GMC_GWS_MAX_WRENCHES` wrenches, a contact whose wrench is longer than
/// `GMC_GWS_MAX_WRENCH_NORM` (no grasp comes near it; beyond it the hull geometry overflows).
/// `GMC_STATUS_NUMERICAL_ERROR` carries Qhull's message when the hull fails. `*out` is written
/// only on success. Thread-safe; no state.
///
/// # Safety
/// `contacts` is valid for `count` contacts (NULL only with `count = 0`); `params` NULL or a
/// filled `gmc_gws_params`; `out` NULL or valid for one `gmc_gws_result`.
#[unsafe(no_mangle)]
#[must_use]
pub unsafe extern "C" fn gmc_gws_evaluate(
    contacts: *const gmc_contact,
    count: usize,
    params: *const gmc_gws_params,
    out: *mut gmc_gws_result,
) -> gmc_status {
    ffi_guard!({
        let out = Output::new(out, "out")?;
        // SAFETY: per the contract.
        let params = unsafe { read_gws_params(params, "params") }?;
        // The wrench bound before any allocation, so a hostile count fails fast.
        let per_contact = params.wrenches_per_contact();
        if count.saturating_mul(per_contact) > quality::MAX_WRENCHES {
            return Err(FfiError::invalid_argument(
                "count",
                format!(
                    "{count} contacts make more than GMC_GWS_MAX_WRENCHES = {} wrenches",
                    quality::MAX_WRENCHES
                ),
            ));
        }
        // SAFETY: per the contract.
        let raw = unsafe { read_slice(contacts, count, "contacts") }?;
        let contacts: Vec<Contact> = raw.iter().map(|c| Contact::from(*c)).collect();
        let result = quality::evaluate(&contacts, &params).map_err(gws_error)?;
        // SAFETY: per the contract.
        unsafe { out.write(result.into()) };
        Ok(())
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_layouts_are_the_header_layouts() {
        assert_eq!(std::mem::size_of::<gmc_contact>(), 48);
        assert_eq!(GWS_PARAMS_MINIMUM_SIZE, 64);
        assert_eq!(std::mem::size_of::<gmc_gws_params>(), 72);
        assert_eq!(std::mem::size_of::<gmc_gws_result>(), 40);
    }
}
