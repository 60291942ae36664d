//! Times the fast Grasp Wrench Space path on contact sets read from a file, for
//! `benches/gws_vs_scipy.py` (which times scipy's ConvexHull on the very same sets).
//!
//! Usage: `cargo run --release --example gws_timing -- FILE`. The file holds blocks
//! `set FRICTION CONE_EDGES COUNT` followed by COUNT lines `px py pz nx ny nz` (torque reference
//! at the origin, ρ = 1); `#` starts a comment line. For each set it prints
//! `index epsilon force_closure microseconds`, the time being the best of five batches.

use std::error::Error;
use std::time::Instant;

use graspmc::quality::{Contact, GwsParams, evaluate};
use nalgebra::Vector3;

/// One contact set and its friction model.
struct ContactSet {
    contacts: Vec<Contact>,
    params: GwsParams,
}

fn parse(text: &str) -> Result<Vec<ContactSet>, Box<dyn Error>> {
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'));
    let mut sets = Vec::new();
    while let Some(header) = lines.next() {
        let fields: Vec<&str> = header.split_whitespace().collect();
        let [tag, friction, cone_edges, count] = fields[..] else {
            return Err(format!("bad set header: {header}").into());
        };
        if tag != "set" {
            return Err(format!("expected `set`, got: {header}").into());
        }
        let params = GwsParams {
            friction: friction.parse()?,
            cone_edges: cone_edges.parse()?,
            ..GwsParams::default()
        };
        let count: usize = count.parse()?;
        let contacts = (0..count)
            .map(|_| {
                let line = lines.next().ok_or("missing contact line")?;
                let v: Vec<f64> = line
                    .split_whitespace()
                    .map(str::parse)
                    .collect::<Result<_, _>>()?;
                let [px, py, pz, nx, ny, nz] = v[..] else {
                    return Err(format!("bad contact line: {line}").into());
                };
                Ok(Contact::new(Vector3::new(px, py, pz), Vector3::new(nx, ny, nz)))
            })
            .collect::<Result<Vec<_>, Box<dyn Error>>>()?;
        sets.push(ContactSet { contacts, params });
    }
    Ok(sets)
}

fn main() -> Result<(), Box<dyn Error>> {
    let path = std::env::args().nth(1).ok_or("usage: gws_timing FILE")?;
    let sets = parse(&std::fs::read_to_string(path)?)?;
    for (index, set) in sets.iter().enumerate() {
        let result = evaluate(&set.contacts, &set.params)?;
        // Enough calls per batch for about half a millisecond.
        let start = Instant::now();
        let mut calls = 0u32;
        while start.elapsed().as_secs_f64() < 5e-4 {
            std::hint::black_box(evaluate(&set.contacts, &set.params)?);
            calls += 1;
        }
        let best = (0..5)
            .map(|_| {
                let start = Instant::now();
                for _ in 0..calls {
                    let _ = std::hint::black_box(evaluate(&set.contacts, &set.params));
                }
                start.elapsed().as_secs_f64() / f64::from(calls)
            })
            .fold(f64::INFINITY, f64::min);
        println!(
            "{index} {:.17e} {} {:.3}",
            result.epsilon,
            u8::from(result.force_closure),
            best * 1e6
        );
    }
    Ok(())
}
