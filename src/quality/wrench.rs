//! Contacts and the primitive wrenches of their linearised friction cones (docs/design.md,
//! "Grasp quality").

use std::f64::consts::TAU;

use nalgebra::{Vector3, Vector6};

use super::{GwsError, GwsParams};

/// A wrench `(force, torque / ρ)` in R⁶: force in the first three coordinates.
pub type Wrench = Vector6<f64>;

/// Largest number of primitive wrenches one evaluation accepts. The fast path copes with many
/// more, but the Qhull hull of a few thousand 6-D points already takes seconds to minutes.
pub const MAX_WRENCHES: usize = 4096;

/// How far from 1 a contact normal's length may be. Accepted normals are normalised before use.
pub const NORMAL_TOLERANCE: f64 = 1e-6;

/// Longest primitive wrench one evaluation accepts (its force has length at least 1). No grasp
/// comes near it: it is a contact 10¹² torque scales from the torque reference, or a friction
/// coefficient of 10¹². Below it the squares and the products of the hull geometry stay far
/// from overflow; above it they did not (a contact 2e154 m away hung the rank's SVD).
pub const MAX_WRENCH_NORM: f64 = 1e12;

/// A point contact between a finger and the object.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Contact point `p_i`, object frame, metres.
    pub point: Vector3<f64>,
    /// Unit contact normal `n_i` pointing INTO the object (the direction the finger pushes).
    pub normal: Vector3<f64>,
}

impl Contact {
    /// A contact at `point` with inward unit `normal`.
    pub fn new(point: Vector3<f64>, normal: Vector3<f64>) -> Self {
        Self { point, normal }
    }
}

/// The primitive wrenches of `contacts` under `params`, contact by contact, in cone-edge order
/// (then the two torsional wrenches, `+γ_t` first, when `params.torsional_friction > 0`).
///
/// For contact i with unit normal n: tangents `a = e_x if |n_x| < 0.9 else e_y`,
/// `t1 = normalize(n × a)`, `t2 = n × t1`; cone edge j of m, `θ_j = 2πj/m`:
/// `f_ij = n + μ (cos θ_j t1 + sin θ_j t2)` (unit normal component, not renormalised), and μ = 0
/// gives the single force `f_i = n`. Each wrench is `(f, (p − c_o) × f / ρ)`. Soft fingers add
/// `(n, ((p − c_o) × n ± γ_t n) / ρ)`.
///
/// # Errors
/// The first invalid parameter ([`GwsParams::validate`]), [`GwsError::TooManyWrenches`] above
/// [`MAX_WRENCHES`], then the first invalid contact: a non-finite point or normal, a normal
/// whose length is not 1 within [`NORMAL_TOLERANCE`], or [`GwsError::WrenchOverflow`] when a
/// wrench is longer than [`MAX_WRENCH_NORM`] (or not finite).
pub fn primitive_wrenches(contacts: &[Contact], params: &GwsParams) -> Result<Vec<Wrench>, GwsError> {
    params.validate()?;
    let count = contacts.len().saturating_mul(params.wrenches_per_contact());
    if count > MAX_WRENCHES {
        return Err(GwsError::TooManyWrenches { count });
    }
    let normals = contacts
        .iter()
        .enumerate()
        .map(|(index, contact)| unit_normal(index, contact))
        .collect::<Result<Vec<_>, _>>()?;

    let edges: Vec<(f64, f64)> = if params.friction > 0.0 {
        let m = params.cone_edges as usize;
        (0..m)
            .map(|j| (TAU * j as f64 / m as f64).sin_cos())
            .map(|(sin, cos)| (cos, sin))
            .collect()
    } else {
        Vec::new()
    };
    let mut wrenches = Vec::with_capacity(count);
    for (index, (contact, normal)) in contacts.iter().zip(normals).enumerate() {
        let arm = contact.point - params.torque_reference;
        let first = wrenches.len();
        let mut push = |force: Vector3<f64>, torque: Vector3<f64>| {
            let torque = torque / params.torque_scale;
            wrenches.push(Wrench::new(
                force.x, force.y, force.z, torque.x, torque.y, torque.z,
            ));
        };
        if edges.is_empty() {
            push(normal, arm.cross(&normal));
        } else {
            let (t1, t2) = tangent_basis(&normal);
            for &(cos, sin) in &edges {
                let force = normal + (t1 * cos + t2 * sin) * params.friction;
                push(force, arm.cross(&force));
            }
        }
        if params.torsional_friction > 0.0 {
            let moment = arm.cross(&normal);
            let twist = normal * params.torsional_friction;
            push(normal, moment + twist);
            push(normal, moment - twist);
        }
        // Finite inputs can still overflow (a point 1e300 from the reference, ρ = 1e-300), and
        // every later step needs squares and products of wrenches that are finite.
        if !wrenches[first..].iter().all(|w| w.norm() <= MAX_WRENCH_NORM) {
            return Err(GwsError::WrenchOverflow { index });
        }
    }
    Ok(wrenches)
}

/// The normalised normal of contact `index`, after checking the contact.
fn unit_normal(index: usize, contact: &Contact) -> Result<Vector3<f64>, GwsError> {
    if !contact.point.iter().all(|c| c.is_finite()) {
        return Err(GwsError::NonFinitePoint { index });
    }
    if !contact.normal.iter().all(|c| c.is_finite()) {
        return Err(GwsError::NonFiniteNormal { index });
    }
    let norm = contact.normal.norm();
    if (norm - 1.0).abs() > NORMAL_TOLERANCE {
        return Err(GwsError::NonUnitNormal { index, norm });
    }
    Ok(contact.normal / norm)
}

/// The contract's tangent frame of a unit normal: `a = e_x if |n_x| < 0.9 else e_y`,
/// `t1 = normalize(n × a)`, `t2 = n × t1`.
fn tangent_basis(normal: &Vector3<f64>) -> (Vector3<f64>, Vector3<f64>) {
    let a = if normal.x.abs() < 0.9 {
        Vector3::x()
    } else {
        Vector3::y()
    };
    let t1 = normal.cross(&a).normalize();
    let t2 = normal.cross(&t1);
    (t1, t2)
}

/// The largest Euclidean norm of the wrenches (0 for none): the length unit of every
/// tolerance of this module.
pub(crate) fn wrench_scale(wrenches: &[Wrench]) -> f64 {
    wrenches.iter().map(|w| w.norm()).fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(friction: f64, cone_edges: u32) -> GwsParams {
        GwsParams {
            friction,
            cone_edges,
            ..GwsParams::default()
        }
    }

    #[test]
    fn a_cone_of_more_edges_than_wrenches_allowed_is_refused_even_without_contacts() {
        // Found by the gws_evaluate fuzz target: the cone of 4.3e9 edges was built for no contact.
        assert_eq!(
            primitive_wrenches(&[], &params(0.5, u32::MAX)),
            Err(GwsError::TooManyWrenches {
                count: u32::MAX as usize
            })
        );
        assert_eq!(primitive_wrenches(&[], &params(0.5, 8)), Ok(Vec::new()));
    }

    #[test]
    fn finite_inputs_whose_wrench_overflows_are_refused() {
        // Found by the gws_evaluate fuzz target: infinite torques made the fast path loop.
        let contact = Contact::new(Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0));
        let far = GwsParams {
            torque_reference: Vector3::new(-f64::MAX, 0.0, 0.0),
            ..params(0.5, 8)
        };
        assert_eq!(
            primitive_wrenches(&[contact, contact], &far),
            Err(GwsError::WrenchOverflow { index: 0 })
        );
        let slippery = params(f64::MAX, 8);
        assert_eq!(
            primitive_wrenches(&[contact], &slippery),
            Err(GwsError::WrenchOverflow { index: 0 })
        );
    }

    #[test]
    fn wrenches_longer_than_the_bound_are_refused() {
        // Found by the gws_evaluate fuzz target: a contact 2e154 m from the reference gave
        // finite wrenches whose squares overflowed, and the rank's SVD never converged.
        let near = Contact::new(Vector3::new(0.75, 0.0, 0.25), Vector3::new(0.0, 0.0, -1.0));
        let far = Contact::new(Vector3::new(-2.0e154, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0));
        assert_eq!(
            primitive_wrenches(&[near, far], &params(0.5, 8)),
            Err(GwsError::WrenchOverflow { index: 1 })
        );
        // At the bound's edge: an arm of 1e11 torque scales is accepted, 1e13 is not.
        for (arm, accepted) in [(1e11, true), (1e13, false)] {
            let contact = Contact::new(Vector3::new(arm, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0));
            assert_eq!(
                primitive_wrenches(&[contact], &params(0.5, 8)).is_ok(),
                accepted,
                "arm {arm}"
            );
        }
        assert!(primitive_wrenches(&[near], &params(1e13, 8)).is_err());
    }

    #[test]
    fn tangent_basis_follows_the_rule_and_is_orthonormal() {
        for normal in [
            Vector3::new(0.0, 0.0, 1.0),
            Vector3::new(0.95, 0.1, (1.0f64 - 0.95 * 0.95 - 0.01).sqrt()),
            Vector3::new(-1.0, 0.0, 0.0),
            Vector3::new(0.6, -0.8, 0.0),
        ] {
            let (t1, t2) = tangent_basis(&normal);
            let a = if normal.x.abs() < 0.9 {
                Vector3::x()
            } else {
                Vector3::y()
            };
            assert!((t1 - normal.cross(&a).normalize()).norm() < 1e-15);
            assert!(t1.dot(&normal).abs() < 1e-15 && t2.dot(&normal).abs() < 1e-15);
            assert!(t1.dot(&t2).abs() < 1e-15);
            assert!((t1.norm() - 1.0).abs() < 1e-15 && (t2.norm() - 1.0).abs() < 1e-15);
            // Right-handed: t1 × t2 = n.
            assert!((t1.cross(&t2) - normal).norm() < 1e-15);
        }
    }

    #[test]
    fn edge_zero_of_a_z_normal_is_the_hand_computed_wrench() {
        // n = e_z: a = e_x, t1 = e_z × e_x = e_y, t2 = e_z × e_y = −e_x. Edge 0 (θ = 0) is
        // f = e_z + μ e_y; at p = (1, 0, 0), c_o = 0, ρ = 2: torque = p × f / ρ = (0, −1, μ) / 2.
        let contact = Contact::new(Vector3::new(1.0, 0.0, 0.0), Vector3::z());
        let p = GwsParams {
            torque_scale: 2.0,
            ..params(0.25, 4)
        };
        let w = primitive_wrenches(&[contact], &p).unwrap();
        assert_eq!(w.len(), 4);
        let expected = Wrench::new(0.0, 0.25, 1.0, 0.0, -0.5, 0.125);
        assert!((w[0] - expected).norm() < 1e-15, "{}", w[0]);
        // Edge 1 (θ = π/2): f = e_z + μ t2 = (−μ, 0, 1); torque = (0, −1, 0) / 2.
        let expected = Wrench::new(-0.25, 0.0, 1.0, 0.0, -0.5, 0.0);
        assert!((w[1] - expected).norm() < 1e-15, "{}", w[1]);
    }

    #[test]
    fn frictionless_contact_gives_the_normal_wrench_only() {
        let contact = Contact::new(Vector3::new(0.0, 2.0, 0.0), Vector3::new(0.0, 0.0, -1.0));
        let w = primitive_wrenches(&[contact], &params(0.0, 8)).unwrap();
        // p × n = (0, 2, 0) × (0, 0, −1) = (−2, 0, 0).
        assert_eq!(w, vec![Wrench::new(0.0, 0.0, -1.0, -2.0, 0.0, 0.0)]);
    }

    #[test]
    fn torsional_wrenches_follow_the_cone() {
        let contact = Contact::new(Vector3::new(0.0, 2.0, 0.0), Vector3::new(0.0, 0.0, -1.0));
        let p = GwsParams {
            torsional_friction: 0.1,
            ..params(0.3, 5)
        };
        let w = primitive_wrenches(&[contact], &p).unwrap();
        let plain = primitive_wrenches(
            &[contact],
            &GwsParams {
                torsional_friction: 0.0,
                ..p
            },
        )
        .unwrap();
        assert_eq!(w.len(), 7);
        assert_eq!(&w[..5], &plain[..]);
        // (n, p × n ± γ n) = (0, 0, −1, −2, 0, ∓0.1).
        assert!((w[5] - Wrench::new(0.0, 0.0, -1.0, -2.0, 0.0, -0.1)).norm() < 1e-15);
        assert!((w[6] - Wrench::new(0.0, 0.0, -1.0, -2.0, 0.0, 0.1)).norm() < 1e-15);
    }

    #[test]
    fn invalid_contacts_are_named() {
        let good = Contact::new(Vector3::zeros(), Vector3::x());
        let p = params(0.5, 4);
        let mut bad = [good, good, good];
        bad[1].point.y = f64::NAN;
        assert_eq!(
            primitive_wrenches(&bad, &p),
            Err(GwsError::NonFinitePoint { index: 1 })
        );
        let mut bad = [good, good, good];
        bad[2].normal.z = f64::INFINITY;
        assert_eq!(
            primitive_wrenches(&bad, &p),
            Err(GwsError::NonFiniteNormal { index: 2 })
        );
        let mut bad = [good, good];
        bad[0].normal = Vector3::zeros();
        assert_eq!(
            primitive_wrenches(&bad, &p),
            Err(GwsError::NonUnitNormal { index: 0, norm: 0.0 })
        );
        let mut bad = [good];
        bad[0].normal.x = 1.0 + 2e-6;
        assert!(matches!(
            primitive_wrenches(&bad, &p),
            Err(GwsError::NonUnitNormal { index: 0, .. })
        ));
        // Within the tolerance the normal is accepted and normalised.
        let mut ok = [good];
        ok[0].normal.x = 1.0 + 5e-7;
        let w = primitive_wrenches(&ok, &params(0.0, 0)).unwrap();
        assert_eq!(w[0].fixed_rows::<3>(0).norm(), 1.0);
    }

    #[test]
    fn wrench_count_is_bounded() {
        let contact = Contact::new(Vector3::zeros(), Vector3::x());
        let p = params(0.5, 1024);
        assert_eq!(primitive_wrenches(&[contact; 4], &p).unwrap().len(), 4096);
        assert_eq!(
            primitive_wrenches(&[contact; 5], &p),
            Err(GwsError::TooManyWrenches { count: 5120 })
        );
        let p = params(0.5, u32::MAX);
        assert!(matches!(
            primitive_wrenches(&[contact; 3], &p),
            Err(GwsError::TooManyWrenches { .. })
        ));
    }

    #[test]
    fn no_contacts_give_no_wrenches() {
        assert!(primitive_wrenches(&[], &GwsParams::default()).unwrap().is_empty());
    }
}
