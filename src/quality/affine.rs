//! Small dense linear algebra in R⁶ for the fast path: orthonormal frames of affine hulls
//! (up to 7 points) and the 6×6 solve that gives a facet's hyperplane.

use super::Wrench;

/// A new direction shorter than this fraction of its edge counts as affinely dependent.
const DEPENDENCE_TOLERANCE: f64 = 1e-10;

/// A pivot smaller than this fraction of the largest entry makes a 6×6 system singular.
const PIVOT_TOLERANCE: f64 = 1e-12;

/// An orthonormal frame (modified Gram–Schmidt, re-orthogonalised once) of the affine hull
/// of `s_0, …, s_k`: directions `q_j` and the triangular `R` with `s_j − s_0 = Σ_i R_ij q_i`.
pub(crate) struct AffineFrame {
    origin: Wrench,
    basis: [Wrench; 6],
    r: [[f64; 6]; 6],
    dim: usize,
}

impl AffineFrame {
    /// The frame of `points` (1 to 7 of them), or `None` when they are affinely dependent
    /// within [`DEPENDENCE_TOLERANCE`].
    pub(crate) fn new(points: &[Wrench]) -> Option<Self> {
        let (&origin, rest) = points.split_first()?;
        if rest.len() > 6 {
            return None;
        }
        let mut frame = Self {
            origin,
            basis: [Wrench::zeros(); 6],
            r: [[0.0; 6]; 6],
            dim: 0,
        };
        for (j, point) in rest.iter().enumerate() {
            let edge = point - origin;
            let mut v = edge;
            for _pass in 0..2 {
                for i in 0..j {
                    let c = frame.basis[i].dot(&v);
                    v -= frame.basis[i] * c;
                    frame.r[i][j] += c;
                }
            }
            let length = v.norm();
            if length <= DEPENDENCE_TOLERANCE * edge.norm() || length == 0.0 {
                return None;
            }
            frame.r[j][j] = length;
            frame.basis[j] = v / length;
            frame.dim = j + 1;
        }
        Some(frame)
    }

    /// The point of the affine hull nearest the origin, and its affine coordinates
    /// (one per input point, summing to 1; entries past the input count are 0).
    pub(crate) fn nearest_to_origin(&self) -> ([f64; 7], Wrench) {
        let k = self.dim;
        let mut projection = [0.0; 6];
        let mut nearest = self.origin;
        for (p, q) in projection.iter_mut().zip(&self.basis[..k]) {
            *p = q.dot(&self.origin);
            nearest -= q * *p;
        }
        // R β = −Qᵀ s_0, back substitution.
        let mut beta = [0.0; 6];
        for i in (0..k).rev() {
            let tail: f64 = (i + 1..k).map(|j| self.r[i][j] * beta[j]).sum();
            beta[i] = (-projection[i] - tail) / self.r[i][i];
        }
        let mut coefficients = [0.0; 7];
        coefficients[0] = 1.0 - beta[..k].iter().sum::<f64>();
        coefficients[1..=k].copy_from_slice(&beta[..k]);
        (coefficients, nearest)
    }

    /// A unit vector orthogonal to the hull's directions: the coordinate axis with the largest
    /// component orthogonal to them, made orthogonal. `None` when the hull spans R⁶.
    pub(crate) fn orthogonal_direction(&self) -> Option<Wrench> {
        if self.dim == 6 {
            return None;
        }
        (0..6)
            .map(|axis| {
                let mut v = Wrench::ith(axis, 1.0);
                for _pass in 0..2 {
                    for q in &self.basis[..self.dim] {
                        v -= q * q.dot(&v);
                    }
                }
                v
            })
            .max_by(|a, b| a.norm_squared().total_cmp(&b.norm_squared()))
            .map(|v| v.normalize())
    }
}

/// Solves the 6×6 system `rows · a = 1` (each row dotted with `a` gives 1) by Gaussian
/// elimination with partial pivoting; `None` when a pivot falls below [`PIVOT_TOLERANCE`]
/// times the largest entry.
pub(crate) fn solve_unit_rhs(rows: &[Wrench; 6]) -> Option<Wrench> {
    let mut m = [[0.0f64; 7]; 6];
    let mut largest = 0.0f64;
    for (row, source) in m.iter_mut().zip(rows) {
        for (entry, &value) in row.iter_mut().zip(source.iter()) {
            *entry = value;
            largest = largest.max(value.abs());
        }
        row[6] = 1.0;
    }
    let threshold = PIVOT_TOLERANCE * largest;
    for col in 0..6 {
        let pivot = (col..6)
            .max_by(|&a, &b| m[a][col].abs().total_cmp(&m[b][col].abs()))
            .unwrap_or(col);
        if m[pivot][col].abs() <= threshold || m[pivot][col].is_nan() {
            return None;
        }
        m.swap(col, pivot);
        let (upper, lower) = m.split_at_mut(col + 1);
        let pivot_row = &upper[col];
        for row in lower {
            let factor = row[col] / pivot_row[col];
            if factor != 0.0 {
                for (entry, &p) in row[col..].iter_mut().zip(&pivot_row[col..]) {
                    *entry -= factor * p;
                }
            }
        }
    }
    let mut a = Wrench::zeros();
    for row in (0..6).rev() {
        let tail: f64 = (row + 1..6).map(|k| m[row][k] * a[k]).sum();
        a[row] = (m[row][6] - tail) / m[row][row];
    }
    Some(a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nearest_point_of_a_segment_and_its_coordinates() {
        // Segment from (2, −1, 0…) to (2, 3, 0…): nearest point (2, 0, 0…) at 1/4 of the way.
        let a = Wrench::new(2.0, -1.0, 0.0, 0.0, 0.0, 0.0);
        let b = Wrench::new(2.0, 3.0, 0.0, 0.0, 0.0, 0.0);
        let frame = AffineFrame::new(&[a, b]).unwrap();
        let (coefficients, nearest) = frame.nearest_to_origin();
        assert!((nearest - Wrench::ith(0, 2.0)).norm() < 1e-15);
        assert!((coefficients[0] - 0.75).abs() < 1e-15);
        assert!((coefficients[1] - 0.25).abs() < 1e-15);
        let v = frame.orthogonal_direction().unwrap();
        assert!((v.norm() - 1.0).abs() < 1e-15 && v.dot(&(b - a)).abs() < 1e-15);
    }

    #[test]
    fn full_simplex_reaches_the_origin_with_barycentric_coordinates() {
        // Simplex with vertices e_1..e_6 and −(1,…,1): the origin has coordinates 1/7 each.
        let mut points: Vec<Wrench> = (0..6).map(|k| Wrench::ith(k, 1.0)).collect();
        points.push(Wrench::repeat(-1.0));
        let frame = AffineFrame::new(&points).unwrap();
        let (coefficients, nearest) = frame.nearest_to_origin();
        assert!(nearest.norm() < 1e-15);
        for c in coefficients {
            assert!((c - 1.0 / 7.0).abs() < 1e-15, "{coefficients:?}");
        }
        assert!(frame.orthogonal_direction().is_none());
    }

    #[test]
    fn dependent_points_have_no_frame() {
        let a = Wrench::ith(0, 1.0);
        let b = Wrench::ith(1, 1.0);
        assert!(AffineFrame::new(&[a, b, (a + b) * 0.5]).is_none());
        assert!(AffineFrame::new(&[a, a]).is_none());
        assert!(AffineFrame::new(&[]).is_none());
    }

    #[test]
    fn unit_rhs_solve() {
        // Rows 2 e_k: a = (1/2, …, 1/2); a singular system has no solution.
        let rows: [Wrench; 6] = std::array::from_fn(|k| Wrench::ith(k, 2.0));
        let a = solve_unit_rhs(&rows).unwrap();
        assert!((a - Wrench::repeat(0.5)).norm() < 1e-15);
        let mut singular = rows;
        singular[5] = singular[4];
        assert!(solve_unit_rhs(&singular).is_none());
    }
}
