//! Darting on a mixture of three well-separated Gaussians in R⁶ (weights 0.2, 0.3, 0.5):
//! MCMC Kameleon with Generalized Darting between regions around the three means, the
//! regions' covariances estimated during burn-in; `--no-darting` runs Kameleon alone, which
//! stays in the mode it starts in.
//!
//! ```text
//! cargo run --release --example mixture -- [--no-darting] [--iterations N] [--burn-in N]
//!     [--seed S] [OUTPUT.csv]
//! ```
//!
//! Writes the samples after burn-in as CSV (header `x1,…,x6,component`, `component` the index
//! of the nearest mean) to OUTPUT, or to stdout without one (or with `-`); prints the fraction
//! of samples per component to stderr.

#[path = "../tests/common/mixture.rs"]
mod mixture;

use std::io::Write;

use graspmc::kernel::GaussianKernel;
use graspmc::sampler::{
    DartingParams, EuclideanSampler, GaussianRandomWalk, KameleonParams, LocalAlgorithm, SamplerParams,
};
use graspmc::space::EuclideanSpace;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (mut darting, mut iterations, mut burn_in, mut seed, mut output) =
        (true, 40_000usize, 10_000usize, 0u64, None);
    let mut arguments = std::env::args().skip(1);
    while let Some(argument) = arguments.next() {
        let mut value = |name: &str| -> Result<u64, String> {
            let text = arguments.next().ok_or_else(|| format!("{name} needs a value"))?;
            text.parse().map_err(|error| format!("{name}: {error}"))
        };
        match argument.as_str() {
            "--no-darting" => darting = false,
            "--iterations" => iterations = value("--iterations")? as usize,
            "--burn-in" => burn_in = value("--burn-in")? as usize,
            "--seed" => seed = value("--seed")?,
            "-" => output = None,
            path if !path.starts_with("--") => output = Some(path.to_owned()),
            unknown => return Err(format!("unknown option {unknown}").into()),
        }
    }
    let local = LocalAlgorithm::<_, GaussianRandomWalk>::Kameleon {
        kernel: GaussianKernel::new(1.0),
        params: KameleonParams::euclidean(mixture::DIMENSION, 0.3),
    };
    let params = SamplerParams {
        darting: darting.then(|| DartingParams {
            radius: 2.5,
            ..DartingParams::new(mixture::means())
        }),
        burn_in,
        seed,
        ..SamplerParams::new(local)
    };
    let space = EuclideanSpace::new(mixture::DIMENSION);
    let start = mixture::means()[0].clone();
    let mut sampler = EuclideanSampler::new(space, mixture::log_density, start, params)?;
    let mut samples = Vec::with_capacity(iterations);
    sampler.run(iterations, |x| samples.push(x.clone()))?;
    let fractions = mixture::component_fractions(&samples);
    let stats = sampler.stats();
    eprintln!(
        "fractions {:.3} {:.3} {:.3} (weights {:?}); darts accepted {} of {}; {:.3} s",
        fractions[0],
        fractions[1],
        fractions[2],
        mixture::WEIGHTS,
        stats.sampling.darts_accepted,
        stats.sampling.darts_attempted,
        stats.elapsed.as_secs_f64()
    );
    let sink: Box<dyn Write> = match &output {
        Some(path) => Box::new(std::fs::File::create(path)?),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut out = std::io::BufWriter::new(sink);
    let header: Vec<String> = (1..=mixture::DIMENSION).map(|i| format!("x{i}")).collect();
    writeln!(out, "{},component", header.join(","))?;
    for x in &samples {
        let row: Vec<String> = x.iter().map(|v| v.to_string()).collect();
        writeln!(out, "{},{}", row.join(","), mixture::nearest_component(x))?;
    }
    out.flush()?;
    Ok(())
}
