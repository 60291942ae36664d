//! Surfaces of revolution: a profile in the (r, z) half-plane turned about the z axis, with
//! rectangular openings left in its grid where tubes (handles) are attached.

use std::f64::consts::TAU;
use std::ops::Range;

use nalgebra::Vector3;

use super::tube::{Station, rectangle_loop, section, twice_signed_area};

/// A profile: points `[r, z]` from a point on the axis to a point on the axis, with the solid on
/// the left when walking along it (r to the right, z up). Turned about z, it bounds a closed,
/// outward-oriented surface of genus 0.
pub(super) struct Profile {
    points: Vec<[f64; 2]>,
    step: f64,
}

impl Profile {
    /// A profile starting on the axis at height `z`, sampled at most `step` apart.
    pub(super) fn from_axis(z: f64, step: f64) -> Self {
        Self {
            points: vec![[0.0, z]],
            step,
        }
    }

    /// The last point.
    pub(super) fn end(&self) -> [f64; 2] {
        self.points[self.points.len() - 1]
    }

    /// The point of index `row`.
    pub(super) fn point(&self, row: usize) -> [f64; 2] {
        self.points[row]
    }

    /// A straight line to `[r, z]`; returns the indices of the points added.
    pub(super) fn line_to(&mut self, to: [f64; 2]) -> Range<usize> {
        let from = self.end();
        let length = (to[0] - from[0]).hypot(to[1] - from[1]);
        self.curve(length, 1, |t| {
            [from[0] + t * (to[0] - from[0]), from[1] + t * (to[1] - from[1])]
        })
    }

    /// A circular arc about `center` from angle `from` to angle `to` (radians, measured from +r
    /// towards +z); it must start at the current end. Returns the indices of the points added.
    pub(super) fn arc(&mut self, center: [f64; 2], radius: f64, from: f64, to: f64) -> Range<usize> {
        debug_assert!({
            let [r, z] = self.end();
            (r - center[0] - radius * from.cos()).abs() < 1e-12
                && (z - center[1] - radius * from.sin()).abs() < 1e-12
        });
        let min_segments = (3.0 * (to - from).abs() / std::f64::consts::FRAC_PI_2).ceil() as usize;
        self.curve(radius * (to - from).abs(), min_segments, |t| {
            let angle = from + t * (to - from);
            [center[0] + radius * angle.cos(), center[1] + radius * angle.sin()]
        })
    }

    /// Samples `curve(t)` for `t` in (0, 1] with at least `min_segments` pieces and pieces at
    /// most `step` long (by the given `length`); `curve(0)` must be the current end.
    pub(super) fn curve(
        &mut self,
        length: f64,
        min_segments: usize,
        curve: impl Fn(f64) -> [f64; 2],
    ) -> Range<usize> {
        let segments = ((length / self.step).ceil() as usize).max(min_segments).max(1);
        let start = self.points.len();
        self.points
            .extend((1..=segments).map(|k| curve(k as f64 / segments as f64)));
        start..self.points.len()
    }

    /// The row (point index) in `rows` whose height is closest to `z`.
    pub(super) fn row_nearest(&self, rows: Range<usize>, z: f64) -> usize {
        let distance = |row: usize| (self.points[row][1] - z).abs();
        rows.clone()
            .min_by(|&a, &b| distance(a).total_cmp(&distance(b)))
            .unwrap_or(rows.start)
    }
}

/// A rectangle of grid quads left open: quads between rows `rows.start..rows.end + 1` and
/// columns `columns.start..columns.end + 1` (columns do not wrap around).
#[derive(Clone, Debug)]
pub(super) struct Opening {
    pub(super) rows: Range<usize>,
    pub(super) columns: Range<usize>,
}

impl Opening {
    /// The number of rows of the straight wall segment `wall` (rows as returned by
    /// [`Profile::line_to`]) closest to `height` metres, at least 1.
    pub(super) fn rows_for(profile: &Profile, wall: &Range<usize>, height: f64) -> usize {
        ((height / row_spacing(profile, wall)).round() as usize).max(1)
    }

    /// The root of a handle on the −x side (angle π): an opening about `width` wide (around the
    /// axis, at `radius`) and `rows` rows high, centred near height `z`, whose vertex rows all
    /// lie on the straight wall segment `wall` (rows as returned by [`Profile::line_to`]). An
    /// even number of columns, at least 2, so that the opening is centred on −x.
    pub(super) fn handle_root(
        profile: &Profile,
        wall: Range<usize>,
        segments: usize,
        [radius, z, width]: [f64; 3],
        rows: usize,
    ) -> Opening {
        let column_spacing = column_angle(1, segments) * radius;
        let columns = 2 * ((width / (2.0 * column_spacing)).round() as usize).max(1);
        let half_height = row_spacing(profile, &wall) * rows as f64 / 2.0;
        // Vertex rows `first..=first + rows`, all on the segment (which starts one row early).
        let first = profile.row_nearest(wall.start - 1..wall.end - rows, z - half_height);
        Opening {
            rows: first..first + rows,
            columns: segments / 2 - columns / 2..segments / 2 + columns / 2,
        }
    }

    /// The number of quads across (columns) and up (rows).
    pub(super) fn size(&self) -> (usize, usize) {
        (self.columns.len(), self.rows.len())
    }

    /// The border's vertices in the order of `offsets` (`(a, c)` as from [`rectangle_loop`]):
    /// `a` counts columns, `c` rows, upwards (from the lowest row) if `upwards`, else downwards
    /// from the highest.
    pub(super) fn border(&self, surface: &Revolution, offsets: &[(usize, usize)], upwards: bool) -> Vec<u32> {
        let row = |c: usize| {
            if upwards {
                self.rows.start + c
            } else {
                self.rows.end - c
            }
        };
        offsets
            .iter()
            .map(|&(a, c)| surface.vertex(row(c), self.columns.start + a))
            .collect()
    }

    /// The mean position of the border's vertices.
    pub(super) fn border_center(&self, surface: &Revolution) -> Vector3<f64> {
        let border = self.border(
            surface,
            &rectangle_loop(self.columns.len(), self.rows.len()),
            true,
        );
        border
            .iter()
            .map(|&i| surface.vertices[i as usize])
            .sum::<Vector3<f64>>()
            / border.len() as f64
    }

    /// The offsets of [`rectangle_loop`], in the direction in which the border (read with
    /// `upwards` as in [`Opening::border`]) turns counter-clockwise on `station`'s plane: the
    /// order of a tube's rings leaving the opening through `station`.
    pub(super) fn counter_clockwise_offsets(
        &self,
        surface: &Revolution,
        upwards: bool,
        station: &Station,
    ) -> Vec<(usize, usize)> {
        let mut offsets = rectangle_loop(self.columns.len(), self.rows.len());
        let border = self.border(surface, &offsets, upwards);
        if twice_signed_area(&section(&surface.vertices, &border, station)) < 0.0 {
            offsets.reverse();
        }
        offsets
    }

    fn contains(&self, row: usize, column: usize) -> bool {
        self.rows.contains(&row) && self.columns.contains(&column)
    }
}

/// The height between consecutive rows of a straight wall segment.
fn row_spacing(profile: &Profile, wall: &Range<usize>) -> f64 {
    profile.point(wall.start)[1] - profile.point(wall.start - 1)[1]
}

/// A revolved surface: vertex grid (row = profile point, column = angle) and triangles.
pub(super) struct Revolution {
    pub(super) vertices: Vec<Vector3<f64>>,
    pub(super) triangles: Vec<[u32; 3]>,
    rows: usize,
    segments: usize,
}

impl Revolution {
    /// The vertex at profile point `row` and angle `2π · column / segments` (columns wrap);
    /// the end rows are single poles on the axis.
    pub(super) fn vertex(&self, row: usize, column: usize) -> u32 {
        match row {
            0 => 0,
            _ if row == self.rows - 1 => (1 + (self.rows - 2) * self.segments) as u32,
            _ => (1 + (row - 1) * self.segments + column % self.segments) as u32,
        }
    }
}

/// The angle of column `column` of `segments`.
pub(super) fn column_angle(column: usize, segments: usize) -> f64 {
    TAU * column as f64 / segments as f64
}

/// Turns `profile` about z in `segments` columns; `place(angle, [r, z])` gives each vertex's
/// position (the plain revolution is `(r cos φ, r sin φ, z)`; a deformation may bend it, and
/// must map the axis to the axis). The quads of `openings` are left out.
pub(super) fn revolve(
    profile: &Profile,
    segments: usize,
    place: impl Fn(f64, [f64; 2]) -> Vector3<f64>,
    openings: &[Opening],
) -> Revolution {
    let rows = profile.points.len();
    debug_assert!(rows >= 3 && profile.points[0][0] == 0.0 && profile.end()[0] == 0.0);
    let mut vertices = vec![place(0.0, profile.points[0])];
    for &point in &profile.points[1..rows - 1] {
        vertices.extend((0..segments).map(|column| place(column_angle(column, segments), point)));
    }
    vertices.push(place(0.0, profile.end()));
    let mut surface = Revolution {
        vertices,
        triangles: Vec::with_capacity(2 * segments * (rows - 2)),
        rows,
        segments,
    };
    for row in 0..rows - 1 {
        for column in (0..segments).filter(|&c| !openings.iter().any(|o| o.contains(row, c))) {
            // Walking up the profile (rows) and around the axis (columns), `(row, column)` →
            // `(row, column + 1)` → `(row + 1, column + 1)` turns counter-clockwise seen from
            // the side where the solid is not: outward.
            let v = |r: usize, c: usize| surface.vertex(r, c);
            let (a, b, c, d) = (
                v(row, column),
                v(row, column + 1),
                v(row + 1, column + 1),
                v(row + 1, column),
            );
            if row != 0 {
                surface.triangles.push([a, b, c]);
            }
            if row + 1 != rows - 1 {
                surface.triangles.push([a, c, d]);
            }
        }
    }
    surface
}

/// The plain revolution: `(r cos φ, r sin φ, z)`.
pub(super) fn revolved(angle: f64, [r, z]: [f64; 2]) -> Vector3<f64> {
    Vector3::new(r * angle.cos(), r * angle.sin(), z)
}
