//! R^d, where the chart is plain addition.

use nalgebra::DVector;

use super::{StateSpace, Tangent};

/// The Euclidean space R^d: points are `DVector<f64>` of length `d`, `x ⊕ δ = x + δ`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EuclideanSpace {
    dimension: usize,
}

impl EuclideanSpace {
    /// R^d.
    pub fn new(dimension: usize) -> Self {
        Self { dimension }
    }
}

impl StateSpace for EuclideanSpace {
    type Point = DVector<f64>;

    fn dimension(&self) -> usize {
        self.dimension
    }

    fn contains(&self, x: &DVector<f64>) -> bool {
        x.len() == self.dimension && x.iter().all(|v| v.is_finite())
    }

    fn retract(&self, x: &DVector<f64>, delta: &Tangent) -> DVector<f64> {
        x + delta
    }

    fn local_coordinates(&self, x: &DVector<f64>, y: &DVector<f64>) -> Option<Tangent> {
        Some(y - x)
    }

    fn in_chart_domain(&self, _delta: &Tangent) -> bool {
        true
    }

    fn chart_density(&self, _xi: &Tangent) -> f64 {
        1.0
    }
}
