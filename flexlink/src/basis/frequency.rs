//! The clamped beam with a rigid tip body: frequency equation, its roots, and the mode constants σ, τ
//! (`docs/model.md` §3.8).
//!
//! In units where L = 1 and ρA = 1, the tip body has mass r = m/(ρAL), first moment c = s/(ρAL²) (s = m·c_x,
//! its centre of mass c_x beyond the tip along the axis) and rotary inertia j = J/(ρAL³) about the tip
//! point. With Φ(y) = cosh y − cos y − σ(sinh y − sin y), y = λξ, the tip conditions
//! EI φ''' = −ω²(mφ + sφ') and EI φ'' = ω²(sφ + Jφ') read, in y-derivatives at y = λ,
//!
//! ```text
//! Φ''' + ρΦ + κΦ' = 0,   Φ'' − κΦ − kΦ' = 0,     ρ = rλ, κ = cλ², k = jλ³,
//! ```
//!
//! and the determinant of this 2×2 system in (1, σ), divided by 2, is the frequency function
//!
//! ```text
//! 1 + cos λ cosh λ + ρ(cos λ sinh λ − sin λ cosh λ) − k(sin λ cosh λ + cos λ sinh λ)
//!   + (ρk − κ²)(1 − cos λ cosh λ) − 2κ sin λ sinh λ.
//! ```
//!
//! ρk − κ² = λ⁴(rj − c²) ≥ 0 is the body's inertia about its own centre of mass (scaled). Everything is
//! evaluated multiplied by 2e^(−λ), so that no term overflows and 1 − σ is formed without cancellation.
//!
//! **Small λ.** A heavy tip body pushes λ₁ towards 0 (λ₁⁴ ≈ 3/r). There the shape is Φ ≈ y² − σy³/3 with
//! σ ≈ 1/λ, and the exponential form subtracts terms of size σ to get it: at r = 1e9 (λ₁ = 7.4e-3) the shape
//! lost five digits near the clamp, and the static tip compliance it captures was off by 4e-7 (1e-4 at
//! r = 1e10). Below [`SERIES_LAMBDA`] the four combinations cosh ± cos, sinh ± sin are summed from their
//! power series instead ([`combinations`]), which forms each without cancellation, and σ, the frequency
//! function and the shape are built from them.

use crate::error::BasisError;

/// The tip body of one bending plane in beam units: r = m/(ρAL), c = s/(ρAL²), j = J/(ρAL³).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct TipRatios {
    pub mass: f64,
    pub moment: f64,
    pub inertia: f64,
}

/// Below this λ a mode is evaluated from the power series of [`combinations`] (module docs): where the
/// exponential form's relative error, about 1e-16/λ³, passes 1e-14 (a tip body of more than about 800 times
/// the beam's mass, λ₁⁴ ≈ 3/r).
pub(crate) const SERIES_LAMBDA: f64 = 0.25;

/// [A, B, C, D] = [cosh y + cos y, sinh y + sin y, cosh y − cos y, sinh y − sin y], each the power series
/// 2Σₖ y^(4k+i)/(4k+i)! (i = 0, 1, 2, 3) of positive terms for y ≥ 0: no cancellation (C ≈ y², D ≈ y³/3),
/// and for 0 ≤ y ≤ 1 the terms kept (to y²³/23!) leave a relative 1e-22.
pub(crate) fn combinations(y: f64) -> [f64; 4] {
    let mut out = [0.0; 4];
    let mut term = 2.0;
    for n in 0..24 {
        out[n % 4] += term;
        term *= y / (n + 1) as f64;
    }
    out
}

/// cos y cosh y − 1 = Σₖ₌₁ (−4)ᵏ y^(4k)/(4k)!, without cancellation for small y (≈ −y⁴/6).
fn cos_cosh_minus_one(y: f64) -> f64 {
    let y4 = y.powi(4);
    let (mut sum, mut term) = (0.0, 1.0);
    for k in 1..8 {
        let n = 4 * k;
        term *= -4.0 * y4 / (n * (n - 1) * (n - 2) * (n - 3)) as f64;
        sum += term;
    }
    sum
}

/// σ and τ for λ < [`SERIES_LAMBDA`] ([`sigma_tau`]'s rows from [`combinations`]); 1 − σ is not small there.
fn sigma_tau_series(lam: f64, tip: TipRatios) -> (f64, f64) {
    let [a, b, cm, dm] = combinations(lam);
    let rho = tip.mass * lam;
    let kappa = tip.moment * lam * lam;
    let k = tip.inertia * lam.powi(3);
    let (m21, m22) = (dm + rho * cm + kappa * b, a + rho * dm + kappa * cm);
    let (n1, n2) = (a - kappa * cm - k * b, b - kappa * dm - k * cm);
    let shear = tip.moment >= 0.0
        || m22.abs() / (1.0 + rho.abs() + kappa.abs()) >= n2.abs() / (1.0 + kappa.abs() + k.abs());
    let sigma = if shear { m21 / m22 } else { n1 / n2 };
    (sigma, (1.0 - sigma) * lam.exp())
}

/// e^(−λ), e^(−2λ), sin λ, cos λ: with them 2e^(−λ)cosh λ = 1 + e^(−2λ) and 2e^(−λ)sinh λ = 1 − e^(−2λ).
fn exp_sin_cos(lam: f64) -> (f64, f64, f64, f64) {
    let e = (-lam).exp();
    let (s, c) = lam.sin_cos();
    (e, e * e, s, c)
}

/// σ and τ = (1 − σ)e^λ of mode λ. The shear row Φ''' + ρΦ + κΦ' = 0 gives
/// σ = (Dm + ρCm + κB)/(A + ρDm + κCm) with A = cosh + cos, B = sinh + sin, Cm = cosh − cos,
/// Dm = sinh − sin; its denominator is ≥ 2e^(−λ)(cosh λ + cos λ) > 0.9·(…) whenever c ≥ 0. For a tip body
/// whose centre of mass lies behind the tip (c < 0) it can vanish, and the moment row
/// Φ'' − κΦ − kΦ' = 0, σ = (A − κCm − kB)/(B − κDm − kCm), is used when its denominator is the larger.
pub(crate) fn sigma_tau(lam: f64, tip: TipRatios) -> (f64, f64) {
    if lam < SERIES_LAMBDA {
        return sigma_tau_series(lam, tip);
    }
    let (e, e2, s, c) = exp_sin_cos(lam);
    let rho = tip.mass * lam;
    let kappa = tip.moment * lam * lam;
    let k = tip.inertia * lam.powi(3);
    // Shear row, scaled by 2e^(−λ): m21 = Dm + ρCm + κB, m22 = A + ρDm + κCm.
    let m22 = (1.0 + e2)
        + 2.0 * c * e
        + rho * ((1.0 - e2) - 2.0 * s * e)
        + kappa * ((1.0 + e2) - 2.0 * c * e);
    let m21 = (1.0 - e2) - 2.0 * s * e
        + rho * ((1.0 + e2) - 2.0 * c * e)
        + kappa * ((1.0 - e2) + 2.0 * s * e);
    // (m22 − m21)·e^λ, expanded so that the O(1) parts cancel analytically: 2e^λ·2e^(−λ)·(A − Dm + …)/2.
    let diff_scaled = 2.0 * e
        + 2.0 * (c + s)
        + rho * (-2.0 * e + 2.0 * (c - s))
        + kappa * (2.0 * e - 2.0 * (c + s));
    if tip.moment >= 0.0 {
        return (m21 / m22, diff_scaled / m22);
    }
    // Moment row: n1 = A − κCm − kB, n2 = B − κDm − kCm (scaled by 2e^(−λ)).
    let n2 = (1.0 - e2) + 2.0 * s * e
        - kappa * ((1.0 - e2) - 2.0 * s * e)
        - k * ((1.0 + e2) - 2.0 * c * e);
    let n1 = (1.0 + e2) + 2.0 * c * e
        - kappa * ((1.0 + e2) - 2.0 * c * e)
        - k * ((1.0 - e2) + 2.0 * s * e);
    let scale_shear = 1.0 + rho.abs() + kappa.abs();
    let scale_moment = 1.0 + kappa.abs() + k.abs();
    if m22.abs() / scale_shear >= n2.abs() / scale_moment {
        return (m21 / m22, diff_scaled / m22);
    }
    // (n2 − n1)e^λ: B − A = −e^(−λ) + sin − cos, Dm − Cm = −e^(−λ) + cos − sin, Cm − B = e^(−λ) − cos − sin.
    let diff2 = 2.0 * (-e + s - c) - kappa * 2.0 * (-e + c - s) - k * 2.0 * (e - c - s);
    (n1 / n2, diff2 / n2)
}

/// The frequency function (module docs) scaled by 2e^(−λ): bounded for a bare beam, O(λ⁴) with a tip body;
/// the same roots as the frequency equation.
pub(crate) fn frequency_function(lam: f64, tip: TipRatios) -> f64 {
    let (e, e2, s, c) = exp_sin_cos(lam);
    let rho = tip.mass * lam;
    let k = tip.inertia * lam.powi(3);
    let kappa = tip.moment * lam * lam;
    if lam < SERIES_LAMBDA {
        // cos sinh − sin cosh = ½(A D − B C), sin cosh + cos sinh = ½(A B − C D), sin sinh = ¼(B² − D²).
        let [a, b, cm, dm] = combinations(lam);
        let ccm1 = cos_cosh_minus_one(lam);
        let f = 2.0 + ccm1 + rho * 0.5 * (a * dm - b * cm)
            - k * 0.5 * (a * b - cm * dm)
            - (k * rho - kappa * kappa) * ccm1
            - 2.0 * kappa * 0.25 * (b * b - dm * dm);
        return 2.0 * e * f;
    }
    2.0 * e + c * (1.0 + e2) + rho * (c * (1.0 - e2) - s * (1.0 + e2))
        - k * (c * (1.0 - e2) + s * (1.0 + e2))
        + (k * rho - kappa * kappa) * (2.0 * e - c * (1.0 + e2))
        - 2.0 * kappa * s * (1.0 - e2)
}

/// The first `n` positive roots, bracketed by a scan and refined by bisection to the last bit.
///
/// The scan steps by min(π/64, λ/4) from λ = 1e-6 (geometric for small λ, where a heavy tip body pushes λ₁
/// towards 0). Consecutive roots of the clamped beam with a tip body are at least ~π/2 apart above the first
/// two, so the step cannot skip a pair.
pub(crate) fn frequency_roots(n: usize, tip: TipRatios) -> Result<Vec<f64>, BasisError> {
    let mut roots = Vec::with_capacity(n);
    let mut lo = 1e-6;
    let mut f_lo = frequency_function(lo, tip);
    let lam_max = (n as f64 + 2.0) * std::f64::consts::PI;
    while roots.len() < n {
        let hi = lo + (std::f64::consts::PI / 64.0).min(0.25 * lo);
        if hi > lam_max {
            return Err(BasisError::RootNotFound {
                mode: roots.len() + 1,
            });
        }
        let f_hi = frequency_function(hi, tip);
        if f_lo == 0.0 {
            roots.push(lo);
        } else if f_lo.signum() != f_hi.signum() && f_hi != 0.0 {
            roots.push(bisect(|x| frequency_function(x, tip), lo, hi, f_lo));
        }
        lo = hi;
        f_lo = f_hi;
    }
    Ok(roots)
}

fn bisect(f: impl Fn(f64) -> f64, mut a: f64, mut b: f64, mut fa: f64) -> f64 {
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if m <= a || m >= b {
            break;
        }
        let fm = f(m);
        if fm == 0.0 {
            return m;
        }
        if fm.signum() == fa.signum() {
            a = m;
            fa = fm;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

/// Derivatives 0..=4 with respect to y of Φ(y) = cosh y − cos y − σ(sinh y − sin y), with τ = (1 − σ)e^λ.
pub(crate) fn raw_derivatives(lam: f64, sigma: f64, tau: f64, y: f64) -> [f64; 5] {
    if lam < SERIES_LAMBDA {
        // Φ = C − σD, Φ' = B − σC, Φ'' = A − σB, Φ''' = D − σA (module docs, small λ).
        let [a, b, cm, dm] = combinations(y);
        let phi = cm - sigma * dm;
        return [phi, b - sigma * cm, a - sigma * b, dm - sigma * a, phi];
    }
    let ep = 0.5 * tau * (y - lam).exp(); // ½(1 − σ)eʸ, O(1)
    let em = 0.5 * (1.0 + sigma) * (-y).exp(); // ½(1 + σ)e⁻ʸ
    let (s, c) = y.sin_cos();
    let hyp_even = ep + em; // cosh y − σ sinh y
    let hyp_odd = ep - em; // sinh y − σ cosh y
    [
        hyp_even - (c - sigma * s),
        hyp_odd - (-s - sigma * c),
        hyp_even - (-c + sigma * s),
        hyp_odd - (s + sigma * c),
        hyp_even - (c - sigma * s),
    ]
}
