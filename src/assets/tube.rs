//! Tubes swept from an opening of a revolved surface: the handles. A tube's first ring is the
//! opening's border itself, so the handle and the body form one closed surface, not two
//! overlapping shells.

use nalgebra::Vector3;

/// Grid offsets `(a, c)` around a rectangle of `width × height` quads, in order:
/// `(0, 0) → (width, 0) → (width, height) → (0, height) → (0, 1)`.
pub(super) fn rectangle_loop(width: usize, height: usize) -> Vec<(usize, usize)> {
    let bottom = (0..width).map(|a| (a, 0));
    let right = (0..height).map(|c| (width, c));
    let top = (1..=width).rev().map(|a| (a, height));
    let left = (1..=height).rev().map(|c| (0, c));
    bottom.chain(right).chain(top).chain(left).collect()
}

/// A cross-section plane along a tube: its centre and its axes `u`, `v` (unit, orthogonal);
/// the tube runs along `u × v`.
#[derive(Clone, Copy, Debug)]
pub(super) struct Station {
    pub(super) center: Vector3<f64>,
    pub(super) u: Vector3<f64>,
    pub(super) v: Vector3<f64>,
}

impl Station {
    /// A station at `center` for a tube running along `tangent`, with `u` along `side` (which
    /// must not be parallel to `tangent`).
    pub(super) fn new(center: Vector3<f64>, tangent: &Vector3<f64>, side: &Vector3<f64>) -> Self {
        let tangent = tangent.normalize();
        let u = (side - tangent * tangent.dot(side)).normalize();
        Self {
            center,
            u,
            v: tangent.cross(&u),
        }
    }

    /// The coordinates of `point` projected on this plane.
    pub(super) fn local(&self, point: &Vector3<f64>) -> [f64; 2] {
        let d = point - self.center;
        [d.dot(&self.u), d.dot(&self.v)]
    }

    /// The point with plane coordinates `[a, b]`.
    pub(super) fn place(&self, [a, b]: [f64; 2]) -> Vector3<f64> {
        self.center + self.u * a + self.v * b
    }
}

/// The section of a ring of existing vertices, projected on `station`'s plane.
pub(super) fn section(vertices: &[Vector3<f64>], ring: &[u32], station: &Station) -> Vec<[f64; 2]> {
    ring.iter()
        .map(|&i| station.local(&vertices[i as usize]))
        .collect()
}

/// Twice the signed area of a closed polygon: positive when counter-clockwise.
pub(super) fn twice_signed_area(section: &[[f64; 2]]) -> f64 {
    let next = section.iter().cycle().skip(1);
    section
        .iter()
        .zip(next)
        .map(|(p, q)| p[0] * q[1] - q[0] * p[1])
        .sum()
}

/// Moves each point of a star-shaped section along its ray from the centre towards the
/// superellipse `|u/A|^p + |v/B|^p = 1` through the section's extremes: `amount` 0 leaves it,
/// 1 puts it on the curve (p = 2 an ellipse, larger p a rounded rectangle). The angular order is
/// kept, so the result is a simple polygon again.
pub(super) fn rounded(section: &[[f64; 2]], exponent: f64, amount: f64) -> Vec<[f64; 2]> {
    let half = |axis: usize| section.iter().map(|p| p[axis].abs()).fold(0.0, f64::max);
    let (half_u, half_v) = (half(0), half(1));
    section
        .iter()
        .map(|&[a, b]| {
            let norm =
                ((a / half_u).abs().powf(exponent) + (b / half_v).abs().powf(exponent)).powf(1.0 / exponent);
            let factor = 1.0 - amount + amount / norm;
            [a * factor, b * factor]
        })
        .collect()
}

/// Linear interpolation between two sections of equal length.
pub(super) fn lerp_sections(from: &[[f64; 2]], to: &[[f64; 2]], t: f64) -> Vec<[f64; 2]> {
    from.iter()
        .zip(to)
        .map(|(p, q)| [p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])])
        .collect()
}

/// How a tube ends.
pub(super) enum TubeEnd<'a> {
    /// On an existing ring of vertices (another opening), in the same order as the start ring.
    Attached(&'a [u32]),
    /// Closed by a flat fan about the last ring's centroid.
    Capped,
}

/// Appends a tube from the `start` ring (indices of existing vertices) through `rings` (new
/// positions) to `end`. Every ring has the start ring's length and order, and that order turns
/// counter-clockwise about the direction of travel (from `start` towards the end): then every
/// triangle faces out of the tube.
pub(super) fn sweep(
    vertices: &mut Vec<Vector3<f64>>,
    triangles: &mut Vec<[u32; 3]>,
    start: &[u32],
    rings: &[Vec<Vector3<f64>>],
    end: TubeEnd<'_>,
) {
    let mut previous = start.to_vec();
    for ring in rings {
        let first = vertices.len() as u32;
        vertices.extend(ring);
        let current: Vec<u32> = (first..first + ring.len() as u32).collect();
        connect(triangles, &previous, &current);
        previous = current;
    }
    match end {
        TubeEnd::Attached(last) => connect(triangles, &previous, last),
        TubeEnd::Capped => {
            let centroid = previous
                .iter()
                .map(|&i| vertices[i as usize])
                .sum::<Vector3<f64>>()
                / previous.len() as f64;
            let center = vertices.len() as u32;
            vertices.push(centroid);
            let next = previous.iter().cycle().skip(1);
            triangles.extend(previous.iter().zip(next).map(|(&a, &b)| [center, a, b]));
        }
    }
}

/// The band of triangles between two rings of equal length, `near` first along the tube.
fn connect(triangles: &mut Vec<[u32; 3]>, near: &[u32], far: &[u32]) {
    let n = near.len();
    for k in 0..n {
        let (a, b) = (near[k], near[(k + 1) % n]);
        let (c, d) = (far[(k + 1) % n], far[k]);
        triangles.push([a, b, c]);
        triangles.push([a, c, d]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_rectangle_loop_visits_each_border_point_once() {
        let border = rectangle_loop(3, 2);
        assert_eq!(border.len(), 10);
        assert_eq!(&border[..4], &[(0, 0), (1, 0), (2, 0), (3, 0)]);
        assert_eq!(border.last(), Some(&(0, 1)));
        let mut sorted = border.clone();
        sorted.sort_unstable();
        sorted.dedup();
        assert_eq!(sorted.len(), 10);
        let as_points: Vec<[f64; 2]> = border.iter().map(|&(a, c)| [a as f64, c as f64]).collect();
        assert_eq!(twice_signed_area(&as_points), 12.0);
    }

    #[test]
    fn full_rounding_puts_a_square_on_its_inscribed_circle() {
        let square = [[1.0, 1.0], [-1.0, 1.0], [-1.0, -1.0], [1.0, -1.0], [1.0, 0.0]];
        for [a, b] in rounded(&square, 2.0, 1.0) {
            assert!((a.hypot(b) - 1.0).abs() < 1e-15);
        }
        assert_eq!(rounded(&square, 2.0, 0.0), square.to_vec());
    }
}
