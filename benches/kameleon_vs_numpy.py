#!/usr/bin/env python3
"""MCMC Kameleon on the banana target, in Rust (graspmc's examples/banana.rs) and in a
straightforward numpy implementation of the same algorithm, timed side by side.

Both run Sejdinovic et al.'s setting: d = 8, b = 0.03, V = 100, a Gaussian kernel of width 5,
gamma = 0.2, nu = 2.38/sqrt(8), subsample n = 1000 redrawn from the chain history before every
burn-in iteration and frozen after it, the proposal covariance of the current state cached.
Prints both times, both quantile-coverage errors and the ratio.

With --steps N it times N post-burn-in numpy steps instead, on the setting of the
`cargo bench --bench kameleon` figure "kameleon step, banana R^8, n=1000" (a frozen subsample
of n points drawn uniformly from [-5, 5]^8, chains of many seeds taken in turn), and prints the
time per step to compare with it.

    pip install numpy
    python3 benches/kameleon_vs_numpy.py [--iterations 40000] [--burn-in 20000] [--seed 0]
    python3 benches/kameleon_vs_numpy.py --steps 20000 [--subsample 1000]
"""

import argparse
import math
import os
import re
import subprocess
import sys
import time

import numpy as np

D, B, V = 8, 0.03, 100.0
WIDTH, GAMMA = 5.0, 0.2
NU = 2.38 / math.sqrt(D)


def preimage_norm_squared(x):
    """y^T Sigma^-1 y of the Gaussian pre-image of the points x (rows)."""
    y2 = x[..., 1] - B * (x[..., 0] ** 2 - V)
    return x[..., 0] ** 2 / V + y2**2 + np.sum(x[..., 2:] ** 2, axis=-1)


def log_density(x):
    return -0.5 * preimage_norm_squared(x)


def chi2_8_cdf(t):
    h = 0.5 * t
    return 1.0 - math.exp(-h) * (1.0 + h + h * h / 2.0 + h**3 / 6.0)


def chi2_8_quantile(p):
    low, high = 0.0, 100.0
    for _ in range(200):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if chi2_8_cdf(middle) < p else (low, middle)
    return 0.5 * (low + high)


def quantile_error(samples):
    norms = preimage_norm_squared(samples)
    levels = [i / 10.0 for i in range(1, 10)]
    return sum(abs(np.mean(norms <= chi2_8_quantile(p)) - p) for p in levels) / len(levels)


def proposal(x, subsample):
    """Cholesky factor of R(x) = gamma^2 I + nu^2 M^T H M and log sqrt det R(x)."""
    diff = subsample - x
    k = np.exp(-np.einsum("ij,ij->i", diff, diff) / (2.0 * WIDTH**2))
    gradients = 2.0 * k[:, None] * diff / WIDTH**2  # rows 2 grad k(x, z_i)
    centred = gradients - gradients.mean(axis=0)
    covariance = GAMMA**2 * np.eye(D) + NU**2 * (centred.T @ centred)
    factor = np.linalg.cholesky(covariance)
    return factor, np.sum(np.log(np.diag(factor)))


def log_normal(delta, proposal_at):
    factor, log_sqrt_det = proposal_at
    standardised = np.linalg.solve(factor, delta)
    return -0.5 * standardised @ standardised - log_sqrt_det


def kameleon_step(rng, subsample, x, lp, current):
    """One Kameleon Metropolis-Hastings step from x (log density lp, proposal factor current):
    the next (x, lp, proposal factor)."""
    delta = current[0] @ rng.standard_normal(D)
    candidate = x + delta
    candidate_lp = log_density(candidate)
    reverse = proposal(candidate, subsample)
    log_alpha = candidate_lp - lp + log_normal(-delta, reverse) - log_normal(delta, current)
    if rng.random() < math.exp(min(0.0, log_alpha)):
        return candidate, candidate_lp, reverse
    return x, lp, current


def kameleon_numpy(iterations, burn_in, subsample_size, seed):
    rng = np.random.default_rng(seed)
    x = np.zeros(D)
    lp = log_density(x)
    history = np.empty((burn_in + 1, D))
    history[0] = x
    subsample = history[:1].copy()
    current = proposal(x, subsample)
    samples = np.empty((iterations, D))
    for t in range(burn_in + iterations):
        if t <= burn_in:  # redraw before each burn-in iteration, and once more at its end
            pool = history[: t + 1]
            chosen = rng.choice(len(pool), size=min(subsample_size, len(pool)), replace=False)
            subsample = pool[chosen]
            current = proposal(x, subsample)
        x, lp, current = kameleon_step(rng, subsample, x, lp, current)
        if t < burn_in:
            history[t + 1] = x
        else:
            samples[t - burn_in] = x
    return samples


def post_burn_in_step_seconds(steps, subsample_size, seeds=32):
    """CPU seconds per post-burn-in step (this thread's: other work on a shared machine does not
    count, as in the Rust benchmark), over chains of `seeds` seeds taken in turn."""
    chains = []
    for seed in range(seeds):
        rng = np.random.default_rng(seed)
        subsample = rng.uniform(-5.0, 5.0, size=(subsample_size, D))
        x = rng.uniform(-5.0, 5.0, size=D)
        chains.append([rng, subsample, x, log_density(x), proposal(x, subsample)])
    started = time.thread_time()
    for t in range(steps):
        chain = chains[t % seeds]
        rng, subsample = chain[0], chain[1]
        chain[2:] = kameleon_step(rng, subsample, *chain[2:])
    return (time.thread_time() - started) / steps


def kameleon_rust(iterations, burn_in, subsample_size, seed):
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    build = ["cargo", "build", "--quiet", "--release", "--example", "banana"]
    subprocess.run(build, cwd=root, check=True)
    target_dir = os.environ.get("CARGO_TARGET_DIR", os.path.join(root, "target"))
    binary = os.path.join(target_dir, "release", "examples", "banana")
    arguments = [binary, "--iterations", str(iterations), "--burn-in", str(burn_in),
                 "--subsample", str(subsample_size), "--seed", str(seed), os.devnull]
    summary = subprocess.run(arguments, check=True, capture_output=True, text=True).stderr
    values = dict(re.findall(r"(\w+)=([-\w.]+)", summary))
    return float(values["seconds"]), float(values["quantile_error"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--iterations", type=int, default=40_000)
    parser.add_argument("--burn-in", type=int, default=20_000)
    parser.add_argument("--subsample", type=int, default=1000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--steps", type=int, default=0)
    options = parser.parse_args()
    if options.steps > 0:
        seconds = post_burn_in_step_seconds(options.steps, options.subsample)
        print(f"numpy post-burn-in step, banana d={D}, n={options.subsample}: {seconds * 1e6:.1f} us CPU "
              f"(numpy {np.__version__}, load average {os.getloadavg()[0]:.2f})")
        return 0
    rust_seconds, rust_error = kameleon_rust(options.iterations, options.burn_in, options.subsample, options.seed)
    started = time.perf_counter()
    samples = kameleon_numpy(options.iterations, options.burn_in, options.subsample, options.seed)
    numpy_seconds = time.perf_counter() - started
    numpy_error = quantile_error(samples)
    print(f"banana d={D}: {options.burn_in} burn-in + {options.iterations} iterations, n={options.subsample}")
    print(f"rust  : {rust_seconds:8.3f} s   quantile error {rust_error:.4f}")
    print(f"numpy : {numpy_seconds:8.3f} s   quantile error {numpy_error:.4f}   (numpy {np.__version__})")
    print(f"ratio : rust is {numpy_seconds / rust_seconds:.1f}x faster")
    return 0


if __name__ == "__main__":
    sys.exit(main())
