//! Validation of the linearised dynamics: the rotating cantilever (Southwell, Wright et al.) and the rig's
//! frequencies from clamped-free (J_h → ∞) to pinned-free (J_h = 0).
//!
//! Stiffness matrices are exact: ∂(M ẍ + h − Q)/∂x by forward-mode duals of the model's
//! `inverse_dynamics` (helpers in `common`).

mod validation_common;

use flexlink::{FlexibleLink, HubInput, HubLink, HubParams, LinkParams, Plane, Section};
use std::f64::consts::TAU;
use validation_common::{bisect, block, generalised_eigenvalues, linearise_hub};

/// A unit link, ρA = EI_y = EI_z = L = 1 (so ω is in units of √(EI/ρAL⁴) and Ω is λ = Ω√(ρAL⁴/EI)),
/// no payload, hub offset `h`, ζ_L = 0, no gravity.
fn unit_link(n: usize, h: f64) -> HubLink {
    let params = LinkParams::new(1.0, 1.0, 1.0, Section::general(1.0, 1.0, 1.0))
        .with_modes(n, n)
        .with_hub_offset(h);
    let link = FlexibleLink::new(params).unwrap();
    HubLink::new(
        link,
        HubParams {
            inertia: 1.0,
            gravity: [0.0; 3],
            ..HubParams::default()
        },
    )
    .unwrap()
}

/// Squared frequencies (w plane, v plane) of the modal rows linearised about q = p = 0 at steady spin
/// θ̇ = Ω, θ̈ = 0 prescribed: M_qq ẍ_m + K_eff x_m = 0 with K_eff = ∂τ_m/∂x_m.
fn spinning_frequencies_sq(model: &HubLink, omega: f64) -> (Vec<f64>, Vec<f64>) {
    let nq = model.nq();
    let n = model.link().modes_w();
    let x0 = vec![0.0; nq];
    let mut xd0 = vec![0.0; nq];
    xd0[0] = omega;
    let lin = linearise_hub(model, &x0, &xd0, &vec![0.0; nq], &HubInput::zero());
    let k = block(&lin.stiffness, 1, nq - 1);
    let m = block(&lin.mass, 1, nq - 1);
    // At ζ_L = 0 the planes decouple: no w–v stiffness and no gyroscopic (∂/∂ẋ) coupling (ω ⟂ link axis).
    assert!(k.view((0, n), (n, n)).amax() == 0.0 && k.view((n, 0), (n, n)).amax() == 0.0);
    let d = block(&lin.damping, 1, nq - 1);
    assert!(d.amax() == 0.0, "no velocity coupling at q = p = 0");
    (
        generalised_eigenvalues(&block(&k, 0, n), &block(&m, 0, n)),
        generalised_eigenvalues(&block(&k, n, n), &block(&m, n, n)),
    )
}

/// First clamped-free root of 1 + cos λ cosh λ = 0 and its σ = (cosh λ + cos λ)/(sinh λ + sin λ).
fn clamped_free_first() -> (f64, f64) {
    let lam = bisect(|l| l.cos() + 1.0 / l.cosh(), 1.5, 2.5, 1e-15);
    (lam, (lam.cosh() + lam.cos()) / (lam.sinh() + lam.sin()))
}

#[test]
fn rotating_cantilever_flap_frequency_matches_published_values() {
    // Reference: first flapwise frequency of a uniform rotating cantilever, h = 0, ω/√(EI/ρAL⁴) = 4.1373 at
    // λ = 2 and 11.2023 at λ = 10 (Wright, Smith, Thresher & Wang 1982, J. Appl. Mech. 49; Hodges &
    // Rutkowski 1981, AIAA J. 19). Flap is the v plane at ζ_L = 0 (ω = θ̇ z₃ bends v with the centrifugal
    // tension only). Ritz on nested subspaces converges from above, monotonically.
    // Measured (1, 2, 4, 8 modes): λ = 2: 4.139530, 4.137691, 4.137336, 4.137320;
    //                              λ = 10: 11.47589, 11.27038, 11.20904, 11.20270.
    // 1e-4 relative to the tables needs 2 modes at λ = 2 and 8 modes at λ = 10 (6 modes give 1.2e-4 there).
    for (lam, table) in [(2.0, 4.1373), (10.0, 11.2023)] {
        let mut last = f64::INFINITY;
        for n in [1, 2, 4, 8] {
            let (_, v) = spinning_frequencies_sq(&unit_link(n, 0.0), lam);
            let w1 = v[0].sqrt();
            assert!(w1 < last, "not monotone in n at λ = {lam}, n = {n}");
            last = w1;
        }
        let err = (last - table) / table;
        assert!(
            err.abs() < 1e-4,
            "λ = {lam}: ω₁ = {last}, table {table}, rel. {err:e}"
        );
        // Ritz upper bound: ω₁ stays above the exact value, which the table gives to ±5e-5 (the converged
        // values, from 20 modes, are ≈ 4.1373196 and 11.202323).
        assert!(
            last > table - 5e-5,
            "λ = {lam}: {last} below the table {table}"
        );
    }
}

#[test]
fn lead_lag_is_flap_minus_spin_squared_for_every_mode_count() {
    // Reference: for equal EI the in-plane (w) operator is the out-of-plane (v) operator minus Ω²·(mass):
    // the in-plane centrifugal softening −Ω² ∫m w² (docs/model.md §2.2, §8.4), so ω_w² = ω_v² − Ω² for every
    // eigenvalue and every Galerkin truncation.
    for n in 1..=8 {
        let model = unit_link(n, 0.0);
        for omega in [0.5, 2.0, 10.0] {
            let (w, v) = spinning_frequencies_sq(&model, omega);
            for (ww, vv) in w.iter().zip(&v) {
                let rel = (ww - (vv - omega * omega)).abs() / vv;
                assert!(
                    rel < 1e-12,
                    "n = {n}, Ω = {omega}: ω_w² = {ww}, ω_v² − Ω² = {}",
                    vv - omega * omega
                );
            }
        }
    }
}

#[test]
fn one_mode_southwell_coefficients() {
    // Reference: with one clamped-free mode, ω² = ω₀² + K_S Ω² (flap) and ω² = ω₀² + (K_S − 1)Ω² (lead-lag),
    // K_S = 5/4 − σλ/2 + (σλ)²/3 = 1.1933 for h = 0 (docs/model.md §3.5 "Southwell coefficient", §8.4), and with a
    // hub offset K_S(h) = K_S(0) + (h/L)(2 − σλ + (σλ)²/2) (from 2(P2 + 2hP1)₁₁/L with the closed-form P1, P2
    // diagonals of §3), increasing with h. ω₀ = λ₁² (units √(EI/ρAL⁴)).
    let (lam, sigma) = clamped_free_first();
    let sl = sigma * lam;
    let ks0 = 1.25 - sl / 2.0 + sl * sl / 3.0;
    assert!((ks0 - 1.1933).abs() < 5e-5, "K_S = {ks0}");
    let w0sq = lam.powi(4);
    let mut last = 0.0;
    for h in [0.0, 0.1, 0.5] {
        let ks = ks0 + h * (2.0 - sl + sl * sl / 2.0);
        assert!(ks > last);
        last = ks;
        let model = unit_link(1, h);
        for omega in [1.0, 3.0, 10.0] {
            let (w, v) = spinning_frequencies_sq(&model, omega);
            let o2 = omega * omega;
            let kv = (v[0] - w0sq) / o2;
            let kw = (w[0] - w0sq) / o2;
            assert!(
                (kv - ks).abs() < 1e-12 * ks,
                "h = {h}, Ω = {omega}: flap K = {kv}, K_S = {ks}"
            );
            assert!(
                (kw - (ks - 1.0)).abs() < 1e-12 * ks,
                "h = {h}: lead-lag K = {kw}, K_S − 1 = {}",
                ks - 1.0
            );
        }
    }
}

/// Frequencies (Hz) of the rig's HubLink linearised at rest: the eigenvalues of K v = ω² M v with the full
/// M(0) (hub row included) and K = ∂(M ẍ + h − Q)/∂x. Sorted, the first is the rigid rotation (0).
fn rig_frequencies_hz(inertia: f64, modes_w: usize, modes_v: usize) -> Vec<f64> {
    let link = FlexibleLink::new(LinkParams::paper_rig().with_modes(modes_w, modes_v)).unwrap();
    let model = HubLink::new(
        link,
        HubParams {
            inertia,
            gravity: [0.0; 3],
            ..HubParams::default()
        },
    )
    .unwrap();
    let nq = model.nq();
    let z = vec![0.0; nq];
    let lin = linearise_hub(&model, &z, &z, &z, &HubInput::zero());
    // θ_b is cyclic without gravity: its column of K is exactly zero.
    assert!(lin.stiffness.column(0).amax() == 0.0);
    let ev = generalised_eigenvalues(&lin.stiffness, &lin.mass);
    let k_scale = lin.stiffness.amax() / lin.mass.amax();
    assert!(
        ev[0].abs() < 1e-12 * k_scale,
        "rigid mode eigenvalue {}",
        ev[0]
    );
    ev.iter().map(|e| e.max(0.0).sqrt() / TAU).collect()
}

#[test]
fn rig_with_stiff_hub_has_clamped_free_frequencies() {
    // Reference: clamped-free frequencies f = λ²√(EI/ρA)/(2πL²) with λ = 1.875104, 4.694091 (roots of
    // 1 + cos λ cosh λ = 0): rig 1.142, 7.159 Hz in-plane (w, EI_z) and 22.85, 143.2 Hz out-of-plane
    // (v, EI_y) (docs/model.md §5.2, §8.2, §8.15). J_h = 1e9 kg·m² clamps the hub; the residual coupling shifts
    // ω² by ~c²/(μJ_h) ≈ 1e-10 relative.
    let f = rig_frequencies_hz(1e9, 2, 2);
    let p = LinkParams::paper_rig();
    let rho_a = p.density * p.section.area;
    let l2 = p.length * p.length;
    let lam1 = clamped_free_first().0;
    let lam2 = bisect(|l| l.cos() + 1.0 / l.cosh(), 4.0, 5.0, 1e-15);
    let cf = |lam: f64, ei: f64| lam * lam * (ei / rho_a).sqrt() / (TAU * l2);
    let (ei_z, ei_y) = (
        p.youngs_modulus * p.section.i_z,
        p.youngs_modulus * p.section.i_y,
    );
    let want = [
        cf(lam1, ei_z),
        cf(lam2, ei_z),
        cf(lam1, ei_y),
        cf(lam2, ei_y),
    ];
    for (got, want) in f[1..].iter().zip(want) {
        assert!(((got - want) / want).abs() < 1e-9, "{got} vs {want} Hz");
    }
    // The published (rounded) rig values.
    for (got, table, tol) in [
        (f[1], 1.142, 5e-4),
        (f[2], 7.159, 5e-4),
        (f[3], 22.85, 5e-3),
        (f[4], 143.2, 5e-2),
    ] {
        assert!((got - table).abs() < tol, "{got} Hz vs {table} Hz");
    }
}

#[test]
fn free_hub_tends_to_pinned_free() {
    // Reference: as J_h decreases the hub stops clamping the link; at J_h = 0 (and h = 0) the in-plane
    // problem is the pinned-free beam, first nonzero root of tan λ = tanh λ, λ = 3.9266 (Blevins table 8-1),
    // f = λ²√(EI_z/ρA)/(2πL²) = 5.0095 Hz for the rig (docs/model.md §8.15). The basis {rigid rotation,
    // clamped-free modes} is a Ritz basis for it: the estimate decreases with the mode count, from above.
    let lam_pf = bisect(|l| l.sin() * l.cosh() - l.cos() * l.sinh(), 3.5, 4.2, 1e-15);
    assert!((lam_pf - 3.9266).abs() < 5e-5);
    let p = LinkParams::paper_rig();
    let f_pf =
        lam_pf * lam_pf * (p.youngs_modulus * p.section.i_z / (p.density * p.section.area)).sqrt()
            / (TAU * p.length * p.length);
    // The first flexible in-plane frequency (index 1; the v plane with one mode is at 22.85 Hz, above).
    let mut last = 0.0;
    for jh in [1e9, 1.0, 0.1, 0.03, 0.01, 1e-3, 0.0] {
        let f1 = rig_frequencies_hz(jh, 8, 1)[1];
        assert!(
            f1 > last,
            "must rise as J_h decreases: J_h = {jh}, {f1} Hz ≤ {last} Hz"
        );
        assert!(f1 < 22.0);
        last = f1;
    }
    let mut prev = f64::INFINITY;
    let mut errs = Vec::new();
    for n in [1, 2, 4, 8] {
        let f1 = rig_frequencies_hz(0.0, n, 1)[1];
        assert!(
            f1 > f_pf && f1 < prev,
            "n = {n}: {f1} Hz (pinned-free {f_pf} Hz, previous {prev})"
        );
        prev = f1;
        errs.push((f1 - f_pf) / f_pf);
    }
    // Measured relative errors at J_h = 0 (1, 2, 4, 8 modes): 3.3e-1, 1.1e-3, 1.1e-5, 9.6e-8 (≈ 100× per
    // doubling); the trend over J_h = 1e9 … 0 (8 modes): 1.142, 1.209, 1.680, 2.436, 3.478, 4.813, 5.0095 Hz.
    assert!(errs[3] < 2e-7, "{errs:?}");
}

#[test]
fn basis_frequencies_are_the_non_rotating_eigenvalues() {
    // Reference: without rotation and gravity the modal rows are M_qq q̈ + K_w q = 0 with a clamped-free
    // (orthogonal) basis, so the eigenfrequencies are exactly ω_i = γ_i²√(EI/ρA) (docs/model.md §8.2).
    let model = unit_link(6, 0.0);
    let (w, v) = spinning_frequencies_sq(&model, 0.0);
    let want = model.link().basis_frequencies(Plane::W);
    for i in 0..6 {
        assert!((w[i].sqrt() - want[i]).abs() < 1e-12 * want[i]);
        assert!((v[i].sqrt() - want[i]).abs() < 1e-12 * want[i]);
    }
}
