//! What a sampler needs of a state space: points, and a chart `x ⊕ δ` with its inverse at every
//! point.

use nalgebra::DVector;

/// Chart coordinates at a point (a tangent vector), `δ ∈ R^d` with `d` the space's dimension.
pub type Tangent = DVector<f64>;

/// A state space with a chart at every point.
///
/// The samplers never add points: they move by `x ⊕ δ` ([`StateSpace::retract`]) and measure
/// by its inverse ([`StateSpace::local_coordinates`]). Densities (targets, proposals) are taken
/// with respect to the space's reference measure, whose density in the chart at any point is
/// [`StateSpace::chart_density`] (Lebesgue on R^d, Haar on the rotations of a pose).
pub trait StateSpace: Clone {
    /// A point of the space.
    type Point: Clone + std::fmt::Debug;

    /// The dimension `d` of the charts (the length of every [`Tangent`]).
    fn dimension(&self) -> usize;

    /// Whether `x` is a point of this space: the right number of components, all finite.
    fn contains(&self, x: &Self::Point) -> bool;

    /// `x ⊕ δ`, the point at chart coordinates `δ` around `x`.
    ///
    /// # Panics
    /// If `delta` does not have [`StateSpace::dimension`] components.
    fn retract(&self, x: &Self::Point, delta: &Tangent) -> Self::Point;

    /// The chart coordinates of `y` at `x`, so that `x ⊕ local_coordinates(x, y) = y`; `None`
    /// where the chart does not reach `y` (a relative half turn on poses).
    fn local_coordinates(&self, x: &Self::Point, y: &Self::Point) -> Option<Tangent>;

    /// Whether `δ` lies where the chart is one-to-one (`|δ_r| < π` on poses; all of R^d).
    ///
    /// A proposed step outside counts as a rejection (docs/design.md, "Samplers").
    fn in_chart_domain(&self, delta: &Tangent) -> bool;

    /// The density of the reference measure in chart coordinates at `ξ`, relative to its value
    /// at `ξ = 0`: 1 on R^d, the Haar density `J(θ) = 2(1 − cos θ)/θ²` of the rotation part on
    /// poses.
    fn chart_density(&self, xi: &Tangent) -> f64;
}
