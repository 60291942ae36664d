//! MCMC Kameleon (or the random walk) on the banana target of Sejdinovic et al. (d = 8,
//! b = 0.03, V = 100), at their settings: 20 000 burn-in iterations, 40 000 samples, subsample
//! n = 1000, Gaussian kernel of width 5, γ = 0.2, ν = 2.38/√8.
//!
//! ```text
//! cargo run --release --example banana -- [--random-walk] [--iterations N] [--burn-in N]
//!     [--subsample N] [--seed S] [--learn-scale] [OUTPUT.csv]
//! ```
//!
//! Writes the samples after burn-in as CSV (header `x1,…,x8`, one row a sample) to OUTPUT, or
//! to stdout without one (or with `-`); prints a summary line to stderr:
//! `algorithm=… seconds=… quantile_error=… mean_norm=… acceptance=…` (the true mean is 0).

#[path = "../tests/common/banana.rs"]
mod banana;

use std::io::Write;

use graspmc::kernel::GaussianKernel;
use graspmc::sampler::{
    EuclideanSampler, GaussianRandomWalk, KameleonParams, LocalAlgorithm, SamplerParams, default_scale,
};
use graspmc::space::EuclideanSpace;
use nalgebra::DVector;

struct Options {
    random_walk: bool,
    iterations: usize,
    burn_in: usize,
    subsample: usize,
    seed: u64,
    learn_scale: bool,
    output: Option<String>,
}

fn parse_options() -> Result<Options, String> {
    let mut options = Options {
        random_walk: false,
        iterations: 40_000,
        burn_in: 20_000,
        subsample: 1000,
        seed: 0,
        learn_scale: false,
        output: None,
    };
    let mut arguments = std::env::args().skip(1);
    while let Some(argument) = arguments.next() {
        let mut value = |name: &str| {
            arguments
                .next()
                .ok_or_else(|| format!("{name} needs a value"))?
                .parse::<u64>()
                .map_err(|error| format!("{name}: {error}"))
        };
        match argument.as_str() {
            "--random-walk" => options.random_walk = true,
            "--learn-scale" => options.learn_scale = true,
            "--iterations" => options.iterations = value("--iterations")? as usize,
            "--burn-in" => options.burn_in = value("--burn-in")? as usize,
            "--subsample" => options.subsample = value("--subsample")? as usize,
            "--seed" => options.seed = value("--seed")?,
            "-" => options.output = None,
            path if !path.starts_with("--") => options.output = Some(path.to_owned()),
            unknown => return Err(format!("unknown option {unknown}")),
        }
    }
    if options.iterations == 0 {
        return Err("--iterations must be at least 1".to_owned());
    }
    Ok(options)
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let options = parse_options()?;
    let local = if options.random_walk {
        LocalAlgorithm::RandomWalk(GaussianRandomWalk::isotropic(
            banana::DIMENSION,
            default_scale(banana::DIMENSION),
        )?)
    } else {
        LocalAlgorithm::Kameleon {
            kernel: GaussianKernel::new(5.0),
            params: KameleonParams {
                subsample_size: options.subsample,
                median_heuristic: false,
                learn_scale: options.learn_scale,
                ..KameleonParams::euclidean(banana::DIMENSION, 0.2)
            },
        }
    };
    let params = SamplerParams {
        burn_in: options.burn_in,
        seed: options.seed,
        ..SamplerParams::new(local)
    };
    let start = DVector::zeros(banana::DIMENSION);
    let space = EuclideanSpace::new(banana::DIMENSION);
    let mut sampler = EuclideanSampler::new(space, banana::log_density, start, params)?;
    let mut samples = Vec::with_capacity(options.iterations);
    sampler.run(options.iterations, |x| samples.push(x.clone()))?;
    let stats = sampler.stats();
    eprintln!(
        "algorithm={} seconds={:.4} quantile_error={:.4} mean_norm={:.3} acceptance={:.3}",
        if options.random_walk {
            "random-walk"
        } else {
            "kameleon"
        },
        stats.elapsed.as_secs_f64(),
        banana::quantile_error(&samples),
        (samples.iter().sum::<DVector<f64>>() / samples.len().max(1) as f64).norm(),
        stats.sampling.local_accepted as f64 / stats.sampling.local_proposals.max(1) as f64
    );
    let sink: Box<dyn Write> = match &options.output {
        Some(path) => Box::new(std::fs::File::create(path)?),
        None => Box::new(std::io::stdout().lock()),
    };
    let mut out = std::io::BufWriter::new(sink);
    let header: Vec<String> = (1..=banana::DIMENSION).map(|i| format!("x{i}")).collect();
    writeln!(out, "{}", header.join(","))?;
    for x in &samples {
        let row: Vec<String> = x.iter().map(|v| v.to_string()).collect();
        writeln!(out, "{}", row.join(","))?;
    }
    out.flush()?;
    Ok(())
}
