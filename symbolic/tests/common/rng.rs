//! A small reproducible generator (SplitMix64) for the states of the checks, so that they need no
//! dependency; shared by the tests and the benchmark.

/// SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators", 2014).
#[derive(Clone, Debug)]
pub struct SplitMix(pub u64);

impl SplitMix {
    /// The next number, uniform in [0, 1).
    pub fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [−a, a].
    pub fn symmetric(&mut self, a: f64) -> f64 {
        a * (2.0 * self.next_f64() - 1.0)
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
