//! Signals and modes read off a run: zero-crossing frequencies, decay rates, the hub's modal drive, the
//! band-pass of p1 and the linearized out-of-plane mode.

use chain::{ChainModel, ChainWorkspace, RobotDescription, bias_forces, mass_matrix};
use nalgebra::DMatrix;
use num_dual::Dual64;

use super::design::motor;
use super::{ExperimentRun, PaperError};

/// The frequency (Hz) of `x` over the samples with t in [t0, t1], from its zero crossings (linear
/// interpolation between samples): (crossings − 1)/(2 · (last − first crossing)). `None` with fewer than
/// three crossings.
pub fn zero_crossing_frequency(t: &[f64], x: &[f64], t0: f64, t1: f64) -> Option<f64> {
    let mut crossings = Vec::new();
    for k in 1..t.len().min(x.len()) {
        if t[k - 1] < t0 || t[k] > t1 {
            continue;
        }
        let (a, b) = (x[k - 1], x[k]);
        if (a < 0.0 && b >= 0.0) || (a > 0.0 && b <= 0.0) {
            crossings.push(t[k - 1] + (t[k] - t[k - 1]) * a / (a - b));
        }
    }
    let n = crossings.len();
    (n >= 3).then(|| (n - 1) as f64 / (2.0 * (crossings[n - 1] - crossings[0])))
}

/// The hub-inertia drive of the first in-plane and first out-of-plane mode along a run:
/// f_m(t_k) = −M_{m,θ}(q_k) θ̈_b(t_k), the modal force the hub's acceleration applies through the mass
/// matrix's coupling (docs/model.md §4.2: M_qθ = b c, M_pθ = −a c). Returns (f_q1, f_p1) (N).
pub fn hub_drive(
    robot: &RobotDescription,
    run: &ExperimentRun,
) -> Result<(Vec<f64>, Vec<f64>), PaperError> {
    let model = ChainModel::new(robot, [0.0; 3]).map_err(|source| PaperError::Load {
        rig: robot.name().to_owned(),
        source: Box::new(source),
    })?;
    let [theta, q1, _, p1, _] = run.coordinates;
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let mut fq = Vec::with_capacity(run.t.len());
    let mut fp = Vec::with_capacity(run.t.len());
    for (q, qdd) in run.trajectory.q.iter().zip(&run.trajectory.qdd) {
        let m = mass_matrix(&model, &mut ws, q);
        fq.push(-m[(q1, theta)] * qdd[theta]);
        fp.push(-m[(p1, theta)] * qdd[theta]);
    }
    Ok((fq, fp))
}

/// The first out-of-plane mode of `robot` linearized at rest (gravity off), as (damped frequency in Hz,
/// damping ratio): the eigenvalue nearest ω_v1 of [[0, I], [−M⁻¹K, −M⁻¹D]] on all the chain's coordinates,
/// M = M(0), K = ∂h/∂q and D = ∂h/∂q̇ at rest (exact, dual numbers).
///
/// * `hub_damping: None`: the hub free and nothing damped (D = 0). Through the mass coupling −a c of
///   docs/model.md §4.2 the free hub raises the frequency above the clamped f_v1 by a factor
///   ≈ 1/√(1 − a²cᵀM_qq⁻¹c/J) (docs/model.md §8.15: between clamped-free and pinned-free); with the hub held
///   it is f_v1.
/// * `hub_damping: Some(c)`: D as modelled (modal damping, joint viscous friction) plus c (N·m·s/rad) on the
///   hub, for instance the motor's back-EMF damping (N k_t)²/R when its voltage is held, as the ZOH holds it
///   between samples.
///
/// `None` if the rig has no flexible link with a v mode or M is singular.
pub fn out_of_plane_mode(robot: &RobotDescription, hub_damping: Option<f64>) -> Option<(f64, f64)> {
    let model = ChainModel::new(robot, [0.0; 3]).ok()?;
    let link = model.bodies().iter().find_map(|b| b.flexible.as_ref())?;
    let omega_v1 = *link.basis_frequencies(flexlink::Plane::V).first()?;
    let (theta, _, _) = motor(&model)?;
    let nq = model.nq();
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let m = mass_matrix(&model, &mut ws, &vec![0.0; nq]).clone();
    let mut dws = ChainWorkspace::<Dual64>::new(&model);
    let dzero = vec![Dual64::from(0.0); nq];
    let mut k = DMatrix::<f64>::zeros(nq, nq);
    let mut d = DMatrix::<f64>::zeros(nq, nq);
    for j in 0..nq {
        let mut dq = dzero.clone();
        dq[j] = Dual64::new(0.0, 1.0);
        let h = bias_forces(&model, &mut dws, &dq, &dzero);
        for i in 0..nq {
            k[(i, j)] = h[i].eps;
        }
        let h = bias_forces(&model, &mut dws, &dzero, &dq);
        for i in 0..nq {
            d[(i, j)] = h[i].eps;
        }
    }
    match hub_damping {
        None => d.fill(0.0),
        Some(c) => d[(theta, theta)] += c,
    }
    let m_inv = m.try_inverse()?;
    let mut a = DMatrix::<f64>::zeros(2 * nq, 2 * nq);
    a.view_mut((0, nq), (nq, nq))
        .copy_from(&DMatrix::identity(nq, nq));
    a.view_mut((nq, 0), (nq, nq)).copy_from(&(-(&m_inv * &k)));
    a.view_mut((nq, nq), (nq, nq)).copy_from(&(-(&m_inv * &d)));
    a.complex_eigenvalues()
        .iter()
        .filter(|z| z.im > 0.0)
        .min_by(|x, y| {
            (x.norm() - omega_v1)
                .abs()
                .total_cmp(&(y.norm() - omega_v1).abs())
        })
        .map(|z| (z.im / std::f64::consts::TAU, -z.re / z.norm()))
}

/// The damping ratio of an oscillation of frequency `f` (Hz) in `x` over [t0, t1]: the least-squares
/// slope −σ of ln|x| at its extrema between zero crossings, ζ = σ/√(σ² + (2πf)²). `None` with fewer than
/// three extrema.
pub fn decay_damping_ratio(t: &[f64], x: &[f64], t0: f64, t1: f64, f: f64) -> Option<f64> {
    let mut peaks: Vec<(f64, f64)> = Vec::new();
    let mut current: Option<(f64, f64)> = None;
    for k in 0..t.len().min(x.len()) {
        if t[k] < t0 || t[k] > t1 {
            continue;
        }
        if k > 0 && x[k - 1] * x[k] < 0.0 {
            peaks.extend(current.take());
        }
        if current.is_none_or(|(_, a)| x[k].abs() > a) {
            current = Some((t[k], x[k].abs()));
        }
    }
    // The last half cycle may be cut by the window: left out.
    if peaks.len() < 3 {
        return None;
    }
    let n = peaks.len() as f64;
    let (st, sl) = peaks
        .iter()
        .fold((0.0, 0.0), |(a, b), (t, v)| (a + t, b + v.ln()));
    let (mt, ml) = (st / n, sl / n);
    let (num, den) = peaks.iter().fold((0.0, 0.0), |(a, b), (t, v)| {
        (a + (t - mt) * (v.ln() - ml), b + (t - mt) * (t - mt))
    });
    let sigma = -num / den;
    let w = std::f64::consts::TAU * f;
    Some(sigma / (sigma * sigma + w * w).sqrt())
}

/// The centred moving average of `x` over `width` samples (fewer at the ends).
pub(super) fn moving_average(x: &[f64], width: usize) -> Vec<f64> {
    let half = width / 2;
    let mut prefix = vec![0.0; x.len() + 1];
    for (k, v) in x.iter().enumerate() {
        prefix[k + 1] = prefix[k] + v;
    }
    (0..x.len())
        .map(|k| {
            let (a, b) = (k.saturating_sub(half), (k + width - half).min(x.len()));
            (prefix[b] - prefix[a]) / (b - a) as f64
        })
        .collect()
}

/// The band-pass filter used to measure the p1 oscillation, on samples `dt` apart: a centred boxcar over
/// one controller sample T_s (its response vanishes at every multiple of 1/T_s, so the ripple the held
/// input puts on the accelerations goes, and 23 Hz passes with a gain of 0.98 and no phase shift), minus
/// a centred boxcar over one period 1/f of the expected oscillation (which removes the slow response and
/// passes frequencies near f, where its own gain is near zero).
pub fn band_pass(x: &[f64], dt: f64, sample_time: f64, f: f64) -> Vec<f64> {
    let samples = |t: f64| ((t / dt).round() as usize).max(1);
    let smooth = moving_average(x, samples(sample_time));
    let slow = moving_average(&smooth, samples(1.0 / f));
    smooth.iter().zip(&slow).map(|(a, b)| a - b).collect()
}

/// The window [t_a, t_w] in which the p1 oscillation is measured: from one period 1/f_v1 after the step
/// (the filter's edge) to the last output time at which the band-passed |ṗ1| reaches 10 % of its peak
/// (after that the free oscillation, damped through the hub's coupling, is below the rest of the signal).
pub fn p1_window(t: &[f64], filtered_rate: &[f64], f_v1: f64) -> (f64, f64) {
    let peak = filtered_rate.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    let last = filtered_rate
        .iter()
        .rposition(|v| v.abs() >= 0.1 * peak)
        .unwrap_or(0);
    (t.first().copied().unwrap_or(0.0) + 1.0 / f_v1, t[last])
}
