//! Grasp Wrench Space quality on grasps whose ε is known in closed form, plus the contract's
//! edge cases (two contacts, origin on the boundary, soft fingers, errors, diagnostics).
//! Each case runs both methods: the fast path and the full Qhull hull.

mod common;

use common::{assert_close, unit_vector};
use graspmc::quality::{
    Contact, GwsError, GwsMethod, GwsParams, GwsPath, GwsResult, Wrench, evaluate, primitive_wrenches,
};
use nalgebra::{Matrix6, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn params(friction: f64, cone_edges: u32) -> GwsParams {
    GwsParams {
        friction,
        cone_edges,
        ..GwsParams::default()
    }
}

/// Both methods' results, checked to agree on verdict, rank and ε (1e-12 relative).
fn both(contacts: &[Contact], params: &GwsParams) -> (GwsResult, GwsResult) {
    let fast = evaluate(
        contacts,
        &GwsParams {
            method: GwsMethod::Fast,
            ..*params
        },
    )
    .expect("fast path");
    let hull = evaluate(
        contacts,
        &GwsParams {
            method: GwsMethod::Hull,
            ..*params
        },
    )
    .expect("qhull path");
    assert_eq!(fast.force_closure, hull.force_closure, "{fast:?} vs {hull:?}");
    assert_eq!(fast.rank, hull.rank);
    assert!(
        (fast.epsilon - hull.epsilon).abs() <= 1e-12 * hull.epsilon,
        "fast ε = {} vs qhull ε = {}",
        fast.epsilon,
        hull.epsilon
    );
    (fast, hull)
}

/// Fails, naming `what`, unless `actual` is within 1e-12 relative of `expected`.
fn assert_close_relative(what: &str, actual: f64, expected: f64) {
    assert_close(what, actual, expected, 1e-12 * expected.abs());
}

/// Two point contacts never give force closure, whatever μ: every force through p1 or p2
/// has zero moment about the line p1p2, so all wrenches satisfy one linear equation (rank ≤ 5).
/// Qhull would refuse such a flat set; the rank test reports it as ε = 0 instead.
#[test]
fn two_point_contacts_never_give_force_closure() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x6753_1001);
    let antipodal = [
        Contact::new(Vector3::x(), -Vector3::x()),
        Contact::new(-Vector3::x(), Vector3::x()),
    ];
    let mut pairs = vec![antipodal.to_vec()];
    for _ in 0..20 {
        pairs.push(
            (0..2)
                .map(|_| {
                    let d = unit_vector(&mut rng);
                    Contact::new(d, (-d + unit_vector(&mut rng) * 0.3).normalize())
                })
                .collect(),
        );
    }
    for contacts in &pairs {
        for friction in [0.0, 0.3, 1.0, 3.0, 10.0] {
            for cone_edges in [4, 8, 16] {
                let (fast, hull) = both(contacts, &params(friction, cone_edges));
                for result in [fast, hull] {
                    assert_eq!(result.epsilon, 0.0);
                    assert!(!result.force_closure);
                    assert!(result.rank <= 5, "rank {}", result.rank);
                    assert_eq!(result.path, GwsPath::Degenerate);
                }
            }
        }
    }
}

/// Six contacts at ±e_x, ±e_y, ±e_z on the unit sphere, normals to the centre (n = −p), c_o
/// the centre, ρ = 1.
///
/// Every torque is `p × (n + μ t) = μ p × t` (p × n = 0), and every force has a unit normal
/// part. Take the pure-torque direction `u* = (0, e)`, `e = (1, 1, 1)/√3`: the support value
/// of contact i is `μ max_j ⟨e × p_i, t_ij⟩`. The tangential vector `e × p_i` has length
/// √(2/3), and in the contract's tangent frame of each of the six contacts it points at an
/// odd multiple of 45° (e.g. at p = e_y: t1 = e_z, t2 = −e_x, and e × p ∝ (−1, 0, 1) = t1 + t2).
/// With m = 8 or 16 an edge lies exactly along it; with m = 4 (edges at 0°, 90°, …) the best
/// edge is 45° off, a factor cos 45°. So ε ≤ h(u*) = μ √(2/3) for m ∈ {8, 16} and μ/√3 for
/// m = 4. That no facet is closer — the direction u* is the minimiser — is the numerical half
/// of the derivation: for m = 4 it is checked below by enumerating every 6-subset of the 24
/// wrenches, independently of Qhull and of the fast path.
#[test]
fn symmetric_six_contact_sphere_grasp() {
    let contacts = sphere_six();
    for friction in [0.2, 0.5, 1.0] {
        for (cone_edges, factor) in [
            (4, 1.0 / 3f64.sqrt()),
            (8, (2.0f64 / 3.0).sqrt()),
            (16, (2.0f64 / 3.0).sqrt()),
        ] {
            let (fast, hull) = both(&contacts, &params(friction, cone_edges));
            assert!(fast.force_closure && hull.force_closure);
            assert_close_relative("fast ε", fast.epsilon, friction * factor);
            assert_close_relative("qhull ε", hull.epsilon, friction * factor);
        }
    }
}

fn sphere_six() -> Vec<Contact> {
    (0..6)
        .map(|i| {
            let p = Vector3::ith(i / 2, if i % 2 == 0 { 1.0 } else { -1.0 });
            Contact::new(p, -p)
        })
        .collect()
}

/// The lower half of the derivation above for m = 4, μ = 0.5: the smallest distance from the
/// origin to a hyperplane through 6 of the 24 wrenches with all wrenches on one side is μ/√3.
#[test]
fn six_contact_sphere_value_by_exhaustive_facet_enumeration() {
    let wrenches = primitive_wrenches(&sphere_six(), &params(0.5, 4)).unwrap();
    assert_eq!(wrenches.len(), 24);
    let n = wrenches.len();
    let mut best = f64::INFINITY;
    let mut facets = 0;
    let mut subset = [0usize, 1, 2, 3, 4, 5];
    loop {
        // Plane ⟨a, x⟩ = 1 through the subset (the origin is inside, so it misses the origin).
        if let Some(a) = solve_polar(subset.map(|i| wrenches[i]))
            && wrenches.iter().all(|w| a.dot(w) <= 1.0 + 1e-9)
        {
            facets += 1;
            best = best.min(1.0 / a.norm());
        }
        // Next 6-subset in lexicographic order.
        let Some(k) = (0..6).rev().find(|&k| subset[k] < n - 6 + k) else {
            break;
        };
        subset[k] += 1;
        for j in k + 1..6 {
            subset[j] = subset[j - 1] + 1;
        }
    }
    assert!(facets > 100, "{facets} facet simplices");
    assert_close_relative("enumerated ε", best, 0.5 / 3f64.sqrt());
}

/// Solves `⟨a, p_k⟩ = 1` for six points with nalgebra's LU (independent of the crate's own
/// elimination); `None` when they are (nearly) linearly dependent.
fn solve_polar(points: [Wrench; 6]) -> Option<Wrench> {
    let m = Matrix6::from_fn(|i, j| points[i][j]);
    let volume: f64 = points.iter().map(|p| p.norm()).product();
    if m.determinant().abs() <= 1e-9 * volume {
        return None;
    }
    m.lu().solve(&Wrench::repeat(1.0))
}

/// μ = 0: twelve contacts on the cube [−1, 1]³, two per face, frictionless. On face ±x at
/// (±1, 0, ±a) with n = ∓e_x the wrench is (∓e_x, torque ∓a e_y or ±a e_y): the four wrenches of
/// the x faces are the rectangle {±1} × {±a} in the (f_x, τ_y) plane. The y faces (points
/// (±a, ±1, 0)) give the same rectangle in (f_y, τ_z), the z faces ((0, ±a, ±1)) in (f_z, τ_x).
/// The three planes are orthogonal and complementary, so the GWS is the free sum of the three
/// rectangles: its support function is the largest of theirs, each at least min(1, a)·|u_k| on
/// the plane component u_k, which is smallest (min(1, a)/√3) when the three components have
/// equal length. So ε = min(1, a/ρ)/√3. Its volume is 2!2!2!/6! · (4a/ρ)³, and its 4·4·4 = 64
/// facets are simplices.
#[test]
fn frictionless_cube_grasp() {
    for (a, rho) in [(0.5, 1.0), (2.0, 1.0), (0.5, 2.0), (0.8, 0.5)] {
        let mut contacts = Vec::new();
        for s in [1.0, -1.0] {
            for t in [a, -a] {
                contacts.push(Contact::new(Vector3::new(s, 0.0, t), Vector3::new(-s, 0.0, 0.0)));
                contacts.push(Contact::new(Vector3::new(t, s, 0.0), Vector3::new(0.0, -s, 0.0)));
                contacts.push(Contact::new(Vector3::new(0.0, t, s), Vector3::new(0.0, 0.0, -s)));
            }
        }
        let p = GwsParams {
            torque_scale: rho,
            ..params(0.0, 8)
        };
        let (fast, hull) = both(&contacts, &p);
        let expected = (1.0f64).min(a / rho) / 3f64.sqrt();
        assert_close_relative("fast ε", fast.epsilon, expected);
        assert_close_relative("qhull ε", hull.epsilon, expected);
        let stats = hull.hull.expect("qhull statistics");
        assert_close_relative("volume", stats.volume, 8.0 / 720.0 * (4.0 * a / rho).powi(3));
        assert_eq!(stats.facet_count, 64);
    }
}

/// An origin exactly on the GWS boundary gives 0, not a rounding-sized positive ε. Contacts at
/// ±e_x (antipodal, μ = 0.5) span every wrench coordinate but τ_x and hold the origin as the
/// mean of their cone edges; a third contact at e_y whose normal tilts down by 60° (tan 60° > μ)
/// adds only wrenches with τ_x = f_z < 0. The set has rank 6, lies in τ_x ≤ 0, and the origin
/// is on its facet τ_x = 0.
#[test]
fn origin_on_the_boundary_gives_zero() {
    let tilt = 60f64.to_radians();
    let contacts = [
        Contact::new(Vector3::x(), -Vector3::x()),
        Contact::new(-Vector3::x(), Vector3::x()),
        Contact::new(Vector3::y(), Vector3::new(0.0, -tilt.cos(), -tilt.sin())),
    ];
    for cone_edges in [4, 8, 16] {
        let p = params(0.5, cone_edges);
        let wrenches = primitive_wrenches(&contacts, &p).unwrap();
        assert!(wrenches.iter().all(|w| w[3] <= 1e-15), "τ_x ≤ 0");
        let (fast, hull) = both(&contacts, &p);
        for result in [fast, hull] {
            assert_eq!(result.rank, 6);
            assert_eq!(result.epsilon, 0.0);
            assert!(!result.force_closure);
        }
        let distance = hull.min_signed_distance.expect("qhull ran");
        assert!(distance.abs() < 1e-12, "the origin is on a facet: {distance}");
    }
}

/// An independent statement of the contract's wrench formula, for comparison.
fn contract_wrenches(contacts: &[Contact], p: &GwsParams) -> Vec<Wrench> {
    let mut out = Vec::new();
    for c in contacts {
        let n = c.normal;
        let a = if n.x.abs() < 0.9 {
            Vector3::x()
        } else {
            Vector3::y()
        };
        let t1 = n.cross(&a).normalize();
        let t2 = n.cross(&t1);
        for j in 0..p.cone_edges {
            let theta = 2.0 * std::f64::consts::PI * f64::from(j) / f64::from(p.cone_edges);
            let f = n + p.friction * (theta.cos() * t1 + theta.sin() * t2);
            let tau = (c.point - p.torque_reference).cross(&f) / p.torque_scale;
            out.push(Wrench::new(f.x, f.y, f.z, tau.x, tau.y, tau.z));
        }
    }
    out
}

/// With γ_t = 0 the wrenches are exactly the contract's; with γ_t > 0 each contact keeps its
/// cone edges and adds (n, ((p − c_o) × n ± γ_t n)/ρ).
#[test]
fn soft_fingers_off_is_the_plain_contract_and_on_adds_two_wrenches() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x6753_1002);
    for _ in 0..50 {
        let contacts: Vec<Contact> = (0..rng.random_range(1..=6))
            .map(|_| {
                let d = unit_vector(&mut rng);
                Contact::new(d * rng.random_range(0.5..2.0), unit_vector(&mut rng))
            })
            .collect();
        let plain = GwsParams {
            friction: rng.random_range(0.01..1.5),
            cone_edges: rng.random_range(3..=12),
            torque_reference: unit_vector(&mut rng) * 0.2,
            torque_scale: rng.random_range(0.3..3.0),
            ..GwsParams::default()
        };
        let expected = contract_wrenches(&contacts, &plain);
        let actual = primitive_wrenches(&contacts, &plain).unwrap();
        assert_eq!(actual.len(), expected.len());
        for (a, e) in actual.iter().zip(&expected) {
            assert!((a - e).norm() <= 1e-14, "{a} vs {e}");
        }
        let gamma = rng.random_range(0.001..0.1);
        let soft = GwsParams {
            torsional_friction: gamma,
            ..plain
        };
        let with_soft = primitive_wrenches(&contacts, &soft).unwrap();
        let m = plain.cone_edges as usize;
        assert_eq!(with_soft.len(), contacts.len() * (m + 2));
        for (i, c) in contacts.iter().enumerate() {
            let block = &with_soft[i * (m + 2)..(i + 1) * (m + 2)];
            assert_eq!(&block[..m], &actual[i * m..(i + 1) * m]);
            let moment = (c.point - plain.torque_reference).cross(&c.normal);
            for (w, sign) in block[m..].iter().zip([1.0, -1.0]) {
                let tau = (moment + c.normal * (sign * gamma)) / plain.torque_scale;
                let e = Wrench::new(c.normal.x, c.normal.y, c.normal.z, tau.x, tau.y, tau.z);
                assert!((w - e).norm() <= 1e-14);
            }
        }
    }
}

/// Soft fingers resist the torque about the line of two antipodal contacts: with μ > 0 and
/// γ_t > 0 they reach force closure, and ε grows with γ_t until friction limits it.
#[test]
fn soft_fingers_make_two_antipodal_contacts_force_closure() {
    let contacts = [
        Contact::new(Vector3::new(0.0, 0.0, 0.05), Vector3::new(0.0, 0.0, -1.0)),
        Contact::new(Vector3::new(0.0, 0.0, -0.05), Vector3::new(0.0, 0.0, 1.0)),
    ];
    let base = GwsParams {
        torque_scale: 0.05,
        ..params(0.4, 8)
    };
    let (plain, _) = both(&contacts, &base);
    assert!(!plain.force_closure && plain.rank == 5);
    let mut previous = 0.0;
    for gamma in [0.001, 0.005, 0.01, 0.02] {
        let (fast, hull) = both(
            &contacts,
            &GwsParams {
                torsional_friction: gamma,
                ..base
            },
        );
        assert!(fast.force_closure && hull.force_closure, "γ_t = {gamma}");
        assert_eq!(hull.rank, 6);
        assert!(fast.epsilon > previous);
        previous = fast.epsilon;
    }
    // Without friction the wrenches (n, ±γ_t n/ρ) (here p × n = 0) span only the force along
    // n and the torque about it: no closure.
    let frictionless = GwsParams {
        torsional_friction: 0.01,
        ..params(0.0, 8)
    };
    let (fast, _) = both(&contacts, &frictionless);
    assert!(!fast.force_closure && fast.rank < 6);
}

/// What each path reports besides ε, as `GwsResult` documents it.
#[test]
fn diagnostics_follow_the_path() {
    let contacts = sphere_six();
    let (fast, hull) = both(&contacts, &params(0.5, 8));
    assert_eq!(fast.path, GwsPath::Expanded);
    assert_eq!(fast.min_signed_distance, Some(fast.epsilon));
    assert_eq!(fast.hull, None);
    assert_eq!(fast.wrench_count, 48);
    assert_eq!(hull.path, GwsPath::Hull);
    assert_eq!(hull.min_signed_distance, Some(hull.epsilon));
    let stats = hull.hull.expect("qhull statistics");
    assert!(stats.volume > 0.0 && stats.facet_count > 100);

    // Four contacts on the cap 45° around +z: every force has f_z ≤ −cos 45° (1 − μ) < 0,
    // so no force closure, but rank 6, so Qhull runs.
    let cap: Vec<Contact> = (0..4)
        .map(|k| {
            let phi = f64::from(k) * std::f64::consts::FRAC_PI_2;
            let s = std::f64::consts::FRAC_1_SQRT_2;
            let p = Vector3::new(s * phi.cos(), s * phi.sin(), s);
            Contact::new(p, -p)
        })
        .collect();
    let (fast, hull) = both(&cap, &params(0.5, 8));
    assert!(!fast.force_closure && fast.rank == 6);
    assert_eq!(fast.path, GwsPath::Rejected);
    assert_eq!(fast.min_signed_distance, None);
    assert_eq!(hull.path, GwsPath::Hull);
    assert!(hull.min_signed_distance.expect("qhull ran") <= 0.0);
    assert!(hull.hull.expect("qhull statistics").volume > 0.0);
}

#[test]
fn invalid_input_is_an_error_naming_the_culprit() {
    let contacts = sphere_six();
    let mut bad = contacts.clone();
    bad[4].normal *= 2.0;
    let error = evaluate(&bad, &GwsParams::default()).unwrap_err();
    assert_eq!(error, GwsError::NonUnitNormal { index: 4, norm: 2.0 });
    assert!(error.to_string().contains("contact 4"), "{error}");
    let error = evaluate(
        &contacts,
        &GwsParams {
            torque_scale: -1.0,
            ..GwsParams::default()
        },
    )
    .unwrap_err();
    assert!(error.to_string().contains("torque_scale"), "{error}");
    let error = evaluate(&contacts, &params(0.5, 2)).unwrap_err();
    assert_eq!(error, GwsError::TooFewConeEdges { cone_edges: 2 });
}

/// Evaluations share nothing: two threads get bit-identical results.
#[test]
fn evaluation_is_deterministic_across_threads() {
    let contacts = sphere_six();
    let p = params(0.7, 12);
    let reference = evaluate(&contacts, &p).unwrap();
    std::thread::scope(|scope| {
        let handles: Vec<_> = (0..2)
            .map(|_| scope.spawn(|| evaluate(&contacts, &p).unwrap()))
            .collect();
        for handle in handles {
            let result = handle.join().unwrap();
            assert_eq!(result.epsilon.to_bits(), reference.epsilon.to_bits());
            assert_eq!(result, reference);
        }
    });
}
