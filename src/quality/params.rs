//! The parameters of a Grasp Wrench Space evaluation and their validation.

use nalgebra::Vector3;

use super::GwsError;

/// How ε is computed. Both methods return the same ε (to 1e-9 relative; the test suite checks
/// it on 10,000 random contact sets) and the same force-closure verdict and rank.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum GwsMethod {
    /// The fast exact path (default): a GJK-style force-closure pre-test rejects sets whose
    /// hull does not strictly contain the origin without building any hull, and an expanding
    /// polytope search outward from the origin finds the closest hull facet without
    /// enumerating the others. It builds no Qhull hull, so it reports no volume or facet count
    /// (see [`GwsResult::hull`](super::GwsResult::hull)); on the rare numerically degenerate
    /// set it falls back to [`GwsMethod::Hull`] (see [`GwsPath::Hull`](super::GwsPath::Hull)).
    #[default]
    Fast,
    /// The full Qhull hull (no joggling), as GraspIt!, scipy and Dex-Net compute it: the
    /// reference computation, and the only one that reports the hull's volume and facet count.
    Hull,
}

/// Friction model, cone discretisation and torque normalisation of the Grasp Wrench Space.
///
/// With `torsional_friction == 0.0` the wrenches are exactly those of the contract in
/// docs/design.md, "Grasp quality" (Ferrari–Canny L1 hull of linearised Coulomb cones).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GwsParams {
    /// Coulomb friction coefficient μ ≥ 0. Zero gives one wrench per contact (the normal force).
    pub friction: f64,
    /// Number m of edges of the linearised friction cone (at least 3 when `friction > 0`;
    /// ignored when `friction == 0`).
    pub cone_edges: u32,
    /// Torque reference point c_o (usually the object's centre of mass), object frame, metres.
    pub torque_reference: Vector3<f64>,
    /// Torque scale ρ > 0 in metres (usually the largest distance from c_o to the object's
    /// surface): torques are divided by it so that force and torque are commensurate.
    pub torque_scale: f64,
    /// Torsional friction length γ_t ≥ 0 in metres of the soft-finger model; 0 turns it off.
    /// When positive each contact adds the two wrenches `(n, ((p − c_o) × n ± γ_t n) / ρ)`.
    pub torsional_friction: f64,
    /// Which computation to run.
    pub method: GwsMethod,
}

impl Default for GwsParams {
    /// μ = 0.5, 8 cone edges, torque reference at the origin, ρ = 1, no torsional friction,
    /// [`GwsMethod::Fast`].
    fn default() -> Self {
        Self {
            friction: 0.5,
            cone_edges: 8,
            torque_reference: Vector3::zeros(),
            torque_scale: 1.0,
            torsional_friction: 0.0,
            method: GwsMethod::Fast,
        }
    }
}

impl GwsParams {
    /// Checks every field, reporting the first invalid one in declaration order.
    pub fn validate(&self) -> Result<(), GwsError> {
        let finite = |value: f64, name: &'static str| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(GwsError::NonFiniteParameter { name })
            }
        };
        finite(self.friction, "friction")?;
        if self.friction < 0.0 {
            return Err(GwsError::NegativeFriction {
                friction: self.friction,
            });
        }
        if self.friction > 0.0 && self.cone_edges < 3 {
            return Err(GwsError::TooFewConeEdges {
                cone_edges: self.cone_edges,
            });
        }
        for &component in self.torque_reference.iter() {
            finite(component, "torque_reference")?;
        }
        finite(self.torque_scale, "torque_scale")?;
        if self.torque_scale <= 0.0 {
            return Err(GwsError::NonPositiveTorqueScale {
                torque_scale: self.torque_scale,
            });
        }
        finite(self.torsional_friction, "torsional_friction")?;
        if self.torsional_friction < 0.0 {
            return Err(GwsError::NegativeTorsionalFriction {
                torsional_friction: self.torsional_friction,
            });
        }
        // A single contact already past the bound could never be scored.
        if self.wrenches_per_contact() > super::MAX_WRENCHES {
            return Err(GwsError::TooManyWrenches {
                count: self.wrenches_per_contact(),
            });
        }
        Ok(())
    }

    /// Number of primitive wrenches one contact generates: 1 without friction, else
    /// `cone_edges`, plus 2 with torsional friction.
    pub fn wrenches_per_contact(&self) -> usize {
        let cone = if self.friction > 0.0 {
            self.cone_edges as usize
        } else {
            1
        };
        let torsion = if self.torsional_friction > 0.0 { 2 } else { 0 };
        cone + torsion
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_documented_values() {
        let p = GwsParams::default();
        assert_eq!(p.friction, 0.5);
        assert_eq!(p.cone_edges, 8);
        assert_eq!(p.torque_reference, Vector3::zeros());
        assert_eq!(p.torque_scale, 1.0);
        assert_eq!(p.torsional_friction, 0.0);
        assert_eq!(p.method, GwsMethod::Fast);
        assert_eq!(p.validate(), Ok(()));
    }

    #[test]
    fn each_invalid_field_is_named() {
        let base = GwsParams::default();
        let cases = [
            (
                GwsParams {
                    friction: f64::NAN,
                    ..base
                },
                GwsError::NonFiniteParameter { name: "friction" },
            ),
            (
                GwsParams {
                    friction: -0.1,
                    ..base
                },
                GwsError::NegativeFriction { friction: -0.1 },
            ),
            (
                GwsParams {
                    cone_edges: 2,
                    ..base
                },
                GwsError::TooFewConeEdges { cone_edges: 2 },
            ),
            (
                GwsParams {
                    torque_reference: Vector3::new(0.0, f64::INFINITY, 0.0),
                    ..base
                },
                GwsError::NonFiniteParameter {
                    name: "torque_reference",
                },
            ),
            (
                GwsParams {
                    torque_scale: f64::NEG_INFINITY,
                    ..base
                },
                GwsError::NonFiniteParameter { name: "torque_scale" },
            ),
            (
                GwsParams {
                    torque_scale: 0.0,
                    ..base
                },
                GwsError::NonPositiveTorqueScale { torque_scale: 0.0 },
            ),
            (
                GwsParams {
                    torsional_friction: f64::NAN,
                    ..base
                },
                GwsError::NonFiniteParameter {
                    name: "torsional_friction",
                },
            ),
            (
                GwsParams {
                    torsional_friction: -1e-3,
                    ..base
                },
                GwsError::NegativeTorsionalFriction {
                    torsional_friction: -1e-3,
                },
            ),
        ];
        for (params, expected) in cases {
            assert_eq!(params.validate(), Err(expected));
        }
    }

    #[test]
    fn cone_edges_are_irrelevant_without_friction() {
        let p = GwsParams {
            friction: 0.0,
            cone_edges: 0,
            ..GwsParams::default()
        };
        assert_eq!(p.validate(), Ok(()));
        assert_eq!(p.wrenches_per_contact(), 1);
    }

    #[test]
    fn wrench_count_per_contact() {
        let p = GwsParams {
            cone_edges: 6,
            torsional_friction: 0.01,
            ..GwsParams::default()
        };
        assert_eq!(p.wrenches_per_contact(), 8);
    }
}
