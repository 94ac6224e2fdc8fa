//! Sample designs over the unit cube: full grids, Latin hypercubes and plain Monte Carlo, seeded.
//!
//! The random designs draw from ChaCha8 (rand_chacha), whose stream is fixed by its specification, so a
//! seed gives the same samples on every platform and version.

use crate::study::error::StudyError;
use rand_chacha::ChaCha8Rng;
use rand_chacha::rand_core::{Rng, SeedableRng};

/// How the parameter space is sampled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sampling {
    /// A full factorial grid with `per_axis` evenly spaced values per swept parameter, bounds included
    /// (`per_axis^d` samples; a parameter held at one value contributes one).
    Grid {
        /// Values per axis (≥ 2 to include both bounds; 1 gives the midpoint).
        per_axis: usize,
    },
    /// A Latin hypercube of `samples` points (McKay, Beckman & Conover 1979): each parameter's interval is
    /// cut into `samples` strata and each stratum is hit exactly once.
    LatinHypercube {
        /// Number of samples.
        samples: usize,
        /// Random seed.
        seed: u64,
    },
    /// Independent uniform samples.
    MonteCarlo {
        /// Number of samples.
        samples: usize,
        /// Random seed.
        seed: u64,
    },
}

/// A uniform double in [0, 1) from the top 53 bits.
fn unit(rng: &mut ChaCha8Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// A uniform index below `n` (Lemire's multiply-shift; the bias is below 2⁻³² for the n used here).
fn below(rng: &mut ChaCha8Rng, n: usize) -> usize {
    ((u128::from(rng.next_u64()) * n as u128) >> 64) as usize
}

impl Sampling {
    /// The sample points in the unit cube, one row of `degenerate.len()` coordinates each. Parameters
    /// with `degenerate[i]` (a zero-width interval) get 0.5 and do not multiply a grid.
    ///
    /// # Errors
    /// [`StudyError::InvalidOption`] for zero samples or a grid of more than a million points.
    pub fn unit_points(&self, degenerate: &[bool]) -> Result<Vec<Vec<f64>>, StudyError> {
        let d = degenerate.len();
        match *self {
            Sampling::Grid { per_axis } => {
                if per_axis == 0 {
                    return Err(StudyError::InvalidOption {
                        option: "grid points per axis",
                        value: 0.0,
                        reason: "must be at least 1",
                    });
                }
                let axes: Vec<Vec<f64>> = degenerate
                    .iter()
                    .map(|&deg| {
                        if deg || per_axis == 1 {
                            vec![0.5]
                        } else {
                            (0..per_axis)
                                .map(|k| k as f64 / (per_axis - 1) as f64)
                                .collect()
                        }
                    })
                    .collect();
                let total = axes
                    .iter()
                    .map(Vec::len)
                    .try_fold(1usize, usize::checked_mul);
                match total {
                    Some(n) if n <= 1_000_000 => {}
                    _ => {
                        return Err(StudyError::InvalidOption {
                            option: "grid size",
                            value: (per_axis as f64).powi(d as i32),
                            reason: "more than a million samples; use --samples (Latin hypercube)",
                        });
                    }
                }
                let mut points = vec![Vec::with_capacity(d)];
                for axis in &axes {
                    points = points
                        .into_iter()
                        .flat_map(|p| {
                            axis.iter().map(move |&u| {
                                let mut q = p.clone();
                                q.push(u);
                                q
                            })
                        })
                        .collect();
                }
                Ok(points)
            }
            Sampling::LatinHypercube { samples, seed } | Sampling::MonteCarlo { samples, seed } => {
                if samples == 0 {
                    return Err(StudyError::InvalidOption {
                        option: "samples",
                        value: 0.0,
                        reason: "must be at least 1",
                    });
                }
                let mut rng = ChaCha8Rng::seed_from_u64(seed);
                let mut points = vec![vec![0.5; d]; samples];
                let latin = matches!(self, Sampling::LatinHypercube { .. });
                for (i, &deg) in degenerate.iter().enumerate() {
                    if deg {
                        continue;
                    }
                    if latin {
                        // A random permutation of the strata (Fisher-Yates), jittered inside each.
                        let mut strata: Vec<usize> = (0..samples).collect();
                        for k in (1..samples).rev() {
                            strata.swap(k, below(&mut rng, k + 1));
                        }
                        for (p, s) in points.iter_mut().zip(strata) {
                            p[i] = (s as f64 + unit(&mut rng)) / samples as f64;
                        }
                    } else {
                        for p in &mut points {
                            p[i] = unit(&mut rng);
                        }
                    }
                }
                Ok(points)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_covers_the_bounds_and_skips_held_parameters() {
        let p = Sampling::Grid { per_axis: 3 }
            .unit_points(&[false, true, false])
            .unwrap();
        assert_eq!(p.len(), 9);
        assert!(p.iter().all(|x| x[1] == 0.5));
        assert_eq!(p[0], vec![0.0, 0.5, 0.0]);
        assert_eq!(p[8], vec![1.0, 0.5, 1.0]);
    }

    /// The defining property of a Latin hypercube: every stratum of every axis is hit exactly once.
    #[test]
    fn latin_hypercube_hits_each_stratum_once() {
        let n = 17;
        let p = Sampling::LatinHypercube {
            samples: n,
            seed: 7,
        }
        .unit_points(&[false, false, false])
        .unwrap();
        for axis in 0..3 {
            let mut hit = vec![0; n];
            for x in &p {
                assert!((0.0..1.0).contains(&x[axis]));
                hit[(x[axis] * n as f64) as usize] += 1;
            }
            assert!(hit.iter().all(|&h| h == 1), "axis {axis}: {hit:?}");
        }
    }

    #[test]
    fn seeds_reproduce_and_differ() {
        let a = Sampling::MonteCarlo {
            samples: 5,
            seed: 1,
        }
        .unit_points(&[false, false]);
        let b = Sampling::MonteCarlo {
            samples: 5,
            seed: 1,
        }
        .unit_points(&[false, false]);
        let c = Sampling::MonteCarlo {
            samples: 5,
            seed: 2,
        }
        .unit_points(&[false, false]);
        assert_eq!(a.as_ref().unwrap(), b.as_ref().unwrap());
        assert_ne!(a.unwrap(), c.unwrap());
    }

    #[test]
    fn bad_sizes_are_errors() {
        assert!(
            Sampling::Grid { per_axis: 0 }
                .unit_points(&[false])
                .is_err()
        );
        assert!(
            Sampling::Grid { per_axis: 1000 }
                .unit_points(&[false; 3])
                .is_err()
        );
        assert!(
            Sampling::LatinHypercube {
                samples: 0,
                seed: 0
            }
            .unit_points(&[false])
            .is_err()
        );
    }
}
