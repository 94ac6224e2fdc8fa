//! The shape sets of `docs/model.md` §3 (bases for what a link carries): the clamped beam with a general tip
//! body, correction shapes as Ritz vectors, the shape-count cap and the typed errors.

use flexlink::quadrature::CompositeRule;
use flexlink::{
    BasisError, BasisKind, Corrections, FlexibleLink, LinkParams, MAX_MODES, ModalDamping,
    ModeBasis, ParamError, Plane, Section, TipBody,
};
use proptest::prelude::*;

/// det of the 4×4 boundary system of φ = A cosh λξ + B sinh λξ + C cos λξ + D sin λξ on [0, 1] (L = 1,
/// ρA = EI = 1, ω² = λ⁴): φ(0) = 0, φ'(0) = 0, φ''' + λ⁴(rφ + cφ') = 0 and φ'' − λ⁴(cφ + jφ') = 0 at
/// ξ = 1 (the tip conditions EIφ''' = −ω²(mφ + sφ'), EIφ'' = ω²(sφ + Jφ'), derived from the tip body's
/// kinetic energy ½(mẇ² + 2sẇẇ' + Jẇ'²)). Written from scratch here, independent of flexlink's scaled
/// 2×2 form.
fn boundary_det(lam: f64, r: f64, c: f64, j: f64) -> f64 {
    let (ch, sh, co, si) = (lam.cosh(), lam.sinh(), lam.cos(), lam.sin());
    // d^k/dξ^k of [cosh, sinh, cos, sin](λξ) at ξ = 1.
    let d = |k: usize| -> [f64; 4] {
        let l = lam.powi(k as i32);
        match k % 4 {
            0 => [l * ch, l * sh, l * co, l * si],
            1 => [l * sh, l * ch, -l * si, l * co],
            2 => [l * ch, l * sh, -l * co, -l * si],
            _ => [l * sh, l * ch, l * si, -l * co],
        }
    };
    let l4 = lam.powi(4);
    let (d0, d1, d2, d3) = (d(0), d(1), d(2), d(3));
    let shear: Vec<f64> = (0..4)
        .map(|i| d3[i] + l4 * (r * d0[i] + c * d1[i]))
        .collect();
    let moment: Vec<f64> = (0..4)
        .map(|i| d2[i] - l4 * (c * d0[i] + j * d1[i]))
        .collect();
    let m = nalgebra::Matrix4::new(
        1.0, 0.0, 1.0, 0.0, //
        0.0, lam, 0.0, lam, //
        shear[0], shear[1], shear[2], shear[3], //
        moment[0], moment[1], moment[2], moment[3],
    );
    m.determinant()
}

/// The roots of `boundary_det` below `lam_max`, by a fine scan and bisection.
fn det_roots(r: f64, c: f64, j: f64, lam_max: f64) -> Vec<f64> {
    let mut roots = vec![];
    let steps = 20_000;
    let f = |x: f64| boundary_det(x, r, c, j);
    let mut lo = 1e-3;
    let mut flo = f(lo);
    for k in 1..=steps {
        let hi = 1e-3 + (lam_max - 1e-3) * k as f64 / steps as f64;
        let fhi = f(hi);
        if flo.signum() != fhi.signum() {
            let (mut a, mut b, mut fa) = (lo, hi, flo);
            for _ in 0..200 {
                let m = 0.5 * (a + b);
                let fm = f(m);
                if fm.signum() == fa.signum() {
                    a = m;
                    fa = fm;
                } else {
                    b = m;
                }
            }
            roots.push(0.5 * (a + b));
        }
        lo = hi;
        flo = fhi;
    }
    roots
}

#[test]
fn first_tip_body_frequency_equals_the_root_of_the_full_boundary_system() {
    // Reference: boundary_det above (all four tip-body terms), to 1e-8.
    for (r, c, j) in [
        (1.0, 0.0, 0.0),
        (1.0, 0.1, 0.05),
        (2.5, 0.6, 0.3),
        (0.4, -0.05, 0.01),
    ] {
        let b = ModeBasis::new(
            BasisKind::ClampedTipMass,
            1.0,
            1,
            [r, c, j],
            &Corrections::none(),
        )
        .unwrap();
        let want = det_roots(r, c, j, 4.0)[0];
        assert!(
            (b.lambda(0) - want).abs() < 1e-8 * want,
            "r {r}, c {c}, j {j}: {} vs {want}",
            b.lambda(0)
        );
    }
    // Blevins, Formulas for Natural Frequency and Mode Shape, table 8-8: λ₁ = 1.2479 at m/ρAL = 1.
    let link = FlexibleLink::new(
        LinkParams::new(1.0, 7e10, 2700.0, Section::rectangle(0.01, 0.02)).with_tip_body(TipBody {
            mass: 2700.0 * 2e-4,
            ..TipBody::default()
        }),
    )
    .unwrap();
    assert!((link.basis(Plane::W).lambda(0) - 1.2479).abs() < 5e-5);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn every_root_of_the_boundary_system_is_a_mode(
        r in 0.0f64..5.0, off in -0.3f64..0.5, jc in 0.0f64..0.5,
    ) {
        // Reference: boundary_det; the basis's first five λ are exactly the first five roots (none skipped,
        // none spurious), for random physical tip bodies: c = r·offset, j = j_c + r·offset² ≥ c²/r.
        let (c, j) = (r * off, jc + r * off * off);
        let b = ModeBasis::new(BasisKind::ClampedTipMass, 1.0, 5, [r, c, j], &Corrections::none())
            .unwrap();
        let roots = det_roots(r, c, j, b.lambda(4) + 0.5);
        prop_assert_eq!(roots.len(), 5, "roots {:?} vs basis", roots);
        for (k, want) in roots.iter().enumerate() {
            prop_assert!((b.lambda(k) - want).abs() < 1e-8 * want, "mode {}: {} vs {}", k + 1, b.lambda(k), want);
        }
    }
}

/// The eigenproblem's inner products of shapes i, j on [0, L] with tip ratios [r, c, j] (ρA = EI = 1):
/// mass ∫φ_iφ_j + rLφ_iφ_j + cL²(φ_iφ'_j + φ'_iφ_j) + jL³φ'_iφ'_j at L, stiffness ∫φ''_iφ''_j.
fn inner_products(
    b: &ModeBasis,
    panels: usize,
) -> (nalgebra::DMatrix<f64>, nalgebra::DMatrix<f64>) {
    let l = b.length();
    let rule = CompositeRule::split(0.0, l, panels, 24, &b.kinks());
    let n = b.len();
    let (r, c, j) = (
        b.mass_ratio() * l,
        b.moment_ratio() * l * l,
        b.inertia_ratio() * l.powi(3),
    );
    let m = nalgebra::DMatrix::from_fn(n, n, |p, q| {
        let (dp, dq) = (b.derivatives(p, l), b.derivatives(q, l));
        rule.integrate(|x| b.eval(p, x, 0) * b.eval(q, x, 0))
            + r * dp[0] * dq[0]
            + c * (dp[0] * dq[1] + dp[1] * dq[0])
            + j * dp[1] * dq[1]
    });
    let k = nalgebra::DMatrix::from_fn(n, n, |p, q| {
        rule.integrate(|x| b.eval(p, x, 2) * b.eval(q, x, 2))
    });
    (m, k)
}

#[test]
fn augmented_sets_are_mass_and_stiffness_orthogonal() {
    // Reference: Ritz vectors of the generalised eigenproblem (K, M) orthogonal to exact eigenfunctions of the
    // same operator are M- and K-orthogonal to them (K(φ_j, r) = γ_j⁴M(φ_j, r)); normalised to
    // M = (L/4)I, and K = diag(γ⁴)L/4 (γ of the normal mode or the Ritz value). To 1e-12, plus the
    // rounding of the correction shapes' cancelling terms, ≈ 1e-15 × ModeBasis::cancellation (the
    // documented accuracy), with a margin of 4.
    let corr = Corrections::tip().with_stations([0.2, 0.55]);
    for (kind, tip) in [
        (BasisKind::ClampedFree, [0.0; 3]),
        (BasisKind::ClampedTipMass, [1.5, 0.2, 0.1]),
    ] {
        for modes in [1, 3, 8] {
            let b = ModeBasis::new(kind, 0.8, modes, tip, &corr).unwrap();
            assert_eq!(b.len(), modes + 6);
            let (m, k) = inner_products(&b, 40);
            let n = b.len();
            let mu = 0.25 * 0.8;
            let kmax = k.amax();
            let mut worst = 0.0f64;
            for p in 0..n {
                for q in 0..n {
                    let tol = 1e-12 + 4e-15 * (b.cancellation(p) + b.cancellation(q));
                    let want_m = if p == q { mu } else { 0.0 };
                    let em = (m[(p, q)] - want_m).abs() / mu;
                    assert!(
                        em < tol,
                        "{kind:?} {modes}: M[{p},{q}] = {} (tol {tol:.1e})",
                        m[(p, q)]
                    );
                    let want_k = if p == q { mu * b.gamma(p).powi(4) } else { 0.0 };
                    let ek = (k[(p, q)] - want_k).abs() / kmax;
                    assert!(
                        ek < tol,
                        "{kind:?} {modes}: K[{p},{q}] = {} vs {want_k} (tol {tol:.1e})",
                        k[(p, q)]
                    );
                    worst = worst.max(em).max(ek);
                }
            }
            let cmax = (0..n).map(|p| b.cancellation(p)).fold(0.0, f64::max);
            println!(
                "{kind:?}, {modes} modes + 6: worst {worst:.1e}, largest cancellation factor {cmax:.1e}"
            );
            // Normal modes first, then the Ritz shapes by increasing frequency; the tip sign convention.
            for p in modes + 1..n {
                assert!(b.gamma(p) >= b.gamma(p - 1));
            }
            for p in 0..n {
                let sign = if p % 2 == 0 { 1.0 } else { -1.0 };
                assert!(b.tip_value(p) * sign >= 0.0);
            }
        }
    }
}

#[test]
fn shapes_are_accurate_at_the_mode_cap_with_a_heavy_tip_body() {
    // Reference: the eigen-ODE φ'''' = γ⁴φ everywhere, the tip conditions, and mass-orthonormality by
    // quadrature, for the highest allowed mode (MAX_MODES) with a heavy tip body offset from the tip.
    let (r, c, j) = (3.0, 0.4, 0.2);
    let b = ModeBasis::new(
        BasisKind::ClampedTipMass,
        1.0,
        MAX_MODES,
        [r, c, j],
        &Corrections::none(),
    )
    .unwrap();
    let rule = CompositeRule::new(0.0, 1.0, 120, 24);
    for p in [0, 1, 49, 98, MAX_MODES - 1] {
        let g4 = b.gamma(p).powi(4);
        let g = b.gamma(p);
        for k in 0..=40 {
            let x = k as f64 / 40.0;
            let d = b.derivatives(p, x);
            assert!(
                (d[4] - g4 * d[0]).abs() < 1e-12 * g4,
                "mode {} ODE at {x}",
                p + 1
            );
        }
        let d = b.derivatives(p, 1.0);
        // EIφ''' = −ω²(mφ + sφ'), EIφ'' = ω²(sφ + Jφ') in beam units, scaled by the derivative magnitudes.
        assert!(
            (d[3] + g4 * (r * d[0] + c * d[1])).abs()
                < 1e-12 * g.powi(3) * (1.0 + g * r + g * g * c)
        );
        assert!(
            (d[2] - g4 * (c * d[0] + j * d[1])).abs()
                < 1e-12 * g * g * (1.0 + g * g * c + g.powi(3) * j)
        );
        for q in [0, 49, MAX_MODES - 1] {
            let dq = b.derivatives(q, 1.0);
            let mass = rule.integrate(|x| b.eval(p, x, 0) * b.eval(q, x, 0))
                + r * d[0] * dq[0]
                + c * (d[0] * dq[1] + d[1] * dq[0])
                + j * d[1] * dq[1];
            let want = if p == q { 0.25 } else { 0.0 };
            assert!(
                (mass - want).abs() < 1e-12,
                "modes {} {}: {mass}",
                p + 1,
                q + 1
            );
        }
    }
    // Beyond the cap: a typed error naming the field.
    let err = FlexibleLink::new(LinkParams::paper_rig().with_modes(MAX_MODES + 1, 2)).unwrap_err();
    assert!(matches!(
        err,
        ParamError::Basis(BasisError::TooManyShapes {
            field: "modes_w",
            requested: 101,
            ..
        })
    ));
}

#[test]
fn the_payload_is_the_default_tip_body() {
    // The clamped-tip-mass basis without an explicit tip body reproduces the payload's eigenproblem bit for
    // bit, and with it the mass matrix is μI.
    let p = LinkParams::paper_rig()
        .with_payload(0.1, 2e-4)
        .with_modes(4, 3)
        .with_basis(BasisKind::ClampedTipMass);
    let a = FlexibleLink::new(p.clone()).unwrap();
    let b = FlexibleLink::new(p.with_tip_body(TipBody {
        mass: 0.1,
        first_moment: 0.0,
        inertia_w: 2e-4,
        inertia_v: 2e-4,
    }))
    .unwrap();
    assert_eq!(a.constants(), b.constants());
    let mu = a.constants().mu;
    let mq = &a.constants().w.modal_mass;
    for i in 0..4 {
        for k in 0..4 {
            let want = if i == k { mu } else { 0.0 };
            assert!((mq[(i, k)] - want).abs() < 1e-12 * mu);
        }
    }
    // The planes differ once J_zz ≠ J_yy, and the cross block is then rectangular and not diagonal.
    let c = FlexibleLink::new(
        LinkParams::paper_rig()
            .with_modes(3, 2)
            .with_tip_body(TipBody {
                mass: 0.2,
                first_moment: 0.004,
                inertia_w: 3e-3,
                inertia_v: 1e-4,
            }),
    )
    .unwrap();
    assert_ne!(c.basis(Plane::W).lambda(0), c.basis(Plane::V).lambda(0));
    let wv = &c.constants().mass_translational_wv;
    assert_eq!(wv.shape(), (3, 2));
    assert!(wv[(0, 1)].abs() > 1e-6 * wv[(0, 0)].abs());
}

#[test]
fn damping_lists_per_normal_mode_or_per_shape() {
    let base = LinkParams::paper_rig()
        .with_modes(2, 2)
        .with_corrections(Corrections::tip());
    // One ratio per normal mode: the corrections take the last one. One per shape: as listed.
    let a = FlexibleLink::new(base.clone().with_damping(
        ModalDamping::PerMode(vec![0.01, 0.02]),
        ModalDamping::PerMode(vec![0.01, 0.02, 0.03, 0.04]),
    ))
    .unwrap();
    let om = a.basis_frequencies(Plane::W);
    let mu = a.constants().mu;
    let zeta: Vec<f64> = (0..4)
        .map(|i| a.damping_w()[i] / (2.0 * om[i] * mu))
        .collect();
    for (z, want) in zeta.iter().zip([0.01, 0.02, 0.02, 0.02]) {
        assert!((z - want).abs() < 1e-15);
    }
    let om_v = a.basis_frequencies(Plane::V);
    assert!((a.damping_v()[3] / (2.0 * om_v[3] * mu) - 0.04).abs() < 1e-15);
    let err = FlexibleLink::new(base.with_damping(
        ModalDamping::PerMode(vec![0.01, 0.02, 0.03]),
        ModalDamping::Uniform(0.0),
    ))
    .unwrap_err();
    assert_eq!(
        err,
        ParamError::WrongShapeLength {
            field: "damping_w",
            given: 3,
            modes: 2,
            shapes: 4
        }
    );
}

#[test]
fn bad_tip_bodies_and_stations_are_typed_errors() {
    let rig = || LinkParams::paper_rig().with_modes(2, 2);
    let tip = |t: TipBody| FlexibleLink::new(rig().with_tip_body(t)).unwrap_err();
    assert!(matches!(
        tip(TipBody {
            mass: -1.0,
            ..TipBody::default()
        }),
        ParamError::Negative {
            field: "tip_body.mass",
            ..
        }
    ));
    assert!(matches!(
        tip(TipBody {
            mass: 1.0,
            inertia_w: -1e-3,
            ..TipBody::default()
        }),
        ParamError::Negative {
            field: "tip_body.inertia_w",
            ..
        }
    ));
    // J < s²/m: a negative inertia about the centre of mass (m = 1, c_x = 0.1 needs J ≥ 0.01).
    assert!(matches!(
        tip(TipBody {
            mass: 1.0,
            first_moment: 0.1,
            inertia_w: 0.02,
            inertia_v: 0.005
        }),
        ParamError::Unphysical {
            field: "tip_body.inertia_v",
            ..
        }
    ));
    // A first moment without mass.
    assert!(matches!(
        tip(TipBody {
            first_moment: 0.1,
            inertia_w: 1.0,
            inertia_v: 1.0,
            ..TipBody::default()
        }),
        ParamError::Unphysical {
            field: "tip_body.inertia_w",
            ..
        }
    ));
    // A tip body with clamped-free shapes.
    let mut p = rig().with_tip_body(TipBody {
        mass: 1.0,
        ..TipBody::default()
    });
    p.basis = BasisKind::ClampedFree;
    assert!(matches!(
        FlexibleLink::new(p).unwrap_err(),
        ParamError::Unphysical {
            field: "tip_body",
            ..
        }
    ));
    let station = |s: Vec<f64>| {
        FlexibleLink::new(rig().with_corrections(Corrections::none().with_stations(s))).unwrap_err()
    };
    let l = LinkParams::paper_rig().length;
    for (list, index, why) in [
        (vec![0.0], 0, "outside"),
        (vec![0.5, -0.1], 1, "outside"),
        (vec![l + 0.1], 0, "outside"),
        (vec![f64::NAN], 0, "outside"),
        (vec![l], 0, "tip"),
        (vec![0.3, 0.5, 0.3], 2, "repeats"),
    ] {
        match station(list.clone()) {
            ParamError::Basis(BasisError::InvalidStation {
                index: i, reason, ..
            }) => {
                assert_eq!(i, index, "{list:?}");
                assert!(reason.contains(why), "{list:?}: {reason}");
            }
            e => panic!("{list:?}: {e}"),
        }
    }
    // Two stations closer than rounding can separate: dependent after removing the modes.
    assert!(matches!(
        station(vec![0.4, 0.4 + 1e-7]),
        ParamError::Basis(BasisError::DependentCorrections { .. })
    ));
    assert!(matches!(
        station((1..=17).map(|k| 0.05 * k as f64).collect()),
        ParamError::Basis(BasisError::TooManyShapes {
            field: "corrections.stations",
            ..
        })
    ));
    // Tip corrections on top of 20 tip-mass modes: the modes already hold the tip static shapes, the
    // correction would be a cancellation of ~1e11 (8 modes: ~7e8, accepted).
    assert!(
        ModeBasis::new(
            BasisKind::ClampedTipMass,
            1.0,
            8,
            [1.81, 0.0, 0.405],
            &Corrections::tip()
        )
        .is_ok()
    );
    assert!(matches!(
        ModeBasis::new(
            BasisKind::ClampedTipMass,
            1.0,
            20,
            [1.81, 0.0, 0.405],
            &Corrections::tip()
        ),
        Err(BasisError::CorrectionCaptured { .. })
    ));
    // The message names the field and the value.
    let msg = station(vec![2.0]).to_string();
    assert!(
        msg.contains("corrections.stations[0]") && msg.contains('2'),
        "{msg}"
    );
}
