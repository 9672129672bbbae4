//! Seeded random streams. Every random draw in a run comes from a
//! `ChaCha8Rng` keyed by (scenario seed, trial, owner, purpose), so that a
//! result depends on nothing but the scenario and its seed, whatever the
//! thread count, run mode or order of execution.
//!
//! Floats are derived from `next_u64()` here rather than through `rand`'s
//! distributions, whose sampling may change between minor releases.

use rand::{Rng, SeedableRng};
pub use rand_chacha::ChaCha8Rng;

/// What a stream is used for; part of its key so that two uses of one
/// owner never share draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// Start positions of the UAVs of a trial.
    Starts = 1,
    /// Initial ages of the cells of a trial.
    InitialAges = 2,
    /// An agent's own policy (random headings, ...).
    Policy = 3,
    /// Offline optimizers (ISIS, GA) run outside a trial.
    Optimizer = 4,
    /// Replicated planning inside agents (every agent uses the same key).
    Plan = 5,
    /// Link loss decisions.
    Link = 6,
    /// When each UAV's wear shows ([`crate::health`]).
    Health = 7,
}

/// SplitMix64 finaliser: a bijective mix of one word.
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// Folds a key into one word, order-sensitively.
pub fn hash_key(seed: u64, key: &[u64]) -> u64 {
    key.iter().fold(mix64(seed), |h, &k| mix64(h ^ mix64(k)))
}

/// The stream for `(seed, trial, owner, purpose)`.
pub fn stream(seed: u64, trial: u64, owner: u64, purpose: Purpose) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(hash_key(seed, &[trial, owner]));
    rng.set_stream(purpose as u64);
    rng
}

/// Uniform in `[0, 1)` with 53 random bits.
pub fn unit(rng: &mut impl Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Uniform in `[lo, hi)`.
pub fn uniform(rng: &mut impl Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * unit(rng)
}

/// Uniform integer in `0..n` (Lemire's multiply-shift; the bias for the
/// small `n` used here is below 2^-40).
pub fn below(rng: &mut impl Rng, n: u64) -> u64 {
    assert!(n > 0);
    ((rng.next_u64() as u128 * n as u128) >> 64) as u64
}

/// Standard normal by Box–Muller.
pub fn normal(rng: &mut impl Rng) -> f64 {
    let u1 = 1.0 - unit(rng); // (0, 1]
    let u2 = unit(rng);
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_distinct() {
        let a: Vec<u64> = (0..4)
            .map(|_| stream(7, 0, 1, Purpose::Policy).next_u64())
            .collect();
        assert!(a.windows(2).all(|w| w[0] == w[1]));
        let mut p = stream(7, 0, 1, Purpose::Policy);
        let mut q = stream(7, 0, 1, Purpose::Starts);
        let mut r = stream(7, 0, 2, Purpose::Policy);
        let (x, y, z) = (p.next_u64(), q.next_u64(), r.next_u64());
        assert!(x != y && x != z && y != z);
    }

    #[test]
    fn unit_is_in_range() {
        let mut r = stream(1, 2, 3, Purpose::Policy);
        for _ in 0..10_000 {
            let u = unit(&mut r);
            assert!((0.0..1.0).contains(&u));
            assert!(below(&mut r, 7) < 7);
        }
    }
}
