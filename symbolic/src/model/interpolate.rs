//! M and h with parameters kept: interpolation over each parameter's basis, and the structural check
//! of the result at random states.

use crate::expr::Expr;
use chain::{ChainModel, ChainWorkspace, RobotDescription};
use flexlink::Scalar;
use nalgebra::DMatrix;
use num_traits::Zero;

use super::SymbolicError;
use super::assembly::mass_matrix_rows;
use super::parameter::{Parameter, set};
use chain::lump_fixed_bodies;

/// The reproducible generator (SplitMix64) of the structural check's states.
pub(super) struct SplitMix(pub(super) u64);

impl SplitMix {
    /// The next number, uniform in [0, 1).
    pub(super) fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [−a, a].
    pub(super) fn symmetric(&mut self, a: f64) -> f64 {
        a * (2.0 * self.next_f64() - 1.0)
    }
    /// A state (q, q̇): joint coordinates in [−π, π] rad (or m), joint rates in [−2, 2], modal coordinates
    /// in [−5, 5] mm and modal rates in [−0.05, 0.05] m/s (small deflections, where M is positive definite).
    pub(super) fn state(&mut self, is_joint: &[bool]) -> (Vec<f64>, Vec<f64>) {
        let q = is_joint
            .iter()
            .map(|&j| self.symmetric(if j { std::f64::consts::PI } else { 5e-3 }))
            .collect();
        let qd = is_joint
            .iter()
            .map(|&j| self.symmetric(if j { 2.0 } else { 0.05 }))
            .collect();
        (q, qd)
    }
}

pub(super) fn is_joint(model: &ChainModel) -> Vec<bool> {
    let mut v = vec![false; model.nq()];
    for b in model.bodies() {
        if let Some(i) = b.coordinate {
            v[i] = true;
        }
    }
    v
}

/// M (row-major) and h.
pub(super) type MassBias = (Vec<Expr>, Vec<Expr>);

/// M and h with `params` kept, by interpolation over each parameter's basis (recursively, one parameter
/// after another: a tensor-product interpolation).
pub(super) fn interpolate(
    robot: &RobotDescription,
    gravity: [f64; 3],
    params: &[Parameter],
    symbols: &[Expr],
    q: &[Expr],
    qd: &[Expr],
) -> Result<MassBias, SymbolicError> {
    let (Some((p, rest)), Some((symbol, rest_symbols))) =
        (params.split_first(), symbols.split_first())
    else {
        let model = ChainModel::new(robot, gravity).map_err(|e| SymbolicError::Rebuild {
            parameter: "gravity".into(),
            value: f64::NAN,
            reason: e.to_string(),
        })?;
        let model = lump_fixed_bodies(&model);
        let mut ws = ChainWorkspace::<Expr>::new(&model);
        let mass = mass_matrix_rows(&model, q);
        let bias = chain::bias_forces(&model, &mut ws, q, qd)
            .as_slice()
            .to_vec();
        return Ok((mass, bias));
    };
    let (points, _) = p.basis.samples(p.nominal);
    let k = points.len();
    // The interpolation system V_jb = b_b(p_j), with its columns scaled by b_b(p0) (E is ~10¹¹ Pa, so the
    // unscaled columns 1, √E, E differ by 22 orders of magnitude); the inverse is unscaled after.
    let scale: Vec<f64> = p
        .basis
        .eval(&p.nominal)
        .into_iter()
        .map(|s| {
            if s.is_finite() && s.abs() > 1e-3 {
                s
            } else {
                1.0
            }
        })
        .collect();
    let v = DMatrix::from_fn(k, k, |j, b| p.basis.eval(&points[j])[b] / scale[b]);
    let vinv = v
        .try_inverse()
        .ok_or_else(|| SymbolicError::Rebuild {
            parameter: p.name().to_string(),
            value: p.nominal,
            reason: "singular interpolation system".into(),
        })?
        .map_with_location(|b, _, x| x / scale[b]);
    let mut samples = Vec::with_capacity(k);
    for &value in &points {
        let mut r = robot.clone();
        set(&mut r, p, value)?;
        samples.push(interpolate(&r, gravity, rest, rest_symbols, q, qd)?);
    }
    let basis = p.basis.eval(symbol);
    let combine = |pick: &dyn Fn(&MassBias) -> &Vec<Expr>| -> Vec<Expr> {
        let n = pick(&samples[0]).len();
        (0..n)
            .map(|i| {
                let mut total = Expr::zero();
                for (b, basis_b) in basis.iter().enumerate() {
                    let mut coefficient = Expr::zero();
                    for (j, s) in samples.iter().enumerate() {
                        coefficient.add_scaled(&pick(s)[i], vinv[(b, j)]);
                    }
                    total += coefficient * basis_b;
                }
                total
            })
            .collect()
    };
    Ok((combine(&|s| &s.0), combine(&|s| &s.1)))
}
