//! The bundled pitcher: a thick-walled body of revolution with a lip spout and a handle.

use std::f64::consts::PI;

use nalgebra::Vector3;

use super::Resolution;
use super::revolve::{Opening, Profile, revolve, revolved};
use super::tube::{Station, TubeEnd, lerp_sections, rounded, section, sweep};
use crate::geometry::TriangleMesh;

/// Height of the rim's top before the spout lifts it (m).
pub(super) const RIM_HEIGHT: f64 = 0.222;
/// Wall thickness (m).
pub(super) const WALL: f64 = 0.004;
/// Thickness of the bottom (m): the cavity's floor is at this height.
pub(super) const BOTTOM: f64 = 0.008;
/// The outer wall's radius at heights `z` (m), piecewise linear: foot, belly, neck, rim.
pub(super) const OUTER_RADIUS: [(f64, f64); 4] =
    [(0.0, 0.060), (0.100, 0.068), (0.190, 0.061), (0.220, 0.064)];
/// How far the spout pushes the rim out (+x) and up (m), and its half-width (rad).
pub(super) const SPOUT_REACH: f64 = 0.02;
const SPOUT_LIFT: f64 = 0.006;
const SPOUT_HALF_ANGLE: f64 = 0.6;
/// The spout shapes the wall from this height up.
const SPOUT_START: f64 = 0.15;
/// Heights of the handle's upper and lower roots (centres, m), on the −x side.
pub(super) const HANDLE_HEIGHTS: [f64; 2] = [0.165, 0.055];
/// How far the middle of the handle's centre line stands off the wall (m).
pub(super) const HANDLE_REACH: f64 = 0.04;
/// The handle's nominal width (along y) and thickness (m); the grid rounds them.
const HANDLE_WIDTH: f64 = 0.024;
const HANDLE_THICKNESS: f64 = 0.014;
const OUTER_FILLET: f64 = 0.008;
const INNER_FILLET: f64 = 0.004;

/// The outer wall's radius at height `z`.
pub(super) fn outer_radius(z: f64) -> f64 {
    let pieces = OUTER_RADIUS.windows(2);
    let mut radius = OUTER_RADIUS[0].1;
    for piece in pieces {
        let [(z0, r0), (z1, r1)] = [piece[0], piece[1]];
        if z >= z0 {
            radius = r0 + (r1 - r0) * ((z.min(z1) - z0) / (z1 - z0));
        }
    }
    radius
}

/// The pitcher mesh at `resolution` (see [`super::pitcher()`]).
pub fn pitcher_with(resolution: &Resolution) -> TriangleMesh {
    let Resolution { segments, step } = resolution.clamped();
    let [(_, _), (belly_z, belly_r), (neck_z, neck_r), (flare_z, flare_r)] = OUTER_RADIUS;
    let mut profile = Profile::from_axis(0.0, step);
    let foot = outer_radius(OUTER_FILLET);
    profile.line_to([foot - OUTER_FILLET, 0.0]);
    profile.arc([foot - OUTER_FILLET, OUTER_FILLET], OUTER_FILLET, -PI / 2.0, 0.0);
    let belly = profile.line_to([belly_r, belly_z]);
    let neck = profile.line_to([neck_r, neck_z]);
    profile.line_to([flare_r, flare_z]);
    profile.arc([flare_r - WALL / 2.0, flare_z], WALL / 2.0, 0.0, PI);
    profile.line_to([neck_r - WALL, neck_z]);
    profile.line_to([belly_r - WALL, belly_z]);
    let heel = BOTTOM + INNER_FILLET;
    profile.line_to([outer_radius(heel) - WALL, heel]);
    let floor = outer_radius(heel) - WALL - INNER_FILLET;
    profile.arc([floor, heel], INNER_FILLET, 0.0, -PI / 2.0);
    profile.line_to([0.0, BOTTOM]);

    // The handle's two roots, openings of the same size in the neck and the belly on −x.
    let rows = Opening::rows_for(&profile, &neck, HANDLE_THICKNESS);
    let radius = outer_radius(HANDLE_HEIGHTS[0]);
    let root = |wall, z| Opening::handle_root(&profile, wall, segments, [radius, z, HANDLE_WIDTH], rows);
    let (upper, lower) = (root(neck, HANDLE_HEIGHTS[0]), root(belly, HANDLE_HEIGHTS[1]));
    let mut surface = revolve(&profile, segments, spout, &[upper.clone(), lower.clone()]);

    // Both roots' borders in one order: `a` runs along y, `c` across the handle's thickness
    // from its outer side (away from the other root) inwards, so ring k at one root meets ring
    // k at the other without a twist.
    debug_assert_eq!(upper.size(), lower.size());
    let (top, bottom) = (upper.border_center(&surface), lower.border_center(&surface));
    // The centre line: a half-ellipse in the xz plane leaving each root along −x / +x.
    let station = |angle: f64| {
        let center =
            top + (bottom - top) * ((1.0 - angle.cos()) / 2.0) - Vector3::x() * (HANDLE_REACH * angle.sin());
        let tangent = (bottom - top) * (angle.sin() / 2.0) - Vector3::x() * (HANDLE_REACH * angle.cos());
        Station::new(center, &tangent, &Vector3::y())
    };
    let order = upper.counter_clockwise_offsets(&surface, false, &station(0.0));
    let (start, end) = (
        upper.border(&surface, &order, false),
        lower.border(&surface, &order, true),
    );
    let start_section = section(&surface.vertices, &start, &station(0.0));
    let end_section = section(&surface.vertices, &end, &station(PI));
    let path_length = PI * (HANDLE_REACH + (top - bottom).norm() / 2.0) / 2.0;
    let ring_count = ((path_length / step).ceil() as usize).max(6);
    let rings: Vec<Vec<Vector3<f64>>> = (1..ring_count)
        .map(|k| {
            let t = k as f64 / ring_count as f64;
            let at = station(PI * t);
            let section = rounded(
                &lerp_sections(&start_section, &end_section, t),
                2.0,
                (PI * t).sin(),
            );
            section.into_iter().map(|p| at.place(p)).collect()
        })
        .collect();
    sweep(
        &mut surface.vertices,
        &mut surface.triangles,
        &start,
        &rings,
        TubeEnd::Attached(&end),
    );
    TriangleMesh::from_trusted_parts(surface.vertices, surface.triangles)
}

/// The body's revolution, with the rim near +x pushed out and up into a lip. The push depends
/// on height and angle only, so the inner and outer walls move together and the wall keeps its
/// thickness; it grows with height, so the profile stays simple.
fn spout(angle: f64, [r, z]: [f64; 2]) -> Vector3<f64> {
    let phi = if angle > PI { angle - 2.0 * PI } else { angle };
    let across = if phi.abs() < SPOUT_HALF_ANGLE {
        (PI * phi / (2.0 * SPOUT_HALF_ANGLE)).cos().powi(2)
    } else {
        0.0
    };
    let x = ((z - SPOUT_START) / (RIM_HEIGHT - SPOUT_START)).clamp(0.0, 1.0);
    let up = x * x * (3.0 - 2.0 * x);
    revolved(
        angle,
        [r + SPOUT_REACH * across * up * up, z + SPOUT_LIFT * across * up],
    )
}
