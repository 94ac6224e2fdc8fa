//! A small reproducible generator for the states of the checks.

/// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators", 2014): the state
/// is the seed, advanced by a fixed odd increment and mixed.
#[derive(Clone, Debug)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// The next number, uniform in [0, 1) (53 random bits).
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [−a, a].
    pub fn symmetric(&mut self, a: f64) -> f64 {
        a * (2.0 * self.next_f64() - 1.0)
    }

    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// A random state (q, q̇) for checks: joint coordinates in [−π, π] rad (or m), joint rates in [−2, 2],
/// modal coordinates in [−5, 5] mm and modal rates in [−0.05, 0.05] m/s (small deflections, where M is
/// positive definite).
pub fn random_state(rng: &mut SplitMix, is_joint: &[bool]) -> (Vec<f64>, Vec<f64>) {
    let q = is_joint
        .iter()
        .map(|&j| rng.symmetric(if j { std::f64::consts::PI } else { 5e-3 }))
        .collect();
    let qd = is_joint
        .iter()
        .map(|&j| rng.symmetric(if j { 2.0 } else { 0.05 }))
        .collect();
    (q, qd)
}

#[cfg(test)]
mod tests {
    use super::SplitMix;

    #[test]
    fn first_outputs_match_the_reference_sequence() {
        // Reference: the first three outputs of Vigna's reference C implementation (splitmix64.c) from
        // state 0.
        let mut r = SplitMix(0);
        for want in [
            0xE220_A839_7B1D_CDAF,
            0x6E78_9E6A_A1B9_65F4,
            0x06C4_5D18_8009_454F,
        ] {
            assert_eq!(r.next_u64(), want);
        }
    }

    #[test]
    fn uniform_numbers_stay_in_their_interval() {
        let mut r = SplitMix(7);
        for _ in 0..10_000 {
            let u = r.next_f64();
            assert!((0.0..1.0).contains(&u));
            let s = r.symmetric(2.0);
            assert!((-2.0..=2.0).contains(&s));
            let v = r.uniform(-3.0, 5.0);
            assert!((-3.0..5.0).contains(&v));
        }
    }
}
