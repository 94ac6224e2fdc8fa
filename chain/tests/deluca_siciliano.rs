//! A planar two-link flexible arm against an independent closed-form model in the style of De Luca &
//! Siciliano, "Closed-form dynamic model of planar multilink lightweight robots", IEEE Trans. SMC 21(4),
//! 1991: assumed modes, linear deformation, no foreshortening, exact planar kinematics.
//!
//! Reference: `reference/deluca_siciliano.py` (sympy Lagrangian, numpy/mpmath mode integrals; no flexrobot
//! code) wrote `reference/deluca_siciliano.rs`: the parameters, six states (joint angles O(1), modal
//! amplitudes ~1e-3 m, rates O(1)) and M(q), h(q, q̇) at each. See the script's docstring for the model.
//!
//! The same arm in URDF (zero configuration: everything along +x, joint axes along z, gravity off):
//!
//! * `shoulder` (revolute z) base → `hub1`: rigid, mass M1H on the axis, I_zz = J1;
//! * `clamp1` (fixed, at the axis) → `beam1`: flexible along x, `modes_w = 2`, `modes_v = 0`, `flex:section`
//!   with `i_z` = I_z (governs w, the in-plane deflection);
//! * `stator_mount` (fixed, origin x = L1 on beam1) → `elbow_stator`: the elbow motor's stator, mass M2H,
//!   I_zz = J2H about its centre at the tip. It is the PARENT side of joint 2: it turns with θ1 + w1'(L1);
//! * `elbow` (revolute z, origin x = L1 on beam1) → `hub2`: rotor + hub of link 2, mass M2R, I_zz = J2, the
//!   CHILD side of joint 2: it turns with θ1 + w1'(L1) + θ2 (the chain's mount R_z(w'(L)) = De Luca &
//!   Siciliano's R(θ2 + w1'(L1)));
//! * `clamp2` (fixed, at joint 2's axis) → `beam2`: flexible, as beam 1;
//! * `payload_mount` (fixed, origin x = L2 on beam2) → `payload`: mass MP, I_zz = JP.
//!
//! Out-of-plane moments of inertia: "tiny" ixx, iyy would be natural for a planar arm, but the loader rejects those
//! because they violate the triangle inequality ixx + iyy ≥ izz (see
//! `tiny_out_of_plane_inertia_is_rejected_by_the_loader`), so every rigid body here is a thin disc,
//! ixx = iyy = izz/2 (× 1.01 for margin). They do not matter for planar motion about z: ω ∥ z at all
//! times, so Iω = I_zz ω and ω × Iω = 0 for a diagonal inertia; `out_of_plane_inertia_does_not_matter`
//! checks this.
//!
//! Foreshortening (the chain as loaded) against the script's exact foreshortening variant and against the
//! model without it: see `foreshortening_enters_m_at_first_order_and_the_chain_has_it_right` and
//! `foreshortening_in_h`. The with-minus-without difference is first order in the deflection for M
//! (second order only when the links are collinear); the chain's M with foreshortening differs from the
//! exact one by O(q²) (its beams' own kinetic energy is kept to second order).

use chain::{ChainModel, ChainWorkspace, Mount, bias_forces, mass_matrix};
use nalgebra::{DMatrix, DVector};

#[path = "reference/deluca_siciliano.rs"]
mod reference;
use reference::*;

/// The arm as extended URDF; `disc` scales ixx = iyy relative to izz (0.5 is a thin disc).
fn urdf(disc: f64) -> String {
    let inertial = |m: f64, izz: f64| {
        let i = disc * izz;
        format!(
            r#"<inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="{m}"/><inertia ixx="{i}" ixy="0" ixz="0" iyy="{i}" iyz="0" izz="{izz}"/></inertial>"#
        )
    };
    let beam = |l: f64, e: f64, rho: f64, a: f64, iy: f64, iz: f64| {
        format!(
            r#"<flex:beam length="{l}" modes_w="2" modes_v="0" basis="clamped-free">
      <flex:material youngs_modulus="{e}" density="{rho}"/>
      <flex:section area="{a}" i_y="{iy}" i_z="{iz}"/>
    </flex:beam>"#
        )
    };
    let limit = r#"<limit lower="-10" upper="10" effort="100" velocity="100"/>"#;
    format!(
        r#"<?xml version="1.0"?>
<robot name="deluca_siciliano_planar" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="hub1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>{limit}
  </joint>
  <link name="hub1">{hub1}</link>
  <joint name="clamp1" type="fixed">
    <parent link="hub1"/><child link="beam1"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="beam1">
    {beam1}
  </link>
  <joint name="stator_mount" type="fixed">
    <parent link="beam1"/><child link="elbow_stator"/><origin xyz="{L1} 0 0" rpy="0 0 0"/>
  </joint>
  <link name="elbow_stator">{stator}</link>
  <joint name="elbow" type="revolute">
    <parent link="beam1"/><child link="hub2"/>
    <origin xyz="{L1} 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>{limit}
  </joint>
  <link name="hub2">{hub2}</link>
  <joint name="clamp2" type="fixed">
    <parent link="hub2"/><child link="beam2"/><origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="beam2">
    {beam2}
  </link>
  <joint name="payload_mount" type="fixed">
    <parent link="beam2"/><child link="payload"/><origin xyz="{L2} 0 0" rpy="0 0 0"/>
  </joint>
  <link name="payload">{payload}</link>
</robot>
"#,
        hub1 = inertial(M1H, J1),
        beam1 = beam(L1, E1, DENSITY1, AREA1, IY1, IZ1),
        stator = inertial(M2H, J2H),
        hub2 = inertial(M2R, J2),
        beam2 = beam(L2, E2, DENSITY2, AREA2, IY2, IZ2),
        payload = inertial(MP, JP),
    )
}

const COORDINATES: [&str; 6] = [
    "shoulder", "beam1.w1", "beam1.w2", "elbow", "beam2.w1", "beam2.w2",
];

fn description(disc: f64) -> chain::RobotDescription {
    chain::from_str(&urdf(disc)).unwrap()
}

/// The chain as loaded (foreshortening on).
fn with_foreshortening(disc: f64) -> ChainModel {
    let m = ChainModel::new(&description(disc), [0.0; 3]).unwrap();
    assert_eq!(m.coordinate_names(), COORDINATES);
    m
}

/// Foreshortening off, switched in the description before the model is built
/// ([`chain::RobotDescription::without_foreshortening`]), so that both the beams' own constants and the
/// beam-mount stations (S_s = ∫₀ˢφ'φ'ᵀ, computed by `ChainModel::new`) see it.
fn without_foreshortening(disc: f64) -> ChainModel {
    let robot = description(disc).without_foreshortening().unwrap();
    let m = ChainModel::new(&robot, [0.0; 3]).unwrap();
    assert_eq!(m.coordinate_names(), COORDINATES);
    m
}

fn reference_m(s: &State) -> DMatrix<f64> {
    DMatrix::from_fn(6, 6, |i, j| s.m[i][j])
}

fn reference_h(s: &State) -> DVector<f64> {
    DVector::from_row_slice(&s.h)
}

/// max |M_chain − M_ref| / max |M_ref| and the same for h, worst over the stored states.
fn worst_vs_reference(model: &ChainModel) -> (f64, f64) {
    let mut ws = ChainWorkspace::<f64>::new(model);
    let (mut em, mut eh) = (0.0f64, 0.0f64);
    for s in STATES {
        let m = mass_matrix(model, &mut ws, &s.q).clone();
        let h = bias_forces(model, &mut ws, &s.q, &s.qd).clone();
        let (mr, hr) = (reference_m(s), reference_h(s));
        em = em.max((&m - &mr).amax() / mr.amax());
        eh = eh.max((&h - &hr).amax() / hr.amax());
    }
    (em, eh)
}

#[test]
fn the_chain_without_foreshortening_equals_de_luca_siciliano() {
    eprintln!("reference: {VERSIONS}");
    // The mode data of the two independent bases agree (flexlink's vs the script's mpmath shapes).
    let model = without_foreshortening(0.505);
    for (name, tip, slope) in [("beam1", TIP1, SLOPE1), ("beam2", TIP2, SLOPE2)] {
        let b = model.bodies().iter().find(|b| b.name == name).unwrap();
        let basis = b.flexible.as_ref().unwrap().basis(flexlink::Plane::W);
        for j in 0..2 {
            assert!((basis.tip_value(j) - tip[j]).abs() < 1e-13);
            assert!((basis.tip_slope(j) - slope[j]).abs() < 1e-12 * slope[j].abs());
        }
    }
    let (em, eh) = worst_vs_reference(&model);
    eprintln!("without foreshortening: max relative difference M {em:.2e}, h {eh:.2e}");
    // Element by element as well (relative to each reference entry, with a floor of 1e-9 of the largest).
    let mut ws = ChainWorkspace::<f64>::new(&model);
    let mut worst_entry = 0.0f64;
    for s in STATES {
        let m = mass_matrix(&model, &mut ws, &s.q).clone();
        let h = bias_forces(&model, &mut ws, &s.q, &s.qd).clone();
        let (mr, hr) = (reference_m(s), reference_h(s));
        for (a, b) in m.iter().zip(mr.iter()) {
            worst_entry = worst_entry.max((a - b).abs() / b.abs().max(1e-9 * mr.amax()));
        }
        for (a, b) in h.iter().zip(hr.iter()) {
            worst_entry = worst_entry.max((a - b).abs() / b.abs().max(1e-9 * hr.amax()));
        }
    }
    eprintln!("without foreshortening: worst entry-wise relative difference {worst_entry:.2e}");
    assert!(em < 1e-9 && eh < 1e-9, "M {em:e}, h {eh:e}");
    assert!(worst_entry < 1e-9, "{worst_entry:e}");
}

#[test]
fn out_of_plane_inertia_does_not_matter() {
    let (a, b) = (without_foreshortening(0.505), without_foreshortening(3.0));
    let (mut wa, mut wb) = (ChainWorkspace::new(&a), ChainWorkspace::new(&b));
    for s in STATES {
        let ma = mass_matrix(&a, &mut wa, &s.q).clone();
        let mb = mass_matrix(&b, &mut wb, &s.q).clone();
        assert!((&ma - &mb).amax() <= 1e-14 * ma.amax());
        let ha = bias_forces(&a, &mut wa, &s.q, &s.qd).clone();
        let hb = bias_forces(&b, &mut wb, &s.q, &s.qd).clone();
        assert!((&ha - &hb).amax() <= 1e-14 * ha.amax());
    }
}

#[test]
fn tiny_out_of_plane_inertia_is_a_load_warning_and_a_strict_error() {
    // The rigid hubs' moments break the triangle inequality: kept with a warning (positive semidefinite,
    // docs/urdf-extension.md, "Loading existing URDF files"), an error when loading strictly.
    let robot = chain::from_str(&urdf(1e-6)).unwrap();
    assert!(
        robot
            .warnings()
            .iter()
            .any(|w| w.to_string().contains("triangle")),
        "{:?}",
        robot.warnings()
    );
    let err =
        chain::from_str_with(&urdf(1e-6), &chain::LoadOptions::default().strict(true)).unwrap_err();
    assert!(err.to_string().contains("triangle"), "{err}");
}

fn m_of(m: &[[f64; 6]; 6]) -> DMatrix<f64> {
    DMatrix::from_fn(6, 6, |i, j| m[i][j])
}

#[test]
fn the_mount_station_data_equal_the_scripts() {
    // S_s = ∫₀^L1 φ'φ'ᵀ at joint 2's mount (chain, foreshortening on) against the script's mpmath value.
    let model = with_foreshortening(0.505);
    let hub2 = model.bodies().iter().find(|b| b.name == "hub2").unwrap();
    let Mount::Beam(st) = &hub2.mount else {
        panic!("joint 2 is mounted on beam 1")
    };
    for (i, row) in S1.iter().enumerate() {
        for (j, s) in row.iter().enumerate() {
            assert!((st.slope_integral_w[(i, j)] - s).abs() < 1e-13 * S1[0][0]);
        }
    }
}

/// The largest `f` over the foreshortening cases of one kind at one ε.
fn worst<F: FnMut(&ForeshorteningCase) -> f64>(collinear: bool, eps: f64, f: F) -> f64 {
    FORESHORTENING
        .iter()
        .filter(|c| c.collinear == collinear && c.eps == eps)
        .map(f)
        .fold(0.0, f64::max)
}

#[test]
fn foreshortening_enters_m_at_first_order_and_the_chain_has_it_right() {
    // With foreshortening (the chain as loaded) minus without, the deflection state (modal amplitudes and
    // modal rates) scaled by ε ∈ {1, ½, ¼}. The reference's `FORESHORTENING` cases hold the script's exact
    // model with foreshortening (every beam point, the elbow and the payload displaced axially by
    // u(x) = −½qᵀS(x)q) beside the model without.
    //
    // The difference is NOT second order in M for this arm: the elbow's axial velocity u̇(L1) = −q₁ᵀS₁q̇₁
    // is first order in q, and link 2, when not in line with link 1 (sin θ2 ≠ 0), has O(1) velocity along
    // link 1's axis, so ΔM_{q1j,θ2} = C2 sin θ2 (S₁q₁)_j + O(q²) (and similar entries, e.g.
    // ΔM_{θ1,q2j} ≈ −L1 sin θ2 (K_m2 q₂)_j). Halving ε halves ΔM (ratio ≈ 2), in the exact model as in the
    // chain; only when the links are collinear (θ2 = 0 or π) is ΔM second order (ratio ≈ 4).
    let (on, off) = (with_foreshortening(0.505), without_foreshortening(0.505));
    let (mut w_on, mut w_off) = (ChainWorkspace::new(&on), ChainWorkspace::new(&off));
    let mut chain_dm = |c: &ForeshorteningCase| {
        mass_matrix(&on, &mut w_on, &c.q).clone() - mass_matrix(&off, &mut w_off, &c.q)
    };
    let exact_dm = |c: &ForeshorteningCase| m_of(&c.m_fs) - m_of(&c.m);
    let mut table = Vec::new();
    for collinear in [false, true] {
        let mut row = Vec::new();
        for eps in [1.0, 0.5, 0.25] {
            let chain = worst(collinear, eps, |c| chain_dm(c).amax());
            let exact = worst(collinear, eps, |c| exact_dm(c).amax());
            // The chain's ΔM against the exact ΔM: the chain keeps the beams' own kinetic energy to second
            // order in the deflection (docs/model.md §2), so its M differs from the exact foreshortening
            // model's by O(q²).
            let err = worst(collinear, eps, |c| {
                (mass_matrix(&on, &mut ChainWorkspace::new(&on), &c.q).clone() - m_of(&c.m_fs))
                    .amax()
            });
            row.push((chain, exact, err));
        }
        table.push(row);
    }
    for (collinear, row) in [false, true].iter().zip(&table) {
        let kind = if *collinear { "collinear" } else { "random" };
        for (k, (chain, exact, err)) in row.iter().enumerate() {
            eprintln!(
                "{kind} eps = {}: |dM| chain {chain:.4e}, exact {exact:.4e}; |M_chain - M_exact| with foreshortening {err:.3e}",
                [1.0, 0.5, 0.25][k]
            );
        }
        let r = |k: usize, f: fn(&(f64, f64, f64)) -> f64| f(&row[k]) / f(&row[k + 1]);
        eprintln!(
            "{kind} ratios eps -> eps/2: chain dM {:.3} {:.3}, exact dM {:.3} {:.3}, chain-vs-exact {:.3} {:.3}",
            r(0, |t| t.0),
            r(1, |t| t.0),
            r(0, |t| t.1),
            r(1, |t| t.1),
            r(0, |t| t.2),
            r(1, |t| t.2)
        );
        for k in 0..2 {
            let (chain, exact, err) = (r(k, |t| t.0), r(k, |t| t.1), r(k, |t| t.2));
            if *collinear {
                assert!(chain > 3.0 && chain < 5.0, "collinear chain ratio {chain}");
                assert!(exact > 3.0 && exact < 5.0, "collinear exact ratio {exact}");
            } else {
                assert!(chain > 1.8 && chain < 2.2, "random chain ratio {chain}");
                assert!(exact > 1.8 && exact < 2.2, "random exact ratio {exact}");
            }
            assert!(err > 3.0, "chain vs exact (foreshortening) ratio {err}");
        }
    }
    // The leading term, entry by entry: ΔM_{q1j,θ2} = C2 sin θ2 (S₁q₁)_j + O(q²). The residual must be
    // second order (÷ 4 per halving), i.e. this is the whole first-order part of those entries. (The
    // relative residual is a few % at ε = 1: e.g. ψ_j Δ(Σm|ρ|²) = −φ'_1j(L1) q₂ᵀK_c2 q₂ is O(q²) with an
    // O(1) coefficient.)
    let mut residual = Vec::new();
    for eps in [1.0, 0.5, 0.25] {
        let (mut abs, mut size) = (0.0f64, 0.0f64);
        for c in FORESHORTENING
            .iter()
            .filter(|c| !c.collinear && c.eps == eps)
        {
            let d = chain_dm(c);
            for j in 0..2 {
                let s_q = S1[j][0] * c.q[1] + S1[j][1] * c.q[2];
                let predicted = C2 * c.q[3].sin() * s_q;
                abs = abs.max((d[(1 + j, 3)] - predicted).abs());
                size = size.max(predicted.abs());
            }
        }
        eprintln!(
            "eps = {eps}: dM_(q1j, theta2) - C2 sin(theta2) (S1 q1)_j: worst {abs:.3e} (largest term {size:.3e})"
        );
        residual.push(abs);
    }
    for k in 0..2 {
        let r = residual[k] / residual[k + 1];
        assert!(r > 3.0 && r < 5.0, "leading-term residual ratio {r}");
    }
}

#[test]
fn foreshortening_in_h() {
    // Δh = h(with) − h(without), deflection state scaled by ε. Asymptotically Δh is FIRST order (the
    // centrifugal stiffening θ̇²K_c q of the modal rows, the axial tension of link 2 on beam 1), but at
    // these amplitudes (q ~ 1e-3 m, q̇ ~ 1 m/s) the O(q̇²) terms (the elbow's axial acceleration
    // −q̇₁ᵀS₁q̇₁ carrying link 2, the Coriolis terms of u̇) dominate by ~q̇²/(θ̇²q) ~ 1e3, so the ratio is
    // ≈ 4 over ε ∈ [¼, 1]; the first-order part is ~1.7e-2 of |Δh| at ε = 1 (measured below), so the ratio
    // falls to 2 only for ε ≲ 1e-2. The chain's Δh must match the exact one.
    let (on, off) = (with_foreshortening(0.505), without_foreshortening(0.505));
    let (mut w_on, mut w_off) = (ChainWorkspace::new(&on), ChainWorkspace::new(&off));
    let mut rows = Vec::new();
    for eps in [1.0, 0.5, 0.25] {
        let (mut chain, mut exact, mut err) = (0.0f64, 0.0f64, 0.0f64);
        for c in FORESHORTENING
            .iter()
            .filter(|c| !c.collinear && c.eps == eps)
        {
            let h_on = bias_forces(&on, &mut w_on, &c.q, &c.qd).clone();
            let h_off = bias_forces(&off, &mut w_off, &c.q, &c.qd).clone();
            let (hfs, h) = (
                DVector::from_row_slice(&c.h_fs),
                DVector::from_row_slice(&c.h),
            );
            chain = chain.max((&h_on - &h_off).amax());
            exact = exact.max((&hfs - &h).amax());
            err = err.max((&h_on - &hfs).amax());
        }
        eprintln!(
            "eps = {eps}: |dh| chain {chain:.4e}, exact {exact:.4e}; |h_chain - h_exact| with foreshortening {err:.3e}"
        );
        rows.push((chain, exact, err));
    }
    for k in 0..2 {
        let (a, b) = (rows[k], rows[k + 1]);
        eprintln!(
            "ratios: chain dh {:.3}, exact dh {:.3}, chain-vs-exact {:.3}",
            a.0 / b.0,
            a.1 / b.1,
            a.2 / b.2
        );
        assert!(a.0 / b.0 > 3.0 && a.0 / b.0 < 5.0);
        assert!(a.1 / b.1 > 3.0 && a.1 / b.1 < 5.0);
        assert!(
            a.2 < 0.1 * a.1,
            "the chain's foreshortening terms are the exact ones to leading order"
        );
    }
    // Far below the crossover (ε = 1e-4 … 2.5e-5; the chain only, which carries the exact leading terms
    // as shown above) Δh is first order: ratio ≈ 2 per halving.
    let small: Vec<f64> = [1e-4, 5e-5, 2.5e-5]
        .iter()
        .map(|&eps| {
            let mut worst = 0.0f64;
            for s in STATES {
                let (mut q, mut qd) = (s.q, s.qd);
                for i in [1, 2, 4, 5] {
                    q[i] *= eps;
                    qd[i] *= eps;
                }
                let d = bias_forces(&on, &mut w_on, &q, &qd).clone()
                    - bias_forces(&off, &mut w_off, &q, &qd);
                worst = worst.max(d.amax());
            }
            eprintln!("eps = {eps:e}: |dh| chain {worst:.4e}");
            worst
        })
        .collect();
    for k in 0..2 {
        let r = small[k] / small[k + 1];
        eprintln!("small-eps ratio {r:.3}");
        assert!(r > 1.8 && r < 2.2, "small-eps ratio {r}");
    }
}
