//! Grasp Wrench Space ε: the fast path against the full Qhull hull, for 2, 3, 4 and 6 contacts
//! × 4, 8 and 16 cone edges, on force-closure and non-force-closure sets separately.
//!
//! Each benchmark cycles through a pool of seeded contact sets, one evaluation per iteration,
//! so the reported time is per evaluation. Two contacts are never force closure and have rank
//! 5: both methods stop at the rank test (group `degenerate`). Run with
//! `cargo bench --bench gws`; `-- --quick` or a filter such as `-- "c4_e8"` shortens it.

use std::hint::black_box;
use std::time::Duration;

#[path = "../tests/common/mod.rs"]
mod common;

use common::unit_vector;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use graspmc::quality::{Contact, GwsMethod, GwsParams, evaluate};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

const POOL: usize = 8;
const FRICTION: f64 = 0.5;

/// Contacts on a unit sphere with inward normals tilted by up to ~17°; with `cap` all points
/// lie within 60° of +z (normals pushing down), which is rarely force closure.
fn random_contacts(rng: &mut ChaCha8Rng, count: usize, cap: bool) -> Vec<Contact> {
    (0..count)
        .map(|_| {
            let mut d = unit_vector(rng);
            if cap {
                while d.z < 0.5 {
                    d = unit_vector(rng);
                }
            }
            let normal = (-d + unit_vector(rng) * rng.random_range(0.0..0.3)).normalize();
            Contact::new(d * rng.random_range(0.9..1.1), normal)
        })
        .collect()
}

/// Up to `POOL` sets with the wanted verdict (and rank 6 unless `degenerate`).
fn pool(rng: &mut ChaCha8Rng, count: usize, params: &GwsParams, force_closure: bool) -> Vec<Vec<Contact>> {
    let mut sets = Vec::new();
    for _ in 0..20_000 {
        if sets.len() == POOL {
            break;
        }
        let contacts = random_contacts(rng, count, !force_closure && count > 3);
        let result = evaluate(&contacts, params).expect("valid contacts");
        let rank_ok = count == 2 || result.rank == 6;
        if result.force_closure == force_closure && rank_ok {
            sets.push(contacts);
        }
    }
    sets
}

fn bench_gws(c: &mut Criterion) {
    let mut rng = ChaCha8Rng::seed_from_u64(0x6753_b001);
    for count in [2usize, 3, 4, 6] {
        for cone_edges in [4u32, 8, 16] {
            let params = GwsParams {
                friction: FRICTION,
                cone_edges,
                ..GwsParams::default()
            };
            let verdicts: &[(bool, &str)] = if count == 2 {
                &[(false, "degenerate")]
            } else {
                &[(true, "closure"), (false, "no_closure")]
            };
            for &(force_closure, label) in verdicts {
                let sets = pool(&mut rng, count, &params, force_closure);
                if sets.is_empty() {
                    eprintln!("c{count}_e{cone_edges}/{label}: no such set found, skipped");
                    continue;
                }
                let mut group = c.benchmark_group(format!("c{count}_e{cone_edges}/{label}"));
                for (method, name) in [(GwsMethod::Fast, "fast"), (GwsMethod::Hull, "qhull")] {
                    let p = GwsParams { method, ..params };
                    group.bench_function(BenchmarkId::from_parameter(name), |b| {
                        let mut i = 0;
                        b.iter(|| {
                            i = (i + 1) % sets.len();
                            black_box(evaluate(black_box(&sets[i]), &p).expect("evaluates"))
                        });
                    });
                }
                group.finish();
            }
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1500));
    targets = bench_gws
}
criterion_main!(benches);
