//! The bundled plate: a revolved profile with a flat well, a rising rim and a rounded edge.

use std::f64::consts::PI;

use super::Resolution;
use super::revolve::{Profile, revolve, revolved};
use crate::geometry::TriangleMesh;

/// Radius of the flat well (m), where the underside starts to rise.
pub(super) const WELL_RADIUS: f64 = 0.07;
/// Radius where the rim's rounded edge begins (m); the plate's radius adds half its thickness.
pub(super) const RIM_RADIUS: f64 = 0.126;
/// How high the underside rises at the rim (m), and the plate's thickness (m).
pub(super) const RIM_RISE: f64 = 0.015;
pub(super) const THICKNESS: f64 = 0.004;

/// The height of the underside at radius `r` (flat in the well, then a smooth rise).
pub(super) fn underside(r: f64) -> f64 {
    let x = ((r - WELL_RADIUS) / (RIM_RADIUS - WELL_RADIUS)).clamp(0.0, 1.0);
    RIM_RISE * x * x * (3.0 - 2.0 * x)
}

/// The plate mesh at `resolution` (see [`super::plate()`]).
pub fn plate_with(resolution: &Resolution) -> TriangleMesh {
    let Resolution { segments, step } = resolution.clamped();
    let rise_length = (RIM_RADIUS - WELL_RADIUS).hypot(RIM_RISE);
    let mut profile = Profile::from_axis(0.0, step);
    profile.line_to([WELL_RADIUS, 0.0]);
    profile.curve(rise_length, 1, |t| {
        let r = WELL_RADIUS + t * (RIM_RADIUS - WELL_RADIUS);
        [r, underside(r)]
    });
    profile.arc(
        [RIM_RADIUS, RIM_RISE + THICKNESS / 2.0],
        THICKNESS / 2.0,
        -PI / 2.0,
        PI / 2.0,
    );
    profile.curve(rise_length, 1, |t| {
        let r = RIM_RADIUS - t * (RIM_RADIUS - WELL_RADIUS);
        [r, underside(r) + THICKNESS]
    });
    profile.line_to([0.0, THICKNESS]);
    let surface = revolve(&profile, segments, revolved, &[]);
    TriangleMesh::from_trusted_parts(surface.vertices, surface.triangles)
}
