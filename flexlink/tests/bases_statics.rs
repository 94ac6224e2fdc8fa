//! Static loads on a link with correction shapes: the static shapes make the represented static
//! deflection exact for any number of normal modes (`docs/model.md` §3, bases for what a link carries).
//!
//! The solve is in shape space through the public API: K η = f with K the plane's bending stiffness
//! EI∫φ''φ''ᵀ and f the generalised force of the load (φ(a) for a unit force at a, φ'(a) for a unit
//! moment); the deflection at x is φ(x)ᵀη and the slope φ'(x)ᵀη. References: Euler-Bernoulli cantilever
//! closed forms (Timoshenko & Gere, Mechanics of Materials, table of cantilever deflections):
//!
//! * tip force P: y(L) = PL³/3EI, y'(L) = PL²/2EI; tip moment M: y(L) = ML²/2EI, y'(L) = ML/EI;
//! * force P at a: y(a) = Pa³/3EI, y(L) = Pa²(3L − a)/6EI, y'(L) = Pa²/2EI;
//! * moment M at a: y(a) = Ma²/2EI, y(L) = Ma(L − a/2)/EI, y'(L) = Ma/EI.

use flexlink::{BasisKind, Corrections, FlexibleLink, LinkParams, Plane, Section, TipBody};
use nalgebra::DVector;

/// A steel-like beam with unequal bending stiffnesses, and a tip body for the tip-mass bases.
fn params(modes: usize, basis: BasisKind, corrections: Corrections) -> LinkParams {
    let p = LinkParams::new(0.9, 2.0e11, 7800.0, Section::rectangle(0.004, 0.012))
        .with_modes(modes, modes)
        .with_payload(0.3, 2e-4)
        .with_corrections(corrections);
    match basis {
        BasisKind::ClampedTipMass => {
            p.with_tip_body(TipBody::from_centre_of_mass(0.8, 0.05, 3e-3, 1e-3))
        }
        _ => p,
    }
}

/// The static response of one plane to generalised force `f`: (deflection at x, slope at x) for each x.
fn solve(link: &FlexibleLink, plane: Plane, f: &DVector<f64>, at: &[f64]) -> Vec<(f64, f64)> {
    let k = &link.constants().plane(plane).stiffness;
    let eta = k
        .clone()
        .cholesky()
        .expect("K is positive definite")
        .solve(f);
    let b = link.basis(plane);
    at.iter()
        .map(|&x| {
            let y: f64 = (0..b.len()).map(|j| b.eval(j, x, 0) * eta[j]).sum();
            let s: f64 = (0..b.len()).map(|j| b.eval(j, x, 1) * eta[j]).sum();
            (y, s)
        })
        .collect()
}

/// Generalised force of a unit force (order 0) or unit moment (order 1) at x.
fn load(link: &FlexibleLink, plane: Plane, x: f64, order: usize) -> DVector<f64> {
    let b = link.basis(plane);
    DVector::from_fn(b.len(), |j, _| b.eval(j, x, order))
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn tip_corrections_make_tip_loads_exact_for_any_mode_count() {
    for basis in [BasisKind::ClampedFree, BasisKind::ClampedTipMass] {
        for modes in [1, 2, 4] {
            let link = FlexibleLink::new(params(modes, basis, Corrections::tip())).unwrap();
            let l = link.params().length;
            for plane in [Plane::W, Plane::V] {
                let ei = link.bending_stiffness(plane);
                let force = solve(&link, plane, &load(&link, plane, l, 0), &[l])[0];
                let moment = solve(&link, plane, &load(&link, plane, l, 1), &[l])[0];
                let want = [
                    (force.0, l.powi(3) / (3.0 * ei)),
                    (force.1, l * l / (2.0 * ei)),
                    (moment.0, l * l / (2.0 * ei)),
                    (moment.1, l / ei),
                ];
                for (i, (got, exact)) in want.iter().enumerate() {
                    assert!(
                        rel(*got, *exact) < 1e-10,
                        "{basis:?}, {modes} modes, {plane:?}, quantity {i}: {got:e} vs {exact:e}"
                    );
                }
                // The compliance report says the same.
                let c = link.tip_compliance(plane);
                assert!((c.force_captured - 1.0).abs() < 1e-10);
                assert!((c.coupling_captured - 1.0).abs() < 1e-10);
                assert!((c.moment_captured - 1.0).abs() < 1e-10);
            }
        }
    }
}

#[test]
fn without_corrections_the_modes_capture_less_than_the_exact_compliance() {
    // Reference: Rayleigh-Ritz, the captured fraction φ(L)ᵀK⁻¹φ(L)/(L³/3EI) is ≤ 1 and grows with the mode
    // count; for one clamped-free mode it is 3·4/λ₁⁴ = 0.9707 (φ₁(L)² = 1, K₁₁ = EIλ₁⁴/(4L³)).
    let mut last = 0.0;
    for modes in [1, 2, 4, 8] {
        let link =
            FlexibleLink::new(params(modes, BasisKind::ClampedFree, Corrections::none())).unwrap();
        let c = link.tip_compliance(Plane::W);
        assert!(c.force_captured < 1.0 && c.force_captured > last);
        assert!(c.moment_captured < 1.0);
        if modes == 1 {
            let lam = link.basis(Plane::W).lambda(0);
            assert!((c.force_captured - 12.0 / lam.powi(4)).abs() < 1e-13);
        }
        last = c.force_captured;
    }
}

#[test]
fn station_corrections_make_interior_loads_exact() {
    let stations = [0.25, 0.6];
    for basis in [BasisKind::ClampedFree, BasisKind::ClampedTipMass] {
        for modes in [1, 2, 4] {
            let corr = Corrections::tip().with_stations(stations);
            let link = FlexibleLink::new(params(modes, basis, corr)).unwrap();
            let l = link.params().length;
            for plane in [Plane::W, Plane::V] {
                let ei = link.bending_stiffness(plane);
                for &a in &stations {
                    let f = solve(&link, plane, &load(&link, plane, a, 0), &[a, l]);
                    let m = solve(&link, plane, &load(&link, plane, a, 1), &[a, l]);
                    let checks = [
                        (f[0].0, a.powi(3) / (3.0 * ei), "force: y(a)"),
                        (f[1].0, a * a * (3.0 * l - a) / (6.0 * ei), "force: y(L)"),
                        (f[1].1, a * a / (2.0 * ei), "force: y'(L)"),
                        (m[0].0, a * a / (2.0 * ei), "moment: y(a)"),
                        (m[1].0, a * (l - 0.5 * a) / ei, "moment: y(L)"),
                        (m[1].1, a / ei, "moment: y'(L)"),
                    ];
                    for (got, exact, what) in checks {
                        assert!(
                            rel(got, exact) < 1e-10,
                            "{basis:?}, {modes} modes, {plane:?}, a = {a}, {what}: {got:e} vs {exact:e}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn shape_counts_are_modes_plus_corrections() {
    let corr = Corrections::tip().with_stations([0.3]);
    let link =
        FlexibleLink::new(params(3, BasisKind::ClampedTipMass, corr).with_modes(3, 0)).unwrap();
    assert_eq!(link.modes_w(), 3 + 4);
    assert_eq!(link.normal_modes(Plane::W), 3);
    // A plane without normal modes stays rigid: no corrections are added to it.
    assert_eq!(link.modes_v(), 0);
    assert_eq!(link.basis_frequencies(Plane::W).len(), 7);
}

#[test]
fn a_tip_body_a_billion_times_the_beam_leaves_the_first_mode_the_static_shape() {
    // Reference: the cantilever's tip deflection PL³/3EI under a tip force. For a tip mass r times the
    // beam's, the first clamped-tip-mass mode is the static shape of a mass on a nearly massless beam, and
    // the compliance it misses falls like 1/r² (1.6e-9 at r = 1e3 with one mode), below 1e-14 from r = 1e6:
    // the normal modes alone must give the closed form to round-off, the shapes' evaluation at
    // λ₁ = (3/r)^¼ → 0 included (where the exponential form subtracts terms of size 1/λ₁).
    for ratio in [1e6, 1e9, 1e12] {
        for modes in [1, 2, 4] {
            let p = LinkParams::new(0.9, 2.0e11, 7800.0, Section::rectangle(0.004, 0.012))
                .with_modes(modes, modes);
            let beam_mass = p.density * p.section.area * p.length;
            let p = p.with_tip_body(TipBody::from_centre_of_mass(
                ratio * beam_mass,
                0.0,
                0.0,
                0.0,
            ));
            let link = FlexibleLink::new(p).unwrap();
            let l = link.params().length;
            for plane in [Plane::W, Plane::V] {
                let ei = link.bending_stiffness(plane);
                let (y, _) = solve(&link, plane, &load(&link, plane, l, 0), &[l])[0];
                let err = rel(y, l.powi(3) / (3.0 * ei));
                assert!(
                    err < 1e-12,
                    "r = {ratio:e}, {modes} modes, {plane:?}: tip deflection off by {err:e}"
                );
                let c = link.tip_compliance(plane);
                assert!((c.force_captured - 1.0).abs() < 1e-12, "{ratio:e}, {modes}");
            }
        }
    }
}
