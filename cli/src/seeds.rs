//! Seeds derived from a base seed and a path of indices, so that every piece of work (an
//! object's demonstrations, a sketch, one learner) has its own stream whatever the order or the
//! thread it runs on.

/// The seed of the work at `path` under `base`: SplitMix64 folded over the path.
pub fn derive_seed(base: u64, path: &[u64]) -> u64 {
    path.iter()
        .fold(mix(base), |seed, &index| mix(seed ^ mix(index.wrapping_add(1))))
}

/// The SplitMix64 finaliser: a bijection of `u64` that scatters nearby inputs.
fn mix(value: u64) -> u64 {
    let mut z = value.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paths_give_distinct_reproducible_seeds() {
        let seeds: Vec<u64> = (0..3)
            .flat_map(|a| (0..30).map(move |b| derive_seed(7, &[a, b])))
            .collect();
        let mut unique = seeds.clone();
        unique.sort_unstable();
        unique.dedup();
        assert_eq!(unique.len(), seeds.len());
        assert_eq!(derive_seed(7, &[1, 2]), derive_seed(7, &[1, 2]));
        assert_ne!(derive_seed(7, &[1, 2]), derive_seed(7, &[2, 1]));
        assert_ne!(derive_seed(7, &[]), derive_seed(8, &[]));
    }
}
