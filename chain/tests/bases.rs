//! The `basis` and `corrections` attributes of `<flex:beam>` through robot files (docs/urdf-extension.md,
//! docs/model.md §3.8): the tip body the loader resolves, static tip loads with correction shapes against
//! the cantilever's closed forms, the first frequency of a beam with a tip body against its frequency
//! equation, a one-link chain against flexlink's hub-link model with the same basis, convergence orders on
//! the two-link arm, symmetric positive-definite mass matrices, energy conservation, and the tip histories of
//! two bases: one answer undamped, each basis its own with modal damping.

use chain::{
    ChainModel, ChainWorkspace, CorrectionSet, EquilibriumOptions, LoadError, ModeGroup,
    ModeOptions, RobotDescription, bias_forces, from_str, inverse_dynamics, kinetic_energy,
    mass_matrix, modal_analysis, potential_energy, static_equilibrium,
};
use flexlink::{BasisKind, FlexibleLink, HubInput, HubLink, HubParams, HubWorkspace, Plane};

/// A beam clamped to a hub on a held revolute joint about z, with a rigid body of mass `m` on a fixed joint
/// at the tip, its centre of mass `d` beyond the tip along the beam axis, principal inertias `jxx`, `jyy`,
/// `jzz` about its centre of mass. E = 1e9, A = 1e-4, I_z = 2e-9, I_y = 5e-9 (EI_z = 2, EI_y = 5 N·m²),
/// L = 1.
#[allow(clippy::too_many_arguments)]
fn tip_loaded(
    density: f64,
    m: f64,
    d: f64,
    [jxx, jyy, jzz]: [f64; 3],
    modes: usize,
    basis: &str,
    corrections: &str,
) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="tip_loaded" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <link name="hub"/>
  <joint name="hub_joint" type="continuous">
    <parent link="base"/><child link="hub"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="clamp" type="fixed"><parent link="hub"/><child link="beam"/></joint>
  <link name="beam">
    <flex:beam length="1" modes="{modes}" basis="{basis}" corrections="{corrections}">
      <flex:material youngs_modulus="1e9" density="{density}"/>
      <flex:section area="1e-4" i_y="5e-9" i_z="2e-9"/>
    </flex:beam>
  </link>
  <joint name="tip" type="fixed">
    <parent link="beam"/><child link="payload"/><origin xyz="1 0 0"/>
  </joint>
  <link name="payload">
    <inertial>
      <origin xyz="{d} 0 0"/><mass value="{m}"/>
      <inertia ixx="{jxx}" ixy="0" ixz="0" iyy="{jyy}" iyz="0" izz="{jzz}"/>
    </inertial>
  </link>
</robot>"#
    )
}

fn load(text: &str) -> RobotDescription {
    from_str(text).unwrap()
}

#[test]
fn static_tip_force_and_moment_are_exact_with_tip_corrections() {
    // Reference: the Euler-Bernoulli cantilever under a tip force P and a tip moment M,
    // w(L) = PL³/3EI + ML²/2EI, w'(L) = PL²/2EI + ML/EI (Timoshenko & Gere, Mechanics of Materials, table
    // of cantilever deflections). The load is the weight of a body on the tip: P = −mg, and with its centre
    // of mass d beyond the tip also M = −mgd. The beam's own weight is 3ρAL/8m < 1e-13 of the tip load
    // (density 1e-16), and the deflection is ~1e-6 L so that the geometric nonlinearity of the exact static
    // balance is ~1e-12 relative: with the tip correction shapes both closed forms hold to 1e-10 for
    // 1, 2 and 4 normal modes, in each plane.
    let (g, l) = (9.81, 1.0f64);
    let opts = EquilibriumOptions {
        rtol: 1e-15,
        atol: 0.0,
        max_iterations: 30,
    };
    for modes in [1, 2, 4] {
        for d in [0.0, 0.3] {
            for (plane, ei, gravity, m) in [
                (Plane::W, 2.0, [0.0, -g, 0.0], 6e-7),
                (Plane::V, 5.0, [0.0, 0.0, -g], 1.5e-6),
            ] {
                let r = load(&tip_loaded(
                    1e-16,
                    m,
                    d,
                    [1e-9; 3],
                    modes,
                    "clamped-free",
                    "tip",
                ));
                let model = ChainModel::new(&r, gravity).unwrap();
                let eq = static_equilibrium(&model, &vec![0.0; model.nq()], &opts).unwrap();
                let f = r.link("beam").unwrap().flexible().unwrap();
                let qp = &eq.q[1..];
                let k = match plane {
                    Plane::W => 0,
                    Plane::V => 1,
                };
                let w = flexlink::tip_deflection(f, qp)[k];
                let slope = flexlink::tip_slope(f, qp)[k];
                // The w plane: a force along −y and a moment −mgd about z bend w towards −y. The v plane: a
                // force along −z and the moment +mgd about y (a downward load beyond the tip turns the
                // section nose down, v' < 0): both give negative v and v'.
                let (p, mo) = (-m * g, -m * g * d);
                let w_ref = p * l.powi(3) / (3.0 * ei) + mo * l * l / (2.0 * ei);
                let s_ref = p * l * l / (2.0 * ei) + mo * l / ei;
                assert!(
                    ((w - w_ref) / w_ref).abs() < 1e-10,
                    "{plane:?}, {modes} modes, d = {d}: w(L) = {w:e}, closed form {w_ref:e}"
                );
                assert!(
                    ((slope - s_ref) / s_ref).abs() < 1e-10,
                    "{plane:?}, {modes} modes, d = {d}: w'(L) = {slope:e}, closed form {s_ref:e}"
                );
            }
        }
    }
}

#[test]
fn without_corrections_the_static_tip_deflection_is_short() {
    // Reference: the same cantilever closed form PL³/3EI; the clamped-free modes alone capture
    // 1 − 3.0e-2 (1 mode) of it (Rayleigh-Ritz bound, docs/model.md §3.8), so the test above can fail.
    let r = load(&tip_loaded(
        1e-9,
        6e-7,
        0.0,
        [1e-9; 3],
        1,
        "clamped-free",
        "none",
    ));
    let model = ChainModel::new(&r, [0.0, -9.81, 0.0]).unwrap();
    let eq = static_equilibrium(&model, &vec![0.0; model.nq()], &Default::default()).unwrap();
    let f = r.link("beam").unwrap().flexible().unwrap();
    let w = flexlink::tip_deflection(f, &eq.q[1..])[0];
    let w_ref = -6e-7 * 9.81 / (3.0 * 2.0);
    let captured = w / w_ref;
    assert!(captured < 0.98 && captured > 0.9, "captured {captured}");
    let c = f.tip_compliance(Plane::W);
    assert!((c.force_captured - captured).abs() < 1e-6);
}

/// The frequency equation of the clamped beam with a tip body whose centre of mass is at the tip (mass
/// ratio r = m/ρAL, inertia ratio j = J/ρAL³), divided by cosh λ: the tip-mass and rotary-inertia terms
/// (Laura, Pombo & Susemihl 1974, J. Sound Vib. 37: 161-168; docs/model.md §3.8 with c = 0).
fn frequency_equation(lam: f64, r: f64, j: f64) -> f64 {
    let (s, c) = lam.sin_cos();
    let (sh, ch) = (lam.sinh(), lam.cosh());
    (1.0 + c * ch + r * lam * (c * sh - s * ch) - j * lam.powi(3) * (s * ch + c * sh)
        + r * j * lam.powi(4) * (1.0 - c * ch))
        / ch
}

fn first_root(r: f64, j: f64) -> f64 {
    let mut a = 1e-3;
    let mut b = a;
    while frequency_equation(b, r, j) > 0.0 {
        a = b;
        b += 1e-3;
    }
    for _ in 0..200 {
        let m = 0.5 * (a + b);
        if frequency_equation(m, r, j) > 0.0 {
            a = m;
        } else {
            b = m;
        }
    }
    0.5 * (a + b)
}

#[test]
fn clamped_tip_mass_with_one_mode_has_the_exact_first_frequency() {
    // Reference: the first root λ₁ of the frequency equation above, ω₁ = λ₁²√(EI/ρAL⁴), for the tip body
    // m = 0.5 kg, J_zz = 0.02, J_yy = 0.05 kg·m² about the tip (centre of mass at the tip); ρAL = 0.27 kg.
    // The one loaded mode is the exact eigenfunction, so the chain's one-shape frequency equals it.
    let (m, jzz, jyy) = (0.5, 0.02, 0.05);
    let r = load(&tip_loaded(
        2700.0,
        m,
        0.0,
        [0.04, jyy, jzz],
        1,
        "clamped-tip-mass",
        "none",
    ));
    let beam = r.link("beam").unwrap();
    let tb = beam.beam().unwrap().tip_body.unwrap();
    assert_eq!((tb.mass, tb.first_moment), (m, 0.0));
    assert!((tb.inertia_w - jzz).abs() < 1e-15 && (tb.inertia_v - jyy).abs() < 1e-15);
    let model = ChainModel::new(&r, [0.0; 3]).unwrap();
    let a = modal_analysis(&model, &ModeOptions::default()).unwrap();
    let rho_a = 2700.0 * 1e-4;
    for (plane, ei, jt) in [(Plane::W, 2.0, jzz), (Plane::V, 5.0, jyy)] {
        let lam = first_root(m / rho_a, jt / rho_a);
        let omega = lam * lam * (ei / rho_a).sqrt();
        let got = a
            .modes
            .iter()
            .find(|md| matches!(md.dominant().0, ModeGroup::Link { plane: p, .. } if *p == plane))
            .unwrap()
            .frequency_hz
            * std::f64::consts::TAU;
        assert!(
            ((got - omega) / omega).abs() < 1e-8,
            "{plane:?}: ω₁ = {got}, frequency equation {omega}"
        );
        // The clamped-free single mode is a Rayleigh quotient above it.
        let cf = load(&tip_loaded(
            2700.0,
            m,
            0.0,
            [0.04, jyy, jzz],
            1,
            "clamped-free",
            "none",
        ));
        let b = modal_analysis(
            &ChainModel::new(&cf, [0.0; 3]).unwrap(),
            &Default::default(),
        )
        .unwrap();
        let upper = b
            .modes
            .iter()
            .find(|md| matches!(md.dominant().0, ModeGroup::Link { plane: p, .. } if *p == plane))
            .unwrap()
            .frequency_hz
            * std::f64::consts::TAU;
        assert!(
            upper > omega * (1.0 + 1e-3),
            "{plane:?}: {upper} vs {omega}"
        );
    }
}

/// A two-link arm (each link a beam on a revolute joint) whose first beam carries, at its tip, a rigid
/// housing on a fixed joint and the elbow (a moving joint) with the second link; `tip_xyz` places the
/// housing relative to the tip, `basis` and `corrections` apply to link 1.
fn arm(basis: &str, corrections: &str, modes: usize) -> String {
    format!(
        r#"<?xml version="1.0"?>
<robot name="arm" xmlns:flex="urn:flexrobot:urdf:1">
  <link name="base"/>
  <joint name="shoulder" type="continuous">
    <parent link="base"/><child link="link1"/><axis xyz="0 0 1"/>
  </joint>
  <link name="link1">
    <flex:beam length="1" modes="{modes}" basis="{basis}" corrections="{corrections}">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.008" along_z="0.0134"/>
    </flex:beam>
  </link>
  <joint name="mid_mount" type="fixed">
    <parent link="link1"/><child link="sensor"/><origin xyz="0.4 0 0"/>
  </joint>
  <link name="sensor">
    <inertial><mass value="0.05"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>
  </link>
  <joint name="elbow_mount" type="fixed">
    <parent link="link1"/><child link="housing"/><origin xyz="1 0 0"/>
  </joint>
  <link name="housing">
    <inertial>
      <origin xyz="0.02 0 0"/><mass value="0.5"/>
      <inertia ixx="3e-4" ixy="0" ixz="0" iyy="3.5e-4" iyz="0" izz="4e-4"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="housing"/><child link="link2"/><origin xyz="0.05 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="4"/>
  </joint>
  <link name="link2">
    <flex:beam length="0.8" modes="2">
      <flex:material youngs_modulus="70e9" density="2700"/>
      <flex:rectangle along_y="0.007" along_z="0.01"/>
    </flex:beam>
  </link>
  <joint name="payload_mount" type="fixed">
    <parent link="link2"/><child link="payload"/><origin xyz="0.8 0 0"/>
  </joint>
  <link name="payload">
    <inertial><mass value="0.2"/><inertia ixx="5e-5" ixy="0" ixz="0" iyy="5e-5" iyz="0" izz="5e-5"/></inertial>
  </link>
</robot>"#
    )
}

#[test]
fn the_tip_body_of_a_moving_joint_is_the_outboard_arm_at_the_reference_pose() {
    // Reference: the mass properties about link 1's tip point, summed by hand. Housing: 0.5 kg at x = 0.02,
    // J_zz = 4e-4 + 0.5·0.02², J_yy = 3.5e-4 + 0.5·0.02². Link 2 as a rigid slender bar from x = 0.05 to 0.85:
    // ρAL = 2700·0.007·0.01·0.8 = 0.1512 kg, centre 0.45, J = ρAL(0.05² + 0.05·0.8 + 0.8²/3) about the tip.
    // Payload: 0.2 kg at x = 0.85, J = 5e-5 + 0.2·0.85². The sensor at x = 0.4 is inside the beam: not in it.
    let r = load(&arm("clamped-tip-mass", "joints", 2));
    let b = r.link("link1").unwrap().beam().unwrap();
    let tb = b.tip_body.unwrap();
    let bar = 2700.0 * 0.007 * 0.01 * 0.8;
    let bar_j = bar * (0.05f64.powi(2) + 0.05 * 0.8 + 0.8f64.powi(2) / 3.0);
    let m = 0.5 + bar + 0.2;
    let s = 0.5 * 0.02 + bar * 0.45 + 0.2 * 0.85;
    let jzz = 4e-4 + 0.5 * 0.02f64.powi(2) + bar_j + 5e-5 + 0.2 * 0.85f64.powi(2);
    let jyy = 3.5e-4 + 0.5 * 0.02f64.powi(2) + bar_j + 5e-5 + 0.2 * 0.85f64.powi(2);
    for (got, want) in [
        (tb.mass, m),
        (tb.first_moment, s),
        (tb.inertia_w, jzz),
        (tb.inertia_v, jyy),
    ] {
        assert!(
            (got - want).abs() < 1e-14 * want.max(1.0),
            "{got} vs {want}"
        );
    }
    // `joints`: the tip pair plus a pair at the sensor's station 0.4 (the elbow mount is the tip).
    assert_eq!(b.corrections, CorrectionSet::Joints);
    assert_eq!(b.correction_stations, vec![0.4]);
    assert_eq!(b.shapes(Plane::W), 2 + 4);
    let names = &r.graph().coordinates();
    assert!(
        names.iter().any(|c| c.name == "link1.w6") && !names.iter().any(|c| c.name == "link1.w7")
    );
    let f = r.link("link1").unwrap().flexible().unwrap();
    assert_eq!(f.params().basis, BasisKind::ClampedTipMass);
    assert_eq!(f.params().tip_body, Some(tb));
    // A clamped-free basis carries no tip body.
    let cf = load(&arm("clamped-free", "tip", 2));
    assert_eq!(cf.link("link1").unwrap().beam().unwrap().tip_body, None);
}

#[test]
fn clamped_tip_mass_without_a_tip_body_has_the_clamped_free_shapes() {
    // Reference: with r = c = j = 0 the frequency equation is 1 + cos λ cosh λ = 0 (docs/model.md §3.1):
    // a loaded basis on a tip that carries nothing is the clamped-free basis, and the loader builds it as
    // such (the same link as basis="clamped-free").
    let text = arm("clamped-tip-mass", "none", 3)
        .replace(r#"<origin xyz="0.8 0 0"/>"#, r#"<origin xyz="0.7 0 0"/>"#)
        .replace(
            r#"<flex:beam length="0.8" modes="2">"#,
            r#"<flex:beam length="0.8" modes="2" basis="clamped-tip-mass">"#,
        );
    let r = load(&text);
    let l2 = r.link("link2").unwrap();
    assert_eq!(l2.beam().unwrap().basis, BasisKind::ClampedFree);
    assert_eq!(l2.beam().unwrap().tip_body, None);
    let f = l2.flexible().unwrap();
    let cf = load(&text.replace(
        r#"modes="2" basis="clamped-tip-mass">"#,
        r#"modes="2" basis="clamped-free">"#,
    ));
    let g = cf.link("link2").unwrap().flexible().unwrap();
    assert_eq!(f.params(), g.params());
    assert_eq!(f.constants().w.stiffness, g.constants().w.stiffness);
    // Link 1 carries the outboard arm: its basis stays loaded.
    assert_eq!(
        r.link("link1").unwrap().flexible().unwrap().params().basis,
        BasisKind::ClampedTipMass
    );
}

#[test]
fn a_one_link_chain_with_a_tip_body_equals_the_hub_link_model() {
    // Reference: flexlink's HubLink (docs/model.md §4) with the same beam, the payload as its tip payload
    // and the same basis (the tip body of the loaded basis is the payload): inverse dynamics and the mass
    // matrix agree to 1e-12 at random hub angles, random rates and accelerations of every coordinate, with
    // the beam undeformed (the chain's route: recursive Newton-Euler with the beam's momentum). Deformed,
    // the two differ for any basis with a payload: flexlink expands the payload's rotation to second order
    // in the deflection (docs/model.md §6.4), the chain's child body moves exactly.
    for (basis, corr) in [
        ("clamped-free", "none"),
        ("clamped-tip-mass", "none"),
        ("clamped-free", "tip"),
        ("clamped-tip-mass", "tip"),
    ] {
        let d = hub_link_difference(basis, corr);
        assert!(d < 1e-12, "{basis}/{corr}: worst relative difference {d:e}");
    }
}

fn hub_link_difference(basis: &str, corr: &str) -> f64 {
    let (m, j) = (0.4, 3e-3);
    let text = tip_loaded(2700.0, m, 0.0, [j; 3], 2, basis, corr)
        .replace(r#"<link name="hub"/>"#, r#"<link name="hub"><inertial><mass value="1"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.05"/></inertial></link>"#);
    let r = load(&text);
    let model = ChainModel::new(&r, [0.0, 0.0, -9.81]).unwrap();
    let beam = r.link("beam").unwrap().beam().cloned().unwrap();
    let params = beam.link_params().with_payload(m, j);
    let link = FlexibleLink::new(params).unwrap();
    let chain_link = r.link("beam").unwrap().flexible().unwrap();
    for k in 0..link.shapes(Plane::W) {
        assert_eq!(
            link.basis(Plane::W).lambda(k),
            chain_link.basis(Plane::W).lambda(k)
        );
    }
    let hub = HubLink::new(
        link,
        HubParams {
            inertia: 0.05,
            ..HubParams::default()
        },
    )
    .unwrap();
    let n = model.nq();
    let mut cw = ChainWorkspace::<f64>::new(&model);
    let mut hw = HubWorkspace::<f64>::new(&hub);
    let mut seed = 0x2545f4914f6cdd1du64;
    let mut next = |scale: f64| {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        ((seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0) * scale
    };
    let mut worst: f64 = 0.0;
    for _ in 0..10 {
        let q: Vec<f64> = (0..n)
            .map(|i| next(if i == 0 { 3.0 } else { 0.0 }))
            .collect();
        let qd: Vec<f64> = (0..n)
            .map(|i| next(if i == 0 { 2.0 } else { 0.2 }))
            .collect();
        let qdd: Vec<f64> = (0..n).map(|_| next(3.0)).collect();
        let tc = inverse_dynamics(&model, &mut cw, &q, &qd, &qdd).clone();
        let th =
            flexlink::inverse_dynamics(&hub, &mut hw, &q, &qd, &qdd, &HubInput::zero()).clone();
        worst = worst.max((&tc - &th).amax() / th.amax().max(1.0));
        let mc = mass_matrix(&model, &mut cw, &q).clone();
        let mh = flexlink::mass_matrix(&hub, &mut hw, &q).clone();
        worst = worst.max((&mc - &mh).amax() / mh.amax());
    }
    worst
}

/// The two lowest in-plane natural frequencies (Hz) of robots/two_link_arm.urdf at rest, joints held, with
/// `modes` normal modes per plane and the given basis on both links.
fn two_link_frequencies(modes: usize, basis: &str, corrections: &str) -> Vec<f64> {
    let path = format!("{}/../robots/two_link_arm.urdf", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(path).unwrap().replace(
        r#"modes="2" basis="clamped-tip-mass" corrections="none""#,
        &format!(r#"modes="{modes}" basis="{basis}" corrections="{corrections}""#),
    );
    let r = load(&text);
    let model = ChainModel::new(&r, [0.0; 3]).unwrap();
    let a = modal_analysis(&model, &ModeOptions::default()).unwrap();
    a.modes
        .iter()
        .filter(|md| {
            !md.rigid_body
                && matches!(
                    md.dominant().0,
                    ModeGroup::Link {
                        plane: Plane::W,
                        ..
                    }
                )
        })
        .map(|md| md.frequency_hz)
        .take(2)
        .collect()
}

#[test]
fn convergence_orders_on_the_two_link_arm() {
    // Reference: the converged in-plane frequencies of the arm at rest (both joints held) from 24 clamped-free
    // modes with joint corrections; the Rayleigh-Ritz frequencies of every basis lie above them. The error
    // of the two lowest frequencies per doubling of the normal modes (2 → 4 → 8), measured: clamped-free
    // 9.5e-2, 5.0e-2, 2.5e-2 (ratio 1.9: first order, the tip loads' slow series); clamped-free + tip
    // corrections 3.4e-6, 2.0e-7, 8.3e-9 (ratios 17, 24); clamped-tip-mass 1.4e-4, 7.1e-7, 1.7e-8 (ratios
    // 200, 41). docs/model.md §3.8 has the same study on the manoeuvre's histories.
    let reference = two_link_frequencies(24, "clamped-free", "joints");
    let err = |modes, basis, corr| -> f64 {
        two_link_frequencies(modes, basis, corr)
            .iter()
            .zip(&reference)
            .map(|(f, r)| {
                assert!(
                    *f >= r * (1.0 - 1e-12),
                    "{basis}/{corr} {modes}: {f} below {r}"
                );
                (f - r) / r
            })
            .fold(0.0, f64::max)
    };
    for (basis, corr, lowest, highest) in [
        ("clamped-free", "none", 1.7, 2.3),
        ("clamped-free", "tip", 12.0, f64::INFINITY),
        ("clamped-tip-mass", "none", 30.0, f64::INFINITY),
    ] {
        let e: Vec<f64> = [2, 4, 8].iter().map(|&m| err(m, basis, corr)).collect();
        for k in 0..2 {
            let ratio = e[k] / e[k + 1];
            assert!(
                (lowest..=highest).contains(&ratio),
                "{basis}/{corr}: errors {e:?}, ratio {ratio} outside [{lowest}, {highest}]"
            );
        }
        if basis != "clamped-free" || corr != "none" {
            assert!(e[0] < 1e-3, "{basis}/{corr}: {e:?}");
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite_and_energy_is_conserved() {
    // Reference: M(q) is the Gram matrix of the model's velocity fields (docs/model.md §6.8): symmetric and
    // positive definite; without damping, friction, drive torques or gravity the energy T + ½ηᵀKη is a constant
    // of the motion (docs/model.md §8.8), here to 1e-8 relative over 0.3 s of the two-link arm swinging
    // freely from joint rates 2 and −3 rad/s and bent links (the first shapes at 10 and −5 mm; tips a few mm off), for the loaded bases.
    for (basis, corr) in [("clamped-tip-mass", "joints"), ("clamped-free", "tip")] {
        let path = format!("{}/../robots/two_link_arm.urdf", env!("CARGO_MANIFEST_DIR"));
        let text = std::fs::read_to_string(path).unwrap().replace(
            r#"modes="2" basis="clamped-tip-mass" corrections="none""#,
            &format!(r#"modes="2" basis="{basis}" corrections="{corr}""#),
        );
        let r = load(&text);
        let model = ChainModel::new(&r, [0.0; 3]).unwrap();
        let n = model.nq();
        let mut ws = ChainWorkspace::<f64>::new(&model);
        let mut sim = chain::Simulation::new(&model);
        for j in ["shoulder", "elbow"] {
            sim.drive(j, chain::Drive::Torque(chain::Signal::Constant(0.0)))
                .unwrap();
        }
        let mut q0 = vec![0.0; n];
        let mut qd0 = vec![0.0; n];
        qd0[0] = 2.0;
        let at = |name: &str| {
            model
                .coordinate_names()
                .iter()
                .position(|c| c == name)
                .unwrap()
        };
        q0[at("link1.w1")] = 0.01;
        q0[at("link2.w1")] = -0.005;
        qd0[at("elbow")] = -3.0;
        let e0 =
            kinetic_energy(&model, &mut ws, &q0, &qd0) + potential_energy(&model, &mut ws, &q0);
        let mut options = chain::SimulationOptions::new(0.3)
            .method(chain::Method::dop853(1e-11, 1e-13))
            .output(chain::OutputTimes::Even(0.05));
        options.q0 = Some(q0.clone());
        options.qd0 = Some(qd0);
        let run = sim.run(&options).unwrap();
        let mut bent: f64 = 0.0;
        for (q, qd) in run.q.iter().zip(&run.qd) {
            let m = mass_matrix(&model, &mut ws, q).clone();
            assert!((&m - m.transpose()).amax() <= 1e-13 * m.amax());
            assert!(
                m.cholesky().is_some(),
                "{basis}/{corr}: M not positive definite at {q:?}"
            );
            let e = kinetic_energy(&model, &mut ws, q, qd) + potential_energy(&model, &mut ws, q);
            assert!(
                ((e - e0) / e0).abs() < 1e-8,
                "{basis}/{corr}: E {e0} -> {e}"
            );
            let h = bias_forces(&model, &mut ws, q, qd);
            assert!(h.iter().all(|x| x.is_finite()));
            for d in run.tip_deflections.iter().flatten() {
                bent = bent.max(d[0].abs());
            }
        }
        assert!(
            bent > 1e-3,
            "{basis}/{corr}: the links hardly bent ({bent} m)"
        );
    }
}

#[test]
fn bad_basis_and_corrections_are_named() {
    // Reference: docs/urdf-extension.md, `basis` and `corrections` of <flex:beam>.
    let e = from_str(&arm("clamped-pinned", "none", 2)).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(&e, LoadError::InvalidValue { attribute, value, .. } if attribute == "basis" && value == "clamped-pinned"),
        "{e:?}"
    );
    assert!(
        msg.contains("clamped-free") && msg.contains("clamped-tip-mass") && msg.contains("line 8"),
        "{msg}"
    );
    let e = from_str(&arm("clamped-free", "stations", 2)).unwrap_err();
    let msg = e.to_string();
    assert!(
        matches!(&e, LoadError::InvalidValue { attribute, value, .. } if attribute == "corrections" && value == "stations"),
        "{e:?}"
    );
    assert!(
        msg.contains("`none`")
            && msg.contains("`tip`")
            && msg.contains("`joints`")
            && msg.contains("line 8"),
        "{msg}"
    );
    // Tip corrections on top of many loaded modes: the modes already hold the tip loads' static shapes, so
    // the correction shapes cannot be computed accurately; flexlink refuses, naming the link.
    let e = from_str(&arm("clamped-tip-mass", "tip", 40)).unwrap_err();
    assert!(
        matches!(&e, LoadError::Model { link, line: 8, .. } if link == "link1"),
        "{e:?}"
    );
}

/// Tip deflection histories (w of each flexible link, every 10 ms) of the arm of [`arm`] with link 1 on the
/// given basis and the modal damping ratio `zeta` in both its planes; shoulder cycloidal 0.5 rad in 0.8 s,
/// elbow held, gravity off, 1 s, DOP853 at rtol 1e-9.
fn arm_tip_histories(basis: &str, corrections: &str, modes: usize, zeta: f64) -> Vec<[f64; 2]> {
    let text = arm(basis, corrections, modes).replacen(
        "<flex:rectangle along_y=\"0.008\" along_z=\"0.0134\"/>",
        &format!(
            "<flex:rectangle along_y=\"0.008\" along_z=\"0.0134\"/>\
             <flex:damping w=\"{zeta}\" v=\"{zeta}\"/>"
        ),
        1,
    );
    let model = ChainModel::new(&load(&text), [0.0; 3]).unwrap();
    let mut sim = chain::Simulation::new(&model);
    let cycloid = chain::Profile::cycloidal(0.5, 0.8).unwrap();
    sim.drive("shoulder", chain::Drive::Prescribed(cycloid))
        .unwrap();
    let held = chain::Profile::constant(0.0).unwrap();
    sim.drive("elbow", chain::Drive::Prescribed(held)).unwrap();
    let options = chain::SimulationOptions::new(1.0)
        .method(chain::Method::dop853(1e-9, 1e-12))
        .output(chain::OutputTimes::Even(0.01));
    let run = sim.run(&options).unwrap();
    run.tip_deflections
        .iter()
        .map(|links| [links[0][0], links[1][0]])
        .collect()
}

/// The largest difference of two tip histories over either link, each relative to the peak of `b`'s.
fn history_difference(a: &[[f64; 2]], b: &[[f64; 2]]) -> f64 {
    (0..2)
        .map(|k| {
            let peak = b.iter().map(|y| y[k].abs()).fold(0.0, f64::max);
            let diff = a.iter().zip(b).map(|(x, y)| (x[k] - y[k]).abs());
            diff.fold(0.0, f64::max) / peak
        })
        .fold(0.0, f64::max)
}

#[test]
fn undamped_the_bases_converge_to_one_answer_damped_each_to_its_own() {
    // Reference: every admissible shape set is a Ritz discretisation of the same undamped beam, so the
    // converged histories of two bases must agree (docs/model.md §3.8); modal damping 2ζω acts on each shape
    // at its own basis frequency (docs/urdf-extension.md, `flex:damping`), so with the same ζ the loaded
    // modes (link 1 carries a 0.5 kg housing, the elbow and link 2) and the bare clamped-free modes with tip
    // corrections are two different damping operators. Measured: undamped, 4 loaded modes and 4 clamped-free
    // modes + tip corrections differ by 3.1e-6 of the peaks; with ζ = 5 % by 1.4e-1; the damped loaded basis
    // is within 7.6e-7 of itself at 6 modes (its own converged answer).
    let loaded = |modes, zeta| arm_tip_histories("clamped-tip-mass", "none", modes, zeta);
    let corrected = |zeta| arm_tip_histories("clamped-free", "tip", 4, zeta);
    let undamped = history_difference(&loaded(4, 0.0), &corrected(0.0));
    let damped = history_difference(&loaded(4, 0.05), &corrected(0.05));
    let own = history_difference(&loaded(4, 0.05), &loaded(6, 0.05));
    println!("undamped {undamped:.3e}, damped {damped:.3e}, damped loaded 4 vs 6 modes {own:.3e}");
    assert!(undamped < 1e-4, "undamped bases differ by {undamped}");
    assert!(
        own < 1e-4,
        "the damped loaded basis is not converged: {own}"
    );
    assert!(damped > 100.0 * undamped.max(own), "damped {damped}");
}
