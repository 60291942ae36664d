//! The bundled pan: a shallow thick-walled body of revolution with a long straight handle.

use std::f64::consts::PI;

use nalgebra::Vector3;

use super::Resolution;
use super::revolve::{Opening, Profile, revolve, revolved};
use super::tube::{Station, TubeEnd, rounded, section, sweep};
use crate::geometry::TriangleMesh;

/// Outer radius of the wall (m) and height of the rim's top (m).
pub(super) const RADIUS: f64 = 0.13;
pub(super) const HEIGHT: f64 = 0.05;
/// Wall and bottom thickness (m).
pub(super) const WALL: f64 = 0.004;
pub(super) const BOTTOM: f64 = 0.005;
/// The handle: height of its root's centre, length, upward tilt (rad), nominal width and
/// thickness (m; the grid rounds them), and how much narrower its end is than its root.
pub(super) const HANDLE_HEIGHT: f64 = 0.036;
pub(super) const HANDLE_LENGTH: f64 = 0.2;
pub(super) const HANDLE_TILT: f64 = 12.0 * PI / 180.0;
const HANDLE_WIDTH: f64 = 0.026;
const HANDLE_THICKNESS: f64 = 0.012;
const HANDLE_TAPER: f64 = 0.25;
const OUTER_FILLET: f64 = 0.015;
const INNER_FILLET: f64 = 0.011;

/// The pan mesh at `resolution` (see [`super::pan()`]).
pub fn pan_with(resolution: &Resolution) -> TriangleMesh {
    let Resolution { segments, step } = resolution.clamped();
    let mut profile = Profile::from_axis(0.0, step);
    profile.line_to([RADIUS - OUTER_FILLET, 0.0]);
    profile.arc(
        [RADIUS - OUTER_FILLET, OUTER_FILLET],
        OUTER_FILLET,
        -PI / 2.0,
        0.0,
    );
    let wall = profile.line_to([RADIUS, HEIGHT - WALL / 2.0]);
    profile.arc([RADIUS - WALL / 2.0, HEIGHT - WALL / 2.0], WALL / 2.0, 0.0, PI);
    let heel = BOTTOM + INNER_FILLET;
    profile.line_to([RADIUS - WALL, heel]);
    profile.arc([RADIUS - WALL - INNER_FILLET, heel], INNER_FILLET, 0.0, -PI / 2.0);
    profile.line_to([0.0, BOTTOM]);

    let rows = Opening::rows_for(&profile, &wall, HANDLE_THICKNESS);
    let root = Opening::handle_root(
        &profile,
        wall,
        segments,
        [RADIUS, HANDLE_HEIGHT, HANDLE_WIDTH],
        rows,
    );
    let mut surface = revolve(&profile, segments, revolved, std::slice::from_ref(&root));

    // The section's v axis points down the wall, so the border is read downwards.
    let direction = Vector3::new(-HANDLE_TILT.cos(), 0.0, HANDLE_TILT.sin());
    let center = root.border_center(&surface);
    let station = |distance: f64| Station::new(center + direction * distance, &direction, &Vector3::y());
    let order = root.counter_clockwise_offsets(&surface, false, &station(0.0));
    let start = root.border(&surface, &order, false);
    let start_section = section(&surface.vertices, &start, &station(0.0));
    let ring_count = ((HANDLE_LENGTH / (4.0 * step)).ceil() as usize).max(4);
    let rings: Vec<Vec<Vector3<f64>>> = (1..=ring_count)
        .map(|k| {
            let t = k as f64 / ring_count as f64;
            let at = station(HANDLE_LENGTH * t);
            let narrowing = 1.0 - HANDLE_TAPER * t;
            let tapered: Vec<[f64; 2]> = start_section.iter().map(|&[a, b]| [a * narrowing, b]).collect();
            let rounding = (t / 0.2).min(1.0);
            rounded(&tapered, 4.0, rounding * rounding * (3.0 - 2.0 * rounding))
                .into_iter()
                .map(|p| at.place(p))
                .collect()
        })
        .collect();
    sweep(
        &mut surface.vertices,
        &mut surface.triangles,
        &start,
        &rings,
        TubeEnd::Capped,
    );
    TriangleMesh::from_trusted_parts(surface.vertices, surface.triangles)
}
