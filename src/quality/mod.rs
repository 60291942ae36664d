//! Grasp Wrench Space (GWS) quality: the Ferrari–Canny L1 ε of a set of contacts
//! (docs/design.md, "Grasp quality": the same contract as GraspIt!, Dex-Net and RobWork).
//!
//! Each contact's linearised friction cone gives primitive wrenches `(f, (p − c_o) × f / ρ)`
//! ([`primitive_wrenches`]); the GWS is their convex hull, and ε is the distance from the
//! origin to its boundary when the origin is strictly inside (force closure), else 0
//! ([`evaluate`]). Two computations give the same ε:
//! - [`GwsMethod::Fast`] (default): a force-closure pre-test (Wolfe's minimum-norm point, a
//!   GJK distance query) rejects most grasps in microseconds; for the others an expanding
//!   polytope finds the nearest facet without the rest of the hull. It falls back to Qhull
//!   when rounding defeats it ([`GwsPath::Hull`]).
//! - [`GwsMethod::Hull`]: the full hull by Qhull without joggling, which also gives the volume
//!   and facet count ([`HullStats`]).
//!
//! Tolerances, all relative: the affine rank counts singular values above [`RANK_TOLERANCE`]
//! times the largest; the origin must be farther than [`BOUNDARY_TOLERANCE`] times the largest
//! wrench norm from the boundary to count as inside; contact normals must be unit within
//! [`NORMAL_TOLERANCE`].
//!
//! Everything here is plain data and pure functions: `Send + Sync` and deterministic.

mod affine;
mod epa;
mod error;
#[cfg(test)]
mod fixtures;
mod gjk;
mod gws;
mod hull;
mod params;
mod rank;
mod wrench;

pub use error::GwsError;
pub use gws::{BOUNDARY_TOLERANCE, GwsPath, GwsResult, HullStats, evaluate};
pub use params::{GwsMethod, GwsParams};
pub use rank::{RANK_TOLERANCE, affine_rank};
pub use wrench::{Contact, MAX_WRENCH_NORM, MAX_WRENCHES, NORMAL_TOLERANCE, Wrench, primitive_wrenches};
